#include "sim_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "config_file.hpp"
#include "firmware/app/application.hpp"
#include "hal/emulated/emulated_radar_front_end.hpp"
#include "hal/emulated/emulated_serial_port.hpp"
#include "rd_map.hpp"
#include "run_writer.hpp"
#include "session.hpp"
#include "sim/if_synthesizer.hpp"
#include "sim/ifx_txt.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_loop.hpp"
#include "soak.hpp"

namespace radavoid::tools {
namespace {

const std::vector<OptionSpec> kOptions = {
    {"scenario", true, "FILE.json", "one scenario (docs/interfaces.md)"},
    {"batch", true, "N", "N randomised trials of --scenario-set instead of one scenario"},
    {"trial", true, "I",
     "only trial I of --scenario-set and --seed (as in a batch), with every output file; with --soak, only trial I "
     "of the soak run (same scenario, fault and schedule), at most N frames of it"},
    {"scenario-set", true, "NAME", "paper (default), crossing, wall, slalom, doorway, room or people"},
    {"seed", true, "N", "seed of the radar noise and of the randomised trials (default 1)"},
    {"config", true, "CFG", "key = value configuration of the firmware"},
    {"mode", true, "MODE", "vo or sidestep: the avoid_mode key, after --config"},
    {"fc", true, "MODEL",
     "the FC model flying the vehicle: betaflight, inav or inav_gps (iNav with a GPS); sets the msp_fc key, after "
     "--config (default: the model msp_fc names; any: betaflight)"},
    {"frames-out", true, "FILE",
     "also write every simulated frame in the ifx-txt format, and FILE.session.csv (the frame times and the FC's "
     "bytes) for `radavoid replay --session`"},
    {"map-frame", true, "N", "also write rdmap.csv: the detector's range-Doppler power map of frame N (frame column)"},
    {"out", true, "DIR", "output directory (created)"},
    {"soak", true, "N", "N frames of back-to-back trials with injected faults and invariant checks (soak.txt)"},
    {"oracle", false, "",
     "the world model and planner are given the true obstacles instead of the radar's (host only; with --scenario, "
     "--batch or --trial)"},
};

struct TrialResult {
  sim::RunSummary summary;
  bool succeeded = false;
  int side_switches = 0;  ///< sim::SideSwitchCounter, sampled at every frame
  double wait_s = 0.0;    ///< time below kWaitSpeed_mps after first moving faster (trials.csv wait_s)
  avoidance::PlannerCounters
      planner{};  ///< the planner's counters at the end (follow_starts, travel_looks, look_steps)
};

// A vehicle slower than this, once it has flown faster, waits (stop-and-go).
constexpr double kWaitSpeed_mps = 0.2;

// One closed-loop run. Writes the CSV files, truth.csv and summary.json to
// `dir` when it is not empty.
bool run_trial(const sim::Scenario& scenario, const fw::config::FirmwareConfig& base, const sim::FcModelChoice& fc,
               std::uint64_t seed, const std::string& dir, const std::string& frames_out, TrialResult& result,
               std::string& error, std::optional<std::uint32_t> map_frame = std::nullopt, bool oracle = false) {
  // With output files, a log port: health.csv and events.csv from the firmware's records.
  sim::ScenarioLoopOptions loop_options;
  loop_options.fc = fc;
  loop_options.oracle = oracle;
  if (!dir.empty()) loop_options.log_tx_bytes = 64 * 1024;
  auto loop = std::make_unique<sim::ScenarioLoop>(scenario, loop_options);
  fw::config::ConfigError cerr;
  switch (loop->start(base, seed, cerr)) {
    case sim::LoopStart::kOk:
      break;
    case sim::LoopStart::kConfigRefused: {
      std::array<char, 256> line{};
      TextWriter w(line);
      fw::config::describe_error(cerr, w);
      error = std::string("the firmware refused the configuration: ") + line.data();
      return false;
    }
    case sim::LoopStart::kSimRefused:
      error = "the radar simulator refused the configuration";
      return false;
  }
  const fw::config::FirmwareConfig& config = loop->config();
  hal::emulated::EmulatedSerialPort& fc_port = loop->fc_port();
  const sim::FlightPlant& plant = loop->plant();
  fw::Application& app = loop->app();

  std::unique_ptr<RunWriter> writer;
  std::unique_ptr<LogTap> log_tap;
  std::unique_ptr<std::ofstream> truth_file;
  std::unique_ptr<sim::TruthCsvWriter> truth;
  std::vector<std::uint8_t> sent_to_fc;
  if (!dir.empty()) {
    writer = std::make_unique<RunWriter>();
    if (!writer->open(dir, error)) return false;
    log_tap = std::make_unique<LogTap>(*writer);
    truth_file = std::make_unique<std::ofstream>(dir + "/truth.csv");
    truth = std::make_unique<sim::TruthCsvWriter>(*truth_file);
    fc_port.record_tx(&sent_to_fc);
  }
  // world.csv: the world model's view the planner was given, every frame (body frame).
  std::unique_ptr<std::ofstream> world_file;
  if (!dir.empty()) {
    world_file = std::make_unique<std::ofstream>(dir + "/world.csv");
    *world_file << "frame,t_s,kind,id,x_m,y_m,vx_mps,vy_mps,sigma_m,static,in_view\n";
  }
  // pose.csv: the world model's dead-reckoned pose (its own world frame) beside
  // the vehicle's true pose (arena frame) when the frame was taken.
  std::unique_ptr<std::ofstream> pose_file;
  if (!dir.empty()) {
    pose_file = std::make_unique<std::ofstream>(dir + "/pose.csv");
    *pose_file << "frame,t_s,model_x_m,model_y_m,model_heading_deg,true_x_m,true_y_m,true_yaw_deg\n";
  }
  double frame_true[3] = {0.0, 0.0, 0.0};
  if (!dir.empty()) {
    // The configuration the firmware ran with (scenario values included), for
    // `radavoid replay --config DIR/config.cfg`.
    std::array<char, kMaxConfigTextBytes> text{};
    TextWriter w(text);
    fw::config::write_config_text(config, w);
    std::ofstream cfg(dir + "/config.cfg");
    cfg.write(text.data(), static_cast<std::streamsize>(w.size()));
  }
  std::unique_ptr<std::ofstream> frames_file;
  std::unique_ptr<SessionWriter> session;
  std::vector<std::uint8_t> fc_bytes;  // what the FC sent in this main-loop turn
  if (!frames_out.empty()) {
    frames_file = std::make_unique<std::ofstream>(frames_out);
    if (!*frames_file) {
      error = frames_out + ": cannot be written";
      return false;
    }
    session = std::make_unique<SessionWriter>();
    if (!session->open(frames_out + ".session.csv", error)) return false;
    fc_port.record_rx(&fc_bytes);
  }

  const std::uint64_t end_us = static_cast<std::uint64_t>(scenario.duration_s * 1e6);
  std::uint64_t last_turn_us = 0;
  sim::SideSwitchCounter sides;
  bool moved = false;
  for (std::uint64_t t = rig::kTurnUs; t <= end_us; t += rig::kTurnUs) {
    last_turn_us = t;
    loop->begin_turn(t);
    {
      const auto& v = plant.vehicle().state();
      const bool slow = std::hypot(v.vx_mps, v.vy_mps) < kWaitSpeed_mps;
      if (!slow) moved = true;
      if (slow && moved) result.wait_s += static_cast<double>(rig::kTurnUs) * 1e-6;
    }
    if (session) {
      session->fc_bytes(t, fc_bytes);
      fc_bytes.clear();
    }
    if (loop->frame_due()) {
      const double t_s = static_cast<double>(t) * 1e-6;
      {
        const auto& v = plant.vehicle().state();
        sides.update(v.x_m, v.y_m, v.vx_mps, v.vy_mps, scenario.goal_x_m, scenario.goal_y_m, plant.last_clearance());
      }
      sim::FrameStats stats;
      // One path with or without a recording: the frame the front end got is
      // what is written, so writing it never changes the run.
      if (loop->deliver_frame(stats) == sim::SimStatus::kOk && frames_file) {
        (void)sim::write_ifx_txt_frame(*frames_file, loop->synth().last_frame());
        session->frame(t);
      }
      // The true pose when the frame was taken (pose.csv, truth.csv).
      const auto& v = plant.vehicle().state();
      frame_true[0] = v.x_m;
      frame_true[1] = v.y_m;
      frame_true[2] = v.yaw_rad * 57.29577951308232;
      if (truth) truth->row(t_s, v.x_m, v.y_m, v.vx_mps, v.vy_mps, frame_true[2]);
    }
    if (loop->step() && writer) {
      const fw::FrameResult& r = app.last();
      writer->detections(r.detections);
      writer->tracks(r.detections.frame_sequence, r.tracks);
      writer->command(r.detections.frame_sequence, r.sent);
      if (pose_file) {
        const tracking::WorldModel& wm = app.world_model();
        *pose_file << r.detections.frame_sequence << ',' << static_cast<double>(r.world.timestamp_us) * 1e-6 << ','
                   << wm.pose_x_m() << ',' << wm.pose_y_m() << ',' << wm.heading_rad() * 57.29577951308232F << ','
                   << frame_true[0] << ',' << frame_true[1] << ',' << frame_true[2] << '\n';
      }
      for (std::uint8_t i = 0; world_file && i < r.world.count; ++i) {
        const tracking::WorldObstacle& o = r.world.items[i];
        *world_file << r.detections.frame_sequence << ',' << static_cast<double>(r.world.timestamp_us) * 1e-6 << ','
                    << (o.kind == tracking::WorldObstacleKind::kPoint ? "point" : "object") << ',' << o.id << ','
                    << o.x_m << ',' << o.y_m << ',' << o.vx_mps << ',' << o.vy_mps << ','
                    << position_sigma_m(o.pos_cov_m2) << ',' << (o.is_static ? 1 : 0) << ',' << (o.in_view ? 1 : 0)
                    << '\n';
      }
      if (map_frame && *map_frame == r.detections.frame_sequence && r.detector_status == dsp::DetectorStatus::kOk &&
          !write_rd_map_csv(dir + "/rdmap.csv", r.detections.frame_sequence, app.detector(), error)) {
        return false;
      }
    }
    if (log_tap) log_tap->feed(loop->log_port().take_tx());
    if (loop->finished()) break;
  }
  if (session) {
    if (!frames_file->flush()) {
      error = frames_out + ": write failed";
      return false;
    }
    if (!session->finish(last_turn_us, error)) return false;
  }
  result.summary = plant.summary(loop->frames());
  result.succeeded = plant.succeeded();
  result.side_switches = sides.switches();
  result.planner = loop->app().planner().counters();
  if (!dir.empty()) {
    if (!writer->close(error)) return false;
    std::ofstream scenario_file(dir + "/scenario.json");  // for `radavoid plot`
    sim::write_scenario_json(scenario_file, scenario);
    std::ofstream summary(dir + "/summary.json");
    sim::write_summary_json(summary, result.summary);
    std::ofstream msp(dir + "/msp.bin", std::ios::binary);
    msp.write(reinterpret_cast<const char*>(sent_to_fc.data()), static_cast<std::streamsize>(sent_to_fc.size()));
  }
  return true;
}

}  // namespace

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double pos = (static_cast<double>(values.size()) - 1.0) * std::clamp(p, 0.0, 100.0) / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

BatchStats batch_stats(const std::vector<TrialRow>& rows) {
  BatchStats s;
  std::vector<double> clearance;
  clearance.reserve(rows.size());
  for (const TrialRow& r : rows) {
    ++s.trials;
    s.succeeded += r.succeeded ? 1U : 0U;
    s.collisions += r.collided ? 1U : 0U;
    s.reached_goal += r.reached_goal ? 1U : 0U;
    clearance.push_back(r.min_clearance_m);
    if (r.succeeded && r.reached_goal) {
      ++s.succeeded_at_goal;
      s.on_time += r.time_ratio <= sim::kOnTimeFactor ? 1U : 0U;
    }
    s.side_switches += static_cast<std::size_t>(std::max(r.side_switches, 0));
    if (r.goal_reachable) {  // a dead end's stop is its success, not a wait
      s.wait_s += r.wait_s;
      s.waited += r.wait_s >= 1.0 ? 1U : 0U;
    }
    if (!r.goal_reachable) {
      ++s.dead_ends;
      s.dead_ends_stopped += r.collided ? 0U : 1U;
    }
  }
  s.clearance_min_m = percentile(clearance, 0.0);
  s.clearance_p5_m = percentile(clearance, 5.0);
  s.clearance_p50_m = percentile(clearance, 50.0);
  s.clearance_p95_m = percentile(clearance, 95.0);
  return s;
}

void write_batch_summary_json(std::ostream& os, const std::string& set, const std::string& mode,
                              unsigned long long seed, const BatchStats& s) {
  const auto pct = [](std::size_t part, std::size_t whole) {
    return whole == 0 ? 0.0 : 100.0 * static_cast<double>(part) / static_cast<double>(whole);
  };
  char b[1024];
  std::snprintf(b, sizeof b,
                "{\"scenario_set\": \"%s\", \"mode\": \"%s\", \"seed\": %llu, \"trials\": %zu, \"succeeded\": %zu, "
                "\"success_rate_pct\": %.2f, \"collisions\": %zu, \"reached_goal\": %zu, "
                "\"min_clearance_m\": {\"min\": %.4f, \"p5\": %.4f, \"p50\": %.4f, \"p95\": %.4f}, "
                "\"succeeded_at_goal\": %zu, \"on_time\": %zu, \"on_time_pct\": %.2f, \"side_switches\": %zu, "
                "\"side_switches_per_trial\": %.3f, \"dead_ends\": %zu, \"dead_ends_stopped\": %zu, "
                "\"wait_s_per_trial\": %.3f, \"waited_1s\": %zu}\n",
                set.c_str(), mode.c_str(), seed, s.trials, s.succeeded, pct(s.succeeded, s.trials), s.collisions,
                s.reached_goal, s.clearance_min_m, s.clearance_p5_m, s.clearance_p50_m, s.clearance_p95_m,
                s.succeeded_at_goal, s.on_time, pct(s.on_time, s.succeeded_at_goal), s.side_switches,
                s.trials == 0 ? 0.0 : static_cast<double>(s.side_switches) / static_cast<double>(s.trials), s.dead_ends,
                s.dead_ends_stopped,
                s.trials == s.dead_ends ? 0.0 : s.wait_s / static_cast<double>(s.trials - s.dead_ends), s.waited);
  os << b;
}

int sim_main(int argc, const char* const argv[]) {
  const std::string synopsis =
      "radavoid sim (--scenario FILE.json | (--batch N | --trial I) [--scenario-set NAME] | --soak N [--trial I]) "
      "[--seed N] "
      "[--config CFG] [--mode vo|sidestep] [--fc MODEL] [--frames-out FILE] --out DIR";
  Args args;
  if (!args.parse(argc, argv, 2, kOptions) || !args.positional().empty()) {
    std::fprintf(
        stderr, "radavoid sim: %s\n",
        args.error().empty() ? ("unexpected argument '" + args.positional()[0] + "'").c_str() : args.error().c_str());
    return 2;
  }
  if (args.has("help")) {
    std::fputs(
        usage_text(synopsis,
                   "Closed loop: the scene simulator makes the IF samples, the firmware's application runs "
                   "on them, its MSP bytes drive the flight-controller model and the vehicle. One scenario "
                   "writes detections.csv, tracks.csv, commands.csv, truth.csv, summary.json and msp.bin; "
                   "--batch writes one summary line per trial to trials.csv, the success rate, collisions and the "
                   "minimum-clearance distribution (min, p5, p50, p95) to summary.json and prints them; "
                   "--trial I runs trial I of the batch alone with every output file.",
                   kOptions)
            .c_str(),
        stdout);
    return 0;
  }
  unsigned long long seed = 1;
  unsigned long long batch = 0;
  unsigned long long map_frame = 0;
  if (!args.get_u64("seed", 0, ~0ULL, seed) || !args.get_u64("batch", 1, 1'000'000, batch) ||
      !args.get_u64("map-frame", 0, 0xFFFFFFFFULL, map_frame)) {
    std::fprintf(stderr, "radavoid sim: %s\n", args.error().c_str());
    return 2;
  }
  unsigned long long trial = 0;
  if (!args.get_u64("trial", 0, ~0ULL, trial)) {
    std::fprintf(stderr, "radavoid sim: %s\n", args.error().c_str());
    return 2;
  }
  const bool oracle = args.has("oracle");
  const auto out = args.get("out");
  const int modes = (args.has("scenario") ? 1 : 0) + (args.has("batch") ? 1 : 0) +
                    (args.has("trial") && !args.has("soak") ? 1 : 0) + (args.has("soak") ? 1 : 0);
  if (!out || modes != 1) {
    std::fprintf(
        stderr,
        "radavoid sim: --out and exactly one of --scenario, --batch, --trial or --soak are required (see --help)\n");
    return 2;
  }
  auto config = std::make_unique<fw::config::FirmwareConfig>();
  // The FC model's velocity mode: full deflection is its manual speed.
  config->shaper.fc_max_speed_mps = static_cast<float>(sim::VehicleConfig{}.manual_speed_mps);
  std::string error;
  if (const auto cfg = args.get("config"); cfg && !load_config_file(*cfg, *config, error)) {
    std::fprintf(stderr, "radavoid sim: %s\n", error.c_str());
    return 2;
  }
  if (const auto mode = args.get("mode")) {
    if (*mode == "vo") {
      config->planner.mode = avoidance::PlannerMode::kVelocityObstacle;
    } else if (*mode == "sidestep") {
      config->planner.mode = avoidance::PlannerMode::kSidestep;
    } else {
      std::fprintf(stderr, "radavoid sim: --mode %s: expected vo or sidestep\n", mode->c_str());
      return 2;
    }
  }
  // The FC model: --fc, else the one msp_fc names (any: Betaflight); the firmware then expects that FC.
  sim::FcModelChoice fc{
      config->link.expected_fc == fw::msp::FcVariant::kInav ? sim::FcKind::kInav : sim::FcKind::kBetaflight, false};
  if (const auto name = args.get("fc")) {
    const auto choice = sim::parse_fc_model_name(*name);
    if (!choice) {
      std::fprintf(stderr, "radavoid sim: --fc %s: expected %s\n", name->c_str(), sim::kFcModelNames.data());
      return 2;
    }
    fc = *choice;
    config->link.expected_fc =
        fc.kind == sim::FcKind::kInav ? fw::msp::FcVariant::kInav : fw::msp::FcVariant::kBetaflight;
  }
  std::error_code ec;
  std::filesystem::create_directories(*out, ec);
  if (ec) {
    std::fprintf(stderr, "radavoid sim: %s: %s\n", out->c_str(), ec.message().c_str());
    return 2;
  }
  if (args.has("soak")) {
    unsigned long long soak_frames = 0;
    if (!args.get_u64("soak", 1, 1'000'000'000ULL, soak_frames)) {
      std::fprintf(stderr, "radavoid sim: %s\n", args.error().c_str());
      return 2;
    }
    SoakOptions options;
    options.frames = soak_frames;
    options.seed = seed;
    if (args.has("trial")) options.only_trial = trial;
    const std::string set_name = args.get("scenario-set").value_or("paper");
    if (!sim::parse_scenario_set(set_name, options.set)) {
      std::fprintf(stderr,
                   "radavoid sim: --scenario-set %s: expected paper, crossing, wall, slalom, doorway, room or people\n",
                   set_name.c_str());
      return 2;
    }
    const bool tty = ::isatty(STDERR_FILENO) != 0;
    SoakReport report;
    if (!run_soak(options, *config, report, error, [&](std::uint64_t done) {
          if (tty)
            std::fprintf(stderr, "\rradavoid sim: soak %llu/%llu frames", static_cast<unsigned long long>(done),
                         soak_frames);
        })) {
      std::fprintf(stderr, "radavoid sim: %s\n", error.c_str());
      return 2;
    }
    if (tty) std::fprintf(stderr, "\n");
    const std::string text = format_soak_report(options, report);
    std::ofstream(*out + "/soak.txt") << text;
    std::fputs(text.c_str(), stdout);
    return report.violations == 0U ? 0 : 1;
  }
  if (const auto path = args.get("scenario")) {
    sim::Scenario scenario;
    const sim::ScenarioResult parsed = sim::load_scenario_file(*path, scenario);
    if (parsed.status != sim::ScenarioStatus::kOk) {
      std::fprintf(stderr, "radavoid sim: %s\n", parsed.message.c_str());
      return 2;
    }
    TrialResult r;
    std::optional<std::uint32_t> map;
    if (args.has("map-frame")) map = static_cast<std::uint32_t>(map_frame);
    if (!run_trial(scenario, *config, fc, seed, *out, args.get("frames-out").value_or(""), r, error, map, oracle)) {
      std::fprintf(stderr, "radavoid sim: %s\n", error.c_str());
      return 2;
    }
    std::printf("sim: %s: %s, minimum clearance %.3f m, %s, %.1f s, %lld frames; output in %s\n", path->c_str(),
                r.succeeded ? "success" : "failure", r.summary.min_clearance_m,
                r.summary.collided ? "COLLIDED" : "no contact", r.summary.duration_s,
                static_cast<long long>(r.summary.frames), out->c_str());
    return 0;
  }
  sim::ScenarioSet set = sim::ScenarioSet::kPaper;
  const std::string set_name = args.get("scenario-set").value_or("paper");
  if (!sim::parse_scenario_set(set_name, set)) {
    std::fprintf(stderr,
                 "radavoid sim: --scenario-set %s: expected paper, crossing, wall, slalom, doorway, room or people\n",
                 set_name.c_str());
    return 2;
  }
  const std::string mode_name = config->planner.mode == avoidance::PlannerMode::kSidestep ? "sidestep" : "vo";
  if (args.has("trial")) {
    // Exactly trial I of the batch (same scenario, same radar seed), with
    // every output file, to look at one outcome closely.
    const sim::Scenario scenario = sim::make_scenario(set, seed, trial);
    TrialResult r;
    if (!run_trial(scenario, *config, fc, seed + trial, *out, args.get("frames-out").value_or(""), r, error,
                   std::nullopt, oracle)) {
      std::fprintf(stderr, "radavoid sim: %s\n", error.c_str());
      return 2;
    }
    std::printf(
        "sim: %s trial %llu (seed %llu, %s): %s, minimum clearance %.3f m, %s, %.1f s, %lld frames; output in %s\n",
        set_name.c_str(), trial, seed, mode_name.c_str(), r.succeeded ? "success" : "failure",
        r.summary.min_clearance_m, r.summary.collided ? "COLLIDED" : "no contact", r.summary.duration_s,
        static_cast<long long>(r.summary.frames), out->c_str());
    return 0;
  }
  std::ofstream trials(*out + "/trials.csv");
  trials << "trial,succeeded,collided,reached_goal,min_clearance_m,duration_s,frames,goal_reachable,time_ratio,"
            "side_switches,wait_s,follow_starts,travel_looks,look_steps\n";
  const bool progress = ::isatty(STDERR_FILENO) != 0;
  std::vector<TrialRow> rows;
  rows.reserve(static_cast<std::size_t>(std::min(batch, 1'000'000ULL)));
  unsigned long long ok = 0;
  for (unsigned long long i = 0; i < batch; ++i) {
    const sim::Scenario scenario = sim::make_scenario(set, seed, i);
    TrialResult r;
    if (!run_trial(scenario, *config, fc, seed + i, "", "", r, error, std::nullopt, oracle)) {
      std::fprintf(stderr, "radavoid sim: trial %llu: %s\n", i, error.c_str());
      return 2;
    }
    ok += r.succeeded ? 1U : 0U;
    TrialRow row{r.succeeded, r.summary.collided, r.summary.reached_goal, r.summary.min_clearance_m};
    row.goal_reachable = scenario.goal_reachable;
    row.time_ratio = r.summary.reached_goal ? r.summary.duration_s / sim::straight_line_time_s(scenario) : 0.0;
    row.side_switches = r.side_switches;
    row.wait_s = r.wait_s;
    rows.push_back(row);
    trials << i << ',' << (r.succeeded ? 1 : 0) << ',' << (r.summary.collided ? 1 : 0) << ','
           << (r.summary.reached_goal ? 1 : 0) << ',' << r.summary.min_clearance_m << ',' << r.summary.duration_s << ','
           << r.summary.frames << ',' << (scenario.goal_reachable ? 1 : 0) << ',';
    if (r.summary.reached_goal) trials << row.time_ratio;  // empty when the goal was not reached
    trials << ',' << r.side_switches << ',' << r.wait_s << ',' << r.planner.follow_starts << ','
           << r.planner.travel_looks << ',' << r.planner.look_steps << '\n';
    if (progress) std::fprintf(stderr, "\rradavoid sim: %llu/%llu trials, %llu succeeded", i + 1, batch, ok);
  }
  if (progress) std::fprintf(stderr, "\n");
  const BatchStats st = batch_stats(rows);
  {
    std::ofstream summary(*out + "/summary.json");
    write_batch_summary_json(summary, set_name, mode_name, seed, st);
  }
  std::printf(
      "sim: %s x %llu (seed %llu, %s): %zu succeeded (%.1f %%), %zu collisions; minimum clearance min %.3f / "
      "p5 %.3f / p50 %.3f / p95 %.3f m; %zu of %zu at the goal within %.1fx the straight time; %.2f side switches "
      "per trial; trials in %s/trials.csv, figures in %s/summary.json\n",
      set_name.c_str(), batch, seed, mode_name.c_str(), st.succeeded,
      100.0 * static_cast<double>(st.succeeded) / static_cast<double>(batch), st.collisions, st.clearance_min_m,
      st.clearance_p5_m, st.clearance_p50_m, st.clearance_p95_m, st.on_time, st.succeeded_at_goal, sim::kOnTimeFactor,
      static_cast<double>(st.side_switches) / static_cast<double>(batch), out->c_str(), out->c_str());
  return 0;
}

}  // namespace radavoid::tools
