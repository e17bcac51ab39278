// Draws: a pure function of (seed, stream, index), independent streams, every part inside the
// set's support with the set's statistics, noise computable sample by sample, and the nominal
// robot exactly when the set has no spread.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>
#include <vector>

#include "fopid/model/draw.hpp"
#include "fopid/model/uncertainty.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

const UncertaintySet& default_set() {
  static const UncertaintySet set = resolve_uncertainty("default");
  return set;
}

// A set with an extra disturbance and a per-scenario block, beside the default set's parts.
UncertaintySet rich_set() {
  nlohmann::json j = uncertainty_to_json(default_set());
  j["default"]["extra_disturbance"] = nlohmann::json::parse(R"({"type": "sinusoid",
      "amplitude_right_N_m": {"type": "uniform", "low": -0.01, "high": 0.01},
      "amplitude_left_N_m": {"type": "normal", "mean": 0, "sd": 0.005, "low": -0.02, "high": 0.02},
      "frequency_rad_s": {"type": "log_uniform", "low": 0.5, "high": 5},
      "phase_rad": {"type": "uniform", "low": 0, "high": 6.283185307179586}})");
  j["scenarios"]["line"] = nlohmann::json::parse(R"({"mass_kg": {"type": "uniform", "low": 1.0, "high": 2.0}})");
  return uncertainty_from_json(j, "rich.json");
}

// Everything a draw fixes for a scenario over its first `samples` samples, as numbers.
std::vector<double> flatten(const ScenarioDraw& d, std::size_t samples) {
  const PlantRobot& p = d.plant;
  std::vector<double> v = {p.mass_kg, p.inertia_kg_m2, p.half_axle_m, p.wheel_radius_right_m,
                           p.wheel_radius_left_m, p.cg_offset_m, p.tau_max_N_m.value_or(-1.0),
                           d.extra_disturbance.active ? 1.0 : 0.0, d.extra_disturbance.amplitude_right_N_m,
                           d.extra_disturbance.amplitude_left_N_m, d.extra_disturbance.frequency_rad_s,
                           d.extra_disturbance.phase_rad};
  std::vector<double> noise(3 * samples);
  d.pose_noise.fill(noise);
  v.insert(v.end(), noise.begin(), noise.end());
  return v;
}

TEST(Draw, TheSameKeyGivesTheSameDrawBitForBit) {
  const UncertaintySet set = rich_set();
  const Scenario circle = builtin_scenario("circle");
  const DrawKey key{12345, DrawStream::training, 7};
  const std::vector<double> once = flatten(draw_scenario(set, circle, key), circle.sample_count());
  EXPECT_EQ(flatten(draw_scenario(set, circle, key), circle.sample_count()), once);
  // On another thread, from a set read again (as after a resume): the same numbers.
  std::vector<double> elsewhere;
  std::thread([&] {
    elsewhere = flatten(draw_scenario(rich_set(), builtin_scenario("circle"), key), circle.sample_count());
  }).join();
  EXPECT_EQ(elsewhere, once);
}

TEST(Draw, DrawKDoesNotDependOnTheDrawsBeforeIt) {
  const UncertaintySet set = rich_set();
  const Scenario s = builtin_scenario("s_shape");
  const std::vector<double> alone = flatten(draw_scenario(set, s, {1, DrawStream::training, 9}), 50);
  for (std::uint64_t k = 0; k < 9; ++k) draw_scenario(set, s, {1, DrawStream::training, k});
  EXPECT_EQ(flatten(draw_scenario(set, s, {1, DrawStream::training, 9}), 50), alone);
  // Nor on the draws of another scenario made in between, nor on the order.
  draw_scenario(set, builtin_scenario("line"), {1, DrawStream::validation, 9});
  EXPECT_EQ(flatten(draw_scenario(set, s, {1, DrawStream::training, 9}), 50), alone);
}

TEST(Draw, NoiseAtOneSampleIsComputableOnItsOwn) {
  const ScenarioDraw d = draw_scenario(default_set(), builtin_scenario("s_shape"), {3, DrawStream::training, 2});
  std::vector<double> buffer(3 * 1130);
  d.pose_noise.fill(buffer);
  for (const std::size_t k : {1129u, 0u, 517u, 3u}) {  // any order
    for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(d.pose_noise.at(k, c), buffer[3 * k + c]) << k << c;
  }
}

