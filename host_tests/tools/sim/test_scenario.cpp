// Scenario files (docs/interfaces.md): the reader on valid files, unknown keys, bad
// numbers, truncated and oversized input; the writer round trip; the scenario
// sets (deterministic per seed, within their documented ranges); the writers
// of truth.csv and summary.json.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "tool_test_support.hpp"

namespace radavoid::sim {
namespace {

// The example of docs/interfaces.md, verbatim.
const std::string kExample = R"({
  "arena": {"x_min": -4.5, "x_max": 4.5, "y_min": -4.5, "y_max": 4.5},
  "vehicle": {"x": -4.0, "y": 0.0, "yaw_deg": 0.0, "speed_mps": 0.8, "radius_m": 0.15},
  "goal": {"x": 4.0, "y": 0.0},
  "obstacles": [
    {"x": 0.0, "y": 0.0, "radius_m": 0.25},
    {"x": 1.5, "y": -0.6, "radius_m": 0.25, "vx_mps": 0.0, "vy_mps": 0.0}
  ],
  "duration_s": 20.0
}
)";

ScenarioResult parse(const std::string& text, Scenario& s) {
  return parse_scenario_json(text, s);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

TEST(ScenarioReader, ReadsTheInterfacesExample) {
  Scenario s;
  const auto r = parse(kExample, s);
  ASSERT_EQ(r.status, ScenarioStatus::kOk) << r.message;
  EXPECT_EQ(s.x_min, -4.5);
  EXPECT_EQ(s.y_max, 4.5);
  EXPECT_EQ(s.start_x_m, -4.0);
  EXPECT_EQ(s.speed_mps, 0.8);
  EXPECT_EQ(s.radius_m, 0.15);
  EXPECT_EQ(s.goal_x_m, 4.0);
  ASSERT_EQ(s.obstacles.size(), 2U);
  EXPECT_EQ(s.obstacles[1].disc.x_m, 1.5);
  EXPECT_EQ(s.obstacles[1].disc.y_m, -0.6);
  EXPECT_EQ(s.obstacles[0].type, ObstacleType::kPole);
  EXPECT_EQ(s.duration_s, 20.0);
  EXPECT_TRUE(s.walls.empty());
  EXPECT_TRUE(s.goal_reachable);
}

TEST(ScenarioReader, OptionalKeysTakeTheirDefaults) {
  Scenario s;
  const auto r = parse(R"({"arena": {"x_min": 0, "x_max": 10, "y_min": 0, "y_max": 5},
      "vehicle": {"x": 1, "y": 1}, "goal": {"x": 9, "y": 4}})",
                       s);
  ASSERT_EQ(r.status, ScenarioStatus::kOk) << r.message;
  EXPECT_EQ(s.speed_mps, 0.8);
  EXPECT_EQ(s.radius_m, 0.15);
  EXPECT_EQ(s.duration_s, 20.0);
  EXPECT_TRUE(s.obstacles.empty());
}

TEST(ScenarioReader, ReadsPeopleAndWalls) {
  Scenario s;
  const std::string text =
      replaced(kExample, "\"duration_s\": 20.0",
               "\"walls\": [{\"x0\": 2, \"y0\": -1, \"x1\": 2, \"y1\": 1, \"thickness_m\": 0.2}],\n"
               "\"goal_reachable\": false, \"duration_s\": 20.0");
  const std::string with_person = replaced(text, "\"vy_mps\": 0.0}", "\"vy_mps\": 1.0, \"kind\": \"person\"}");
  const auto r = parse(with_person, s);
  ASSERT_EQ(r.status, ScenarioStatus::kOk) << r.message;
  ASSERT_EQ(s.walls.size(), 1U);
  EXPECT_EQ(s.walls[0].thickness_m, 0.2);
  EXPECT_FALSE(s.goal_reachable);
  EXPECT_EQ(s.obstacles[1].type, ObstacleType::kPerson);
  const Scene scene = to_scene(s);
  EXPECT_EQ(scene.poles.size(), 1U);
  ASSERT_EQ(scene.people.size(), 1U);
  EXPECT_EQ(scene.people[0].vy_mps, 1.0);
  EXPECT_EQ(scene.walls.size(), 1U);
}

