#include "firmware/config/config_store.hpp"

#include <cstring>

#include "common/byte_io.hpp"

namespace radavoid::fw::config {
namespace {

constexpr std::uint32_t kMagic = 0x43564152U;  // "RAVC" little-endian
constexpr std::size_t kHeaderBytes = 16;

// CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, init and final XOR
// 0xFFFFFFFF; check value 0xCBF43926 for "123456789").
std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::uint8_t> bytes) noexcept {
  for (const std::uint8_t b : bytes) {
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = (crc & 1U) != 0U ? (crc >> 1U) ^ 0xEDB88320U : crc >> 1U;
  }
  return crc;
}

std::uint32_t record_crc(std::uint32_t sequence, std::uint32_t length, std::span<const std::uint8_t> text) noexcept {
  std::array<std::uint8_t, 8> head{};
  ByteWriter w(head);
  w.u32(sequence).u32(length);
  return ~crc32_update(crc32_update(0xFFFFFFFFU, head), text);
}

// Sequence numbers wrap: a is newer than b when a - b is "positive".
bool newer(std::uint32_t a, std::uint32_t b) noexcept {
  return static_cast<std::int32_t>(a - b) > 0;
}

}  // namespace

ConfigStore::Header ConfigStore::check_bank(std::uint8_t bank, TextWriter& why) noexcept {
  Header h;
  const std::size_t page = flash_.page_bytes();
  if (page != page_.size() || flash_.bank_bytes() < 2 * page) {
    why.text("unusable flash geometry");
    return h;
  }
  std::array<std::uint8_t, kHeaderBytes> head{};
  if (flash_.read(bank, 0, head) != hal::FlashStatus::kOk) {
    why.text("read error");
    return h;
  }
  ByteReader r(head);
  const std::uint32_t magic = r.u32();
  h.sequence = r.u32();
  h.length = r.u32();
  const std::uint32_t crc = r.u32();
  if (magic != kMagic) {
    bool blank = true;
    for (const auto b : head) blank = blank && b == flash_.erased_value();
    why.text(blank ? "blank" : "no record");
    return h;
  }
  if (h.length == 0 || h.length > text_.size() || h.length > flash_.bank_bytes() - page) {
    why.text("bad length");
    return h;
  }
  const auto text = std::span<std::uint8_t>(reinterpret_cast<std::uint8_t*>(text_.data()), h.length);
  if (flash_.read(bank, page, text) != hal::FlashStatus::kOk) {
    why.text("read error");
    return h;
  }
  if (record_crc(h.sequence, h.length, text) != crc) {
    why.text("CRC mismatch");
    return h;
  }
  h.valid = true;
  return h;
}

LoadResult ConfigStore::load(FirmwareConfig& config, TextWriter& reason) noexcept {
  std::array<char, 48> why0_buf{};
  std::array<char, 48> why1_buf{};
  TextWriter why[2] = {TextWriter(why0_buf), TextWriter(why1_buf)};
  Header h[2];
  for (std::uint8_t b = 0; b < 2; ++b) h[b] = check_bank(b, why[b]);

  // Newest valid copy first, then the other.
  std::uint8_t order[2] = {0, 1};
  if (h[1].valid && (!h[0].valid || newer(h[1].sequence, h[0].sequence))) {
    order[0] = 1;
    order[1] = 0;
  }
  std::array<char, 160> rejected_buf{};
  TextWriter rejected(rejected_buf);
  for (const std::uint8_t b : order) {
    if (!h[b].valid) continue;
    TextWriter scratch(rejected_buf);
    (void)check_bank(b, scratch);  // reload this bank's text into text_
    FirmwareConfig candidate{};
    ConfigReport report;
    if (load_config_text(std::string_view(text_.data(), h[b].length), candidate, report) == ConfigStatus::kOk) {
      config = candidate;
      const std::uint8_t other = static_cast<std::uint8_t>(1U - b);
      reason.text("configuration from flash bank ").u64(b).text(" (sequence ").u64(h[b].sequence).text(")");
      reason.text("; bank ").u64(other).text(": ");
      if (h[other].valid) {
        reason.text(newer(h[b].sequence, h[other].sequence) ? "older copy" : "newer copy rejected");
      } else {
        reason.text(why[other].view());
      }
      return {b == 0 ? LoadSource::kBank0 : LoadSource::kBank1, h[b].sequence};
    }
    // A valid record this firmware does not accept (e.g. written by another version).
    why[b] = TextWriter(b == 0 ? why0_buf : why1_buf);
    why[b].text("text rejected (");
    if (report.count > 0) {
      std::array<char, 96> line{};
      TextWriter w(line);
      describe_error(report.errors[0], w);
      why[b].text(w.view());
    }
    why[b].text(")");
  }
  config = FirmwareConfig{};
  reason.text("defaults; bank 0: ").text(why[0].view()).text("; bank 1: ").text(why[1].view());
  return {LoadSource::kDefaults, 0};
}

StoreStatus ConfigStore::save(const FirmwareConfig& config) noexcept {
  TextWriter w(text_);
  write_config_text(config, w);
  const std::size_t page = flash_.page_bytes();
  if (w.truncated() || page != page_.size() || w.size() > flash_.bank_bytes() - page) return StoreStatus::kTooLarge;
  const auto length = static_cast<std::uint32_t>(w.size());

  // Which bank holds the newest valid copy? Write the other one.
  std::array<char, 16> ignore_buf{};
  Header h[2];
  for (std::uint8_t b = 0; b < 2; ++b) {
    TextWriter ignore(ignore_buf);
    h[b] = check_bank(b, ignore);
  }
  // check_bank overwrote text_: write the text again.
  TextWriter again(text_);
  write_config_text(config, again);
  std::uint8_t target = 0;
  std::uint32_t sequence = 1;
  if (h[0].valid && (!h[1].valid || newer(h[0].sequence, h[1].sequence))) {
    target = 1;
    sequence = h[0].sequence + 1U;
  } else if (h[1].valid) {
    target = 0;
    sequence = h[1].sequence + 1U;
  }

  if (flash_.erase_bank(target) != hal::FlashStatus::kOk) return StoreStatus::kFlashError;
  const auto* text = reinterpret_cast<const std::uint8_t*>(text_.data());
  for (std::size_t off = 0; off < length; off += page) {
    const std::size_t n = length - off < page ? length - off : page;
    page_.fill(flash_.erased_value());
    std::memcpy(page_.data(), text + off, n);
    if (flash_.program_page(target, page + off, page_) != hal::FlashStatus::kOk) return StoreStatus::kFlashError;
  }
  // The header page last: it makes the record valid.
  page_.fill(flash_.erased_value());
  ByteWriter hw(page_);
  hw.u32(kMagic).u32(sequence).u32(length).u32(
      record_crc(sequence, length, std::span<const std::uint8_t>(text, length)));
  if (flash_.program_page(target, 0, page_) != hal::FlashStatus::kOk) return StoreStatus::kFlashError;
  return StoreStatus::kOk;
}

}  // namespace radavoid::fw::config
