#include "hal/emulated/emulated_config_flash.hpp"

#include <algorithm>

namespace radavoid::hal::emulated {
namespace {

// A small deterministic generator for the undefined state a cut leaves.
std::uint32_t next(std::uint32_t& s) noexcept {
  s ^= s << 13U;
  s ^= s >> 17U;
  s ^= s << 5U;
  return s;
}

}  // namespace

EmulatedConfigFlash::EmulatedConfigFlash(std::size_t bank_bytes, std::size_t page_bytes, std::uint8_t erased_value)
    : bank_bytes_(bank_bytes), page_bytes_(page_bytes), erased_(erased_value) {
  for (auto& b : banks_) b.assign(bank_bytes_, erased_);
}

void EmulatedConfigFlash::cut_power_during_operation(std::uint32_t n, std::uint32_t seed) noexcept {
  cut_at_ = static_cast<std::int64_t>(operations_) + n;
  seed_ = seed == 0 ? 1U : seed;
}

bool EmulatedConfigFlash::fails_now() noexcept {
  const bool cut = cut_at_ >= 0 && static_cast<std::int64_t>(operations_) == cut_at_;
  ++operations_;
  if (cut) {
    powered_ = false;
    cut_at_ = -1;
  }
  return cut;
}

FlashStatus EmulatedConfigFlash::erase_bank(std::uint8_t bank) noexcept {
  if (!powered_) return FlashStatus::kFailed;
  if (bank >= kBanks) return FlashStatus::kOutOfRange;
  if (fails_now()) {
    // An interrupted erase: some bytes erased, some old, some neither.
    for (auto& byte : banks_[bank]) {
      const std::uint32_t r = next(seed_) % 3U;
      if (r == 0U) byte = erased_;
      if (r == 1U) byte = static_cast<std::uint8_t>(next(seed_));
    }
    return FlashStatus::kFailed;
  }
  std::fill(banks_[bank].begin(), banks_[bank].end(), erased_);
  return FlashStatus::kOk;
}

FlashStatus EmulatedConfigFlash::program_page(std::uint8_t bank, std::size_t offset,
                                              std::span<const std::uint8_t> page) noexcept {
  if (!powered_) return FlashStatus::kFailed;
  if (bank >= kBanks || page.size() != page_bytes_ || offset % page_bytes_ != 0 || offset + page.size() > bank_bytes_) {
    return FlashStatus::kOutOfRange;
  }
  if (fails_now()) {
    // An interrupted program: a prefix written, then undefined bytes.
    const std::size_t written = next(seed_) % page.size();
    std::copy_n(page.begin(), written, banks_[bank].begin() + static_cast<std::ptrdiff_t>(offset));
    for (std::size_t i = written; i < page.size(); ++i) {
      if (next(seed_) % 2U == 0U) banks_[bank][offset + i] = static_cast<std::uint8_t>(next(seed_));
    }
    return FlashStatus::kFailed;
  }
  std::copy(page.begin(), page.end(), banks_[bank].begin() + static_cast<std::ptrdiff_t>(offset));
  return FlashStatus::kOk;
}

FlashStatus EmulatedConfigFlash::read(std::uint8_t bank, std::size_t offset,
                                      std::span<std::uint8_t> out) const noexcept {
  if (bank >= kBanks || offset > bank_bytes_ || out.size() > bank_bytes_ - offset) return FlashStatus::kOutOfRange;
  std::copy_n(banks_[bank].begin() + static_cast<std::ptrdiff_t>(offset), out.size(), out.begin());
  return FlashStatus::kOk;
}

}  // namespace radavoid::hal::emulated
