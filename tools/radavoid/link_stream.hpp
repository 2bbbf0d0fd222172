#pragma once
/// @file
/// The host side of the board's host-link port: one byte stream carrying the
/// log records (firmware/log/log_records.hpp), command replies (type 7) and
/// raw-frame records (type 6, firmware/hostlink/frame_record.hpp), all as
/// COBS frames ending in 0x00. The reader splits the stream at each 0x00,
/// hands raw-frame records over as the stock firmware's message bytes, and
/// passes every other frame to the firmware's own LogDecoder (which keeps
/// its error counts).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "firmware/log/log_records.hpp"

namespace radavoid::tools {

struct RawFrameStats {
  std::uint64_t frames = 0;         ///< raw-frame records accepted
  std::uint64_t bad = 0;            ///< raw-frame records with a bad CRC or layout
  std::uint64_t overlong = 0;       ///< frames longer than any record can be (skipped)
  std::uint64_t sequence_gaps = 0;  ///< raw-frame records lost (the recorder's count jumped)
};

class LinkStreamReader {
 public:
  using RecordHandler = std::function<void(const fw::log::DecodedRecord&)>;
  /// header: the record's header (frame = radar frame number); message: the
  /// frame-data message exactly as the stock firmware sends it.
  using RawFrameHandler = std::function<void(const fw::log::RecordHeader&, std::span<const std::uint8_t>)>;

  LinkStreamReader(RecordHandler on_record, RawFrameHandler on_raw_frame);
  void feed(std::span<const std::uint8_t> bytes);
  [[nodiscard]] const fw::log::DecoderStats& log_stats() const { return decoder_.stats(); }
  [[nodiscard]] const RawFrameStats& raw_stats() const { return raw_; }

 private:
  void frame_done();

  RecordHandler on_record_;
  RawFrameHandler on_raw_frame_;
  fw::log::LogDecoder decoder_;
  std::unique_ptr<fw::log::DecodedRecord> record_ = std::make_unique<fw::log::DecodedRecord>();
  std::vector<std::uint8_t> frame_;
  std::vector<std::uint8_t> decoded_;
  bool overlong_ = false;
  bool have_sequence_ = false;
  std::uint16_t last_sequence_ = 0;
  RawFrameStats raw_{};
};

}  // namespace radavoid::tools
