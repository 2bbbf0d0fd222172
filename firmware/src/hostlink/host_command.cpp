#include "firmware/hostlink/host_command.hpp"

#include "common/byte_io.hpp"
#include "firmware/log/crc16.hpp"

namespace radavoid::fw::hostlink {
namespace {

bool is_space(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

}  // namespace

std::size_t encode_command(std::uint16_t request_id, std::string_view text, std::span<std::uint8_t> out) noexcept {
  if (text.size() > kMaxHostCommandChars || out.empty()) return 0;
  std::array<std::uint8_t, kCommandHeaderBytes + kMaxHostCommandChars + 2U> payload{};
  ByteWriter w(payload);
  w.u8(kCommandVersion).u8(kCommandType).u16(request_id);
  for (const char c : text) w.u8(static_cast<std::uint8_t>(c));
  const std::uint16_t crc = log::crc16_ccitt_false(w.written());
  w.u16(crc);
  if (!w.ok()) return 0;
  const std::size_t n = log::cobs_encode(w.written(), out.first(out.size() - 1U));
  if (n == 0) return 0;
  out[n] = 0x00U;
  return n + 1U;
}

bool CommandDecoder::push(std::uint8_t byte) noexcept {
  if (byte != 0x00U) {
    if (length_ < frame_.size()) {
      frame_[length_++] = byte;
    } else if (!overlong_) {
      overlong_ = true;
      ++stats_.overlong;
    }
    return false;
  }
  const bool was_overlong = overlong_;
  const std::size_t n = length_;
  length_ = 0;
  overlong_ = false;
  if (was_overlong || n == 0) return false;  // an empty frame is idle
  std::array<std::uint8_t, kCommandHeaderBytes + kMaxHostCommandChars + 2U> decoded{};
  const std::ptrdiff_t m = log::cobs_decode(std::span<const std::uint8_t>(frame_.data(), n), decoded);
  if (m < static_cast<std::ptrdiff_t>(kCommandHeaderBytes + 2U)) {
    ++stats_.bad_frames;
    return false;
  }
  const auto size = static_cast<std::size_t>(m);
  const std::span<const std::uint8_t> payload(decoded.data(), size - 2U);
  const auto crc = static_cast<std::uint16_t>(decoded[size - 2U] | (decoded[size - 1U] << 8U));
  if (log::crc16_ccitt_false(payload) != crc || payload[0] != kCommandVersion || payload[1] != kCommandType) {
    ++stats_.bad_frames;
    return false;
  }
  request_id_ = static_cast<std::uint16_t>(payload[2] | (payload[3] << 8U));
  text_length_ = payload.size() - kCommandHeaderBytes;  // <= kMaxHostCommandChars by the buffer size
  for (std::size_t i = 0; i < text_length_; ++i) text_[i] = static_cast<char>(payload[kCommandHeaderBytes + i]);
  ++stats_.commands;
  return true;
}

CommandWords split_command(std::string_view text) noexcept {
  text = trim(text);
  std::size_t i = 0;
  while (i < text.size() && !is_space(text[i])) ++i;
  return {text.substr(0, i), trim(text.substr(i))};
}

}  // namespace radavoid::fw::hostlink
