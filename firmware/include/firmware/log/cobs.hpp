#pragma once
/// @file
/// Consistent Overhead Byte Stuffing: a frame of any bytes becomes a frame
/// without 0x00, so 0x00 can delimit frames on the wire. Overhead: one byte
/// per 254 bytes of input, plus one. A receiver that joins mid-stream or
/// loses bytes resynchronises at the next 0x00.

#include <cstddef>
#include <cstdint>
#include <span>

namespace radavoid::fw::log {

/// Worst-case encoded size of `n` input bytes (without the delimiter).
[[nodiscard]] constexpr std::size_t cobs_max_encoded_size(std::size_t n) noexcept {
  return n + n / 254U + 1U;
}

/// Encodes `in` into `out` (no delimiter written). Returns the encoded size,
/// or 0 when `out` is too small (nothing meaningful written then).
[[nodiscard]] std::size_t cobs_encode(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) noexcept;

/// Decodes one frame (without its delimiter) into `out`. Returns the decoded
/// size, or -1 when the input is not valid COBS (a 0x00 inside, a code
/// pointing past the end) or `out` is too small.
[[nodiscard]] std::ptrdiff_t cobs_decode(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) noexcept;

}  // namespace radavoid::fw::log
