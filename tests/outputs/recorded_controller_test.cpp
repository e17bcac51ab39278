// The controller travels whole (issue 20, item 1): a spec of every field set away from its default
// comes back equal, field for field, from its JSON, from a result file (and its older schemas,
// whose missing settings mean what they meant then) and from an exported gains file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fopid/outputs/controller_export.hpp"
#include "fopid/outputs/recorded_controller.hpp"
#include "fopid/outputs/result_export.hpp"
#include "fopid/outputs/results.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/tuning.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing_support::TempDir;
using testing_support::write_file;

// Every field of the spec away from its default.
SimOptions every_setting() {
  SimOptions o;
  o.controller = {ControlStructure::offset_point, 0.27};
  o.fractional = {FractionalMethod::gl_blocked, 77, 9, 7, 2e-3, 15.0};
  o.loop = {0.125, 3, 1.75};
  o.criterion = Criterion::itse;
  o.channel_weights = {1.5, 0.25, 2.0};
  o.error_cap = 4.5;
  return o;
}

std::vector<Scenario> short_scenarios() {
  std::vector<Scenario> scenarios = testing_support::shortened_scenarios("circle,line", 6.0);
  for (Scenario& s : scenarios) {
    s.robot.mass_kg = 0.7;
    s.robot.tau_max_N_m = 0.45;
  }
  return scenarios;
}

RobustObjective objective() {
  RobustObjective r;
  r.uncertainty = resolve_uncertainty("default");
  r.samples = 3;
  r.risk = parse_risk("cvar:0.8", "risk");
  r.draw_seed = 99;
  return r;
}

void expect_same_spec(const ControllerSpec& a, const ControllerSpec& b) {
  // Field for field, so that a failure names the one that did not travel.
  EXPECT_EQ(a.options.controller, b.options.controller);
  EXPECT_EQ(a.options.fractional, b.options.fractional);
  EXPECT_EQ(a.options.loop, b.options.loop);
  EXPECT_EQ(a.options.criterion, b.options.criterion);
  EXPECT_EQ(a.options.channel_weights, b.options.channel_weights);
  EXPECT_EQ(a.options.error_cap, b.options.error_cap);
  EXPECT_EQ(a.sample_time_s, b.sample_time_s);
  EXPECT_EQ(a.robot, b.robot);
  EXPECT_EQ(a.longest_run_samples, b.longest_run_samples);
  EXPECT_EQ(a.robust.has_value(), b.robust.has_value());
  if (a.robust && b.robust) {
    EXPECT_TRUE(a.robust->uncertainty == b.robust->uncertainty);
    EXPECT_EQ(a.robust->samples, b.robust->samples);
    EXPECT_EQ(a.robust->risk, b.robust->risk);
    EXPECT_EQ(a.robust->draw_seed, b.robust->draw_seed);
  }
  EXPECT_TRUE(a == b);
}

TEST(ControllerSpec, EveryFieldRoundTripsThroughItsJson) {
  const ControllerSpec spec = controller_spec_of(short_scenarios(), every_setting(), objective());
  EXPECT_EQ(spec.sample_time_s, 0.1);
  ASSERT_TRUE(spec.robot.has_value());
  EXPECT_EQ(spec.robot->tau_max_N_m, 0.45);
  EXPECT_EQ(spec.longest_run_samples, 60u);
  const nlohmann::json j = spec.to_json();
  // Written out whole, defaults too: a reader needs no defaults of ours.
  EXPECT_EQ(j["settings"]["latency_samples"], 3);
  EXPECT_EQ(j["settings"]["channel_weights"]["y"], 0.25);
  expect_same_spec(ControllerSpec::from_json(nlohmann::json::parse(j.dump()), "s.json", "controller_spec"), spec);
  const ControllerSpec plain = controller_spec_of(short_scenarios(), SimOptions{});
  const nlohmann::json p = plain.to_json();
  EXPECT_EQ(p["settings"]["derivative_filter_s"], 0.0);
  EXPECT_TRUE(p["settings"]["torque_rate_limit_N_m_s"].is_null());
  expect_same_spec(ControllerSpec::from_json(p, "s.json", ""), plain);
}

TEST(ControllerSpec, ScenariosThatDifferLeaveNoCommonT0OrRobot) {
  std::vector<Scenario> scenarios = short_scenarios();
  scenarios[1].robot.tau_max_N_m = 0.6;
  const ControllerSpec spec = controller_spec_of(scenarios, SimOptions{});
  EXPECT_FALSE(spec.robot.has_value());
  EXPECT_EQ(spec.sample_time_s, 0.1);
  expect_same_spec(ControllerSpec::from_json(spec.to_json(), "s.json", ""), spec);
}

