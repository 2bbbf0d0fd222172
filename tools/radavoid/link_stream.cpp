#include "link_stream.hpp"

#include "firmware/hostlink/frame_record.hpp"
#include "firmware/log/cobs.hpp"
#include "firmware/log/crc16.hpp"

namespace radavoid::tools {
namespace {

/// Longest frame worth keeping: a raw-frame record of the largest frame.
constexpr std::size_t kMaxWireFrame = fw::hostlink::frame_record_max_bytes(kMaxFrameCodes);

std::uint64_t le(std::span<const std::uint8_t> b, std::size_t at, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(b[at + i]) << (8U * i);
  return v;
}

}  // namespace

LinkStreamReader::LinkStreamReader(RecordHandler on_record, RawFrameHandler on_raw_frame)
    : on_record_(std::move(on_record)), on_raw_frame_(std::move(on_raw_frame)) {
  frame_.reserve(fw::log::kMaxFrameBytes);
}

void LinkStreamReader::feed(std::span<const std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) {
    if (b != 0x00U) {
      if (frame_.size() < kMaxWireFrame) {
        frame_.push_back(b);
      } else if (!overlong_) {
        overlong_ = true;
        ++raw_.overlong;
      }
      continue;
    }
    if (!overlong_) frame_done();
    frame_.clear();
    overlong_ = false;
  }
}

void LinkStreamReader::frame_done() {
  if (frame_.size() >= fw::log::kMaxFrameBytes) {
    // Only a raw-frame record is this long.
    decoded_.resize(frame_.size());
    const std::ptrdiff_t m = fw::log::cobs_decode(frame_, decoded_);
    const std::size_t min = fw::log::kHeaderBytes + 2U;
    if (m < static_cast<std::ptrdiff_t>(min)) {
      ++raw_.bad;
      return;
    }
    const auto size = static_cast<std::size_t>(m);
    const std::span<const std::uint8_t> payload(decoded_.data(), size - 2U);
    const auto crc = static_cast<std::uint16_t>(decoded_[size - 2U] | (decoded_[size - 1U] << 8U));
    if (fw::log::crc16_ccitt_false(payload) != crc || payload[0] != fw::log::kLogVersion ||
        payload[1] != static_cast<std::uint8_t>(fw::log::RecordType::kRawFrame)) {
      ++raw_.bad;
      return;
    }
    fw::log::RecordHeader h;
    h.type = fw::log::RecordType::kRawFrame;
    h.sequence = static_cast<std::uint16_t>(le(payload, 2, 2));
    h.frame = static_cast<std::uint32_t>(le(payload, 4, 4));
    h.timestamp_us = le(payload, 8, 8);
    if (have_sequence_) raw_.sequence_gaps += static_cast<std::uint16_t>(h.sequence - last_sequence_ - 1U);
    have_sequence_ = true;
    last_sequence_ = h.sequence;
    ++raw_.frames;
    if (on_raw_frame_) on_raw_frame_(h, payload.subspan(fw::log::kHeaderBytes));
    return;
  }
  // Everything else: the firmware's own decoder, frame and delimiter.
  for (const std::uint8_t b : frame_) (void)decoder_.push(b, *record_);
  if (decoder_.push(0x00U, *record_) && on_record_) on_record_(*record_);
}

}  // namespace radavoid::tools
