#pragma once
// Shared helpers of the tool tests (host_tests/tools/): a fresh scratch
// directory per test, whole files, lines and CSV rows, a `radavoid`
// subcommand run with its output captured, a raw pseudo-terminal (the serial
// port of the capture and config tests), recordings made by the scene
// simulator, and the one-pole scenario file of the closed-loop tests.
// Helpers that can go wrong return ::testing::AssertionResult, so the test
// keeps its ASSERT/EXPECT; what a test checks stays in the test.

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hal/radar_front_end.hpp"
#include "sim/if_synthesizer.hpp"
#include "sim/scene.hpp"

namespace radavoid::tools::test {

// --- scratch directories -----------------------------------------------------

/// The running test's own directory: TempDir()/radavoid_<Suite>.<Test>.
/// TempDir() is the build tree's own (host_tests/CMakeLists.txt), and every
/// test has its own name, so tests running in parallel never share files.
/// Only the name: nothing on disk changes.
std::string test_dir_name();
/// test_dir_name(), emptied and created. The directory is kept after the
/// test for inspection (the next run of the test empties it again).
std::string fresh_test_dir();

// --- files ---------------------------------------------------------------------

/// The whole file (binary); empty when it cannot be read.
std::string slurp(const std::string& path);
/// The lines of a text, without their '\n'.
std::vector<std::string> lines(const std::string& text);
/// The comma-separated fields of one line.
std::vector<std::string> csv_fields(const std::string& line);
/// The rows of a CSV file after its header line, split into fields.
std::vector<std::vector<std::string>> csv_rows(const std::string& path);

// --- running a subcommand --------------------------------------------------------

/// What a subcommand returned and printed.
struct ToolRun {
  int rc = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};
using ToolMain = int (*)(int, const char* const[]);
/// Runs e.g. replay_main with argv = args (args[0] is the program name),
/// stdout and stderr captured. Captures are process-wide: one at a time.
ToolRun run_tool(ToolMain tool_main, const std::vector<std::string>& args);
/// run_tool(...).rc: a run whose output the test does not look at.
int run_quietly(ToolMain tool_main, const std::vector<std::string>& args);

// --- a pseudo-terminal -------------------------------------------------------------

/// A pseudo-terminal whose slave end is raw before any byte flows (no echo, no
/// line editing, no signals from 0x03): what the tools open as the serial port.
class Pty {
 public:
  Pty();
  ~Pty();
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  /// Both ends are open.
  [[nodiscard]] bool ok() const { return master_ >= 0 && slave_ >= 0; }
  [[nodiscard]] int master() const { return master_; }
  [[nodiscard]] const std::string& slave_path() const { return slave_path_; }
  /// Writes all of `bytes` into the master, `chunk` bytes per write() (each
  /// must be taken whole).
  ::testing::AssertionResult write_all(std::span<const std::uint8_t> bytes, std::size_t chunk);
  /// Closes both ends: whoever reads the slave sees the hang-up (EIO).
  void hang_up();

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
};

// --- recordings of simulated scenes ----------------------------------------------

/// Frames of a scene as the Position2Go would sample them (the scene simulator).
struct SceneFrames {
  hal::RadarConfig radar{};
  sim::SimParams params{};
  std::uint64_t seed = 1;
  sim::Scene scene;
  sim::VehicleState vehicle;
  double frame_period_s = 0.05;  ///< frame f is synthesized at t = f * frame_period_s
};
/// `count` frames of `spec`, from one synthesizer configured once.
::testing::AssertionResult synthesize_frames(const SceneFrames& spec, std::size_t count,
                                             std::vector<std::vector<std::uint16_t>>& frames);
/// The frames as an ifx-txt recording (sim/ifx_txt.hpp).
::testing::AssertionResult write_ifx_txt_file(const std::string& path,
                                              const std::vector<std::vector<std::uint16_t>>& frames);
/// The frames as an ifx-frames recording: frame-data messages with sequence
/// numbers 0, 1, ... and the given endpoint.
::testing::AssertionResult write_ifx_frames_file(const std::string& path, const hal::RadarConfig& radar,
                                                 const std::vector<std::vector<std::uint16_t>>& frames,
                                                 std::uint8_t endpoint);

// --- scenario files ----------------------------------------------------------------

/// The closed-loop tests' scenario: the 9 m x 9 m arena centred on the
/// origin, the vehicle (radius 0.15 m, cruise 0.8 m/s) starting at
/// (start_x_m, 0) facing +x toward the goal (4, 0), one pole of radius
/// 0.25 m.
struct OnePoleScenario {
  double start_x_m = -4.0;
  double pole_x_m = 0.0;
  double pole_y_m = 0.0;
  double duration_s = 3.0;
};
inline constexpr double kOnePoleRadiusM = 0.25;
/// Writes it as a scenario file (docs/interfaces.md); false when the file cannot be written.
::testing::AssertionResult write_scenario_file(const std::string& path, const OnePoleScenario& s);

}  // namespace radavoid::tools::test