TEST(ControllerSpec, AResultFileRecordsItWhole) {
  TuneJob job;
  job.scenarios = short_scenarios();
  job.simulation = every_setting();
  job.run.budget = 16;
  RobustSettings robust;
  robust.uncertainty = objective().uncertainty;
  robust.samples = 3;
  robust.risk = objective().risk;
  robust.validation_draws = 0;
  robust.draw_seed = 99;
  job.robust = robust;
  const nlohmann::json j = tune_result_json(job, run_tune_job(job), "fopid_tune ...");
  EXPECT_EQ(j["schema"], kResultSchema);
  EXPECT_EQ(j["settings"]["controller"]["type"], "offset_point");
  const ResultFile r = result_file_from_json(nlohmann::json::parse(j.dump()), "r.json");
  expect_same_spec(result_spec(r), controller_spec_of(job.scenarios, job.simulation, objective()));
}

TEST(ControllerSpec, OlderSchemasReadWithWhatTheirMissingSettingsMeantThen) {
  TuneJob job;
  job.scenarios = short_scenarios();
  job.run.budget = 16;
  nlohmann::json j = tune_result_json(job, run_tune_job(job), "fopid_tune ...");
  // A default run writes no loop element (settings are as before they existed): /5 reads it.
  EXPECT_FALSE(j["settings"].contains("latency_samples"));
  j["schema"] = kResultSchemaV5;
  const ControllerSpec spec = result_spec(result_file_from_json(j, "v5.json"));
  EXPECT_EQ(spec.options.loop, LoopElements{});
  EXPECT_EQ(spec.options.channel_weights, (ChannelValues{1, 1, 1}));
  // Files before the offset point: the paper's law.
  j["settings"].erase("controller");
  EXPECT_EQ(result_spec(result_file_from_json(j, "v5.json")).options.controller, ControllerSettings{});
  // But a /5 file cannot hold a loop element: one that does was edited by hand.
  j["settings"]["latency_samples"] = 2;
  EXPECT_THAT([&] { result_file_from_json(j, "v5.json"); },
              ThrowsMessage<InputError>(HasSubstr("v5.json: settings: a loop element or channel weight in a file of "
                                                  "schema \"fopid-tune/result/5\"")));
}

TEST(ControllerSpec, AnExportedGainsFileRecordsItWholeAndReadsBackAsGainsAndSpec) {
  const std::vector<Scenario> scenarios = short_scenarios();
  SimOptions options = every_setting();
  options.fractional.method = FractionalMethod::gl;
  const ControllerSpec spec = controller_spec_of(scenarios, options, objective());
  const Gains gains{4, 0.5, 4, 0.9, 0.8};
  const ControllerImplementation im =
      implementation_for(gains, scenarios, options, spec.longest_run_samples, Precision::double_precision, "t");
  const ClosedLoopCheck check = closed_loop_check(gains, im, scenarios, options);
  TempDir dir;
  write_file(dir.file("g.json"), export_json(gains, spec, im, check, nlohmann::json({{"tuned_with", "t"}})));
  const RecordedController recorded = read_recorded_controller(dir.file("g.json"), "--gains");
  EXPECT_EQ(recorded.gains, gains);
  ASSERT_TRUE(recorded.spec.has_value());
  expect_same_spec(*recorded.spec, spec);
  EXPECT_FALSE(recorded.scenarios.has_value());
  EXPECT_EQ(recorded.tuned["tuned_with"], "t");
  // The gains alone, for --initial and --validate-gains.
  EXPECT_EQ(parse_gains(dir.file("g.json")), gains);
}

TEST(ControllerSpec, AnOlderExportGivesItsLawAndCriterionOverTheDefaults) {
  TempDir dir;
  write_file(dir.file("old.json"), R"({"Kp": 4, "Ki": 0.5, "Kd": 4, "a": 0.9, "b": 0.8,
      "tuned": {"result": "op.json", "optimizer": "ea", "cost": 10.41, "criterion": "ise", "evaluations": 4000,
                "budget": 4000, "interrupted": false, "controller": {"type": "offset_point", "lookahead_m": 0.3}}})");
  const RecordedController recorded = read_recorded_controller(dir.file("old.json"), "--gains");
  ASSERT_TRUE(recorded.spec.has_value());
  SimOptions expected;
  expected.criterion = Criterion::ise;
  expected.controller = {ControlStructure::offset_point, 0.3};
  EXPECT_EQ(recorded.spec->options, expected);
  EXPECT_FALSE(recorded.spec->sample_time_s.has_value());
  EXPECT_FALSE(recorded.spec->robot.has_value());
  // A plain gains object, a name or a list: the gains alone.
  write_file(dir.file("plain.json"), R"({"Kp": 4, "Ki": 0.5, "Kd": 4, "a": 0.9, "b": 0.8})");
  EXPECT_FALSE(read_recorded_controller(dir.file("plain.json"), "--gains").spec.has_value());
  EXPECT_FALSE(read_recorded_controller("4,0.5,4,0.9,0.8", "--gains").spec.has_value());
}

}  // namespace
}  // namespace fopid
