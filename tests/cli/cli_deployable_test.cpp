// The deployability verdict where the user looks (issue 20, items 3, 4 and 6): after Table 1 on the
// terminal and in --markdown, in the result file (deployability {verdict, checks [{name, value,
// limit, ok}]}), in analyze and simulate, "no feasible point found" for an infeasible constrained
// run, --max-torque and --max-steady-error recorded and in the checkpoint's identity, and the
// --deployable preset's settings.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing_support::read_file;
using testing_support::run_cli;
using testing_support::TempDir;

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(read_file(path)); }

const nlohmann::json* check_named(const nlohmann::json& verdict, const std::string& name) {
  for (const nlohmann::json& c : verdict["checks"]) {
    if (c["name"] == name) return &c;
  }
  return nullptr;
}

// The shape: {verdict, checks: [{name, value, limit, ok}]}, the peak-torque check named
// with "torque" and its limit the limit it judged against.
void expect_shape(const nlohmann::json& verdict, double torque_limit) {
  ASSERT_TRUE(verdict.is_object()) << verdict.dump();
  EXPECT_TRUE(verdict["verdict"] == "deployable" || verdict["verdict"] == "not deployable");
  bool any_failed = false, torque_seen = false;
  for (const nlohmann::json& c : verdict["checks"]) {
    EXPECT_TRUE(c["name"].is_string());
    EXPECT_TRUE(c["value"].is_number() || c["value"].is_null()) << c.dump();
    EXPECT_TRUE(c["limit"].is_number()) << c.dump();
    EXPECT_TRUE(c["ok"].is_boolean()) << c.dump();
    any_failed = any_failed || !c["ok"].get<bool>();
    if (c["name"].get<std::string>().find("peak torque") != std::string::npos) {
      torque_seen = true;
      EXPECT_NE(c["name"].get<std::string>().find("torque"), std::string::npos);
      EXPECT_EQ(c["limit"], torque_limit);
    }
  }
  EXPECT_TRUE(torque_seen);
  EXPECT_EQ(verdict["verdict"] == "not deployable", any_failed);
  EXPECT_EQ(verdict["torque_limit_N_m"], torque_limit);
}

