#include "hal/xmc4700/usb0_device.hpp"

#include <algorithm>

#include "hal/cortex_m/system_registers.hpp"
#include "hal/xmc4700/clock_tree.hpp"
#include "hal/xmc4700/cpu.hpp"
#include "hal/xmc4700/mmio.hpp"
#include "hal/xmc4700/regs/usb0.hpp"
#include "hal/xmc4700/scu.hpp"

namespace radavoid::hal::xmc4700 {
namespace {

namespace u = usb0;

/// Polls of a self-clearing GRSTCTL bit: the core needs a few PHY clocks
/// (well under 1 us at 48 MHz); 2 000 reads are far more at 144 MHz.
constexpr unsigned kResetPolls = 2000;
constexpr std::uint32_t kFifoStartRx = 0;
constexpr std::uint32_t kFifoStartTx0 = kFifoStartRx + kUsb0Fifos.rx_words;
constexpr std::uint32_t kFifoStartTx1 = kFifoStartTx0 + kUsb0Fifos.tx0_words;
constexpr std::uint32_t kFifoStartTx2 = kFifoStartTx1 + kUsb0Fifos.tx1_words;
constexpr unsigned kBulkEp = 1;
constexpr unsigned kNotifyEp = 2;
constexpr std::uint32_t kSetupBytes = 8;
constexpr std::uint32_t kForceModeDelay_us = 25'000U;
/// NVIC ISER word holding USB0's enable bit.
constexpr std::uintptr_t kNvicIserUsb = cortex_m::nvic_iser(u::kUsbIrq);

bool wait_clear(std::uintptr_t address, std::uint32_t bits) noexcept {
  for (unsigned i = 0; i < kResetPolls; ++i) {
    if ((mmio::read(address) & bits) == 0U) return true;
  }
  return false;
}

bool wait_set(std::uintptr_t address, std::uint32_t bits) noexcept {
  for (unsigned i = 0; i < kResetPolls; ++i) {
    if ((mmio::read(address) & bits) == bits) return true;
  }
  return false;
}

constexpr std::uint32_t fifo_size(std::uint32_t start, std::uint32_t depth) noexcept {
  return (depth << 16U) | start;
}

}  // namespace

Usb0Status Usb0Device::init(const Usb0Config& config, usb::DeviceFunction& function) noexcept {
  state_ = Usb0State::kOff;
  irq_enabled_ = false;
  config_ = config;
  fn_ = &function;
  stats_ = Usb0Stats{};
  if (peripheral_enable(PeripheralBit{static_cast<std::uint8_t>(u::kPrUsbRegister),
                                      static_cast<std::uint8_t>(u::kPrUsbBit)}) != ScuStatus::kOk) {
    return Usb0Status::kModuleInReset;
  }
  mmio::write(u::kScuPwrset, u::kPwrUsbphypdq | u::kPwrUsbotgen);  // PWRSET: write 1 to set

  // Core reset: wait for the AHB master to idle, then CSftRst until it clears.
  if (!wait_set(u::kGrstctl, u::kGrstctlAhbidle)) return Usb0Status::kCoreNotIdle;
  mmio::write(u::kGrstctl, u::kGrstctlCsftrst);
  if (!wait_clear(u::kGrstctl, u::kGrstctlCsftrst)) return Usb0Status::kCoreResetTimeout;
  if (!wait_set(u::kGrstctl, u::kGrstctlAhbidle)) return Usb0Status::kCoreNotIdle;

  const std::uint32_t fifo_ram_words = mmio::read(u::kGhwcfg3) >> 16U;
  if (fifo_ram_words < kUsb0Fifos.total_words()) return Usb0Status::kFifoRamTooSmall;

  mmio::write(u::kPcgcctl, 0U);  // PHY clock running, AHB clock not gated
  // Full-speed on-chip PHY, device mode forced (no ID pin), turnaround time.
  mmio::write(u::kGusbcfg, u::kGusbcfgPhysel | u::kGusbcfgForceDevMode |
                               mmio::field(config.turnaround, u::kGusbcfgTrdtPos, 4U) | 0x7U /* TOutCal */);
  // The forced mode takes effect after 25 ms (DWC2 programming model): once, at start-up.
  delay_us(kForceModeDelay_us);
  mmio::write(u::kDctl, u::kDctlSftdiscon);  // stay disconnected while configuring
  mmio::write(u::kDcfg, u::kDcfgDevspdFs48 | u::kDcfgNzstsouthshk);

  // FIFO RAM: RX, then TX0, TX1, TX2 (GNPTXFSIZ is the device's EP0 TX FIFO).
  mmio::write(u::kGrxfsiz, kUsb0Fifos.rx_words);
  mmio::write(u::kGnptxfsiz, fifo_size(kFifoStartTx0, kUsb0Fifos.tx0_words));
  mmio::write(u::dieptxf(1), fifo_size(kFifoStartTx1, kUsb0Fifos.tx1_words));
  mmio::write(u::dieptxf(2), fifo_size(kFifoStartTx2, kUsb0Fifos.tx2_words));
  for (unsigned n = 3; n < u::kEndpoints; ++n)
    mmio::write(u::dieptxf(n), fifo_size(kFifoStartTx2 + kUsb0Fifos.tx2_words, 0U));
  if (!flush_fifos(u::kGrstctlTxfnumAll, true)) ++stats_.fifo_timeouts;

  for (unsigned n = 0; n < u::kEndpoints; ++n) {
    mmio::write(u::diepctl(n), n == 0U ? 0U : u::kEpctlSnak);
    mmio::write(u::doepctl(n), u::kEpctlSnak);
    mmio::write(u::diepint(n), 0xFFFFU);
    mmio::write(u::doepint(n), 0xFFFFU);
  }
  mmio::write(u::kDiepmsk, u::kEpintXfercompl | u::kEpintTimeout);
  mmio::write(u::kDoepmsk, u::kEpintXfercompl | u::kEpintSetup);
  mmio::write(u::kDaintmsk, 0U);
  mmio::write(u::kGotgint, 0xFFFFFFFFU);
  mmio::write(u::kGintsts, 0xFFFFFFFFU);
  mmio::write(u::kGintmsk, u::kIntOtg | u::kIntRxflvl | u::kIntUsbsusp | u::kIntUsbrst | u::kIntEnumdone | u::kIntIep |
                               u::kIntOep | u::kIntSessreq | u::kIntWkup);
  mmio::write(u::kGahbcfg, u::kGahbcfgGlblIntrMsk);  // slave mode (DMAEn 0)

  ep0_ = Ep0::kIdle;
  configured_ = in_busy_ = in_zlp_due_ = in_halted_ = out_armed_ = out_halted_ = false;
  setup_valid_ = false;
  state_ = (mmio::read(u::kGotgctl) & u::kGotgctlBsesvld) != 0U ? Usb0State::kPowered : Usb0State::kDetached;
  mmio::write(u::kDctl, 0U);  // connect: the PHY applies the D+ pull-up
  irq_enabled_ = config.enable_irq;
  if (irq_enabled_) nvic_enable(u::kUsbIrq, config.irq_priority);
  return Usb0Status::kOk;
}

// Only the USB0 interrupt is masked (NVIC), never the acquisition's: a
// write from the main loop must not delay a sample tick. The read-back of
// ISER completes the ICER write (strongly-ordered PPB) before the critical
// section starts. In polling mode the caller and on_interrupt() share one
// context and nothing needs masking.
std::uint32_t Usb0Device::lock() noexcept {
  if (!irq_enabled_) return 0U;
  nvic_disable(u::kUsbIrq);
  (void)mmio::read(kNvicIserUsb);
  return 1U;
}
void Usb0Device::unlock(std::uint32_t s) noexcept {
  if (s != 0U) nvic_enable(u::kUsbIrq, config_.irq_priority);
}

bool Usb0Device::flush_fifos(std::uint32_t tx_fifo_number, bool rx) noexcept {
  bool ok = true;
  mmio::write(u::kGrstctl, u::kGrstctlTxfflsh | (tx_fifo_number << u::kGrstctlTxfnumPos));
  ok = wait_clear(u::kGrstctl, u::kGrstctlTxfflsh) && ok;
  if (rx) {
    mmio::write(u::kGrstctl, u::kGrstctlRxfflsh);
    ok = wait_clear(u::kGrstctl, u::kGrstctlRxfflsh) && ok;
  }
  return ok;
}

void Usb0Device::on_interrupt() noexcept {
  if (state_ == Usb0State::kOff) return;
  ++stats_.interrupts;
  const std::uint32_t pending = mmio::read(u::kGintsts) & mmio::read(u::kGintmsk);
  if ((pending & u::kIntOtg) != 0U) handle_otg();
  if ((pending & u::kIntSessreq) != 0U) {
    mmio::write(u::kGintsts, u::kIntSessreq);
    ++stats_.sessions;
    if (state_ == Usb0State::kDetached) state_ = Usb0State::kPowered;
  }
  if ((pending & u::kIntUsbrst) != 0U) {
    mmio::write(u::kGintsts, u::kIntUsbrst);
    handle_bus_reset();
  }
  if ((pending & u::kIntEnumdone) != 0U) {
    mmio::write(u::kGintsts, u::kIntEnumdone);
    handle_enum_done();
  }
  if ((pending & u::kIntWkup) != 0U) {
    mmio::write(u::kGintsts, u::kIntWkup);
    if (state_ == Usb0State::kSuspended) {
      state_ = state_before_suspend_;
      ++stats_.resumes;
      fn_->resumed();
      start_bulk_in();
    }
  }
  if ((pending & u::kIntUsbsusp) != 0U) {
    mmio::write(u::kGintsts, u::kIntUsbsusp);
    // A suspend without a session is the bus going idle after an unplug.
    if (state_ != Usb0State::kSuspended && state_ != Usb0State::kDetached) {
      state_before_suspend_ = state_;
      state_ = Usb0State::kSuspended;
      ++stats_.suspends;
      fn_->suspended();
    }
  }
  std::uint32_t endpoints = pending;
  if ((pending & u::kIntRxflvl) != 0U) {
    handle_rx_fifo();
    // Popping a SETUP-done or OUT-done entry raises the endpoint's interrupt now.
    endpoints = mmio::read(u::kGintsts) & mmio::read(u::kGintmsk);
  }
  if ((endpoints & u::kIntOep) != 0U) handle_out_endpoints();
  if ((endpoints & u::kIntIep) != 0U) handle_in_endpoints();
}

void Usb0Device::handle_otg() noexcept {
  const std::uint32_t otg = mmio::read(u::kGotgint);
  mmio::write(u::kGotgint, otg);  // write 1 to clear
  if ((otg & u::kGotgintSesenddet) == 0U) return;
  ++stats_.disconnects;
  configure_endpoints(false);
  ep0_ = Ep0::kIdle;
  setup_valid_ = false;
  mmio::modify(u::kDcfg, u::kDcfgDevaddrMask, 0U);
  state_ = Usb0State::kDetached;
  fn_->disconnected();
}

void Usb0Device::handle_bus_reset() noexcept {
  ++stats_.bus_resets;
  configure_endpoints(false);
  for (unsigned n = 0; n < u::kEndpoints; ++n) {
    mmio::modify(u::doepctl(n), u::kEpctlSnak, u::kEpctlSnak);
    mmio::write(u::diepint(n), 0xFFFFU);
    mmio::write(u::doepint(n), 0xFFFFU);
  }
  if (!flush_fifos(u::kGrstctlTxfnumAll, true)) ++stats_.fifo_timeouts;
  mmio::write(u::kDaintmsk, (1U << 0U) | (1U << 16U));
  mmio::modify(u::kDcfg, u::kDcfgDevaddrMask, 0U);
  ep0_ = Ep0::kIdle;
  setup_valid_ = false;
  state_ = Usb0State::kDefault;
  ep0_arm_out(0);
  fn_->bus_reset();
}

void Usb0Device::handle_enum_done() noexcept {
  ++stats_.enumerations;
  mmio::modify(u::diepctl(0), 0x3U, 0U);  // EP0 MPS code 0: 64 bytes
  mmio::modify(u::kDctl, u::kDctlCgnpinnak, u::kDctlCgnpinnak);
  state_ = Usb0State::kDefault;
  ep0_arm_out(0);
}

void Usb0Device::read_fifo(std::span<std::uint8_t> out, std::size_t bytes) noexcept {
  // Whole words are popped; bytes beyond `out` are discarded.
  for (std::size_t i = 0; i < bytes; i += 4U) {
    const std::uint32_t w = mmio::read(u::fifo(0));
    for (std::size_t k = 0; k < 4U && i + k < bytes; ++k) {
      if (i + k < out.size()) out[i + k] = static_cast<std::uint8_t>(w >> (8U * k));
    }
  }
}

void Usb0Device::write_fifo(unsigned ep, std::span<const std::uint8_t> bytes) noexcept {
  for (std::size_t i = 0; i < bytes.size(); i += 4U) {
    std::uint32_t w = 0;
    for (std::size_t k = 0; k < 4U && i + k < bytes.size(); ++k)
      w |= static_cast<std::uint32_t>(bytes[i + k]) << (8U * k);
    mmio::write(u::fifo(ep), w);
  }
}

void Usb0Device::handle_rx_fifo() noexcept {
  for (unsigned i = 0; i < kRxEntriesPerCall && (mmio::read(u::kGintsts) & u::kIntRxflvl) != 0U; ++i) {
    const std::uint32_t st = mmio::read(u::kGrxstsp);
    const unsigned ep = st & 0xFU;
    const std::size_t count = (st >> u::kRxstsBcntPos) & u::kRxstsBcntMask;
    const std::uint32_t kind = (st >> u::kRxstsPktstsPos) & 0xFU;
    if (kind == u::kPktstsSetupData && ep == 0U && count == kSetupBytes) {
      read_fifo(setup_, count);  // the last of back-to-back SETUPs wins
      setup_valid_ = true;
    } else if (kind == u::kPktstsOutData && ep == 0U) {
      const std::size_t room = ep0_out_.size() - ep0_out_received_;
      read_fifo(std::span<std::uint8_t>(ep0_out_).subspan(ep0_out_received_), count);
      ep0_out_received_ = static_cast<std::uint16_t>(ep0_out_received_ + std::min(room, count));
    } else if (kind == u::kPktstsOutData && ep == kBulkEp) {
      read_fifo(bulk_buf_, count);
      ++stats_.out_packets;
      fn_->put_out(std::span<const std::uint8_t>(bulk_buf_.data(), std::min(count, bulk_buf_.size())));
    } else if (kind == u::kPktstsOutDone || kind == u::kPktstsSetupDone) {
      // Completion entries carry no data; their endpoint interrupts follow.
    } else {
      ++stats_.bad_rx_entries;
      read_fifo({}, count);  // drop the data so the FIFO stays in step
    }
  }
}

void Usb0Device::handle_out_endpoints() noexcept {
  const std::uint32_t daint = mmio::read(u::kDaint) & mmio::read(u::kDaintmsk);
  if ((daint & (1U << 16U)) != 0U) {
    const std::uint32_t flags = mmio::read(u::doepint(0)) & mmio::read(u::kDoepmsk);
    mmio::write(u::doepint(0), flags);
    if ((flags & u::kEpintXfercompl) != 0U) {
      if (ep0_ == Ep0::kDataOut) {
        if (ep0_out_received_ >= ep0_out_expected_) {
          const bool ok = fn_->control_out_done(std::span<const std::uint8_t>(ep0_out_.data(), ep0_out_expected_));
          if (ok) {
            ep0_status_in();
          } else {
            ep0_stall();
          }
        } else {
          ep0_arm_out(static_cast<std::uint16_t>(ep0_out_expected_ - ep0_out_received_));
        }
      } else if (ep0_ == Ep0::kStatusOut) {
        ep0_ = Ep0::kIdle;
        ep0_arm_out(0);
      }
    }
    if ((flags & u::kEpintSetup) != 0U) handle_setup();
  }
  if ((daint & (1U << (16U + kBulkEp))) != 0U) {
    const std::uint32_t flags = mmio::read(u::doepint(kBulkEp)) & mmio::read(u::kDoepmsk);
    mmio::write(u::doepint(kBulkEp), flags);
    if ((flags & u::kEpintXfercompl) != 0U) {
      out_armed_ = false;
      arm_bulk_out();
    }
  }
}

void Usb0Device::handle_in_endpoints() noexcept {
  const std::uint32_t daint = mmio::read(u::kDaint) & mmio::read(u::kDaintmsk);
  if ((daint & 1U) != 0U) {
    const std::uint32_t flags = mmio::read(u::diepint(0)) & mmio::read(u::kDiepmsk);
    mmio::write(u::diepint(0), flags);
    if ((flags & u::kEpintXfercompl) != 0U) {
      if (ep0_ == Ep0::kDataIn) {
        ep0_in_sent_ += ep0_in_last_;
        if (ep0_in_sent_ < ep0_in_.size() || ep0_in_zlp_) {
          if (ep0_in_sent_ >= ep0_in_.size()) ep0_in_zlp_ = false;
          ep0_send_next();
        } else {
          ep0_ = Ep0::kStatusOut;  // the host's zero-length OUT ends the transfer
          ep0_arm_out(0);
        }
      } else if (ep0_ == Ep0::kStatusIn) {
        ep0_ = Ep0::kIdle;
        ep0_arm_out(0);
      }
    }
  }
  if ((daint & (1U << kBulkEp)) != 0U) {
    const std::uint32_t flags = mmio::read(u::diepint(kBulkEp)) & mmio::read(u::kDiepmsk);
    mmio::write(u::diepint(kBulkEp), flags);
    if ((flags & u::kEpintXfercompl) != 0U) {
      in_busy_ = false;
      start_bulk_in();
    }
  }
}

void Usb0Device::handle_setup() noexcept {
  if (!setup_valid_) return;
  setup_valid_ = false;
  if (ep0_ == Ep0::kDataIn || ep0_ == Ep0::kStatusIn) {
    // A new SETUP aborts the previous control transfer: drop its IN data.
    if (!flush_fifos(0, false)) ++stats_.fifo_timeouts;
  }
  ++stats_.setups;
  const usb::SetupPacket s = usb::SetupPacket::parse(setup_);
  const usb::ControlReply r = fn_->control_setup(s, ep0_scratch_);
  switch (r.kind) {
    case usb::ControlKind::kStall:
      ep0_stall();
      return;
    case usb::ControlKind::kNoData:
      if (r.set_address >= 0) {
        // DWC2: the address goes into DCFG before the status stage.
        mmio::modify(u::kDcfg, u::kDcfgDevaddrMask, static_cast<std::uint32_t>(r.set_address) << u::kDcfgDevaddrPos);
        state_ = r.set_address == 0 ? Usb0State::kDefault : Usb0State::kAddressed;
      }
      if (r.configuration_changed) {
        configure_endpoints(r.configuration != 0U);
        state_ = r.configuration != 0U ? Usb0State::kConfigured : Usb0State::kAddressed;
      }
      if (r.halt_changed) set_halt(r.halt_endpoint, r.halt);
      ep0_status_in();
      return;
    case usb::ControlKind::kIn:
      ep0_in_ = r.in;
      ep0_in_sent_ = 0;
      // A short answer that ends on a packet boundary is closed by a zero-length packet.
      ep0_in_zlp_ = r.in.size() < s.length && (r.in.size() % usb::kEp0PacketBytes) == 0U && !r.in.empty();
      ep0_ = Ep0::kDataIn;
      ep0_send_next();
      return;
    case usb::ControlKind::kOut:
      if (r.out_length > ep0_out_.size() || r.out_length != s.length) {
        ep0_stall();
        return;
      }
      ep0_out_expected_ = r.out_length;
      ep0_out_received_ = 0;
      ep0_ = Ep0::kDataOut;
      ep0_arm_out(r.out_length);
      return;
  }
}

void Usb0Device::ep0_send_next() noexcept {
  const std::size_t left = ep0_in_.size() - ep0_in_sent_;
  const auto n = static_cast<std::uint16_t>(std::min<std::size_t>(left, usb::kEp0PacketBytes));
  ep0_in_last_ = n;
  mmio::write(u::dieptsiz(0), (1U << u::kTsizPktcntPos) | n);
  mmio::modify(u::diepctl(0), u::kEpctlEpena | u::kEpctlCnak | u::kEpctlStall, u::kEpctlEpena | u::kEpctlCnak);
  write_fifo(0, ep0_in_.subspan(ep0_in_sent_, n));
}

void Usb0Device::ep0_status_in() noexcept {
  ep0_ = Ep0::kStatusIn;
  mmio::write(u::dieptsiz(0), 1U << u::kTsizPktcntPos);  // one zero-length packet
  mmio::modify(u::diepctl(0), u::kEpctlEpena | u::kEpctlCnak | u::kEpctlStall, u::kEpctlEpena | u::kEpctlCnak);
}

void Usb0Device::ep0_arm_out(std::uint16_t bytes) noexcept {
  // Up to 3 back-to-back SETUPs are always accepted; one OUT packet of `bytes`
  // (64 for the zero-length status packet).
  const std::uint32_t size = bytes == 0U ? usb::kEp0PacketBytes : bytes;
  mmio::write(u::doeptsiz(0), (3U << u::kTsizSupcntPos) | (1U << u::kTsizPktcntPos) | size);
  mmio::modify(u::doepctl(0), u::kEpctlEpena | u::kEpctlCnak | u::kEpctlStall, u::kEpctlEpena | u::kEpctlCnak);
}

void Usb0Device::ep0_stall() noexcept {
  ++stats_.ep0_stalls;
  // The core clears both STALLs itself when the next SETUP arrives.
  mmio::modify(u::diepctl(0), u::kEpctlStall, u::kEpctlStall);
  mmio::write(u::doeptsiz(0), (3U << u::kTsizSupcntPos) | (1U << u::kTsizPktcntPos) | kSetupBytes * 3U);
  mmio::modify(u::doepctl(0), u::kEpctlStall | u::kEpctlEpena, u::kEpctlStall | u::kEpctlEpena);
  ep0_ = Ep0::kIdle;
}

void Usb0Device::configure_endpoints(bool on) noexcept {
  if (on) {
    const std::uint32_t bulk = usb::kBulkPacketBytes | u::kEpctlUsbactep | (u::kEpTypeBulk << u::kEpctlTypePos) |
                               u::kEpctlSetd0pid | u::kEpctlSnak;
    mmio::write(u::diepctl(kBulkEp), bulk | (kBulkEp << u::kEpctlTxfnumPos));
    mmio::write(u::doepctl(kBulkEp), bulk);
    mmio::write(u::diepctl(kNotifyEp), usb::kNotifyPacketBytes | u::kEpctlUsbactep |
                                           (u::kEpTypeInterrupt << u::kEpctlTypePos) |
                                           (kNotifyEp << u::kEpctlTxfnumPos) | u::kEpctlSetd0pid | u::kEpctlSnak);
    mmio::modify(u::kDaintmsk, (1U << kBulkEp) | (1U << (16U + kBulkEp)), (1U << kBulkEp) | (1U << (16U + kBulkEp)));
    configured_ = true;
    in_busy_ = in_zlp_due_ = in_halted_ = out_armed_ = out_halted_ = false;
    arm_bulk_out();
    start_bulk_in();
    return;
  }
  if (configured_ || (mmio::read(u::diepctl(kBulkEp)) & u::kEpctlUsbactep) != 0U) {
    for (unsigned ep = kBulkEp; ep <= kNotifyEp; ++ep) {
      const bool in_on = (mmio::read(u::diepctl(ep)) & u::kEpctlEpena) != 0U;
      mmio::write(u::diepctl(ep), u::kEpctlSnak | (in_on ? u::kEpctlEpdis : 0U));
    }
    const bool out_on = (mmio::read(u::doepctl(kBulkEp)) & u::kEpctlEpena) != 0U;
    mmio::write(u::doepctl(kBulkEp), u::kEpctlSnak | (out_on ? u::kEpctlEpdis : 0U));
    if (!flush_fifos(kBulkEp, false) || !flush_fifos(kNotifyEp, false)) ++stats_.fifo_timeouts;
  }
  mmio::modify(u::kDaintmsk, (1U << kBulkEp) | (1U << (16U + kBulkEp)), 0U);
  configured_ = false;
  in_busy_ = in_zlp_due_ = out_armed_ = false;
}

void Usb0Device::set_halt(std::uint8_t endpoint, bool halt) noexcept {
  const unsigned ep = endpoint & 0x7FU;
  const bool in = (endpoint & 0x80U) != 0U;
  const std::uintptr_t ctl = in ? u::diepctl(ep) : u::doepctl(ep);
  if (halt) {
    mmio::modify(ctl, u::kEpctlStall, u::kEpctlStall);
  } else {
    // Clearing a halt resets the data toggle to DATA0 (USB 2.0 9.4.5).
    mmio::modify(ctl, u::kEpctlStall | u::kEpctlSetd0pid, u::kEpctlSetd0pid);
  }
  if (ep == kBulkEp && in) {
    in_halted_ = halt;
    if (!halt) start_bulk_in();
  } else if (ep == kBulkEp) {
    out_halted_ = halt;
    if (!halt) arm_bulk_out();
  }
}

void Usb0Device::start_bulk_in() noexcept {
  if (!configured_ || in_busy_ || in_halted_ || state_ == Usb0State::kSuspended) return;
  const std::size_t pending = fn_->in_pending();
  if (pending == 0U && !in_zlp_due_) return;
  const std::uint32_t free_words = mmio::read(u::dtxfsts(kBulkEp)) & 0xFFFFU;
  if (free_words < kUsb0Fifos.tx1_words) return;  // the previous packets are still leaving
  const std::size_t n = fn_->take_in(bulk_buf_);
  const std::uint32_t packets =
      n == 0U ? 1U : static_cast<std::uint32_t>((n + usb::kBulkPacketBytes - 1U) / usb::kBulkPacketBytes);
  in_zlp_due_ = n > 0U && (n % usb::kBulkPacketBytes) == 0U;
  mmio::write(u::dieptsiz(kBulkEp), (packets << u::kTsizPktcntPos) | static_cast<std::uint32_t>(n));
  mmio::modify(u::diepctl(kBulkEp), u::kEpctlEpena | u::kEpctlCnak, u::kEpctlEpena | u::kEpctlCnak);
  write_fifo(kBulkEp, std::span<const std::uint8_t>(bulk_buf_.data(), n));
  stats_.in_packets += packets;
  in_busy_ = true;
}

void Usb0Device::arm_bulk_out() noexcept {
  if (!configured_ || out_armed_ || out_halted_) return;
  if (fn_->out_room() < 2U * usb::kBulkPacketBytes) {
    ++stats_.out_paused;
    return;
  }
  mmio::write(u::doeptsiz(kBulkEp), (2U << u::kTsizPktcntPos) | (2U * usb::kBulkPacketBytes));
  mmio::modify(u::doepctl(kBulkEp), u::kEpctlEpena | u::kEpctlCnak, u::kEpctlEpena | u::kEpctlCnak);
  out_armed_ = true;
}

}  // namespace radavoid::hal::xmc4700
