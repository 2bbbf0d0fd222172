#pragma once
/// @file
/// MSP framing (docs/msp.md): encoders for v1, v2 and v2-over-v1 request frames and
/// a byte-wise parser for what the flight controller sends back.
///
///  v1:         '$' 'M' dir size:u8 cmd:u8 payload[size] xor            (6 + N bytes)
///  v1 jumbo:   '$' 'M' dir 255 cmd:u8 size:u16 payload xor             (FC to host only)
///  v2:         '$' 'X' dir flag:u8 cmd:u16 size:u16 payload crc8       (9 + N bytes)
///  v2 over v1: '$' 'M' dir (5 + N + 1) 255 [flag cmd:u16 size:u16 payload crc8] xor
/// xor = XOR of every byte after dir except itself; crc8 = CRC-8/DVB-S2 over
/// flag, cmd, size and payload. All fields little-endian.

#include <cstddef>
#include <cstdint>
#include <span>

#include "common/capacities.hpp"

namespace radavoid::fw::msp {

enum class Version : std::uint8_t {
  kV1 = 0,        ///< '$M', command ids 0..254, XOR checksum
  kV2 = 1,        ///< '$X', 16-bit command ids, CRC-8/DVB-S2
  kV2OverV1 = 2,  ///< a v2 frame wrapped in a v1 frame with command 255
};

enum class Direction : std::uint8_t {
  kRequest = '<',  ///< to the flight controller
  kReply = '>',    ///< from the flight controller
  kError = '!',    ///< error reply (unknown command, bad payload)
};

/// v1 command id that announces a wrapped v2 frame (and the v1 jumbo size byte).
inline constexpr std::uint8_t kV1V2Marker = 255;
/// v2 flag bit 0: "don't reply" (honoured by iNav only).
inline constexpr std::uint8_t kFlagNoReply = 0x01;

/// Bytes of a request frame with `payload_size` payload bytes.
[[nodiscard]] constexpr std::size_t frame_size(Version v, std::size_t payload_size) noexcept {
  switch (v) {
    case Version::kV1:
      return 6U + payload_size;
    case Version::kV2:
      return 9U + payload_size;
    case Version::kV2OverV1:
      return 6U + 6U + payload_size;
  }
  return 0U;
}

/// One CRC-8/DVB-S2 step (polynomial 0xD5, init 0, no reflection, no final xor).
[[nodiscard]] std::uint8_t crc8_dvb_s2(std::uint8_t crc, std::uint8_t byte) noexcept;
[[nodiscard]] std::uint8_t crc8_dvb_s2(std::span<const std::uint8_t> bytes, std::uint8_t crc = 0) noexcept;

enum class [[nodiscard]] EncodeStatus : std::uint8_t{
    kOk = 0,
    kBufferTooSmall,   ///< `out` cannot hold the frame: nothing meaningful was written
    kPayloadTooLarge,  ///< more than 255 (v1) or 249 (v2 over v1) or 65535 (v2) bytes
    kCommandTooLarge,  ///< command id > 254 in plain v1 (use v2 or v2 over v1)
};

struct EncodeResult {
  EncodeStatus status = EncodeStatus::kOk;
  std::size_t size = 0;  ///< bytes of the frame in `out` (0 unless kOk)
};

/// Writes one whole request frame ('<') into `out`. `flags` only exists in v2
/// (ignored for v1).
[[nodiscard]] EncodeResult encode_request(Version version, std::uint16_t command, std::span<const std::uint8_t> payload,
                                          std::span<std::uint8_t> out, std::uint8_t flags = 0) noexcept;

/// A frame the parser accepted. The payload view stays valid until the next
/// call of Parser::feed().
struct Frame {
  Version version = Version::kV1;  ///< kV2OverV1 when a v2 frame arrived wrapped in v1
  Direction direction = Direction::kReply;
  std::uint8_t flags = 0;  ///< v2 flag byte (0 for v1)
  std::uint16_t command = 0;
  bool jumbo = false;  ///< a v1 jumbo frame (size byte 255 then u16 size)
  std::span<const std::uint8_t> payload;
};

enum class [[nodiscard]] ParseEvent : std::uint8_t{
    kNone = 0,       ///< byte consumed, no frame complete yet (or garbage skipped)
    kFrame,          ///< a valid reply or request: see Parser::frame()
    kErrorReply,     ///< a valid '!' frame: see Parser::frame() for its command
    kChecksumError,  ///< a frame whose XOR or CRC did not match: dropped
    kOversize,       ///< a declared payload larger than kMaxMspPayload: dropped
    kBadHeader,      ///< '$' followed by something that is not a header: dropped
};

struct ParserCounters {
  std::uint32_t frames = 0;           ///< kFrame events
  std::uint32_t error_replies = 0;    ///< kErrorReply events
  std::uint32_t checksum_errors = 0;  ///< kChecksumError events (v1 XOR, v2 CRC, outer XOR of v2 over v1)
  std::uint32_t oversize = 0;         ///< kOversize events
  std::uint32_t bad_headers = 0;      ///< kBadHeader events
  std::uint32_t garbage_bytes = 0;    ///< bytes outside any frame start
};

/// Resynchronising MSP parser: scans for '$', bounds every declared length by
/// kMaxMspPayload before storing a single payload byte, checks the checksums,
/// and after any reject starts looking for the next '$' again (a rejected
/// frame's bytes are not rescanned, so the next whole frame is found). Never
/// reads or writes outside its own buffer. Accepts all three directions (the
/// caller decides what a request from the FC means).
class Parser {
 public:
  ParseEvent feed(std::uint8_t byte) noexcept;
  /// The last frame for which feed() returned kFrame or kErrorReply.
  [[nodiscard]] const Frame& frame() const noexcept { return frame_; }
  [[nodiscard]] const ParserCounters& counters() const noexcept { return counters_; }
  /// Forgets a partly received frame (the link calls it after a gap on the line).
  void reset() noexcept;
  /// A frame has started ('$' seen) but is not complete.
  [[nodiscard]] bool in_frame() const noexcept { return state_ != State::kIdle; }