TEST(CliDeployable, TheVerdictFollowsTable1OnTheTerminalInMarkdownAndInTheFile) {
  TempDir dir;
  const auto r = run_cli("--scenario line,circle --budget 120 --quiet --threads 2 "
                         "--verdict-thresholds probe_horizon_s=200 --out " + dir.file("r.json") +
                         " --markdown " + dir.file("r.md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Table 1, then the verdict, then the hint: the terminal first.
  const std::size_t table = r.out.find("| Optimal value (ea) |");
  const std::size_t verdict = r.out.find("Deployability of the optimum (ea): NOT DEPLOYABLE");
  const std::size_t hint = r.out.find("To tune gains that pass every check: add --deployable");
  ASSERT_NE(table, std::string::npos) << r.out;
  ASSERT_NE(verdict, std::string::npos) << r.out;
  ASSERT_NE(hint, std::string::npos) << r.out;
  EXPECT_LT(table, verdict);
  EXPECT_LT(verdict, hint);
  EXPECT_THAT(r.out, HasSubstr("  FAIL  long-horizon probe: line"));  // the paper's law drifts (E8)
  const std::string md = read_file(dir.file("r.md"));
  EXPECT_THAT(md, HasSubstr("**Deployability of the optimum (ea): NOT DEPLOYABLE"));
  EXPECT_THAT(md, HasSubstr("| check | value | rule | result | finding |"));
  const nlohmann::json j = read_json(dir.file("r.json"));
  expect_shape(j["deployability"], 0.5);  // no limit tuned: the default uncertainty set's
  EXPECT_EQ(j["deployability"], j["runs"][0]["deployability"]);
  EXPECT_EQ(j["deployability"]["thresholds"]["probe_horizon_s"], 200.0);
  // With a limit tuned, that limit is the one judged against.
  const auto limited = run_cli("--scenario line --budget 40 --quiet --tau-max 0.3 --verdict-thresholds "
                               "probe_horizon_s=200 --out " + dir.file("l.json"));
  ASSERT_EQ(limited.exit_code, 0) << limited.err;
  expect_shape(read_json(dir.file("l.json"))["deployability"], 0.3);
}

TEST(CliDeployable, AnInfeasibleConstrainedRunFindsNoFeasiblePoint) {
  // The paper's law cannot hold a line (docs/errata.md E8): --require-stable is infeasible.
  TempDir dir;
  const auto r = run_cli("--scenario line --budget 40 --quiet --threads 2 --require-stable --probe-horizon 400 "
                         "--verdict-thresholds probe_horizon_s=400 --out " + dir.file("r.json") + " --markdown " +
                         dir.file("r.md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| No feasible point found (ea) |"));
  EXPECT_THAT(r.out, HasSubstr("(infeasible)"));
  EXPECT_THAT(r.out, HasSubstr("No feasible point found: every point ea evaluated breaks a constraint"));
  EXPECT_THAT(r.out, HasSubstr("No feasible point found: no run met the constraints"));
  EXPECT_THAT(r.out, Not(HasSubstr("Optimal value")));
  EXPECT_THAT(read_file(dir.file("r.md")), HasSubstr("No feasible point found (ea)"));
  const nlohmann::json j = read_json(dir.file("r.json"));
  EXPECT_EQ(j["constraints"]["optimum_meets_them"], false);
  EXPECT_EQ(j["deployability"]["verdict"], "not deployable");
}

TEST(CliDeployable, TorqueAndSteadyErrorConstraintsAreRecordedAndPartOfTheCheckpoint) {
  TempDir dir;
  const std::string job = "--scenario line --budget 40 --quiet --controller offset_point --tau-max 0.5 "
                          "--verdict-thresholds probe_horizon_s=200 --max-torque 0.4 --max-steady-error 0.05 ";
  const auto r = run_cli(job + "--checkpoint " + dir.file("ck.json") + " --out " + dir.file("r.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = read_json(dir.file("r.json"));
  EXPECT_EQ(j["constraints"]["max_torque_N_m"], 0.4);
  EXPECT_EQ(j["constraints"]["max_steady_error_m"], 0.05);
  EXPECT_EQ(j["constraints"]["settle_time_s"], 20.0);
  const nlohmann::json& runs = j["runs"][0]["constraints"]["runs"];
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0]["scenario"], "line");
  if (j["runs"][0]["constraints"]["met"].get<bool>()) {
    EXPECT_LE(runs[0]["settled_peak_torque_N_m"].get<double>(), 0.4);
    EXPECT_LE(runs[0]["steady_error_m"].get<double>(), 0.05);
  }
  // The checkpoint is of this job: another torque constraint is another job.
  const auto other = run_cli("--scenario line --budget 40 --quiet --controller offset_point --tau-max 0.5 "
                             "--verdict-thresholds probe_horizon_s=200 --max-torque 0.3 --max-steady-error 0.05 "
                             "--resume " + dir.file("ck.json") + " --out " + dir.file("o.json"));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_THAT(other.err, HasSubstr("checkpoint of another job"));
  EXPECT_THAT(other.err, HasSubstr("max_torque_N_m"));
}

TEST(CliDeployable, AnalyzeAndSimulateJudgeGivenGains) {
  TempDir dir;
  const auto a = run_cli("analyze --gains 4,0.5,4,0.9,0.8 --controller offset_point --scenario line --probe-horizon 400 "
                         "--verdict-thresholds probe_horizon_s=400 --out " + dir.file("a.json"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_THAT(a.out, HasSubstr("Deployability of these gains:"));
  const nlohmann::json analysis = read_json(dir.file("a.json"));
  expect_shape(analysis["deployability"], 0.5);
  EXPECT_EQ(check_named(analysis["deployability"], "inside the box"), nullptr);  // given gains: no box
  EXPECT_EQ((*check_named(analysis["deployability"], "discrete phase margin"))["value"],
            analysis["margins"]["discrete"]["phase_margin_deg"]);
  // The paper's gains were tuned in the paper's box, with Ki = 0.005596 0.1 % of its range from 0.
  const auto s = run_cli("simulate --gains paper --scenario line --verdict-thresholds probe_horizon_s=400 --out " +
                         dir.file("sim"));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_THAT(s.out, HasSubstr("Deployability of these gains: NOT DEPLOYABLE"));
  const nlohmann::json metrics = read_json(dir.file("sim/metrics.json"));
  expect_shape(metrics["deployability"], 0.5);
  const nlohmann::json* box = check_named(metrics["deployability"], "inside the box");
  ASSERT_NE(box, nullptr);
  EXPECT_FALSE((*box)["ok"].get<bool>());
  EXPECT_NEAR((*box)["value"].get<double>(), 0.005596 / 5, 1e-12);
  EXPECT_THAT((*box)["detail"].get<std::string>(), HasSubstr("Ki = 0.005596 at its lower bound 0"));
  // The metrics file with its verdict is still gains a command reads.
  const auto again = run_cli("simulate --gains " + dir.file("sim/metrics.json") + " --scenario line "
                             "--verdict-thresholds probe_horizon_s=400");
  EXPECT_EQ(again.exit_code, 0) << again.err;
  // On draws of an uncertainty set the held-out checks join in.
  const auto draws = run_cli("simulate --gains 4,0.5,4,0.9,0.8 --controller offset_point --scenario line "
                             "--uncertainty default --draws 16 --threads 2 --verdict-thresholds probe_horizon_s=400 --out " +
                             dir.file("draws"));
  ASSERT_EQ(draws.exit_code, 0) << draws.err;
  const nlohmann::json summary = read_json(dir.file("draws/draws.json"));
  ASSERT_NE(check_named(summary["deployability"], "held-out worst draw"), nullptr);
  EXPECT_EQ((*check_named(summary["deployability"], "held-out worst draw"))["value"], summary["worst"]);
  EXPECT_NE(check_named(summary["deployability"], "held-out diverged draws"), nullptr);
}

TEST(CliDeployable, ThePresetSetsTheLawTheLimitTheSetTheBoxAndTheConstraints) {
  TempDir dir;
  const auto r = run_cli("--deployable --scenario circle,line --budget 45 --samples 2 --validate 8 --threads 2 "
                         "--quiet --verdict-thresholds probe_horizon_s=200 --probe-horizon 200 --out " +
                         dir.file("d.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Deployability of the optimum (ea):"));
  EXPECT_THAT(r.out, HasSubstr("paper (Table 1) (the paper's law, held out):"));
  // The deployable gains beside the paper's on the terminal: the held-out scores side by side.
  const std::size_t side_by_side = r.out.find("The validated gain sets side by side (held-out: 8 draws;");
  ASSERT_NE(side_by_side, std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| paper (Table 1) | the paper's law |", side_by_side), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| ea optimum | offset point |", side_by_side), std::string::npos) << r.out;
  EXPECT_THAT(r.out, Not(HasSubstr("add --deployable")));
  const nlohmann::json j = read_json(dir.file("d.json"));
  EXPECT_EQ(j["settings"]["controller"]["type"], "offset_point");
  EXPECT_EQ(j["scenario_definitions"]["circle"]["robot"]["tau_max_N_m"], 0.5);
  EXPECT_EQ(j["robust"]["validation"]["draws"], 8);
  EXPECT_EQ(j["bounds"]["Ki"][1], 20.0);
  EXPECT_EQ(j["bounds"]["b"][1], 2.0);
  const nlohmann::json& c = j["constraints"];
  EXPECT_EQ(c["require_stable"], true);
  EXPECT_EQ(c["probe_horizon_s"], 200.0);
  EXPECT_EQ(c["min_phase_margin_deg"], 30.0);
  EXPECT_EQ(c["max_sensitivity"], 2.0);
  EXPECT_EQ(c["max_torque_N_m"], 0.5);
  EXPECT_EQ(c["max_saturated_fraction"], 0.05);
  EXPECT_EQ(c["max_steady_error_m"], 0.1);
  EXPECT_EQ(c["max_integral_time_s"], 60.0);
  expect_shape(j["deployability"], 0.5);
  // The paper's gains beside it, under the paper's law.
  const nlohmann::json& paper = j["robust"]["validation"]["gain_sets"][0];
  EXPECT_EQ(paper["label"], "paper (Table 1)");
  EXPECT_EQ(paper["controller"]["type"], "paper");
  expect_shape(paper["deployability"], 0.5);
}

}  // namespace
}  // namespace fopid
