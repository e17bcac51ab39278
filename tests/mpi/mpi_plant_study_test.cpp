// study --plant under `mpirun --oversubscribe -np 3 fopid_tune ...`: every worker rebuilds the
// plant study from the same command line (its plant, tasks, box and training draws)
// and runs whole runs; the study file is the one process's, but for how the runs were spread.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "mpi/mpi_test_support.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using testing_support::read_file;
using testing_support::run_cli;
using testing_support::TempDir;
using namespace mpi_testing;

TEST(MpiPlantStudy, ThreeRanksWriteTheStudyOfOneProcess) {
  TempDir dir;
  const std::string job = "study --plant 'exp(-0.5*s)/(s+1)' --task both --optimizer ea,crs2 --seeds 2 --budget 40 "
                          "--population 8 --fix Kd=0 --uncertainty K=0.2,L=0.2 --samples 3 --quiet";
  const auto one = run_cli(job + " --threads 2 --out " + dir.file("one.json"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto three = run_mpi(3, job + " --threads 1 --out " + dir.file("three.json"));
  ASSERT_EQ(three.exit_code, 0) << three.err;
  EXPECT_EQ(repeatable_study(dir.file("three.json")), repeatable_study(dir.file("one.json")));
  const auto j = nlohmann::json::parse(read_file(dir.file("three.json")));
  EXPECT_EQ(j["ranks"], 3);
  EXPECT_EQ(j["runs"].size(), 4u);
  EXPECT_EQ(j["plant"]["fix"], "Kd=0");
  EXPECT_EQ(j["robust"]["samples"], 3);
}

}  // namespace
}  // namespace fopid