 private:
  enum class State : std::uint8_t {
    kIdle,
    kProto,      // after '$'
    kDirection,  // after 'M' / 'X'
    kV1Size,
    kV1Cmd,
    kV1JumboLo,
    kV1JumboHi,
    kV1Payload,
    kV1Checksum,
    kV2Header,  // 5 header bytes: flag, cmd lo, cmd hi, size lo, size hi
    kV2Payload,
    kV2Crc,
  };
  ParseEvent reject(ParseEvent why) noexcept;
  ParseEvent finish_v1() noexcept;
  ParseEvent finish_v2(std::span<const std::uint8_t> header_and_payload, std::uint8_t crc, Version as) noexcept;
  ParseEvent accept(Version v, std::uint8_t flags, std::uint16_t cmd, bool jumbo, std::size_t offset,
                    std::size_t size) noexcept;

  State state_ = State::kIdle;
  bool v2_ = false;
  Direction direction_ = Direction::kReply;
  std::uint8_t v1_size_ = 0;
  std::uint8_t v1_cmd_ = 0;
  std::uint8_t xor_ = 0;
  std::uint16_t expected_ = 0;  // payload bytes still to come (whole v1 payload or v2 payload)
  std::size_t length_ = 0;      // payload bytes stored
  std::uint8_t header_[5] = {};
  std::size_t header_len_ = 0;
  bool jumbo_ = false;
  // v1 payload (which for v2 over v1 holds the whole wrapped v2 frame) or v2 payload.
  std::uint8_t buffer_[kMaxMspPayload + 6] = {};
  Frame frame_{};
  ParserCounters counters_{};
};

}  // namespace radavoid::fw::msp
