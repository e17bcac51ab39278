#pragma once
// Checks of simulated runs shared by the simulator's tests.
#include <gtest/gtest.h>

#include "fopid/sim/simulate.hpp"

namespace fopid::testing_support {

// Two runs that must be the same bits: cost, effort, divergence and, sample by sample, the
// trace's pose and applied torques.
inline void expect_same_runs(const SimResult& a, const SimResult& b) {
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.metrics.effort, b.metrics.effort);
  EXPECT_EQ(a.metrics.diverged, b.metrics.diverged);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t k = 0; k < a.trace.size(); ++k) {
    ASSERT_EQ(a.trace[k].x, b.trace[k].x) << k;
    ASSERT_EQ(a.trace[k].theta, b.trace[k].theta) << k;
    ASSERT_EQ(a.trace[k].tau_R, b.trace[k].tau_R) << k;
    ASSERT_EQ(a.trace[k].tau_L, b.trace[k].tau_L) << k;
  }
}

}  // namespace fopid::testing_support
