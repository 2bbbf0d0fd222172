#pragma once
/// @file
/// The configuration kept in flash: two copies in two banks, each a record
///   page 0:  u32 magic "RAVC", u32 sequence, u32 text length, u32 CRC-32
///            (IEEE 802.3, over sequence, length and text)
///   page 1+: the configuration as key = value text (write_config_text)
/// A save erases the bank that does not hold the newest valid copy, programs
/// the text pages, then the header page last: until that last page is
/// complete the new record is invalid and the old copy stays the newest, so a
/// power cut at any moment of a save loses nothing. Loading takes the newest
/// copy whose CRC matches and whose text the firmware accepts; otherwise the
/// other copy; otherwise the defaults, with the reason written out.
/// Text rather than a binary image: a firmware update that adds or changes keys
/// still reads what it can check, and rejects with a reason what it cannot.

#include <array>
#include <cstdint>

#include "common/capacities.hpp"
#include "common/text_writer.hpp"
#include "firmware/config/config.hpp"
#include "hal/config_flash.hpp"

namespace radavoid::fw::config {

enum class [[nodiscard]] StoreStatus : std::uint8_t{
    kOk = 0,
    kTooLarge,    ///< the configuration text does not fit a bank (or kMaxConfigTextBytes)
    kFlashError,  ///< an erase or program failed (power cut, flash fault): the previous copy is intact
};

enum class LoadSource : std::uint8_t { kBank0 = 0, kBank1 = 1, kDefaults = 2 };

struct LoadResult {
  LoadSource source = LoadSource::kDefaults;
  std::uint32_t sequence = 0;  ///< of the copy used (0 for defaults)
};

class ConfigStore {
 public:
  explicit ConfigStore(hal::ConfigFlash& flash) noexcept : flash_(flash) {}

  /// Sets `config` from the newest usable copy, or to the defaults; `reason`
  /// receives one line saying which copy was used and why any other was not.
  LoadResult load(FirmwareConfig& config, TextWriter& reason) noexcept;
  /// Saves `config` as the newest copy.
  StoreStatus save(const FirmwareConfig& config) noexcept;

 private:
  struct Header {
    bool valid = false;
    std::uint32_t sequence = 0;
    std::uint32_t length = 0;
  };
  Header check_bank(std::uint8_t bank, TextWriter& why) noexcept;

  hal::ConfigFlash& flash_;
  std::array<char, kMaxConfigTextBytes> text_{};
  std::array<std::uint8_t, 256> page_{};  ///< one flash page (the XMC4700's page size)
};

}  // namespace radavoid::fw::config
