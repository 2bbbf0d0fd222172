#include "firmware/hostlink/frame_record.hpp"

#include <array>

namespace radavoid::fw::hostlink {
namespace {

constexpr std::size_t kChannels = 4;  // RX1 I, RX1 Q, RX2 I, RX2 Q

/// CRC-16/CCITT-FALSE one byte at a time from a table (the bitwise
/// log::crc16_ccitt_false costs about 8 x 5 instructions a byte; a 16 x 64
/// frame is 6 200 bytes). Checked against it in the tests.
constexpr std::array<std::uint16_t, 256> kCrcTable = [] {
  std::array<std::uint16_t, 256> t{};
  for (std::uint32_t i = 0; i < 256U; ++i) {
    std::uint32_t c = i << 8U;
    for (int bit = 0; bit < 8; ++bit) c = (c & 0x8000U) != 0U ? ((c << 1U) ^ 0x1021U) : (c << 1U);
    t[i] = static_cast<std::uint16_t>(c & 0xFFFFU);
  }
  return t;
}();

/// COBS encoder that writes each finished block (code byte + up to 254 data
/// bytes) to the port, and keeps the CRC-16 of the payload it was given.
/// Same output as log::cobs_encode over the whole input. Bytes come in
/// chunks: the CRC runs over a chunk in one tight loop, then the chunk is
/// copied into blocks run by run (zero bytes are rare in ADC data).
class CobsBlockWriter {
 public:
  explicit CobsBlockWriter(hal::SerialPort& port) noexcept : port_(port) {}

  /// Payload bytes (in the CRC).
  void put(const std::uint8_t* p, std::size_t n) noexcept {
    std::uint32_t c = crc_;
    for (std::size_t i = 0; i < n; ++i) c = ((c << 8U) ^ kCrcTable[((c >> 8U) ^ p[i]) & 0xFFU]) & 0xFFFFU;
    crc_ = static_cast<std::uint16_t>(c);
    raw(p, n);
  }
  /// The CRC (not itself part of the CRC), the last block and the delimiter.
  bool finish() noexcept {
    const std::uint8_t crc[2] = {static_cast<std::uint8_t>(crc_ & 0xFFU), static_cast<std::uint8_t>(crc_ >> 8U)};
    raw(crc, 2U);
    block_[0] = static_cast<std::uint8_t>(n_);
    block_[n_] = 0x00U;  // the delimiter after the last block
    flush(n_ + 1U);
    return ok_;
  }

 private:
  void raw(const std::uint8_t* p, std::size_t n) noexcept {
    std::size_t i = 0;
    while (i < n) {
      if (full_pending_) {
        // 254 non-zero bytes and more input: that block ends without a zero.
        flush(255U);
        n_ = 1;
        full_pending_ = false;
      }
      const std::size_t room = 255U - n_;
      const std::size_t end = n - i < room ? n : i + room;
      std::size_t k = n_;
      while (i < end && p[i] != 0U) block_[k++] = p[i++];
      n_ = k;
      if (i < end) {  // a zero: it ends the block
        block_[0] = static_cast<std::uint8_t>(n_);
        flush(n_);
        n_ = 1;
        ++i;
      } else if (n_ == 255U) {
        block_[0] = 0xFFU;
        full_pending_ = true;  // sent when the next byte comes (cobs_encode's rule)
      }
    }
  }
  void flush(std::size_t n) noexcept {
    if (ok_ && port_.write(std::span<const std::uint8_t>(block_.data(), n)) != hal::SerialStatus::kOk) ok_ = false;
  }

