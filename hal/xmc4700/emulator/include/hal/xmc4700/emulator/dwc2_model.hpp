#pragma once
/// @file
/// A behavioural model of the parts of the Synopsys DWC2 USB core (device
/// mode, slave mode) that the USB0 driver uses, on top of the emulated
/// register file, plus the host's side of the bus: SETUP, IN and OUT
/// transactions, bus reset, suspend/resume, plug and unplug.
///
/// Modelled (from the DWC2 programming model as the XMC4700 manual describes
/// it): GRSTCTL self-clearing reset/flush bits and AHBIdle; GINTSTS
/// write-1-to-clear events, RxFLvl/IEPInt/OEPInt/OTGInt derived from the
/// FIFO and endpoint state; GOTGINT; the shared RX FIFO with its status
/// entries popped through GRXSTSP and data words read from any FIFO address,
/// limited to GRXFSIZ words; per-endpoint TX FIFOs limited to their
/// configured depth (overflows counted), DTXFSTS; DxEPCTL action bits (CNAK,
/// SNAK, SetD0PID, EPDis), EPEna cleared at transfer end, STALL on EP0
/// cleared by a SETUP; DxEPTSIZ packet and byte counts; DAINT.

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hal/xmc4700/emulator/register_file.hpp"

namespace radavoid::hal::xmc4700::emulator {

class Dwc2Model {
 public:
  static constexpr unsigned kEndpoints = 7;

  /// Installs the register hooks; `fifo_ram_words` is what GHWCFG3 reports.
  explicit Dwc2Model(RegisterFile& rf, std::uint32_t fifo_ram_words = 320);
  ~Dwc2Model();
  Dwc2Model(const Dwc2Model&) = delete;
  Dwc2Model& operator=(const Dwc2Model&) = delete;

  // The host side.
  void plug();       ///< VBUS on: session valid, session request interrupt
  void unplug();     ///< VBUS off: session end
  void bus_reset();  ///< USB reset then enumeration done at full speed
  void suspend();
  void resume();
  /// A SETUP transaction (always ACKed by the core when the RX FIFO has room).
  bool setup(std::span<const std::uint8_t, 8> packet);
  enum class Handshake { kAck, kNak, kStall };
  struct InResult {
    Handshake handshake = Handshake::kNak;
    std::vector<std::uint8_t> data;  ///< with kAck: the packet (may be empty)
  };
  InResult in(unsigned ep);
  Handshake out(unsigned ep, std::span<const std::uint8_t> data);

  // Inspection.
  [[nodiscard]] bool pulled_up() const;        ///< DCTL.SftDiscon clear
  [[nodiscard]] std::uint8_t address() const;  ///< DCFG.DevAddr
  /// Empty when RX and TX FIFOs are disjoint and inside the FIFO RAM (TX FIFOs
  /// in use at least 16 words), else the reason.
  [[nodiscard]] std::string fifo_layout_error() const;
  [[nodiscard]] std::uint32_t tx_fifo_depth(unsigned ep) const;
  [[nodiscard]] std::uint32_t rx_fifo_depth() const;
  std::uint32_t tx_overflows = 0;
  std::uint32_t rx_underflows = 0;  ///< FIFO reads with no data word, GRXSTSP with no entry
  std::uint32_t core_resets = 0;

 private:
  struct RxEntry {
    std::uint32_t status = 0;
    std::vector<std::uint32_t> words;
    enum class Kind { kData, kOutDone, kSetupDone } kind = Kind::kData;
    unsigned ep = 0;
  };
  std::optional<std::uint32_t> on_read(std::uintptr_t address);
  bool on_write(std::uintptr_t address, std::uint32_t value);
  [[nodiscard]] std::uint32_t gintsts() const;
  [[nodiscard]] std::uint32_t daint() const;
  [[nodiscard]] std::uint32_t rx_used_words() const;
  void reset_core();

  RegisterFile& rf_;
  std::uint32_t fifo_ram_words_;
  std::uint32_t events_ = 0;  ///< latched GINTSTS events
  std::uint32_t gotgint_ = 0;
  bool session_valid_ = false;
  std::array<std::uint32_t, kEndpoints> diepint_{};
  std::array<std::uint32_t, kEndpoints> doepint_{};
  std::array<bool, kEndpoints> in_nak_{};
  std::array<bool, kEndpoints> out_nak_{};
  std::deque<RxEntry> rx_;
  std::deque<std::uint32_t> popped_words_;
  std::array<std::deque<std::uint32_t>, kEndpoints> tx_;
};

}  // namespace radavoid::hal::xmc4700::emulator
