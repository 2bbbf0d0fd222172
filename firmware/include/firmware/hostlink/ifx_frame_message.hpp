#pragma once
/// @file
/// The stock Position2Go firmware's "radar host communication" messages
/// (docs/position2go.md, host link), so that frames recorded from our firmware and
/// from the stock firmware go through one replay path.
///
///   payload message: 0x5A, u8 endpoint, u16 length (LE), payload[length], 0xDB 0xE0
///   status message:  0x5B, u8 endpoint, u16 status (LE, 0 = OK)
///   frame-data payload: 18-byte header
///     u8 0x00, u32 frame number, u32 chirps, u8 RX count, u32 samples per chirp,
///     u8 RX mask, u8 data format (0 real, 1 complex, 2 complex interleaved),
///     u8 ADC resolution (bits), u8 interleaved RX (0 or 1)
///   then the samples bit-packed at the ADC resolution, LSB first; with
///   format 1 and interleaved RX 0, per chirp [RX1 I x N][RX1 Q x N]
///   [RX2 I x N][RX2 Q x N].
/// That layout (2 RX, 12 bits, format 1, RX not interleaved) is the one the
/// stock firmware's documentation gives and the one our firmware sends; the
/// parser counts frame data in any other layout as unsupported rather than
/// guess at an undocumented sample order.

#include <cstddef>
#include <cstdint>
#include <span>

#include "common/capacities.hpp"

namespace radavoid::fw::hostlink {

inline constexpr std::uint8_t kPayloadStart = 0x5A;
inline constexpr std::uint8_t kStatusStart = 0x5B;
inline constexpr std::uint8_t kTrailer0 = 0xDB;
inline constexpr std::uint8_t kTrailer1 = 0xE0;
inline constexpr std::size_t kFrameHeaderBytes = 18;
inline constexpr std::uint8_t kAdcBits = 12;
/// A payload's length is a u16: larger frames cannot be carried.
inline constexpr std::size_t kMaxPayloadBytes = 0xFFFF;
/// Bytes of the message for a frame of `codes` 12-bit samples.
[[nodiscard]] constexpr std::size_t frame_message_bytes(std::size_t codes) noexcept {
  return 4U + kFrameHeaderBytes + (codes * kAdcBits + 7U) / 8U + 2U;
}

struct FrameGeometry {
  std::uint16_t chirps_per_frame = 0;
  std::uint16_t samples_per_chirp = 0;
};

enum class [[nodiscard]] MessageStatus : std::uint8_t{
    kOk = 0,
    kTooLarge,  ///< the frame does not fit a u16 payload, or `out` is too small
    kBadFrame,  ///< geometry outside the capacities, codes of the wrong count or above 4095
};

/// Encodes one frame (our layout: chirp-major, [RX1 I][RX1 Q][RX2 I][RX2 Q]
/// per chirp) as a frame-data payload message. `written` is set on kOk.
MessageStatus encode_frame_message(std::span<const std::uint16_t> codes, FrameGeometry geometry,
                                   std::uint32_t frame_number, std::uint8_t endpoint, std::span<std::uint8_t> out,
                                   std::size_t& written) noexcept;

struct ParserStats {
  std::uint32_t frames = 0;          ///< frame-data messages decoded
  std::uint32_t other_messages = 0;  ///< valid payload messages that are not frame data, status messages
  std::uint32_t bad_trailer = 0;     ///< a payload message without 0xDB 0xE0 after it
  std::uint32_t unsupported = 0;     ///< frame data in a layout we do not read (resolution, RX count, format)
  std::uint32_t bad_geometry = 0;    ///< chirps/samples outside the capacities, or a size that does not match
  std::uint32_t skipped_bytes = 0;   ///< bytes outside any message (resynchronisation)
};

/// Streaming parser of a byte capture (host side: about 200 KiB of buffers).
/// Bytes outside messages are skipped; after a false start (a 0x5A in noise)
/// it resynchronises at the first message start after the bad trailer.
class FrameMessageParser {
 public:
  /// One byte; true when it completed a frame-data message: last_codes()
  /// (our layout), last_geometry() and last_frame_number() then hold it.
  bool push(std::uint8_t byte) noexcept;
  /// Back to the start state, statistics cleared.
  void reset() noexcept {
    state_ = State::kIdle;
    stats_ = {};
    code_count_ = 0;
  }
  [[nodiscard]] std::span<const std::uint16_t> last_codes() const noexcept { return {codes_, code_count_}; }
  [[nodiscard]] FrameGeometry last_geometry() const noexcept { return geometry_; }
  [[nodiscard]] std::uint32_t last_frame_number() const noexcept { return frame_number_; }
  [[nodiscard]] const ParserStats& stats() const noexcept { return stats_; }

 private:
  enum class State : std::uint8_t { kIdle, kHeader, kPayload, kTrailerFirst, kTrailerSecond, kStatus };
  bool finish_payload() noexcept;

  std::uint8_t message_[kMaxPayloadBytes]{};
  std::uint16_t codes_[kMaxFrameCodes]{};
  std::size_t code_count_ = 0;
  FrameGeometry geometry_{};
  std::uint32_t frame_number_ = 0;
  std::uint8_t header_[3]{};
  std::size_t header_fill_ = 0;
  std::size_t length_ = 0;
  std::size_t fill_ = 0;
  State state_ = State::kIdle;
  ParserStats stats_{};
};

}  // namespace radavoid::fw::hostlink
