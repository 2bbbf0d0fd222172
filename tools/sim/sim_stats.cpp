// The figures that compare simulated frames with real recordings
// (sim/frame_statistics.hpp; docs/simulation.md, "Calibration against real
// recordings"), one line per source, the mean over its frames.
// Usage: radavoid_sim_stats [--frames N] [--seed S] [--write FILE] SOURCE...
//   --write: the simulated frames of the sources after it to FILE (ifx-txt)
//   SOURCE: an ifx-txt recording (16 x 64 frames), or `sim:unsaturated` /
//   `sim:saturated` (the calibrated profile, sim/recording_profile.hpp), or
//   `sim:default:R` (the closed loop's default receiver, SimParams{}, with the
//   profile's room scene and a 10 m^2 point at R metres).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "sim/frame_statistics.hpp"
#include "sim/if_synthesizer.hpp"
#include "sim/ifx_txt.hpp"
#include "sim/recording_profile.hpp"

namespace {
using namespace radavoid;

void print(const std::string& name, const sim::StatisticsSummary& s) {
  const sim::FrameStatistics r = s.result();
  std::printf(
      "%-22s frames %3zu  floor %5.1f dB (%4.2f codes rms)  peak/median %5.1f dB at %5.2f m  ridge %5.1f dB  "
      "near range %5.1f dB  channel means %+6.1f %+6.1f %+6.1f %+6.1f  flat tops %5.1f %% (%4.2f codes rms)  rails "
      "%4.2f %%\n",
      name.c_str(), s.frames, r.map_median_db, r.noise_rms_codes, r.peak_over_median_db, r.peak_range_m,
      r.ridge_over_median_db, r.near_range_over_median_db, r.channel_mean_codes[0], r.channel_mean_codes[1],
      r.channel_mean_codes[2], r.channel_mean_codes[3], 100.0 * r.flat_top_share, r.flat_top_noise_rms_codes,
      100.0 * r.rail_share);
}

std::string g_write_path;  // --write: the simulated frames as ifx-txt (for an outside analysis)

int simulated(const std::string& what, long frames, unsigned long long seed) {
  sim::SimParams params = sim::recording_params();
  sim::Scene scene = sim::recording_scene(sim::RecordingScene::kUnsaturated);
  hal::RadarConfig radar = sim::recording_radar_config();
  if (what == "sim:saturated") {
    scene = sim::recording_scene(sim::RecordingScene::kSaturated);
    radar.pga_gain_code = sim::recording_pga_gain_code(sim::RecordingScene::kSaturated);
  } else if (what.rfind("sim:default:", 0) == 0) {
    params = sim::SimParams{};
    params.mount.tilt_up_deg = 0.0;
    char* end = nullptr;
    const double r = std::strtod(what.c_str() + 12, &end);
    if (end == what.c_str() + 12 || *end != '\0' || !(r > 0.3 && r < 15.0)) {
      std::fprintf(stderr, "radavoid_sim_stats: sim:default:R needs a range 0.3..15 m, not '%s'\n", what.c_str());
      return 2;
    }
    sim::Scene::PointTarget t{};
    t.position_m = {r, 0.0, 1.0};
    t.rcs_m2 = 10.0;
    scene.points.push_back(t);
  } else if (what != "sim:unsaturated") {
    std::fprintf(stderr, "radavoid_sim_stats: unknown source '%s'\n", what.c_str());
    return 2;
  }
  sim::IfSynthesizer synth;
  if (synth.configure(radar, params, seed) != sim::SimStatus::kOk) return 1;
  std::vector<std::uint16_t> codes(hal::frame_code_count(radar));
  sim::StatisticsSummary summary;
  std::ofstream dump;
  if (!g_write_path.empty()) dump.open(g_write_path, std::ios::binary);
  for (long i = 0; i < frames; ++i) {
    sim::FrameStats fs{};
    if (synth.synthesize(scene, sim::recording_vehicle(), static_cast<double>(i) * synth.frame_period_s(), codes, fs) !=
        sim::SimStatus::kOk) {
      return 1;
    }
    if (dump.is_open() && !sim::write_ifx_txt_frame(dump, codes)) return 1;
    sim::FrameStatistics st{};
    if (!sim::frame_statistics(codes, radar, st)) return 1;
    summary.add(st);
  }
  print(what, summary);
  return 0;
}

int recording(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "radavoid_sim_stats: cannot open '%s'\n", path.c_str());
    return 1;
  }
  const hal::RadarConfig radar = sim::recording_radar_config();
  sim::IfxTxtReader reader(in);
  std::vector<std::uint16_t> codes(hal::frame_code_count(radar));
  sim::StatisticsSummary summary;
  sim::IfxTxtStatus s = sim::IfxTxtStatus::kOk;
  while ((s = reader.read_frame(codes)) == sim::IfxTxtStatus::kOk) {
    sim::FrameStatistics st{};
    if (!sim::frame_statistics(codes, radar, st)) return 1;
    summary.add(st);
  }
  if (s != sim::IfxTxtStatus::kEndOfInput) {
    std::fprintf(stderr, "radavoid_sim_stats: '%s' line %zu is not an ifx-txt value\n", path.c_str(), reader.line());
    return 1;
  }
  const std::size_t slash = path.find_last_of('/');
  print(slash == std::string::npos ? path : path.substr(slash + 1), summary);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  long frames = 20;
  unsigned long long seed = 1;
  int rc = 0;
  int sources = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--write" && i + 1 < argc) {
      g_write_path = argv[++i];
      continue;
    }
    if ((arg == "--frames" || arg == "--seed") && i + 1 < argc) {
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (end == argv[i] || *end != '\0' || v < 0 || (arg == "--frames" && (v < 1 || v > 100000))) {
        std::fprintf(stderr, "radavoid_sim_stats: %s needs a number (frames 1..100000), not '%s'\n", arg.c_str(),
                     argv[i]);
        return 2;
      }
      if (arg == "--frames") {
        frames = v;
      } else {
        seed = static_cast<unsigned long long>(v);
      }
      continue;
    }
    ++sources;
    const int r = arg.rfind("sim:", 0) == 0 ? simulated(arg, frames, seed) : recording(arg);
    if (r != 0) rc = r;
  }
  if (sources == 0) {
    std::fprintf(stderr,
                 "usage: radavoid_sim_stats [--frames N] [--seed S] FILE.txt|sim:unsaturated|sim:saturated...\n");
    return 2;
  }
  return rc;
}
