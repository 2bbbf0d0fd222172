// The log-stream decoder on arbitrary bytes: no crash, bounded counts, only
// finite values in accepted records, every byte accounted for.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "firmware/log/log_records.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radavoid;
  fw::log::LogDecoder decoder;
  auto rec = std::make_unique<fw::log::DecodedRecord>();
  std::uint32_t accepted = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (!decoder.push(data[i], *rec)) continue;
    ++accepted;
    FUZZ_CHECK(rec->header.version == fw::log::kLogVersion);
    FUZZ_CHECK(rec->detections.count <= kMaxDetections);
    FUZZ_CHECK(rec->tracks.count <= kMaxTracks);
    FUZZ_CHECK(rec->command.rc_count <= kMaxRcChannels);
    FUZZ_CHECK(rec->health.count <= kMaxHealthCounters);
    FUZZ_CHECK(rec->event.length <= kMaxLogEventChars);
    FUZZ_CHECK(rec->reply.length <= kMaxHostReplyChars);
    for (std::size_t k = 0; k < rec->detections.count; ++k) {
      FUZZ_CHECK(std::isfinite(rec->detections.items[k].range_m));
    }
    for (std::size_t k = 0; k < rec->tracks.count; ++k) FUZZ_CHECK(std::isfinite(rec->tracks.items[k].x_m));
  }
  FUZZ_CHECK(decoder.stats().records == accepted);
  FUZZ_CHECK(decoder.stats().bytes == size);
  return 0;
}