// The Pearson correlation of two samples.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  const auto n = static_cast<double>(a.size());
  ma /= n, mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

TEST(Draw, TrainingAndValidationStreamsDifferAndAreIndependent) {
  const Scenario line = builtin_scenario("line");
  constexpr std::size_t n = 4000;
  std::vector<double> train_mass, valid_mass, train_noise, valid_noise, other_seed_mass;
  for (std::uint64_t i = 0; i < n; ++i) {
    const ScenarioDraw t = draw_scenario(default_set(), line, {1, DrawStream::training, i});
    const ScenarioDraw v = draw_scenario(default_set(), line, {1, DrawStream::validation, i});
    EXPECT_NE(t.plant.mass_kg, v.plant.mass_kg) << i;
    train_mass.push_back(t.plant.mass_kg);
    valid_mass.push_back(v.plant.mass_kg);
    train_noise.push_back(t.pose_noise.at(10, 0));
    valid_noise.push_back(v.pose_noise.at(10, 0));
    other_seed_mass.push_back(draw_scenario(default_set(), line, {2, DrawStream::training, i}).plant.mass_kg);
  }
  // Uncorrelated to within 5 standard errors (1/√n).
  const double tolerance = 5 / std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(correlation(train_mass, valid_mass), 0.0, tolerance);
  EXPECT_NEAR(correlation(train_noise, valid_noise), 0.0, tolerance);
  EXPECT_NEAR(correlation(train_mass, other_seed_mass), 0.0, tolerance);
}

TEST(Draw, DefaultSetDrawsHaveTheModelsSupportAndMeans) {
  const Scenario circle = builtin_scenario("circle");
  constexpr std::size_t n = 20000;
  double mass = 0, inertia = 0, cg = 0, right = 0, left = 0;
  std::vector<double> rights, lefts, masses, inertias;
  for (std::uint64_t i = 0; i < n; ++i) {
    const PlantRobot p = draw_scenario(default_set(), circle, {5, DrawStream::training, i}).plant;
    ASSERT_GE(p.mass_kg, 0.52);
    ASSERT_LE(p.mass_kg, 0.78);
    ASSERT_GE(p.inertia_kg_m2, 0.25);
    ASSERT_LE(p.inertia_kg_m2, 0.5);
    ASSERT_GE(p.cg_offset_m, 0.0);
    ASSERT_LE(p.cg_offset_m, 0.02);
    for (const double r : {p.wheel_radius_right_m, p.wheel_radius_left_m}) {
      ASSERT_GE(r, 0.98 * 0.033);
      ASSERT_LE(r, 1.02 * 0.033);
    }
    ASSERT_EQ(p.tau_max_N_m, 0.5);
    ASSERT_EQ(p.half_axle_m, 0.105);  // L stays nominal
    mass += p.mass_kg, inertia += p.inertia_kg_m2, cg += p.cg_offset_m;
    right += p.wheel_radius_right_m, left += p.wheel_radius_left_m;
    rights.push_back(p.wheel_radius_right_m), lefts.push_back(p.wheel_radius_left_m);
    masses.push_back(p.mass_kg), inertias.push_back(p.inertia_kg_m2);
  }
  // Means within 5 standard errors: uniform (a + b)/2, log-uniform (b − a)/ln(b/a).
  const auto se = [](double width) { return 5 * width / std::sqrt(12.0 * n); };
  EXPECT_NEAR(mass / n, 0.65, se(0.26));
  EXPECT_NEAR(inertia / n, 0.25 / std::log(2.0), se(0.25));
  EXPECT_NEAR(cg / n, 0.01, se(0.02));
  EXPECT_NEAR(right / n, 0.033, se(0.04 * 0.033));
  EXPECT_NEAR(left / n, 0.033, se(0.04 * 0.033));
  // Each wheel on its own, and every parameter apart from the others.
  const double tolerance = 5 / std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(correlation(rights, lefts), 0.0, tolerance);
  EXPECT_NEAR(correlation(masses, inertias), 0.0, tolerance);
}

