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
/// bytes) to the port, and keeps the CRC-16 of every byte it was given.
/// Same output as log::cobs_encode over the whole input.
class CobsBlockWriter {
 public:
  explicit CobsBlockWriter(hal::SerialPort& port) noexcept : port_(port) {}

  [[gnu::always_inline]] void put(std::uint8_t b) noexcept {
    crc_ = static_cast<std::uint16_t>((crc_ << 8U) ^ kCrcTable[((crc_ >> 8U) ^ b) & 0xFFU]);
    raw(b);
  }
  /// The CRC (not itself part of the CRC), the last block and the delimiter.
  bool finish() noexcept {
    const std::uint16_t crc = crc_;
    raw(static_cast<std::uint8_t>(crc & 0xFFU));
    raw(static_cast<std::uint8_t>(crc >> 8U));
    block_[0] = static_cast<std::uint8_t>(n_);
    block_[n_] = 0x00U;  // the delimiter after the last block
    flush(n_ + 1U);
    return ok_;
  }

 private:
  [[gnu::always_inline]] void raw(std::uint8_t b) noexcept {
    if (full_pending_) {
      // 254 non-zero bytes and more input: that block ends without a zero.
      flush(255U);
      n_ = 1;
      full_pending_ = false;
    }
    if (b == 0U) {
      block_[0] = static_cast<std::uint8_t>(n_);
      flush(n_);
      n_ = 1;
      return;
    }
    block_[n_++] = b;
    if (n_ == 255U) {
      block_[0] = 0xFFU;
      full_pending_ = true;  // sent when the next byte comes (cobs_encode's rule)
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

void put_u16(CobsBlockWriter& w, std::uint32_t v) noexcept {
  w.put(static_cast<std::uint8_t>(v & 0xFFU));
  w.put(static_cast<std::uint8_t>((v >> 8U) & 0xFFU));
}
void put_u32(CobsBlockWriter& w, std::uint32_t v) noexcept {
  put_u16(w, v & 0xFFFFU);
  put_u16(w, v >> 16U);
}

}  // namespace

RecordStatus send_frame_record(hal::SerialPort& port, const hal::RawFrame& frame,
                               std::uint16_t record_sequence) noexcept {
  const std::size_t codes = frame.codes.size();
  if (codes > kMaxRecordedFrameCodes) return RecordStatus::kTooLarge;
  if (codes == 0U ||
      codes != static_cast<std::size_t>(frame.chirps_per_frame) * frame.samples_per_chirp * kChannels ||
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
  // Log record header.
  w.put(log::kLogVersion);
  w.put(static_cast<std::uint8_t>(log::RecordType::kRawFrame));
  put_u16(w, record_sequence);
  put_u32(w, frame.sequence);
  put_u32(w, static_cast<std::uint32_t>(frame.timestamp_us & 0xFFFFFFFFU));
  put_u32(w, static_cast<std::uint32_t>(frame.timestamp_us >> 32U));
  // The stock firmware's frame-data message.
  const std::size_t packed = (codes * kAdcBits + 7U) / 8U;
  w.put(kPayloadStart);
  w.put(kRecordEndpoint);
  put_u16(w, static_cast<std::uint32_t>(kFrameHeaderBytes + packed));
  w.put(0x00U);  // frame data
  put_u32(w, frame.sequence);
  put_u32(w, frame.chirps_per_frame);
  w.put(2U);     // RX count
  put_u32(w, frame.samples_per_chirp);
  w.put(0x03U);  // RX mask: both
  w.put(1U);     // complex, RX not interleaved
  w.put(kAdcBits);
  w.put(0U);
  for (std::size_t i = 0; i < codes; i += 2U) {
    const std::uint32_t a = frame.codes[i];
    w.put(static_cast<std::uint8_t>(a & 0xFFU));
    if (i + 1U < codes) {
      const std::uint32_t b = frame.codes[i + 1U];
      w.put(static_cast<std::uint8_t>((a >> 8U) | ((b & 0x0FU) << 4U)));
      w.put(static_cast<std::uint8_t>(b >> 4U));
    } else {
      w.put(static_cast<std::uint8_t>(a >> 8U));
    }
  }
  w.put(kTrailer0);
  w.put(kTrailer1);
  return w.finish() ? RecordStatus::kOk : RecordStatus::kPortError;
}

}  // namespace radavoid::fw::hostlink
