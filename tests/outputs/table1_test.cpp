// Table 1 of a result file (table1.hpp), the completeness of a result (result_status.hpp) and its
// exported gains (result_export.hpp): an interrupted job is marked wherever it is shown, gains
// that diverge are marked "(diverges)".
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fopid/outputs/result_export.hpp"
#include "fopid/outputs/result_file.hpp"
#include "fopid/outputs/result_status.hpp"
#include "fopid/outputs/table1.hpp"
#include "support/output_fixtures.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

nlohmann::json committed_table1() { return testing_support::committed_result("table1"); }
using testing_support::interrupted_table1;

TEST(ResultStatus, ACompleteResultIsNotInterrupted) {
  const ResultFile r = result_file_from_json(committed_table1(), "table1.json");
  EXPECT_FALSE(result_interrupted(r));
  EXPECT_TRUE(runs_not_started(r).empty());
  EXPECT_EQ(interruption_text(r), "");
  EXPECT_EQ(run_stop_text(r.runs[1], r.budget), "");
}

TEST(ResultStatus, AnInterruptedResultSaysWhichRunStoppedWhereAndWhichDidNotRun) {
  const ResultFile r = result_file_from_json(interrupted_table1(), "all.json");
  EXPECT_TRUE(result_interrupted(r));
  EXPECT_EQ(runs_not_started(r), (std::vector<std::string>{"isres", "esch"}));
  EXPECT_EQ(run_stop_text(r.runs[1], r.budget), "interrupted after 1421 of 4000 evaluations");
  EXPECT_EQ(interruption_text(r), "Interrupted: crs2 stopped after 1421 of 4000 evaluations; isres and esch did not run.");
  // The last optimiser asked for missing alone: still interrupted, though every run listed is whole.
  nlohmann::json j = committed_table1();
  j["runs"].erase(3);
  const ResultFile three = result_file_from_json(j, "r.json");
  EXPECT_EQ(interruption_text(three), "Interrupted: esch did not run.");
}

TEST(Table1, RowsAsRecordedWithTheBestInBoldAndDivergenceMarked) {
  const nlohmann::json j = committed_table1();
  const std::string table = table1_markdown(result_file_from_json(j, "table1.json"));
  EXPECT_THAT(table, HasSubstr("| Parameter | Kp | Ki | Kd | a | b | cost (IAE, 5 scenarios) |\n"));
  // The paper's initial values diverge (a cost of thousands); its optimum does not.
  EXPECT_THAT(table, HasSubstr("| Initial value | 1 | 1 | 1 | 0.7 | 0.1 | 6770.72 (diverges) |\n"));
  EXPECT_THAT(table, HasSubstr("| Paper's optimum | 5.7632 | 0.005596 | 3.296 | 0.893 | 0.394 | 31.3482 |\n"));
  char best[64];
  std::snprintf(best, sizeof best, "**%.6g** |", j["table1"]["optimal_cost"].get<double>());
  EXPECT_THAT(table, HasSubstr("| Optimal value (ea) | 20 | 5 |"));
  EXPECT_THAT(table, HasSubstr(best));
  EXPECT_EQ(std::count(table.begin(), table.end(), '*'), 4) << "one bold cost";
  EXPECT_THAT(table, Not(HasSubstr("nterrupted")));
}

TEST(Table1, AnInterruptedRunIsABestSoFarRowAndTheTableSaysWhatDidNotRun) {
  const std::string table = table1_markdown(result_file_from_json(interrupted_table1(), "all.json"));
  EXPECT_THAT(table, HasSubstr("| Optimal value (ea) |"));
  EXPECT_THAT(table, HasSubstr("| Best so far (crs2), interrupted after 1421 of 4000 evaluations |"));
  EXPECT_THAT(table, Not(HasSubstr("(isres)")));
  EXPECT_THAT(table, HasSubstr("|\n\nInterrupted: crs2 stopped after 1421 of 4000 evaluations; isres and esch did "
                               "not run.\n"));
}

TEST(Table1, OneScenarioIsCountedInTheSingular) {
  nlohmann::json j = committed_table1();
  j["scenarios"] = {"circle"};
  const std::string table = table1_markdown(result_file_from_json(j, "r.json"));
  EXPECT_THAT(table, HasSubstr("cost (IAE, 1 scenario) |"));
}

TEST(ResultExport, TheTunedObjectSaysWhereTheGainsComeFrom) {
  const ResultFile complete = result_file_from_json(committed_table1(), "results/table1.json");
  const nlohmann::json exported = {{"tuned", tuned_json(complete)}};
  EXPECT_EQ(exported["tuned"]["tuned_with"], tuned_with_line(complete));
  EXPECT_EQ(exported["tuned"]["result"], "results/table1.json");
  EXPECT_EQ(exported["tuned"]["optimizer"], "ea");
  EXPECT_EQ(exported["tuned"]["evaluations"], 4000);
  EXPECT_EQ(exported["tuned"]["budget"], 4000);
  EXPECT_EQ(exported["tuned"]["interrupted"], false);
  EXPECT_FALSE(exported["tuned"].contains("note"));
  EXPECT_THAT(tuned_with_line(complete), Not(HasSubstr("INTERRUPTED")));

  const ResultFile stopped = result_file_from_json(interrupted_table1(), "all.json");
  const nlohmann::json marked = {{"tuned", tuned_json(stopped)}};
  EXPECT_EQ(marked["tuned"]["interrupted"], true);
  EXPECT_EQ(marked["tuned"]["note"], "Interrupted: crs2 stopped after 1421 of 4000 evaluations; isres and esch did not run.");
  EXPECT_THAT(tuned_with_line(stopped),
              HasSubstr("; INTERRUPTED: crs2 stopped after 1421 of 4000 evaluations; isres and esch did not run; "
                        "these gains are the best found so far"));
  EXPECT_EQ(tuned_with_line(stopped).find('\n'), std::string::npos);
}

}  // namespace
}  // namespace fopid
