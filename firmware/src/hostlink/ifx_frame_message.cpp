#include "firmware/hostlink/ifx_frame_message.hpp"

#include "common/byte_io.hpp"

namespace radavoid::fw::hostlink {
namespace {

constexpr std::uint8_t kFrameDataType = 0x00;
constexpr std::uint8_t kFormatComplex = 1;
constexpr std::uint8_t kRxCount = 2;
constexpr std::uint8_t kRxMaskBoth = 0x03;

bool is_power_of_two(std::uint32_t v) noexcept {
  return v != 0 && (v & (v - 1)) == 0;
}

bool geometry_ok(std::uint32_t chirps, std::uint32_t samples) noexcept {
  return chirps >= kMinChirpsPerFrame && chirps <= kMaxChirpsPerFrame && is_power_of_two(chirps) &&
         samples >= kMinSamplesPerChirp && samples <= kMaxSamplesPerChirp && is_power_of_two(samples);
}

constexpr std::size_t packed_bytes(std::size_t codes) noexcept {
  return (codes * kAdcBits + 7U) / 8U;
}

}  // namespace

MessageStatus encode_frame_message(std::span<const std::uint16_t> codes, FrameGeometry g, std::uint32_t frame_number,
                                   std::uint8_t endpoint, std::span<std::uint8_t> out, std::size_t& written) noexcept {
  if (!geometry_ok(g.chirps_per_frame, g.samples_per_chirp) ||
      codes.size() != static_cast<std::size_t>(g.chirps_per_frame) * g.samples_per_chirp * kNumAdcChannels) {
    return MessageStatus::kBadFrame;
  }
  const std::size_t payload = kFrameHeaderBytes + packed_bytes(codes.size());
  if (payload > kMaxPayloadBytes || out.size() < frame_message_bytes(codes.size())) return MessageStatus::kTooLarge;
  ByteWriter w(out);
  w.u8(kPayloadStart).u8(endpoint).u16(static_cast<std::uint16_t>(payload));
  w.u8(kFrameDataType)
      .u32(frame_number)
      .u32(g.chirps_per_frame)
      .u8(kRxCount)
      .u32(g.samples_per_chirp)
      .u8(kRxMaskBoth)
      .u8(kFormatComplex)
      .u8(kAdcBits)
      .u8(0);
  // Two 12-bit samples in three bytes, LSB first.
  for (std::size_t i = 0; i < codes.size(); i += 2) {
    const std::uint32_t a = codes[i];
    const std::uint32_t b = i + 1 < codes.size() ? codes[i + 1] : 0U;
    if (a > 0xFFFU || b > 0xFFFU) return MessageStatus::kBadFrame;
    w.u8(static_cast<std::uint8_t>(a & 0xFFU));
    if (i + 1 < codes.size()) {
      w.u8(static_cast<std::uint8_t>((a >> 8U) | ((b & 0x0FU) << 4U))).u8(static_cast<std::uint8_t>(b >> 4U));
    } else {
      w.u8(static_cast<std::uint8_t>(a >> 8U));
    }
  }
  w.u8(kTrailer0).u8(kTrailer1);
  if (!w.ok()) return MessageStatus::kTooLarge;
  written = w.size();
  return MessageStatus::kOk;
}

bool FrameMessageParser::push(std::uint8_t b) noexcept {
  switch (state_) {
    case State::kIdle:
      if (b == kPayloadStart) {
        state_ = State::kHeader;
        header_fill_ = 0;
      } else if (b == kStatusStart) {
        state_ = State::kStatus;
        header_fill_ = 0;
      } else {
        ++stats_.skipped_bytes;
      }
      return false;
    case State::kHeader:
      header_[header_fill_++] = b;
      if (header_fill_ == 3) {
        length_ = static_cast<std::size_t>(header_[1]) | (static_cast<std::size_t>(header_[2]) << 8U);
        fill_ = 0;
        state_ = length_ == 0 ? State::kTrailerFirst : State::kPayload;
      }
      return false;
    case State::kPayload:
      message_[fill_++] = b;
      if (fill_ == length_) state_ = State::kTrailerFirst;
      return false;
    case State::kTrailerFirst:
      if (b == kTrailer0) {
        state_ = State::kTrailerSecond;
        return false;
      }
      ++stats_.bad_trailer;
      state_ = State::kIdle;
      return push(b);  // this byte may start the next message
    case State::kTrailerSecond:
      state_ = State::kIdle;
      if (b != kTrailer1) {
        ++stats_.bad_trailer;
        return push(b);
      }
      return finish_payload();
    case State::kStatus:
      if (++header_fill_ == 3) {
        ++stats_.other_messages;
        state_ = State::kIdle;
      }
      return false;
  }
  return false;
}

bool FrameMessageParser::finish_payload() noexcept {
  if (length_ < kFrameHeaderBytes || message_[0] != kFrameDataType) {
    ++stats_.other_messages;
    return false;
  }
  ByteReader r(std::span<const std::uint8_t>(message_, length_));
  (void)r.u8();
  const std::uint32_t frame_number = r.u32();
  const std::uint32_t chirps = r.u32();
  const std::uint8_t rx_count = r.u8();
  const std::uint32_t samples = r.u32();
  const std::uint8_t rx_mask = r.u8();
  const std::uint8_t format = r.u8();
  const std::uint8_t bits = r.u8();
  const std::uint8_t interleaved = r.u8();
  if (rx_count != kRxCount || rx_mask != kRxMaskBoth || format != kFormatComplex || bits != kAdcBits ||
      interleaved != 0U) {
    ++stats_.unsupported;
    return false;
  }
  if (!geometry_ok(chirps, samples)) {
    ++stats_.bad_geometry;
    return false;
  }
  const std::size_t count = static_cast<std::size_t>(chirps) * samples * kNumAdcChannels;
  if (length_ != kFrameHeaderBytes + packed_bytes(count)) {
    ++stats_.bad_geometry;
    return false;
  }
  const std::uint8_t* p = message_ + kFrameHeaderBytes;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t bit = i * kAdcBits;
    const std::size_t byte = bit / 8U;
    const std::uint32_t two = static_cast<std::uint32_t>(p[byte]) |
                              (byte + 1 < packed_bytes(count) ? static_cast<std::uint32_t>(p[byte + 1]) << 8U : 0U);
    codes_[i] = static_cast<std::uint16_t>((two >> (bit % 8U)) & 0xFFFU);
  }
  code_count_ = count;
  geometry_ = {static_cast<std::uint16_t>(chirps), static_cast<std::uint16_t>(samples)};
  frame_number_ = frame_number;
  ++stats_.frames;
  return true;
}

}  // namespace radavoid::fw::hostlink
