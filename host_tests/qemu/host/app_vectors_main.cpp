// radavoid_app_vectors: the host's half of the application's host-versus-
// Cortex-M4F test (host_tests/qemu/app_equivalence.cmake runs it).
//   generate --out STIMULUS [--frames N] [--seed S] [--cfar-kind ca|row]
//                                                      closed-loop run -> stimulus
//   run --stimulus STIMULUS --results RESULTS          the host build of the application on it
//   perturb --in STIMULUS --out STIMULUS2 --frame K    flip every code's LSB in frame K
//   compare HOST_RESULTS M4_RESULTS [--require-extents]
//                                                      exit 0 when they agree (and the run exercised
//                                                      what it must: with --require-extents, extent cells)
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "app_vectors_host.hpp"

namespace {

using namespace radavoid::test::app_vectors;

bool read_file(const std::string& path, std::vector<std::uint8_t>& out) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  if (size < 0) return false;
  out.resize(static_cast<std::size_t>(size));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(out.data()), size);
  return static_cast<bool>(in);
}

bool write_file(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}

const char* option(int argc, char** argv, const char* name) {
  for (int i = 2; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == name) return argv[i + 1];
  }
  return nullptr;
}

int usage() {
  std::fputs(
      "usage: radavoid_app_vectors generate --out STIMULUS [--frames N] [--seed S] [--cfar-kind ca|row]\n"
      "       radavoid_app_vectors run --stimulus STIMULUS --results RESULTS\n"
      "       radavoid_app_vectors perturb --in STIMULUS --out STIMULUS2 --frame K\n"
      "       radavoid_app_vectors compare HOST_RESULTS M4_RESULTS [--require-extents]\n",
      stderr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string cmd = argv[1];
  std::string error;
  if (cmd == "generate") {
    const char* out = option(argc, argv, "--out");
    if (out == nullptr) return usage();
    GenerateOptions o;
    if (const char* f = option(argc, argv, "--frames"))
      o.frames = static_cast<std::uint32_t>(std::strtoul(f, nullptr, 10));
    if (const char* s = option(argc, argv, "--seed")) o.seed = std::strtoull(s, nullptr, 10);
    if (const char* k = option(argc, argv, "--cfar-kind")) {
      const std::string kind = k;
      if (kind == "row") {
        o.cfar_kind = radavoid::dsp::CfarKind::kDopplerRow;
      } else if (kind != "ca") {
        std::fprintf(stderr, "generate: --cfar-kind is ca or row, not %s\n", k);
        return 2;
      }
    }
    std::vector<std::uint8_t> stimulus;
    if (!generate_stimulus(o, stimulus, error) || !write_file(out, stimulus)) {
      std::fprintf(stderr, "generate: %s\n", error.empty() ? "cannot write the output" : error.c_str());
      return 1;
    }
    std::printf("generate: %u frames, cfar_kind %s, %zu bytes in %s\n", o.frames,
                o.cfar_kind == radavoid::dsp::CfarKind::kDopplerRow ? "row" : "ca", stimulus.size(), out);
    return 0;
  }
  if (cmd == "run") {
    const char* in = option(argc, argv, "--stimulus");
    const char* out = option(argc, argv, "--results");
    if (in == nullptr || out == nullptr) return usage();
    std::vector<std::uint8_t> stimulus;
    std::vector<std::uint8_t> results;
    if (!read_file(in, stimulus)) {
      std::fprintf(stderr, "run: %s cannot be read\n", in);
      return 1;
    }
    if (!run_on_host(stimulus, results, error) || !write_file(out, results)) {
      std::fprintf(stderr, "run: %s\n", error.empty() ? "cannot write the output" : error.c_str());
      return 1;
    }
    return 0;
  }
  if (cmd == "perturb") {
    const char* in = option(argc, argv, "--in");
    const char* out = option(argc, argv, "--out");
    const char* frame = option(argc, argv, "--frame");
    if (in == nullptr || out == nullptr || frame == nullptr) return usage();
    std::vector<std::uint8_t> stimulus;
    std::vector<std::uint8_t> perturbed;
    if (!read_file(in, stimulus) ||
        !perturb_frame(stimulus, static_cast<std::uint32_t>(std::strtoul(frame, nullptr, 10)), perturbed, error) ||
        !write_file(out, perturbed)) {
      std::fprintf(stderr, "perturb: %s\n", error.empty() ? "cannot read or write" : error.c_str());
      return 1;
    }
    return 0;
  }
  const bool require_extents = argc == 5 && std::string(argv[4]) == "--require-extents";
  if (cmd == "compare" && (argc == 4 || require_extents)) {
    std::vector<std::uint8_t> a;
    std::vector<std::uint8_t> b;
    if (!read_file(argv[2], a) || !read_file(argv[3], b)) {
      std::fprintf(stderr, "compare: cannot read %s or %s\n", argv[2], argv[3]);
      return 1;
    }
    const CompareReport r = compare_results(a, b);
    std::printf(
        "compare: %u frames (%u saturated), %u detections (%u extent cells), %u confirmed-track frames, %u valid "
        "commands, %u avoiding frames, %llu bytes to the FC, %llu log bytes (log %s)\n",
        r.frames, r.saturated_frames, r.detections, r.extent_detections, r.confirmed_track_frames, r.valid_commands,
        r.avoiding_frames, static_cast<unsigned long long>(r.fc_bytes), static_cast<unsigned long long>(r.log_bytes),
        r.log_identical ? "identical" : "differs");
    std::printf(
        "compare: largest difference (must be 0): tracks %.3g, commands %.3g; "
        "%u track values not bit-identical\n",
        static_cast<double>(r.max_track_diff), static_cast<double>(r.max_command_diff), r.track_floats_not_bitwise);
    for (const std::string& m : r.mismatches) std::printf("MISMATCH %s\n", m.c_str());
    if (!r.equal) {
      std::printf("compare: the Cortex-M4F build DIFFERS from the host build\n");
      return 1;
    }
    // A run that exercised nothing proves nothing.
    if (r.frames == 0 || r.detections == 0 || r.confirmed_track_frames == 0 || r.avoiding_frames == 0 ||
        r.fc_bytes == 0 || r.saturated_frames == 0 || (require_extents && r.extent_detections == 0)) {
      std::printf(
          "compare: the stimulus does not exercise detections%s, confirmed tracks, avoidance, saturated frames and "
          "the FC link\n",
          require_extents ? " (extent cells among them)" : "");
      return 1;
    }
    std::printf("compare: the Cortex-M4F build agrees with the host build\n");
    return 0;
  }
  return usage();
}