TEST(Draw, PoseNoiseHasTheSetsSigmaPerChannelAndIndependentSamples) {
  const ScenarioDraw d = draw_scenario(default_set(), builtin_scenario("s_shape"), {8, DrawStream::validation, 0});
  ASSERT_TRUE(d.pose_noise.active());
  EXPECT_EQ(d.pose_noise.sigma(), (std::array<double, 3>{0.001, 0.001, 0.005}));
  // Many samples of one draw: n_k independent, zero mean, standard deviation σ_c.
  constexpr std::size_t n = 100000;
  std::vector<double> noise(3 * n);
  d.pose_noise.fill(noise);
  std::array<std::vector<double>, 3> channel;
  for (std::size_t i = 0; i < noise.size(); ++i) channel[i % 3].push_back(noise[i]);
  for (std::size_t c = 0; c < 3; ++c) {
    const double sigma = d.pose_noise.sigma()[c];
    double sum = 0, sum2 = 0;
    for (const double x : channel[c]) sum += x, sum2 += x * x;
    EXPECT_NEAR(sum / n, 0.0, 5 * sigma / std::sqrt(n)) << c;
    EXPECT_NEAR(std::sqrt(sum2 / n) / sigma, 1.0, 5 * std::sqrt(0.5 / n)) << c;
  }
  const double tolerance = 5 / std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(correlation(channel[0], channel[1]), 0.0, tolerance);
  EXPECT_NEAR(correlation(channel[0], channel[2]), 0.0, tolerance);
  const std::vector<double> now(channel[0].begin(), channel[0].end() - 1), next(channel[0].begin() + 1, channel[0].end());
  EXPECT_NEAR(correlation(now, next), 0.0, tolerance);
}

TEST(Draw, OneRobotForEveryScenarioButItsOwnNoise) {
  // The same block: every scenario of a draw gets the same plant (one robot for the whole run);
  // the noise sequences differ between scenarios and do not depend on the run's other scenarios.
  const DrawKey key{1, DrawStream::training, 3};
  const ScenarioDraw circle = draw_scenario(default_set(), builtin_scenario("circle"), key);
  const ScenarioDraw lemniscate = draw_scenario(default_set(), builtin_scenario("lemniscate"), key);
  EXPECT_EQ(circle.plant, lemniscate.plant);
  EXPECT_NE(circle.pose_noise.at(0, 0), lemniscate.pose_noise.at(0, 0));
  // A scenario with its own mass distribution gets that distribution's value at the same
  // probability: the default's 0.52 + 0.26 u becomes 1 + u.
  const UncertaintySet set = rich_set();
  const ScenarioDraw own = draw_scenario(set, builtin_scenario("line"), key);
  const ScenarioDraw shared = draw_scenario(set, builtin_scenario("line_disturbed"), key);
  EXPECT_GE(own.plant.mass_kg, 1.0);
  EXPECT_NEAR(own.plant.mass_kg - 1.0, (shared.plant.mass_kg - 0.52) / 0.26, 1e-12);
  EXPECT_EQ(own.plant.inertia_kg_m2, shared.plant.inertia_kg_m2);
  EXPECT_EQ(own.extra_disturbance, shared.extra_disturbance);
}

TEST(Draw, ExtraDisturbanceFollowsItsDistributions) {
  const UncertaintySet set = rich_set();
  const Scenario line = builtin_scenario("line");
  for (std::uint64_t i = 0; i < 2000; ++i) {
    const Disturbance d = draw_scenario(set, line, {4, DrawStream::training, i}).extra_disturbance;
    ASSERT_TRUE(d.active);
    ASSERT_LE(std::abs(d.amplitude_right_N_m), 0.01);
    ASSERT_LE(std::abs(d.amplitude_left_N_m), 0.02);
    ASSERT_GE(d.frequency_rad_s, 0.5);
    ASSERT_LE(d.frequency_rad_s, 5.0);
    ASSERT_GE(d.phase_rad, 0.0);
    ASSERT_LE(d.phase_rad, 6.283185307179586);
  }
  EXPECT_FALSE(draw_scenario(default_set(), line, {4, DrawStream::training, 0}).extra_disturbance.active);
}