TEST(ScenarioReader, UnknownKeysAreNamed) {
  Scenario s;
  auto r = parse(replaced(kExample, "\"duration_s\"", "\"duration\""), s);
  EXPECT_EQ(r.status, ScenarioStatus::kUnknownKey);
  EXPECT_NE(r.message.find("'duration'"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("line 9"), std::string::npos) << r.message;
  r = parse(replaced(kExample, "\"speed_mps\"", "\"speed\""), s);
  EXPECT_EQ(r.status, ScenarioStatus::kUnknownKey);
  EXPECT_NE(r.message.find("'vehicle.speed'"), std::string::npos) << r.message;
  r = parse(replaced(kExample, "\"vx_mps\"", "\"vx\""), s);
  EXPECT_EQ(r.status, ScenarioStatus::kUnknownKey);
  EXPECT_NE(r.message.find("'obstacles[1].vx'"), std::string::npos) << r.message;
}

TEST(ScenarioReader, NumbersOutsideTheirRangeAreNamedWithTheRange) {
  Scenario s;
  auto r = parse(replaced(kExample, "\"speed_mps\": 0.8", "\"speed_mps\": 12"), s);
  EXPECT_EQ(r.status, ScenarioStatus::kOutOfRange);
  EXPECT_NE(r.message.find("vehicle.speed_mps"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("allowed (0..10]"), std::string::npos) << r.message;
  r = parse(replaced(kExample, "\"radius_m\": 0.15", "\"radius_m\": 0"), s);
  EXPECT_EQ(r.status, ScenarioStatus::kOutOfRange);
  r = parse(replaced(kExample, "\"duration_s\": 20.0", "\"duration_s\": -1"), s);
  EXPECT_EQ(r.status, ScenarioStatus::kOutOfRange);
  r = parse(replaced(kExample, "\"x\": 1.5", "\"x\": 1e999"), s);
  EXPECT_EQ(r.status, ScenarioStatus::kOutOfRange);
}

// Every kind of field error, each message naming the field in full with the
// line of the offending text (kExample's lines: 2 arena, 3 vehicle, 4 goal,
// 6 and 7 the obstacles, 9 duration_s).
TEST(ScenarioReader, EveryFieldErrorNamesTheFieldAndItsLine) {
  struct Case {
    std::string from, to;
    ScenarioStatus status;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"\"speed_mps\": 0.8", "\"speed_mps\": 12", ScenarioStatus::kOutOfRange,
       "line 3: key 'vehicle.speed_mps' = 12: out of range, allowed (0..10]"},
      {"\"speed_mps\": 0.8", "\"speed_mps\": \"fast\"", ScenarioStatus::kWrongType,
       "line 3: key 'vehicle.speed_mps' must be a number, not a string"},
      {"\"goal\": {\"x\": 4.0, \"y\": 0.0}", "\"goal\": {\"x\": 4.0}", ScenarioStatus::kMissingKey,
       "line 4: missing key 'goal.y'"},
      {"\"arena\": {\"x_min\": -4.5, \"x_max\": 4.5, \"y_min\": -4.5, \"y_max\": 4.5},", "",
       ScenarioStatus::kMissingKey, "line 1: missing key 'arena'"},
      {"\"goal\": {\"x\": 4.0, \"y\": 0.0}", "\"goal\": [4.0, 0.0]", ScenarioStatus::kWrongType,
       "line 4: 'goal' must be an object, not an array"},
      {"\"x_min\": -4.5", "\"x_min\": 4.5", ScenarioStatus::kInconsistent,
       "line 2: arena: x_min < x_max and y_min < y_max required"},
      {"\"vy_mps\": 0.0}", "\"vy_mps\": 0.0, \"kind\": \"car\"}", ScenarioStatus::kOutOfRange,
       "line 7: key 'obstacles[1].kind' = \"car\": allowed \"pole\" or \"person\""},
      {"\"vy_mps\": 0.0}", "\"vy_mps\": 0.0, \"kind\": 2}", ScenarioStatus::kWrongType,
       "line 7: key 'obstacles[1].kind' must be a string, not a number"},
      {"\"vy_mps\": 0.0}", "\"vy_mps\": 11}", ScenarioStatus::kOutOfRange,
       "line 7: key 'obstacles[1].vy_mps' = 11: out of range, allowed [-10..10]"},
      {"\"duration_s\": 20.0", "\"goal_reachable\": 1, \"duration_s\": 20.0", ScenarioStatus::kWrongType,
       "line 9: key 'goal_reachable' must be true or false, not a number"},
      {"\"duration_s\": 20.0", "\"walls\": 3, \"duration_s\": 20.0", ScenarioStatus::kWrongType,
       "line 9: key 'walls' must be an array, not a number"},
      {"\"duration_s\": 20.0", "\"walls\": [1], \"duration_s\": 20.0", ScenarioStatus::kWrongType,
       "line 9: 'walls[0]' must be an object, not a number"},
      {"\"duration_s\": 20.0", "\"walls\": [{\"x0\": 1, \"y0\": 1, \"x1\": 1, \"y1\": 1}], \"duration_s\": 20.0",
       ScenarioStatus::kInconsistent, "line 9: walls[0]: the ends must be at least 0.01 m apart"},
      {"\"duration_s\": 20.0", "\"walls\": [{\"x0\": 1, \"y0\": 1, \"x\": 1}], \"duration_s\": 20.0",
       ScenarioStatus::kUnknownKey, "line 9: unknown key 'walls[0].x'"},
  };
  for (const auto& c : cases) {
    Scenario s;
    s.speed_mps = 1.234;
    const auto r = parse(replaced(kExample, c.from, c.to), s);
    EXPECT_EQ(r.status, c.status) << c.to << ": " << r.message;
    EXPECT_EQ(r.message, c.message) << c.to;
    EXPECT_EQ(s.speed_mps, 1.234) << c.to;  // nothing changed
  }
  Scenario s;
  const auto r = parse("[]", s);
  EXPECT_EQ(r.status, ScenarioStatus::kWrongType);
  EXPECT_EQ(r.message, "line 1: the top level must be an object, not an array");
}

TEST(ScenarioReader, EscapesInKeysAndStringsAreDecoded) {
  Scenario s;
  auto r = parse(replaced(kExample, "\"vy_mps\": 0.0}", "\"\\u0076y_mps\": 1.0, \"kind\": \"p\\u0065rson\"}"), s);
  ASSERT_EQ(r.status, ScenarioStatus::kOk) << r.message;
  EXPECT_EQ(s.obstacles[1].disc.vy_mps, 1.0);
  EXPECT_EQ(s.obstacles[1].type, ObstacleType::kPerson);
  r = parse(replaced(kExample, "\"vy_mps\": 0.0}", "\"vy_mps\": 0.0, \"kind\": \"\\\"pole\\\"\\t\"}"), s);
  EXPECT_EQ(r.status, ScenarioStatus::kOutOfRange);
  EXPECT_EQ(r.message, "line 7: key 'obstacles[1].kind' = \"\"pole\"\t\": allowed \"pole\" or \"person\"");
  r = parse(replaced(kExample, "\"vy_mps\": 0.0}", "\"vy_mps\": 0.0, \"kind\": \"po\\le\"}"), s);
  EXPECT_EQ(r.status, ScenarioStatus::kSyntax);
  EXPECT_EQ(r.message, "line 7: bad escape in a string");
}

TEST(ScenarioReader, MalformedNumbersAreSyntaxErrors) {
  for (const char* bad : {"01", "1.", "1.e3", "+1", ".5", "1e", "1e+", "--1", "NaN", "Infinity", "0x10", "1,5"}) {
    Scenario s;
    const auto r = parse(replaced(kExample, "\"speed_mps\": 0.8", std::string("\"speed_mps\": ") + bad), s);
    EXPECT_TRUE(r.status == ScenarioStatus::kSyntax || r.status == ScenarioStatus::kTruncated)
        << bad << ": " << r.message;
  }
}

TEST(ScenarioReader, WrongTypesMissingAndDuplicateKeys) {
  Scenario s;
  EXPECT_EQ(parse(replaced(kExample, "\"speed_mps\": 0.8", "\"speed_mps\": \"0.8\""), s).status,
            ScenarioStatus::kWrongType);
  EXPECT_EQ(parse(replaced(kExample, "\"goal\": {\"x\": 4.0, \"y\": 0.0},", ""), s).status,
            ScenarioStatus::kMissingKey);
  EXPECT_EQ(parse(replaced(kExample, "\"goal\": {\"x\": 4.0, \"y\": 0.0}", "\"goal\": {\"x\": 4.0}"), s).status,
            ScenarioStatus::kMissingKey);
  EXPECT_EQ(parse(replaced(kExample, "\"y\": 0.0}", "\"y\": 0.0, \"x\": 1.0}"), s).status,
            ScenarioStatus::kDuplicateKey);
  EXPECT_EQ(parse("[]", s).status, ScenarioStatus::kWrongType);
  EXPECT_EQ(parse(kExample + "x", s).status, ScenarioStatus::kSyntax);
}

TEST(ScenarioReader, InconsistentGeometryIsRejected) {
  Scenario s;
  EXPECT_EQ(parse(replaced(kExample, "\"x_max\": 4.5", "\"x_max\": -4.5"), s).status, ScenarioStatus::kInconsistent);
  EXPECT_EQ(parse(replaced(kExample, "\"x\": -4.0", "\"x\": -5.0"), s).status, ScenarioStatus::kInconsistent);
  EXPECT_EQ(parse(replaced(kExample, "\"goal\": {\"x\": 4.0", "\"goal\": {\"x\": 4.6"), s).status,
            ScenarioStatus::kInconsistent);
}

TEST(ScenarioReader, EveryTruncationIsReportedAndChangesNothing) {
  Scenario s;
  s.speed_mps = 1.234;
  const std::size_t end = kExample.rfind('}');
  for (std::size_t n = 0; n <= end; ++n) {
    const auto r = parse(kExample.substr(0, n), s);
    ASSERT_EQ(r.status, ScenarioStatus::kTruncated) << "prefix " << n << ": " << r.message;
    ASSERT_EQ(s.speed_mps, 1.234);
  }
}

TEST(ScenarioReader, BoundsAreEnforced) {
  Scenario s;
  std::string many = "[";
  for (std::size_t i = 0; i <= kScenarioMaxObstacles; ++i)
    many += std::string(i == 0 ? "" : ",") + "{\"x\": 0, \"y\": 1}";
  many += "]";
  const std::string head = kExample.substr(0, kExample.find("\"obstacles\""));
  EXPECT_EQ(parse(head + "\"obstacles\": " + many + "}", s).status, ScenarioStatus::kTooLarge);
  EXPECT_EQ(parse(std::string(100, '[') + std::string(100, ']'), s).status, ScenarioStatus::kTooLarge);
  EXPECT_EQ(parse(kExample + std::string(kScenarioMaxBytes, ' '), s).status, ScenarioStatus::kTooLarge);
}

TEST(ScenarioReader, TooManyObstaclesNamesTheKeyAndTheLimit) {
  std::string many = "[";
  for (std::size_t i = 0; i <= kScenarioMaxObstacles; ++i)
    many += std::string(i == 0 ? "" : ",") + "{\"x\": 0, \"y\": 1}";
  const std::string head = kExample.substr(0, kExample.find("\"obstacles\""));
  Scenario s;
  const auto r = parse(head + "\"obstacles\": " + many + "]}", s);
  EXPECT_EQ(r.status, ScenarioStatus::kTooLarge);
  EXPECT_EQ(r.message, "line 5: key 'obstacles' has more than " + std::to_string(kScenarioMaxObstacles) + " entries");
}

// A scenario file's errors name the file first, then the line and the field.
TEST(ScenarioFile, ErrorsNameTheFileTheLineAndTheField) {
  const std::string dir = tools::test::fresh_test_dir();
  Scenario s;
  s.speed_mps = 1.234;

  const std::string out_of_range = dir + "/fast.json";
  std::ofstream(out_of_range) << replaced(kExample, "\"speed_mps\": 0.8", "\"speed_mps\": 12");
  auto r = load_scenario_file(out_of_range, s);
  EXPECT_EQ(r.status, ScenarioStatus::kOutOfRange);
  EXPECT_EQ(r.message, out_of_range + ": line 3: key 'vehicle.speed_mps' = 12: out of range, allowed (0..10]");

  const std::string malformed = dir + "/cut.json";
  std::ofstream(malformed) << kExample.substr(0, kExample.find("\"goal\""));
  r = load_scenario_file(malformed, s);
  EXPECT_EQ(r.status, ScenarioStatus::kTruncated);
  EXPECT_EQ(r.message, malformed + ": line 4: the text ends inside a value");

  const std::string syntax = dir + "/syntax.json";
  std::ofstream(syntax) << replaced(kExample, "\"speed_mps\": 0.8,", "\"speed_mps\": 0.8;");
  r = load_scenario_file(syntax, s);
  EXPECT_EQ(r.status, ScenarioStatus::kSyntax);
  EXPECT_EQ(r.message, syntax + ": line 3: expected ',' or '}'");

  const std::string large = dir + "/large.json";
  std::ofstream(large) << kExample << std::string(kScenarioMaxBytes, ' ');
  r = load_scenario_file(large, s);
  EXPECT_EQ(r.status, ScenarioStatus::kTooLarge);
  EXPECT_EQ(r.message, large + ": line 1: the file is larger than " + std::to_string(kScenarioMaxBytes) + " bytes");

  const std::string missing = dir + "/none.json";
  r = load_scenario_file(missing, s);
  EXPECT_EQ(r.status, ScenarioStatus::kUnreadable);
  EXPECT_EQ(r.message, missing + ": cannot be read");
  EXPECT_EQ(s.speed_mps, 1.234);  // no failed read changed it

  const std::string good = dir + "/good.json";
  std::ofstream(good) << kExample;
  r = load_scenario_file(good, s);
  ASSERT_EQ(r.status, ScenarioStatus::kOk) << r.message;
  EXPECT_TRUE(r.message.empty());
  EXPECT_EQ(s.speed_mps, 0.8);
  EXPECT_EQ(s.obstacles.size(), 2U);
}

void expect_same(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.x_min, b.x_min);
  EXPECT_EQ(a.y_max, b.y_max);
  EXPECT_EQ(a.start_x_m, b.start_x_m);
  EXPECT_EQ(a.start_y_m, b.start_y_m);
  EXPECT_EQ(a.start_yaw_deg, b.start_yaw_deg);
  EXPECT_EQ(a.speed_mps, b.speed_mps);
  EXPECT_EQ(a.goal_x_m, b.goal_x_m);
  EXPECT_EQ(a.goal_y_m, b.goal_y_m);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.goal_reachable, b.goal_reachable);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].disc.x_m, b.obstacles[i].disc.x_m);
    EXPECT_EQ(a.obstacles[i].disc.vy_mps, b.obstacles[i].disc.vy_mps);
    EXPECT_EQ(a.obstacles[i].type, b.obstacles[i].type);
  }
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t i = 0; i < a.walls.size(); ++i) EXPECT_EQ(a.walls[i].y1_m, b.walls[i].y1_m);
}