  hal::SerialPort& port_;
  std::array<std::uint8_t, 256> block_{};
  std::size_t n_ = 1;
  bool full_pending_ = false;
  bool ok_ = true;
  std::uint16_t crc_ = 0xFFFFU;
};

/// Little-endian fields into a small header buffer.
struct HeaderBytes {
  std::array<std::uint8_t, 48> b{};
  std::size_t n = 0;
  void u8(std::uint32_t v) noexcept { b[n++] = static_cast<std::uint8_t>(v & 0xFFU); }
  void u16(std::uint32_t v) noexcept {
    u8(v);
    u8(v >> 8U);
  }
  void u32(std::uint32_t v) noexcept {
    u16(v & 0xFFFFU);
    u16(v >> 16U);
  }
};

}  // namespace
RecordStatus send_frame_record(hal::SerialPort& port, const hal::RawFrame& frame,
                               std::uint16_t record_sequence) noexcept {
  const std::size_t codes = frame.codes.size();
  if (codes > kMaxRecordedFrameCodes) return RecordStatus::kTooLarge;
  if (codes == 0U || codes != static_cast<std::size_t>(frame.chirps_per_frame) * frame.samples_per_chirp * kChannels ||
      frame.chirps_per_frame > kMaxChirpsPerFrame || frame.samples_per_chirp > kMaxSamplesPerChirp ||
      frame.chirps_per_frame < kMinChirpsPerFrame || frame.samples_per_chirp < kMinSamplesPerChirp) {
    return RecordStatus::kBadFrame;
  }
  // Every code is checked before the first byte goes out: a bad frame must
  // not leave half a record on the port.
  for (const std::uint16_t c : frame.codes) {
    if (c > 0xFFFU) return RecordStatus::kBadFrame;
  }
  if (port.tx_free() < frame_record_max_bytes(codes)) return RecordStatus::kNoRoom;

  CobsBlockWriter w(port);
  const std::size_t packed = (codes * kAdcBits + 7U) / 8U;
  HeaderBytes h;
  // Log record header.
  h.u8(log::kLogVersion);
  h.u8(static_cast<std::uint8_t>(log::RecordType::kRawFrame));
  h.u16(record_sequence);
  h.u32(frame.sequence);
  h.u32(static_cast<std::uint32_t>(frame.timestamp_us & 0xFFFFFFFFU));
  h.u32(static_cast<std::uint32_t>(frame.timestamp_us >> 32U));
  // The stock firmware's frame-data message.
  h.u8(kPayloadStart);
  h.u8(kRecordEndpoint);
  h.u16(static_cast<std::uint32_t>(kFrameHeaderBytes + packed));
  h.u8(0x00U);  // frame data
  h.u32(frame.sequence);
  h.u32(frame.chirps_per_frame);
  h.u8(2U);  // RX count
  h.u32(frame.samples_per_chirp);
  h.u8(0x03U);  // RX mask: both
  h.u8(1U);     // complex, RX not interleaved
  h.u8(kAdcBits);
  h.u8(0U);
  w.put(h.b.data(), h.n);
  // Two codes in three bytes, LSB first, a chunk at a time (the code count
  // is a multiple of 4: no odd code at the end).
  constexpr std::size_t kPairsPerChunk = 84;  // 252 bytes
  std::array<std::uint8_t, 3U * kPairsPerChunk> chunk{};
  const std::uint16_t* c = frame.codes.data();
  for (std::size_t pairs = codes / 2U; pairs > 0;) {
    const std::size_t m = pairs < kPairsPerChunk ? pairs : kPairsPerChunk;
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint32_t a = c[0];
      const std::uint32_t b = c[1];
      c += 2;
      chunk[3 * k] = static_cast<std::uint8_t>(a & 0xFFU);
      chunk[3 * k + 1] = static_cast<std::uint8_t>((a >> 8U) | ((b & 0x0FU) << 4U));
      chunk[3 * k + 2] = static_cast<std::uint8_t>(b >> 4U);
    }
    w.put(chunk.data(), 3U * m);
    pairs -= m;
  }
  const std::uint8_t trailer[2] = {kTrailer0, kTrailer1};
  w.put(trailer, 2U);
  return w.finish() ? RecordStatus::kOk : RecordStatus::kPortError;
}

}  // namespace radavoid::fw::hostlink