TEST(Draw, NoSpreadGivesTheNominalRobotBitForBit) {
  // Every part absent, or present with no spread (a fixed value equal to the nominal, a fixed
  // scale of 1, a normal with sd 0, σ = 0, zero amplitudes): the nominal robot, exactly.
  Scenario scenario = builtin_scenario("line_disturbed");
  scenario.robot.mass_kg = 0.6123;
  scenario.robot.wheel_radius_m = 0.0331;
  scenario.robot.tau_max_N_m = 0.45;
  const UncertaintySet empty = uncertainty_from_json(
      nlohmann::json::parse(R"({"schema": "fopid-tune/uncertainty/1", "default": {}})"), "empty.json");
  const UncertaintySet zero = uncertainty_from_json(nlohmann::json::parse(R"({
      "schema": "fopid-tune/uncertainty/1",
      "default": {
        "mass_kg": {"type": "fixed", "value": 0.6123},
        "inertia_scale": {"type": "fixed", "value": 1},
        "cg_offset_m": {"type": "normal", "mean": 0.01, "sd": 0, "low": 0, "high": 0.02},
        "wheel_radius_right_scale": {"type": "fixed", "value": 1},
        "wheel_radius_left_m": {"type": "fixed", "value": 0.0331},
        "tau_max_N_m": {"type": "fixed", "value": 0.45},
        "pose_noise": {"x_m": 0, "y_m": 0, "theta_rad": 0},
        "extra_disturbance": {"type": "sinusoid",
          "amplitude_right_N_m": {"type": "fixed", "value": 0},
          "amplitude_left_N_m": {"type": "fixed", "value": 0},
          "frequency_rad_s": {"type": "uniform", "low": 1, "high": 3},
          "phase_rad": {"type": "uniform", "low": 0, "high": 3}}}})"), "zero.json");
  for (const UncertaintySet* set : {&empty, &zero}) {
    for (std::uint64_t i = 0; i < 50; ++i) {
      const ScenarioDraw d = draw_scenario(*set, scenario, {77, DrawStream::training, i});
      EXPECT_EQ(d.plant, PlantRobot::from(scenario.robot)) << set->file << " " << i;
      EXPECT_FALSE(d.pose_noise.active());
      for (std::size_t k = 0; k < scenario.sample_count(); ++k) {
        for (std::size_t c = 0; c < 3; ++c) ASSERT_EQ(d.pose_noise.at(k, c), 0.0);
      }
      for (const double t : {0.0, 0.37, 59.9}) {
        const auto extra = d.extra_disturbance.at(t);
        EXPECT_EQ(extra[0], 0.0);
        EXPECT_EQ(extra[1], 0.0);
        // Added to the scenario's own disturbance, it changes nothing.
        EXPECT_EQ(scenario.disturbance.at(t)[0] + extra[0], scenario.disturbance.at(t)[0]);
      }
      const SpeedRates a = speed_rates(d.plant, 0.1, 0.3, {0.21, -0.05});
      const SpeedRates b = speed_rates(scenario.robot, 0.1, 0.3, {0.21, -0.05});
      EXPECT_EQ(a.v_dot, b.v_dot);
      EXPECT_EQ(a.omega_dot, b.omega_dot);
    }
  }
}

TEST(Draw, PinnedValuesGuardTheGenerator) {
  // A change of the hash, the key words or the quantile changes every draw of every result:
  // these numbers are draw 0 of seed 1 (training) of the default set on the circle.
  const ScenarioDraw d = draw_scenario(default_set(), builtin_scenario("circle"), {1, DrawStream::training, 0});
  const std::vector<double> pinned = {0.56922994855318754,   0.2858800020328689,     0.0086338169604472641,
                                      0.033090705437713461,  0.03340425420354004,    -0.00041261766162231178,
                                      0.0020899626773845034, 0.00035595576826426067};
  const std::vector<double> now = {d.plant.mass_kg, d.plant.inertia_kg_m2, d.plant.cg_offset_m,
                                   d.plant.wheel_radius_right_m, d.plant.wheel_radius_left_m,
                                   d.pose_noise.at(0, 0), d.pose_noise.at(0, 2), d.pose_noise.at(629, 1)};
  EXPECT_EQ(now, pinned);
}

}  // namespace
}  // namespace fopid
