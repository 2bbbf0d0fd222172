#include "firmware/log/cobs.hpp"

namespace radavoid::fw::log {

std::size_t cobs_encode(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) noexcept {
  if (out.size() < cobs_max_encoded_size(in.size())) return 0;
  std::size_t code_at = 0;  // where the current block's code byte goes
  std::size_t o = 1;
  std::uint8_t code = 1;  // 1 + bytes in the current block
  for (std::size_t i = 0; i < in.size(); ++i) {
    const std::uint8_t b = in[i];
    if (b == 0U) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
      continue;
    }
    out[o++] = b;
    // A full block of 254 non-zero bytes; a new block only if more follows.
    if (++code == 0xFFU && i + 1U < in.size()) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
    }
  }
  out[code_at] = code;
  return o;
}

std::ptrdiff_t cobs_decode(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) noexcept {
  std::size_t i = 0;
  std::size_t o = 0;
  while (i < in.size()) {
    const std::uint8_t code = in[i++];
    if (code == 0U) return -1;
    const std::size_t run = code - 1U;
    if (i + run > in.size()) return -1;
    for (std::size_t k = 0; k < run; ++k) {
      const std::uint8_t b = in[i++];
      if (b == 0U || o >= out.size()) return -1;
      out[o++] = b;
    }
    // A code below 0xFF stands for a zero after its run, unless the frame ends.
    if (code != 0xFFU && i < in.size()) {
      if (o >= out.size()) return -1;
      out[o++] = 0U;
    }
  }
  return static_cast<std::ptrdiff_t>(o);
}

}  // namespace radavoid::fw::log
