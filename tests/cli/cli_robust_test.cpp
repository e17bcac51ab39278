// Robust tuning from the command line (issue 10): tune --uncertainty end to end (the same bytes
// for any --threads, the robust object, a validated gains file), simulate --draws (every draw's
// cost and the summary agree with the library), eval --uncertainty, and the offset point (issue 11)
// tuned robustly under a stability constraint.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fopid/sim/risk.hpp"
#include "support/figure_checks.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::run_cli;
using testing_support::TempDir;
using testing_support::write_file;

TEST(CliRobust, TuneWritesTheRobustObjectTheSameForAnyThreadCount) {
  TempDir dir;
  write_file(dir.file("given.json"), R"({"Kp": 2.61, "Ki": 0.631, "Kd": 10.0, "a": 0.329, "b": 0.296})");
  const std::string common = "--scenario line,circle --budget 60 --uncertainty default --samples 4 --risk mean "
                             "--validate 12 --validate-gains " + dir.file("given.json") + " --quiet";
  const auto one = run_cli(common + " --threads 1 --out " + dir.file("one.json"));
  const auto two = run_cli(common + " --threads 2 --out " + dir.file("two.json"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  nlohmann::json a = nlohmann::json::parse(read_file(dir.file("one.json")));
  nlohmann::json b = nlohmann::json::parse(read_file(dir.file("two.json")));
  for (nlohmann::json* j : {&a, &b}) {
    j->erase("command");
    j->erase("threads");
    for (auto& run : (*j)["runs"]) run.erase("wall_seconds");
  }
  EXPECT_EQ(a.dump(), b.dump());
  const nlohmann::json& robust = a["robust"];
  EXPECT_EQ(robust["samples"], 4);
  EXPECT_EQ(robust["risk"], "mean");
  EXPECT_EQ(robust["uncertainty"]["schema"], "fopid-tune/uncertainty/1");
  EXPECT_EQ(robust["validation"]["draws"], 12);
  const nlohmann::json& sets = robust["validation"]["gain_sets"];
  ASSERT_EQ(sets.size(), 4u);
  EXPECT_THAT(sets[0]["label"].get<std::string>(), HasSubstr("paper"));
  EXPECT_EQ(sets[2]["gains"], a["table1"]["optimal"]);  // the robust optimum
  EXPECT_EQ(sets[3]["label"], dir.file("given.json"));
  for (const auto& set : sets) {
    for (const char* key : {"label", "gains", "mean", "p50", "p90", "cvar90", "worst", "diverged_fraction"}) {
      EXPECT_TRUE(set.contains(key)) << key;
    }
    EXPECT_LE(set["p50"].get<double>(), set["p90"].get<double>());
    EXPECT_LE(set["p90"].get<double>(), set["cvar90"].get<double>());
    EXPECT_LE(set["cvar90"].get<double>(), set["worst"].get<double>());
  }
  EXPECT_THAT(one.out, HasSubstr("mean over 4 draws"));
  // simulate --draws with the same seed and draws scores the robust optimum as the validation did.
  const auto sim = run_cli("simulate --scenario line,circle --uncertainty default --draws 12 --gains " +
                           dir.file("one.json") + " --out " + dir.file("draws"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const nlohmann::json summary = nlohmann::json::parse(read_file(dir.file("draws/draws.json")));
  EXPECT_EQ(summary["mean"], sets[2]["mean"]);
  EXPECT_EQ(summary["cvar90"], sets[2]["cvar90"]);
  EXPECT_EQ(summary["worst"], sets[2]["worst"]);
  // Every draw's cost, in draw order; the summary is theirs.
  std::istringstream csv(read_file(dir.file("draws/draws.csv")));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "draw,cost,diverged");
  std::vector<double> costs;
  while (std::getline(csv, line)) costs.push_back(std::stod(line.substr(line.find(',') + 1)));
  ASSERT_EQ(costs.size(), 12u);
  EXPECT_EQ(summarize_costs(costs).cvar90, summary["cvar90"].get<double>());
  EXPECT_EQ(mean_cost(costs), summary["mean"].get<double>());
}

// "%.4g" of a number, as the held-out table prints it.
std::string g4(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

TEST(CliRobust, TheHeldOutValidationIsPrintedAfterTable1AndInTheMarkdown) {
  TempDir dir;
  const auto r = run_cli("--scenario line --budget 40 --uncertainty default --samples 2 --validate 20 --quiet --out " +
                         dir.file("r.json") + " --markdown " + dir.file("r.md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The terminal shows what --markdown holds (the verdict in its own form after it).
  EXPECT_EQ(testing_support::before_verdict(read_file(dir.file("r.md"))), testing_support::before_verdict(r.out));
  const std::size_t table1 = r.out.find("| Optimal value (ea) |");
  const std::size_t heldout = r.out.find("Held-out validation: 20 draws of the validation stream (draw seed 1)");
  ASSERT_NE(table1, std::string::npos) << r.out;
  ASSERT_NE(heldout, std::string::npos) << r.out;
  EXPECT_LT(table1, heldout);
  // Each validated gain set's row says what the result file records.
  const nlohmann::json j = nlohmann::json::parse(read_file(dir.file("r.json")));
  const nlohmann::json& sets = j["robust"]["validation"]["gain_sets"];
  ASSERT_EQ(sets.size(), 3u);  // the paper's gains, the initial point, the robust optimum
  for (const auto& set : sets) {
    const auto& g = set["gains"];
    const std::string label = set["label"].get<std::string>();
    const std::string name = label == "ea optimum" ? "**ea optimum (robust)**" : label;
    const std::string row = "| " + name + " | " + g4(g["Kp"]) + ", " + g4(g["Ki"]) + ", " + g4(g["Kd"]) + ", " +
                            g4(g["a"]) + ", " + g4(g["b"]) + " | " + g4(set["mean"]) + " | " + g4(set["p50"]) + " | " +
                            g4(set["p90"]) + " | " + g4(set["cvar90"]) + " | " + g4(set["worst"]) + " | " +
                            g4(100.0 * set["diverged_fraction"].get<double>()) + " % |";
    EXPECT_THAT(r.out, HasSubstr(row)) << label;
  }
  EXPECT_THAT(r.out, HasSubstr("The robust optimum's held-out CVaR90 (the mean of the worst tenth of the draws) is " +
                               g4(sets[2]["cvar90"])));

  // Not validated: said so, under the table.
  const auto unvalidated = run_cli("--scenario line --budget 40 --uncertainty default --samples 2 --validate 0 --quiet "
                                   "--out " + dir.file("u.json"));
  ASSERT_EQ(unvalidated.exit_code, 0) << unvalidated.err;
  EXPECT_THAT(unvalidated.out, HasSubstr("No held-out validation: the run was not validated"));
  // A nominal run has no such part.
  const auto nominal = run_cli("--scenario line --budget 40 --quiet --out " + dir.file("n.json"));
  ASSERT_EQ(nominal.exit_code, 0) << nominal.err;
  EXPECT_THAT(nominal.out, ::testing::Not(HasSubstr("eld-out")));
}

// A robust result's figures (the held-out cost distribution, the worst held-out draw's path and
// errors: decodable PNGs of their SVG's size, the distribution naming every gain set) and the
// report's held-out table: a row per validated gain set with the file's numbers.
TEST(CliRobust, PlotDrawsTheHeldOutFiguresAndTheReportTablesTheValidation) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const auto tune = run_cli("--scenario line,circle --budget 40 --uncertainty default --samples 3 --validate 20 "
                            "--quiet --out " + dir.file("r.json"));
  ASSERT_EQ(tune.exit_code, 0) << tune.err;
  const auto plot = run_cli("plot " + dir.file("r.json") + " --out " + dir.file("figures/r") + " --format png,svg");
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  const nlohmann::json result = nlohmann::json::parse(read_file(dir.file("r.json")));
  const nlohmann::json& sets = result["robust"]["validation"]["gain_sets"];
  ASSERT_EQ(sets.size(), 3u);  // the paper's gains, the initial point, the optimum
  for (const char* name : {"heldout_ecdf", "worst_draw_path", "worst_draw_errors"}) {
    const std::string base = dir.file("figures/r/") + name;
    EXPECT_TRUE(testing_support::is_png_of_svg_size(read_file(base + ".png"), read_file(base + ".svg"))) << name;
  }
  const std::string ecdf = read_file(dir.file("figures/r/heldout_ecdf.svg"));
  for (const auto& set : sets) EXPECT_THAT(ecdf, HasSubstr(set["label"].get<std::string>()));

  const auto report = run_cli("report " + dir.file("r.json") + " --figures " + dir.file("figures") + " --out " +
                              dir.file("README.md"));
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const std::string text = read_file(dir.file("README.md"));
  EXPECT_THAT(text, HasSubstr("Held-out validation: 20 draws of the validation stream"));
  for (const auto& set : sets) {
    std::string cells;
    for (const char* key : {"mean", "p50", "p90", "cvar90", "worst"}) cells += " | " + g4(set[key].get<double>());
    EXPECT_THAT(text, HasSubstr(cells + " | ")) << set["label"];
    EXPECT_THAT(text, HasSubstr(set["label"].get<std::string>()));
  }
  EXPECT_THAT(text, HasSubstr("heldout_ecdf.png"));
}

TEST(CliRobust, EvalAnswersTheRobustObjective) {
  // eval --uncertainty answers what tune minimises: the paper's gains' cost equals the robust
  // result's paper.cost for the same set, samples, risk and seed.
  TempDir dir;
  const auto tuned = run_cli("--scenario line --budget 60 --uncertainty default --samples 3 --validate 0 "
                             "--seed 7 --quiet --out " + dir.file("r.json"));
  ASSERT_EQ(tuned.exit_code, 0) << tuned.err;
  const nlohmann::json r = nlohmann::json::parse(read_file(dir.file("r.json")));
  const auto eval = run_cli("eval --scenario line --uncertainty default --samples 3 --seed 7",
                            R"({"Kp": 5.7632, "Ki": 0.005596, "Kd": 3.296, "a": 0.893, "b": 0.394})" "\n");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const nlohmann::json answer = nlohmann::json::parse(eval.out);
  EXPECT_EQ(answer["cost"], r["paper"]["cost"]);
  EXPECT_EQ(r["robust"]["validation"]["draws"], 0);
  // Another seed, other draws.
  const auto other = run_cli("eval --scenario line --uncertainty default --samples 3 --seed 8",
                             R"({"Kp": 5.7632, "Ki": 0.005596, "Kd": 3.296, "a": 0.893, "b": 0.394})" "\n");
  EXPECT_NE(nlohmann::json::parse(other.out)["cost"], answer["cost"]);
}

TEST(CliRobust, TheOffsetPointTunesRobustlyUnderStabilityConstraints) {
  // Issue 11 beside issue 10: the offset point on draws of the default set, with a margin
  // constraint (on the nominal loop), the same bytes for any thread count; the result records the
  // controller, the robust objective and the constraints, and eval answers its optimum's cost.
  TempDir dir;
  const std::string common = "--scenario line,lemniscate --budget 40 --uncertainty default --samples 3 --validate 6 "
                             "--controller offset_point --lookahead 0.25 --min-phase-margin 20 --seed 5 --quiet";
  const auto one = run_cli(common + " --threads 1 --out " + dir.file("one.json"));
  const auto two = run_cli(common + " --threads 2 --out " + dir.file("two.json"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  nlohmann::json a = nlohmann::json::parse(read_file(dir.file("one.json")));
  nlohmann::json b = nlohmann::json::parse(read_file(dir.file("two.json")));
  for (nlohmann::json* j : {&a, &b}) {
    j->erase("command");
    j->erase("threads");
    for (auto& run : (*j)["runs"]) run.erase("wall_seconds");
  }
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(a["settings"]["controller"], (nlohmann::json{{"type", "offset_point"}, {"lookahead_m", 0.25}}));
  EXPECT_EQ(a["robust"]["samples"], 3);
  EXPECT_EQ(a["constraints"]["min_phase_margin_deg"], 20.0);
  ASSERT_EQ(a["constraints"]["optimum_meets_them"], true);
  EXPECT_GE(a["runs"][0]["constraints"]["discrete_phase_margin_deg"].get<double>(), 20.0);
  const auto eval = run_cli("eval --scenario line,lemniscate --uncertainty default --samples 3 --seed 5 "
                            "--controller offset_point --lookahead 0.25",
                            a["table1"]["optimal"].dump() + "\n");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_EQ(nlohmann::json::parse(eval.out)["cost"], a["table1"]["optimal_cost"]);
}

}  // namespace
}  // namespace fopid
