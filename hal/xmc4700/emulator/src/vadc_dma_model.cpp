#include "hal/xmc4700/emulator/vadc_dma_model.hpp"

#include "hal/xmc4700/emulator/register_file.hpp"

namespace radavoid::hal::xmc4700::emulator {

using namespace vadc_dma;

void VadcDmaModel::sync() {
  auto& log = RegisterFile::get().log;
  for (; seen_ < log.size(); ++seen_) {
    const Access& x = log[seen_];
    if (x.kind != Access::Kind::kWrite) continue;
    for (unsigned c = 0; c < 4U; ++c) {
      if (x.address == dma_ch(c) + 0x08U) dar_[c] = x.value;
      if (x.address == dma_ch(c) + 0x1CU) {
        block_ts_[c] = x.value & 0xFFFU;
        done_[c] = 0;
      }
    }
    if (x.address == kChEnReg) {
      for (unsigned c = 0; c < 4U; ++c) {
        if ((x.value >> (8U + c)) & 1U) enabled_[c] = ((x.value >> c) & 1U) != 0U;
      }
      for (unsigned c = 0; c < 4U; ++c) {
        if (enabled_[c] && pending_[kLine[c]]) {
          pending_[kLine[c]] = false;
          transfer(c, last_value_[c]);
        }
      }
    }
    if (x.address == kClearTfr) tfr_ &= ~x.value;
    if (x.address == kClearErr) err_ &= ~x.value;
    if (x.address == kDlrOvrclr) overrun_ &= ~x.value;
    if (x.address == kDlrLnen) {
      for (unsigned line = 0; line < 8U; ++line) {
        if (((x.value >> line) & 1U) == 0U) pending_[line] = false;
      }
    }
  }
}

std::optional<std::uint32_t> VadcDmaModel::read(std::uintptr_t a) {
  sync();
  for (unsigned c = 0; c < 4U; ++c) {
    if (a == dma_ch(c) + 0x1CU) return done_[c];
  }
  if (a == kChEnReg) {
    std::uint32_t v = 0;
    for (unsigned c = 0; c < 4U; ++c) v |= enabled_[c] ? 1U << c : 0U;
    return v;
  }
  if (a == kStatusTfr) return tfr_;
  if (a == kStatusErr) return err_;
  if (a == kDlrOvrstat) return overrun_;
  return std::nullopt;
}

void VadcDmaModel::convert() {
  sync();
  for (unsigned c = 0; c < 4U; ++c) {
    const auto value = static_cast<std::uint16_t>(code(c, conversions_[c]++));
    last_value_[c] = value;
    const unsigned line = kLine[c];
    if (enabled_[c]) {
      transfer(c, value);
    } else if (pending_[line]) {
      overrun_ |= 1U << line;
    } else {
      pending_[line] = true;
    }
  }
}

void VadcDmaModel::transfer(unsigned c, std::uint16_t value) {
  const auto base = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(landing_.data()));
  const std::uint32_t offset = (dar_[c] - base) / 2U + done_[c];
  if (offset >= landing_.size()) {
    ++stray_writes_;  // dropped: the tests check there are none
    return;
  }
  landing_[offset] = value;
  if (++done_[c] == block_ts_[c]) {
    enabled_[c] = false;
    tfr_ |= 1U << c;
  }
}

}  // namespace radavoid::hal::xmc4700::emulator