TEST(ScenarioWriter, RoundTripsEverySet) {
  for (const ScenarioSet set : {ScenarioSet::kPaper, ScenarioSet::kCrossing, ScenarioSet::kWall}) {
    for (std::uint64_t i = 0; i < 20; ++i) {
      const Scenario a = make_scenario(set, 42, i);
      std::ostringstream os;
      write_scenario_json(os, a);
      Scenario b;
      const auto r = parse_scenario_json(os.str(), b);
      ASSERT_EQ(r.status, ScenarioStatus::kOk) << r.message << "\n" << os.str();
      expect_same(a, b);
    }
  }
}

TEST(ScenarioSets, NamesAndDeterminismPerSeed) {
  ScenarioSet set{};
  EXPECT_TRUE(parse_scenario_set("paper", set));
  EXPECT_EQ(set, ScenarioSet::kPaper);
  EXPECT_TRUE(parse_scenario_set("crossing", set));
  EXPECT_TRUE(parse_scenario_set("wall", set));
  EXPECT_FALSE(parse_scenario_set("walls", set));
  for (const ScenarioSet s : {ScenarioSet::kPaper, ScenarioSet::kCrossing, ScenarioSet::kWall}) {
    expect_same(make_scenario(s, 5, 3), make_scenario(s, 5, 3));
    EXPECT_NE(make_scenario(s, 5, 3).speed_mps, make_scenario(s, 6, 3).speed_mps);
    EXPECT_NE(make_scenario(s, 5, 3).speed_mps, make_scenario(s, 5, 4).speed_mps);
  }
}

