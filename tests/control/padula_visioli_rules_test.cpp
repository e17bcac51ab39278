// Padula and Visioli's rules (control/padula_visioli_rules.hpp) against the formulas written out
// here from the transcription, and against the rule controllers' values computed by an
// independent Python script for the benchmark's research note (4 decimals).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "fopid/control/padula_visioli_rules.hpp"
#include "fopid/support/errors.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using Task = PadulaVisioliTask;

// Written out again, term by term, from the text (not through the library's table).
SeriesFopidGains expected(Task task, double ms, double K, double T, double L) {
  const double tau = L / (L + T), x = L / T;
  double nu = 0;
  double kp = 0, ti = 0, td = 0;
  if (task == Task::setpoint && ms == 1.4) {
    nu = tau < 0.1 ? 1.1 : 1.2;
    kp = 0.6503 * std::pow(tau, -0.9166) - 0.6741;
    ti = 0.04701 * std::pow(x, -0.2611) + 0.9276;
    td = 0.3563 * std::pow(x, 1.2) + 0.0003108;
  } else {
    nu = tau < 0.1 ? 1.0 : tau < 0.4 ? 1.1 : 1.2;
    if (task == Task::setpoint) {
      kp = 0.9294 * std::pow(tau, -0.9330) - 0.9205;
      ti = -0.001427 * std::pow(x, -1.0030) + 1.0310;
      td = 0.4203 * std::pow(x, 1.2290) + 0.01822;
    } else if (ms == 1.4) {
      kp = 0.2776 * std::pow(tau, -1.0950) - 0.1426;
      ti = 0.6241 * std::pow(x, 0.5573) + 0.0442;
      td = 0.4793 * std::pow(x, 0.7469) - 0.02393;
    } else {
      kp = 0.1804 * std::pow(tau, -1.4490) + 0.2319;
      ti = 0.6426 * std::pow(x, 0.8069) + 0.05627;
      td = 0.5970 * std::pow(x, 0.5568) - 0.09536;
    }
  }
  return {kp / K, T * ti, std::pow(T, nu) * td, nu, 10 * std::pow(T, nu - 1)};
}

TEST(PadulaVisioliRules, EqualTheTranscribedFormulasOnEveryTableAcrossPlants) {
  for (const Task task : {Task::setpoint, Task::load}) {
    for (const double ms : {1.4, 2.0}) {
      for (const double K : {1.0, 2.5, -0.7}) {
        for (const double T : {1.0, 0.3, 4.0}) {
          for (const double tau : {0.06, 0.1, 0.25, 0.39, 0.41, 0.5, 0.7, 0.8}) {
            const double L = T * tau / (1 - tau);
            const SeriesFopidGains got = padula_visioli_gains(task, ms, K, T, L, "test");
            const SeriesFopidGains want = expected(task, ms, K, T, L);
            EXPECT_DOUBLE_EQ(got.Kp, want.Kp);
            EXPECT_DOUBLE_EQ(got.Ti, want.Ti);
            EXPECT_DOUBLE_EQ(got.Td, want.Td);
            EXPECT_EQ(got.nu, want.nu);
            EXPECT_DOUBLE_EQ(got.N, want.N);
          }
        }
      }
    }
  }
}

TEST(PadulaVisioliRules, TheOrderSwitchesAtTheStatedThresholds) {
  EXPECT_EQ(padula_visioli_order(Task::setpoint, 1.4, 0.0999, "t"), 1.1);
  EXPECT_EQ(padula_visioli_order(Task::setpoint, 1.4, 0.1, "t"), 1.2);  // strict: τ = 0.1 is the upper branch
  EXPECT_EQ(padula_visioli_order(Task::setpoint, 2.0, 0.0999, "t"), 1.0);
  EXPECT_EQ(padula_visioli_order(Task::load, 1.4, 0.1, "t"), 1.1);
  EXPECT_EQ(padula_visioli_order(Task::load, 2.0, 0.3999, "t"), 1.1);
  EXPECT_EQ(padula_visioli_order(Task::load, 2.0, 0.4, "t"), 1.2);
  // The benchmark's τ = 0.1 cell: L = 1/9 gives back τ = 0.1 exactly, so ν takes the upper branch.
  EXPECT_EQ(padula_visioli_gains(Task::setpoint, 1.4, 1, 1, 0.1 / 0.9, "t").nu, 1.2);
}

TEST(PadulaVisioliRules, MatchTheResearchNotesIndependentTableOfTheBenchmarkCells) {
  struct Row {
    Task task;
    double ms, tau, Kp, Ti, Td, nu;
  };
  // The research note of issue 24 (its own Python rules; 4 decimals). Its table gives ν = 1.0 at
  // τ = 0.1 for the three tables with a 1.0 branch, against its own reading of the thresholds as
  // strict (τ < 0.1): with K = T = 1 Kp, Ti and Td do not depend on ν, and ν here is the strict one.
  const Row rows[] = {{Task::setpoint, 1.4, 0.1, 4.6927, 1.0110, 0.0258, 1.2},
                      {Task::setpoint, 1.4, 0.7, 0.2277, 0.9653, 0.9852, 1.2},
                      {Task::setpoint, 2.0, 0.1, 7.0448, 1.0181, 0.0465, 1.1},
                      {Task::setpoint, 2.0, 0.5, 0.8539, 1.0296, 0.4385, 1.2},
                      {Task::load, 1.4, 0.3, 0.8949, 0.4334, 0.2306, 1.1},
                      {Task::load, 1.4, 0.7, 0.2676, 1.0450, 0.8786, 1.2},
                      {Task::load, 2.0, 0.1, 5.3046, 0.1654, 0.0803, 1.1},
                      {Task::load, 2.0, 0.7, 0.5344, 1.3294, 0.8615, 1.2}};
  for (const Row& r : rows) {
    const SeriesFopidGains g = padula_visioli_gains(r.task, r.ms, 1, 1, r.tau / (1 - r.tau), "t");
    EXPECT_NEAR(g.Kp, r.Kp, 5e-5) << r.tau;
    EXPECT_NEAR(g.Ti, r.Ti, 5e-5) << r.tau;
    EXPECT_NEAR(g.Td, r.Td, 5e-5) << r.tau;
    EXPECT_EQ(g.nu, r.nu);
    EXPECT_EQ(g.N, 10);
  }
}

TEST(PadulaVisioliRules, RefuseWhatTheyWereNotMadeFor) {
  EXPECT_THAT([] { padula_visioli_gains(Task::setpoint, 1.7, 1, 1, 1, "cell"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("cell: ms_target = 1.7: the rules exist for 1.4 and 2.0 only")));
  EXPECT_THAT([] { padula_visioli_gains(Task::load, 1.4, 0, 1, 1, "cell"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("cell: K = 0: must be finite and nonzero")));
  EXPECT_THAT([] { padula_visioli_gains(Task::load, 1.4, 1, -1, 1, "cell"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("cell: T = -1: must be > 0")));
  EXPECT_THAT([] { padula_visioli_gains(Task::load, 1.4, 1, 1, 0, "cell"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("cell: L = 0: must be > 0")));
  EXPECT_THAT([] { padula_visioli_gains(Task::load, 1.4, 1, 1, NAN, "cell"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("cell: L = ")));
}

}  // namespace
}  // namespace fopid
