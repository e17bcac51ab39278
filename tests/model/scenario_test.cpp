// Scenario files: the paper's five, round trips, and every kind of bad field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "fopid/model/scenario.hpp"
#include "fopid/support/errors.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing_support::TempDir;

nlohmann::json circle_json() {
  return nlohmann::json::parse(testing_support::read_file(testing_support::source_path("scenarios/circle.json")));
}

TEST(Scenario, PaperScenariosHoldTheModelNumbers) {
  const Scenario circle = builtin_scenario("circle");
  EXPECT_EQ(circle.start, (Pose{2.1, -0.1, std::numbers::pi}));
  EXPECT_EQ(circle.horizon_s, 63);
  EXPECT_EQ(circle.sample_count(), 630u);
  EXPECT_EQ(circle.substeps, 10);
  EXPECT_EQ(circle.sample_time_s, 0.1);
  EXPECT_EQ(builtin_scenario("s_shape").sample_count(), 1130u);
  EXPECT_EQ(builtin_scenario("lemniscate").start, (Pose{0.75, 0.2, std::numbers::pi / 3}));
  EXPECT_EQ(builtin_scenario("line").start, (Pose{2, 1, std::numbers::pi / 6}));
  const Scenario disturbed = builtin_scenario("line_disturbed");
  EXPECT_TRUE(disturbed.disturbance.active);
  EXPECT_EQ(disturbed.disturbance.at(0.25)[0], 0.01 * std::sin(0.5));
  EXPECT_FALSE(builtin_scenario("line").disturbance.active);
  const Scenario s_shape = builtin_scenario("s_shape");
  const auto& s = std::get<SegmentReference>(s_shape.reference);
  ASSERT_EQ(s.segments.size(), 9u);
  EXPECT_EQ(s.segments[1], (Segment{0.01, 0.1, 5 * std::numbers::pi}));
}

TEST(Scenario, EveryPaperScenarioUsesTheDefaultRobot) {
  const Robot robot = default_robot();
  EXPECT_EQ(robot, Robot{});  // robot.json holds the defaults of docs/model.md §1
  for (const std::string& id : paper_scenario_ids()) EXPECT_EQ(builtin_scenario(id).robot, robot) << id;
}

TEST(Scenario, BuiltinCopiesEqualTheFilesOnDisk) {
  for (const std::string& id : paper_scenario_ids()) {
    EXPECT_EQ(load_scenario(testing_support::source_path("scenarios/" + id + ".json")), builtin_scenario(id));
  }
}

TEST(Scenario, JsonRoundTripIsExact) {
  for (const std::string& id : paper_scenario_ids()) {
    const Scenario s = builtin_scenario(id);
    const nlohmann::json j = scenario_to_json(s);
    EXPECT_EQ(scenario_from_json(nlohmann::json::parse(j.dump()), "round-trip"), s) << id;
  }
}

TEST(Scenario, ResolvesIdsListsAndPaths) {
  EXPECT_EQ(resolve_scenarios("all").size(), 5u);
  const auto two = resolve_scenarios("line, circle");
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].id, "line");
  EXPECT_EQ(resolve_scenarios(testing_support::source_path("scenarios/lemniscate.json"))[0].id, "lemniscate");
  EXPECT_THAT([] { resolve_scenarios("cirle", "--scenario"); },
              ThrowsMessage<InputError>(HasSubstr("--scenario = \"cirle\": unknown scenario (expected all, circle")));
  EXPECT_THAT([] { resolve_scenarios("circle,circle"); }, ThrowsMessage<InputError>(HasSubstr("appears twice")));
  EXPECT_THAT([] { resolve_scenarios("cirle"); },  // in the library's words unless told otherwise
              ThrowsMessage<InputError>(HasSubstr("scenario selector = \"cirle\": unknown scenario")));
}

struct BadField {
  std::string pointer;  // JSON pointer into circle.json
  nlohmann::json value; // the replacement; null with remove = true deletes the field
  bool remove;
  std::string message;  // expected part of the error, after the file name
};
// Readable test names in ctest.
inline void PrintTo(const BadField& p, std::ostream* os) { *os << p.pointer; }


class BadScenarioField : public ::testing::TestWithParam<BadField> {};

