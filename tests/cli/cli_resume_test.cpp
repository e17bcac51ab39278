// --resume takes only the checkpoint of the same job: every setting that changes what a run
// computes is part of the job's identity, so a checkpoint of a job that differs in the control
// law, the fractional operator's settings, the stability constraints, --fix, the plant or the
// robust objective is refused in one line naming the difference, and the output is left as it was.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace fopid {
namespace {

using testing_support::read_file;
using testing_support::refused_in_one_line;
using testing_support::rows;
using testing_support::run_cli;
using testing_support::TempDir;

struct OtherJob {
  std::string made;     // the flags of the job that wrote the checkpoint
  std::string resumed;  // the flags of the job that resumes from it
  std::string message;  // after "checkpoint of another job: "
};

const char* const kOtherJobCases[][3] = {
    {"", "--controller offset_point", "simulation.controller.type = \"paper\" there, \"offset_point\" in this run"},
    {"--controller offset_point", "--controller offset_point --lookahead 0.3",
     "simulation.controller.lookahead_m = 0.2 there, 0.3 in this run"},
    {"", "--fractional gl_fft", "simulation.fractional = \"gl\" there, \"gl_fft\" in this run"},
    {"--fractional gl_short", "--fractional gl_short --memory-length 150",
     "simulation.memory_length = 200 there, 150 in this run"},
    {"--fractional gl_blocked", "--fractional gl_blocked --block-length 5",
     "simulation.block_length = 10 there, 5 in this run"},
    {"--fractional oustaloup", "--fractional oustaloup --oustaloup-order 6",
     "simulation.oustaloup_order = 4 there, 6 in this run"},
    {"--fractional oustaloup", "--fractional oustaloup --band-low 0.01",
     "simulation.band_low_rad_s = 0.001 there, 0.01 in this run"},
    {"--fractional oustaloup", "--fractional oustaloup --band-high 20",
     "simulation.band_high_rad_s = 10.0 there, 20.0 in this run"},
    {"", "--min-phase-margin 10", "constraints = (absent) there, {\"max_sensitivity\":null,\"min_phase_margin_deg\":10.0"},
    {"--min-phase-margin 10", "--min-phase-margin 12", "constraints.min_phase_margin_deg = 10.0 there, 12.0 in this run"},
    {"--max-sensitivity 4", "--max-sensitivity 3", "constraints.max_sensitivity = 4.0 there, 3.0 in this run"},
    {"", "--fix a=0.5", "bounds.a[0] = 0.0 there, 0.5 in this run"},
    {"--fix a=0.5", "--fix a=0.6", "bounds.a[0] = 0.5 there, 0.6 in this run"},
    {"", "--tau-max 0.5", "scenarios[0].robot.tau_max_N_m = null there, 0.5 in this run"},
    {"", "--substeps 5", "scenarios[0].substeps = 10 there, 5 in this run"},
    {"", "--uncertainty default --samples 2 --validate 0", "robust = (absent) there, {\"risk\":\"cvar:0.9\",\"samples\":2"},
    {"--uncertainty default --samples 2 --validate 0", "--uncertainty default --samples 3 --validate 0", "robust.samples = 2 there, 3 in this run"},
    {"--uncertainty default --samples 2 --validate 0", "--uncertainty default --samples 2 --validate 0 --risk mean",
     "robust.risk = \"cvar:0.9\" there, \"mean\" in this run"},
    {"--uncertainty default --samples 2 --validate 0", "--uncertainty default --samples 2 --validate 0 --draw-seed 7",
     "robust.draw_seed = (absent) there, 7 in this run"},
};

TEST(ResumeOfAnotherJobCatalogue, IsRefusedInOneLineNamingTheDifference) {
  testing_support::for_each_case_in_parallel<OtherJob>(
      rows<OtherJob>(kOtherJobCases),
      [](const OtherJob& c) {
        TempDir dir;
        const std::string job = "--scenario line --budget 30 --quiet ";
        const auto made = run_cli(job + c.made + " --checkpoint " + dir.file("ck.json") + " --out " + dir.file("made.json"));
        ASSERT_EQ(made.exit_code, 0) << made.err;
        testing_support::write_file(dir.file("out.json"), "previous\n");
        const auto resumed = run_cli(job + c.resumed + " --resume " + dir.file("ck.json") + " --out " +
                                     dir.file("out.json"));
        EXPECT_TRUE(refused_in_one_line(resumed, dir.file("ck.json") + ": checkpoint of another job: " + c.message));
        EXPECT_EQ(read_file(dir.file("out.json")), "previous\n");
      },
      [](const OtherJob& c) { return c.made + " | " + c.resumed; });
}

}  // namespace
}  // namespace fopid