double distance_to_segment(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax;
  const double dy = by - ay;
  const double t = std::clamp(((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(px - ax - t * dx, py - ay - t * dy);
}

bool in_arena(const Scenario& s, double x, double y) {
  return x >= s.x_min && x <= s.x_max && y >= s.y_min && y <= s.y_max;
}

TEST(ScenarioSets, PaperIsTheArenaOfTheExperiments) {
  std::set<long> directions;
  int two_poles = 0;
  for (std::uint64_t i = 0; i < 400; ++i) {
    const Scenario s = make_scenario(ScenarioSet::kPaper, 1, i);
    EXPECT_EQ(s.x_max - s.x_min, 9.0);
    EXPECT_EQ(s.y_max - s.y_min, 9.0);
    EXPECT_GE(s.speed_mps, 0.5);
    EXPECT_LE(s.speed_mps, 1.5);
    ASSERT_TRUE(in_arena(s, s.start_x_m, s.start_y_m));
    ASSERT_TRUE(in_arena(s, s.goal_x_m, s.goal_y_m));
    // From a side or a corner, toward the opposite one, through the centre.
    EXPECT_NEAR(s.start_x_m + s.goal_x_m, 0.0, 1e-9);
    EXPECT_NEAR(s.start_y_m + s.goal_y_m, 0.0, 1e-9);
    directions.insert(std::lround(std::atan2(s.goal_y_m, s.goal_x_m) * 4.0 / std::numbers::pi));
    ASSERT_GE(s.obstacles.size(), 1U);
    ASSERT_LE(s.obstacles.size(), 2U);
    two_poles += s.obstacles.size() == 2 ? 1 : 0;
    for (const auto& o : s.obstacles) {
      EXPECT_EQ(o.disc.radius_m, 0.25);  // 0.5 m across
      EXPECT_EQ(o.type, ObstacleType::kPole);
      EXPECT_GT(std::hypot(o.disc.x_m - s.start_x_m, o.disc.y_m - s.start_y_m), 1.0);
      EXPECT_GT(std::hypot(o.disc.x_m - s.goal_x_m, o.disc.y_m - s.goal_y_m), 1.0);
    }
    // The first pole blocks the straight path.
    EXPECT_LE(distance_to_segment(s.obstacles[0].disc.x_m, s.obstacles[0].disc.y_m, s.start_x_m, s.start_y_m,
                                  s.goal_x_m, s.goal_y_m),
              0.3 + 1e-9);
  }
  EXPECT_EQ(directions.size(), 8U);  // 4 sides and 4 corners
  EXPECT_GT(two_poles, 120);
  EXPECT_LT(two_poles, 280);
}

TEST(ScenarioSets, CrossingPersonMeetsTheStraightPath) {
  for (std::uint64_t i = 0; i < 300; ++i) {
    const Scenario s = make_scenario(ScenarioSet::kCrossing, 2, i);
    ASSERT_EQ(s.obstacles.size(), 1U);
    const auto& p = s.obstacles[0];
    EXPECT_EQ(p.type, ObstacleType::kPerson);
    EXPECT_GE(std::fabs(p.disc.vy_mps), 0.8);
    EXPECT_LE(std::fabs(p.disc.vy_mps), 1.2);
    EXPECT_EQ(p.disc.vx_mps, 0.0);
    EXPECT_GE(s.speed_mps, 0.5);
    EXPECT_LE(s.speed_mps, 1.5);
    ASSERT_TRUE(in_arena(s, s.start_x_m, s.start_y_m));
    ASSERT_TRUE(in_arena(s, p.disc.x_m, p.disc.y_m));
    // When the vehicle flying straight reaches the crossing point, the person is there.
    const double t = (p.disc.x_m - s.start_x_m) / s.speed_mps;
    EXPECT_GE(t, 2.0 - 1e-9);
    EXPECT_LE(t, 3.5 + 1e-9);
    EXPECT_NEAR(p.disc.y_m + p.disc.vy_mps * t, s.start_y_m, 1e-9);
    EXPECT_LE(std::fabs(p.disc.x_m), 1.0);
  }
}

TEST(ScenarioSets, WallIsAcrossThePath) {
  int unreachable = 0;
  for (std::uint64_t i = 0; i < 300; ++i) {
    const Scenario s = make_scenario(ScenarioSet::kWall, 3, i);
    ASSERT_EQ(s.walls.size(), 1U);
    const auto& w = s.walls[0];
    EXPECT_EQ(w.x0_m, w.x1_m);
    const double ahead = w.x0_m - s.start_x_m;
    EXPECT_GE(ahead, 1.5);
    EXPECT_LE(ahead, 3.0);
    const double lo = std::min(w.y0_m, w.y1_m);
    const double hi = std::max(w.y0_m, w.y1_m);
    EXPECT_LE(lo, s.start_y_m);  // the straight path hits it
    EXPECT_GE(hi, s.start_y_m);
    if (!s.goal_reachable) {
      ++unreachable;
      EXPECT_EQ(lo, s.y_min);
      EXPECT_EQ(hi, s.y_max);
    } else {
      EXPECT_LE(std::min(s.start_y_m - lo, hi - s.start_y_m), 0.8 + 1e-9);  // an end near the path
    }
  }
  EXPECT_GT(unreachable, 60);
  EXPECT_LT(unreachable, 180);
}

TEST(ScenarioOutputs, TruthCsvAndSummaryJson) {
  std::ostringstream csv;
  TruthCsvWriter w(csv);
  w.row(0.05, -3.96, 0.012, 0.8, -0.01, 1.5);
  EXPECT_EQ(csv.str(), "t_s,x_m,y_m,vx_mps,vy_mps,yaw_deg\n0.0500,-3.9600,0.0120,0.8000,-0.0100,1.500\n");
  std::ostringstream js;
  write_summary_json(js, {false, 0.4213, true, 12.35, 247});
  EXPECT_EQ(js.str(),
            "{\"collided\": false, \"min_clearance_m\": 0.4213, \"reached_goal\": true, \"duration_s\": 12.350, "
            "\"frames\": 247}\n");
}

}  // namespace
}  // namespace radavoid::sim