TEST_P(BadScenarioField, NamesFileFieldValueAndRule) {
  const BadField& bad = GetParam();
  nlohmann::json j = circle_json();
  const nlohmann::json::json_pointer ptr(bad.pointer);
  if (bad.remove) {
    j[ptr.parent_pointer()].erase(ptr.back());
  } else {
    j[ptr] = bad.value;
  }
  EXPECT_THAT([&] { scenario_from_json(j, "my.json"); },
              ThrowsMessage<InputError>(HasSubstr("my.json: " + bad.message)));
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, BadScenarioField,
    ::testing::Values(
        BadField{"/horizon_s", -3, false, "horizon_s = -3: must be > 0"},
        BadField{"/horizon_s", 0, false, "horizon_s = 0: must be > 0"},
        BadField{"/horizon_s", 63.05, false, "horizon_s = 63.05: must be a whole, non-zero number of sample_time_s"},
        BadField{"/horizon_s", "63", false, "horizon_s = \"63\": must be a number, got string"},
        BadField{"/horizon_s", 1e300, false, "horizon_s = 1e+300: horizon_s / sample_time_s"},
        BadField{"/horizon_s", nullptr, true, "horizon_s: missing"},
        BadField{"/sample_time_s", -0.1, false, "sample_time_s = -0.1: must be > 0"},
        BadField{"/substeps", 0, false, "substeps = 0: must be in [1, 10000]"},
        BadField{"/substeps", 2.5, false, "substeps = 2.5: must be a whole number"},
        BadField{"/robot/mass_kg", -1, false, "robot.mass_kg = -1: must be > 0"},
        BadField{"/robot/mass_kg", nullptr, true, "robot.mass_kg: missing"},
        BadField{"/robot/inertia_kg_m2", 0.000036, false, "robot.inertia_kg_m2 = 3.6e-05: must be >= m d^2"},
        BadField{"/robot/tau_max_N_m", 0, false, "robot.tau_max_N_m = 0: must be > 0"},
        BadField{"/robot/mas_kg", 1, false, "robot.mas_kg = 1: unknown field"},
        BadField{"/robot", "robot.json", false, "robot = \"robot.json\": must be a JSON object, got string"},
        BadField{"/start/theta_rad", true, false, "start.theta_rad = true: must be a number, got boolean"},
        BadField{"/start/z_m", 0, false, "start.z_m = 0: unknown field"},
        BadField{"/reference/type", "spiral", false, "reference.type = \"spiral\": unknown reference type (expected one of: circle, lemniscate, segments)"},
        BadField{"/reference/radius_m", 0, false, "reference.radius_m = 0: must be > 0"},
        BadField{"/reference/rate_rad_s", 0, false, "reference.rate_rad_s = 0: must be non-zero"},
        BadField{"/disturbance/type", "gust", false, "disturbance.type = \"gust\": unknown disturbance type"},
        BadField{"/disturbance", nullptr, true, "disturbance: missing"},
        BadField{"/id", "Circle One", false, "id = \"Circle One\": must be non-empty lower-case"},
        BadField{"/horizon", 63, false, "horizon = 63: unknown field"}));

TEST(Scenario, BadSegmentsAreNamedByIndex) {
  nlohmann::json j = nlohmann::json::parse(testing_support::read_file(testing_support::source_path("scenarios/s_shape.json")));
  j["reference"]["segments"][3]["duration_s"] = -1;
  EXPECT_THAT([&] { scenario_from_json(j, "s.json"); },
              ThrowsMessage<InputError>(HasSubstr("s.json: reference.segments[3].duration_s = -1: must be > 0")));
  j["reference"]["segments"] = nlohmann::json::array();
  EXPECT_THAT([&] { scenario_from_json(j, "s.json"); },
              ThrowsMessage<InputError>(HasSubstr("reference.segments = []: must be a non-empty array")));
}

TEST(Scenario, BadFilesAreNamed) {
  TempDir dir;
  EXPECT_THAT([&] { load_scenario(dir.file("none.json")); }, ThrowsMessage<InputError>(HasSubstr("none.json: file not found")));
  EXPECT_THAT([&] { load_scenario(dir.path().string()); }, ThrowsMessage<InputError>(HasSubstr("is a directory")));
  testing_support::write_file(dir.file("empty.json"), "  \n");
  EXPECT_THAT([&] { load_scenario(dir.file("empty.json")); }, ThrowsMessage<InputError>(HasSubstr("empty.json: file is empty")));
  testing_support::write_file(dir.file("cut.json"), "{\"id\": \"circle\", \"robot\": {");
  EXPECT_THAT([&] { load_scenario(dir.file("cut.json")); }, ThrowsMessage<InputError>(HasSubstr("cut.json: not valid JSON")));
  testing_support::write_file(dir.file("list.json"), "[1, 2]");
  EXPECT_THAT([&] { load_scenario(dir.file("list.json")); },
              ThrowsMessage<InputError>(HasSubstr("list.json: top level = [1,2]: must be a JSON object, got array")));
  testing_support::write_file(dir.file("huge.json"), "{\"horizon_s\": 1e999}");
  EXPECT_THAT([&] { load_scenario(dir.file("huge.json")); }, ThrowsMessage<InputError>(HasSubstr("huge.json")));
}

TEST(ScenarioOverrides, ApplyAndValidate) {
  Scenario s = builtin_scenario("circle");
  ScenarioOverrides o;
  o.substeps = 20;
  o.tau_max_N_m = 0.5;
  o.apply(s);
  EXPECT_EQ(s.substeps, 20);
  EXPECT_EQ(s.robot.tau_max_N_m, 0.5);
  o.tau_max_N_m = -1;
  EXPECT_THAT([&] { o.apply(s); }, ThrowsMessage<InputError>(HasSubstr("ScenarioOverrides::tau_max_N_m = -1: must be > 0")));
  o = {};
  o.substeps = 0;
  EXPECT_THAT([&] { o.apply(s); }, ThrowsMessage<InputError>(HasSubstr("ScenarioOverrides::substeps = 0: must be in [1, 10000]")));
}

}  // namespace
}  // namespace fopid
