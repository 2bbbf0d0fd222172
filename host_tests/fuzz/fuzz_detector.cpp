// The detector on arbitrary frames (any codes, including values above 12 bits,
// clipped, constant or noise-like): no crash, and every detection it reports
// is finite and inside the configured range and the field of view. Four
// detectors, the first byte picks one: the default (CA-CFAR, leakage guard),
// the row scan (its bearing test), and the two clutter removals (the
// exponential background carries over from input to input, as over frames).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "dsp/detector.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radavoid;
  constexpr std::size_t kDetectors = 4;
  struct Slot {
    dsp::Detector detector;
    std::array<std::uint32_t, 1 << 15> samples{};
    std::array<float, 1 << 14> cells{};
    dsp::DetectorConfig config{};
  };
  static std::array<Slot, kDetectors> slots{};
  static const bool ready = [] {
    slots[1].config.cfar_kind = dsp::CfarKind::kDopplerRow;
    slots[2].config.clutter_removal = dsp::ClutterRemoval::kExponential;
    slots[3].config.clutter_removal = dsp::ClutterRemoval::kFrameMean;
    for (Slot& slot : slots) {
      if (dsp::required_sample_words(slot.config) > slot.samples.size() ||
          dsp::required_cells(slot.config) > slot.cells.size() ||
          slot.detector.init(slot.config, {slot.samples, slot.cells}) != dsp::DetectorStatus::kOk) {
        return false;
      }
    }
    return true;
  }();
  FUZZ_CHECK(ready);
  // The input, repeated, fills one 16 x 64 frame; the first byte picks the
  // code range (mostly 12-bit, sometimes anything).
  constexpr std::size_t kCodes = 16 * 64 * 4;
  static std::array<std::uint16_t, kCodes> codes{};
  if (size < 3) return 0;
  const bool any_value = (data[0] & 0x0F) == 0;
  Slot& slot = slots[(data[0] >> 4U) % kDetectors];
  dsp::Detector& detector = slot.detector;
  const dsp::DetectorConfig& config = slot.config;
  for (std::size_t i = 0; i < kCodes; ++i) {
    const std::size_t k = 1 + (2 * i) % (size - 2);
    const auto v = static_cast<std::uint16_t>(data[k] | (data[k + 1] << 8));
    codes[i] = any_value ? v : static_cast<std::uint16_t>(v & 0x0FFF);
  }
  dsp::DetectionList out;
  const auto status = detector.process({codes, 16, 64, 0, 0}, out);
  FUZZ_CHECK(out.count <= kMaxDetections);
  if (status != dsp::DetectorStatus::kOk) FUZZ_CHECK(out.count == 0);
  for (std::size_t i = 0; i < out.count; ++i) {
    const auto& d = out.items[i];
    FUZZ_CHECK(std::isfinite(d.range_m) && std::isfinite(d.bearing_rad) && std::isfinite(d.radial_velocity_mps) &&
               std::isfinite(d.snr_db));
    FUZZ_CHECK(d.range_m >= 0.0F && d.range_m <= config.max_range_m + 1.0F);
    FUZZ_CHECK(std::fabs(d.bearing_rad) <= 1.5708F);
  }
  return 0;
}
