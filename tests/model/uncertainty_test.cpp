// Uncertainty files: the shipped default set is docs/model.md §7's, round trips are exact, each
// distribution has the support, mean and variance it should, per-scenario blocks replace the
// default field by field, and every kind of bad field is refused with one line naming it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>

#include "fopid/model/uncertainty.hpp"
#include "fopid/support/counter_random.hpp"
#include "fopid/support/errors.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing_support::read_file;
using testing_support::rows;
using testing_support::source_path;
using testing_support::TempDir;
using testing_support::write_file;

nlohmann::json shipped_json() { return nlohmann::json::parse(read_file(source_path("scenarios/uncertainty.json"))); }

// The shipped file with every kind of block: an extra disturbance and a per-scenario block.
nlohmann::json rich_json() {
  nlohmann::json j = shipped_json();
  j["default"]["extra_disturbance"] = nlohmann::json::parse(R"({"type": "sinusoid",
      "amplitude_right_N_m": {"type": "uniform", "low": -0.01, "high": 0.01},
      "amplitude_left_N_m": {"type": "fixed", "value": 0.0},
      "frequency_rad_s": {"type": "log_uniform", "low": 0.5, "high": 5},
      "phase_rad": {"type": "uniform", "low": 0, "high": 6.283185307179586}})");
  j["scenarios"]["line_disturbed"] = nlohmann::json::parse(R"({
      "mass_kg": {"type": "normal", "mean": 0.65, "sd": 0.05, "low": 0.55, "high": 0.75},
      "pose_noise": {"x_m": 0, "y_m": 0, "theta_rad": 0}})");
  return j;
}

TEST(Uncertainty, ShippedDefaultIsTheModelsSet) {
  const UncertaintySet set = resolve_uncertainty("default");
  EXPECT_EQ(set, load_uncertainty(source_path("scenarios/uncertainty.json")));
  EXPECT_EQ(set.file, "scenarios/uncertainty.json");
  const UncertaintyBlock& b = set.defaults;
  // docs/model.md §7: m̃ uniform [0.52, 0.78] kg; Ĩ log-uniform [0.25, 0.50] kg·m²; d̃ uniform
  // [0, 0.02] m; r̃R, r̃L each uniform within ±2 % of the nominal; σ = (1 mm, 1 mm, 5 mrad);
  // τmax = 0.5 N·m.
  EXPECT_EQ(b.mass, (ParameterSpec{UniformRange{0.52, 0.78}, false}));
  EXPECT_EQ(b.inertia, (ParameterSpec{LogUniformRange{0.25, 0.5}, false}));
  EXPECT_EQ(b.cg_offset, (ParameterSpec{UniformRange{0.0, 0.02}, false}));
  EXPECT_EQ(b.wheel_radius_right, (ParameterSpec{UniformRange{0.98, 1.02}, true}));
  EXPECT_EQ(b.wheel_radius_left, (ParameterSpec{UniformRange{0.98, 1.02}, true}));
  EXPECT_EQ(b.pose_noise, (PoseNoiseSigma{0.001, 0.001, 0.005}));
  EXPECT_EQ(b.tau_max_N_m, Distribution{FixedValue{0.5}});
  EXPECT_FALSE(b.extra_disturbance.has_value());
  EXPECT_TRUE(set.scenarios.empty());
}

TEST(Uncertainty, JsonRoundTripIsExact) {
  for (const nlohmann::json& j : {shipped_json(), rich_json()}) {
    const UncertaintySet set = uncertainty_from_json(j, "a.json");
    const UncertaintySet again = uncertainty_from_json(nlohmann::json::parse(uncertainty_to_json(set).dump()), "b.json");
    EXPECT_EQ(again, set);
    EXPECT_EQ(uncertainty_to_json(again), uncertainty_to_json(set));
  }
  const UncertaintySet rich = uncertainty_from_json(rich_json(), "rich.json");
  ASSERT_TRUE(rich.defaults.extra_disturbance.has_value());
  EXPECT_EQ(rich.defaults.extra_disturbance->frequency_rad_s, Distribution(LogUniformRange{0.5, 5}));
  EXPECT_EQ(rich.scenarios.at("line_disturbed").mass->distribution,
            Distribution{(TruncatedNormal{0.65, 0.05, 0.55, 0.75})});
}

TEST(Uncertainty, AScenarioBlockReplacesTheDefaultFieldByField) {
  const UncertaintySet set = uncertainty_from_json(rich_json(), "rich.json");
  const UncertaintyBlock own = set.for_scenario("line_disturbed");
  EXPECT_EQ(own.mass, set.scenarios.at("line_disturbed").mass);  // replaced
  EXPECT_EQ(own.pose_noise, (PoseNoiseSigma{0, 0, 0}));            // replaced
  EXPECT_EQ(own.inertia, set.defaults.inertia);                    // kept
  EXPECT_EQ(own.tau_max_N_m, set.defaults.tau_max_N_m);
  EXPECT_EQ(own.extra_disturbance, set.defaults.extra_disturbance);
  EXPECT_EQ(set.for_scenario("circle"), set.defaults);
}

// ---- distributions ----------------------------------------------------------------------------

struct Moments {
  double mean = 0, variance = 0, min = INFINITY, max = -INFINITY;
};

// n values of the distribution at counter uniforms.
Moments sample(const Distribution& d, std::size_t n = 200000) {
  const CounterKey key = CounterKey(11).then(17);
  Moments m;
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = distribution_quantile(d, key.then(i).uniform());
    sum += x;
    sum2 += x * x;
    m.min = std::min(m.min, x);
    m.max = std::max(m.max, x);
  }
  const auto count = static_cast<double>(n);
  m.mean = sum / count;
  m.variance = sum2 / count - m.mean * m.mean;
  return m;
}

void expect_moments(const Moments& m, double mean, double variance, std::size_t n = 200000) {
  // 5 standard errors for the mean; the variance to 2 % (its relative standard error is
  // sqrt((κ − 1)/n) < 0.5 % for these distributions).
  EXPECT_NEAR(m.mean, mean, 5 * std::sqrt(variance / static_cast<double>(n)));
  EXPECT_NEAR(m.variance / variance, 1.0, 0.02);
}

TEST(Distribution, UniformHasItsSupportMeanAndVariance) {
  const Moments m = sample(UniformRange{0.52, 0.78});
  EXPECT_GE(m.min, 0.52);
  EXPECT_LE(m.max, 0.78);
  EXPECT_LT(m.min, 0.52 + 1e-4);  // and fills it
  EXPECT_GT(m.max, 0.78 - 1e-4);
  expect_moments(m, 0.65, 0.26 * 0.26 / 12);
}

TEST(Distribution, LogUniformHasItsSupportMeanAndVariance) {
  // ln x uniform on [ln a, ln b]: mean (b − a)/ln(b/a), E x² = (b² − a²)/(2 ln(b/a)). For
  // [0.25, 0.5]: mean 0.36067, 4 % below the uniform's 0.375, which the check tells apart.
  const double a = 0.25, b = 0.5;
  const Moments m = sample(LogUniformRange{a, b});
  EXPECT_GE(m.min, a);
  EXPECT_LE(m.max, b);
  const double mean = (b - a) / std::log(b / a);
  expect_moments(m, mean, (b * b - a * a) / (2 * std::log(b / a)) - mean * mean);
  // Over a wide range the log-uniform puts equal mass on every decade: half below √(ab).
  const Distribution wide = LogUniformRange{1e-3, 1e3};
  EXPECT_NEAR(distribution_quantile(wide, 0.5), 1.0, 1e-12);
  EXPECT_NEAR(distribution_quantile(wide, 0.25), std::sqrt(1e-3), 1e-12);
}

TEST(Distribution, TruncatedNormalHasItsSupportMeanAndVariance) {
  // N(0.65, 0.1²) on [0.5, 0.7]: α = −1.5, β = 0.5, Z = Φ(β) − Φ(α);
  // mean μ + σ (φ(α) − φ(β))/Z, variance σ² (1 + (α φ(α) − β φ(β))/Z − ((φ(α) − φ(β))/Z)²).
  const double mu = 0.65, sigma = 0.1, low = 0.5, high = 0.7;
  const auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi); };
  const auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); };
  const double alpha = (low - mu) / sigma, beta = (high - mu) / sigma;
  const double z = cdf(beta) - cdf(alpha);
  const double shift = (phi(alpha) - phi(beta)) / z;
  const Moments m = sample(TruncatedNormal{mu, sigma, low, high});
  EXPECT_GE(m.min, low);
  EXPECT_LE(m.max, high);
  EXPECT_LT(m.mean, 0.62);  // the truncation moves the mean from 0.65 to 0.6144
  expect_moments(m, mu + sigma * shift,
                 sigma * sigma * (1 + (alpha * phi(alpha) - beta * phi(beta)) / z - shift * shift));
  // Wide bounds: the plain normal.
  expect_moments(sample(TruncatedNormal{2.0, 0.3, -100, 100}), 2.0, 0.09);
}

TEST(Distribution, TruncationHoldsInFarTails) {
  // Bounds 10 σ and 40 σ from the mean: Φ is 1 or 0 in doubles there; values stay inside.
  const Distribution upper_far = TruncatedNormal{0.0, 1.0, -0.5, 40.0};
  const Distribution lower_far = TruncatedNormal{0.0, 1.0, -40.0, 1e-3};
  for (const double u : {0x1p-53, 1e-12, 0.5, 1 - 1e-12, 1 - 0x1p-53}) {
    EXPECT_GE(distribution_quantile(upper_far, u), -0.5) << u;
    EXPECT_LE(distribution_quantile(upper_far, u), 40.0) << u;
    EXPECT_GE(distribution_quantile(lower_far, u), -40.0) << u;
    EXPECT_LE(distribution_quantile(lower_far, u), 1e-3) << u;
  }
  // A normal truncated to [μ, μ + 10 σ] is the half-normal: mean σ √(2/π), variance σ²(1 − 2/π).
  expect_moments(sample(TruncatedNormal{1.0, 0.2, 1.0, 3.0}), 1.0 + 0.2 * std::sqrt(2 / std::numbers::pi),
                 0.04 * (1 - 2 / std::numbers::pi));
}

TEST(Distribution, FixedAndZeroSpreadGiveTheirValueExactly) {
  for (const double u : {1e-9, 0.3, 0.999}) {
    EXPECT_EQ(distribution_quantile(FixedValue{0.033}, u), 0.033);
    EXPECT_EQ(distribution_quantile(TruncatedNormal{0.36, 0.0, 0.3, 0.4}, u), 0.36);
    EXPECT_EQ((ParameterSpec{FixedValue{1.0}, true}.value(0.0331, u)), 0.0331);
    EXPECT_EQ((ParameterSpec{FixedValue{0.7}, true}.value(0.5, u)), 0.35);
    EXPECT_EQ((ParameterSpec{FixedValue{0.7}, false}.value(0.5, u)), 0.7);
  }
}

TEST(Distribution, QuantilesAreMonotoneInU) {
  for (const Distribution& d : {Distribution{UniformRange{-1, 2}}, Distribution{LogUniformRange{0.1, 10}},
                                Distribution{TruncatedNormal{0, 1, -2, 3}}}) {
    double previous = -INFINITY;
    for (double u = 1e-6; u < 1; u += 1e-3) {
      const double x = distribution_quantile(d, u);
      EXPECT_GE(x, previous) << u;
      previous = x;
    }
  }
}

// ---- checks against a run ----------------------------------------------------------------------

TEST(Uncertainty, ARunMustHoldEveryScenarioOfTheFile) {
  const UncertaintySet set = uncertainty_from_json(rich_json(), "rich.json");
  const std::vector<Scenario> all = resolve_scenarios("all");
  EXPECT_NO_THROW(set.check_for_run(all));
  EXPECT_THAT([&] { set.check_for_run(resolve_scenarios("circle,line")); },
              ::testing::ThrowsMessage<InputError>(
                  "rich.json: scenarios.line_disturbed: no scenario \"line_disturbed\" in this run "
                  "(the run has: circle, line)"));
  EXPECT_NO_THROW(resolve_uncertainty("default").check_for_run(resolve_scenarios("circle")));
}

TEST(Uncertainty, DrawsMustKeepTheInertiaAboveMdSquared) {
  // I >= m d² for every draw: m up to 0.78 kg and d up to 0.5 m need I >= 0.195 kg·m².
  nlohmann::json j = shipped_json();
  j["default"]["cg_offset_m"] = {{"type", "uniform"}, {"low", -0.5}, {"high", 0.1}};
  j["default"]["inertia_kg_m2"] = {{"type", "uniform"}, {"low", 0.19}, {"high", 0.5}};
  EXPECT_THAT([&] { uncertainty_from_json(j, "u.json").check_for_run(resolve_scenarios("line")); },
              ::testing::ThrowsMessage<InputError>(
                  "u.json: default: for scenario line, draws can give I = 0.19 < m d^2 = 0.195 "
                  "(m up to 0.78, |d| up to 0.5): I = Ic + m d^2 must hold for every draw"));
  j["default"]["inertia_kg_m2"]["low"] = 0.195;
  EXPECT_NO_THROW(uncertainty_from_json(j, "u.json").check_for_run(resolve_scenarios("line")));
  // With scales, the scenario's nominal values count: d̃ = 40 d = 0.4 m, Ĩ = 0.2 I = 0.072,
  // m̃ d̃² up to 0.78 · 0.16 = 0.1248.
  j = shipped_json();
  j["scenarios"]["circle"] = {{"cg_offset_scale", {{"type", "fixed"}, {"value", 40}}},
                              {"inertia_scale", {{"type", "fixed"}, {"value", 0.2}}}};
  EXPECT_THAT([&] { uncertainty_from_json(j, "u.json").check_for_run(resolve_scenarios("circle,line")); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("u.json: scenarios.circle: for scenario circle")));
}

TEST(Uncertainty, BuiltInSetsAreFoundByName) {
  EXPECT_EQ(builtin_uncertainty_names(), std::vector<std::string>{"default"});
  EXPECT_THAT([] { resolve_uncertainty("defualt", "--uncertainty"); },
              ::testing::ThrowsMessage<InputError>(
                  "--uncertainty = \"defualt\": unknown uncertainty set (expected default, or the "
                  "path of a .json file)"));
  EXPECT_THAT([] { resolve_uncertainty("defualt"); },  // the library's words unless told otherwise
              ::testing::ThrowsMessage<InputError>(HasSubstr("uncertainty selector = \"defualt\"")));
  EXPECT_THAT([] { resolve_uncertainty(""); }, ::testing::ThrowsMessage<InputError>(HasSubstr("unknown uncertainty set")));
  EXPECT_THAT([] { resolve_uncertainty("nothere/u.json"); },
              ::testing::ThrowsMessage<InputError>("nothere/u.json: file not found"));
}

TEST(Uncertainty, TheScenarioLoaderIsNotConfusedByTheUncertaintyFile) {
  // scenarios/ holds the five scenarios, the robot and the uncertainty set, all compiled in;
  // only the scenarios are scenarios.
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(source_path("scenarios"))) {
    names.insert(e.path().stem().string());
  }
  std::set<std::string> expected(paper_scenario_ids().begin(), paper_scenario_ids().end());
  expected.insert({"robot", "uncertainty"});
  EXPECT_EQ(names, expected) << "a new file in scenarios/ is compiled in: say here what it is";
  std::vector<std::string> all_ids;
  for (const Scenario& s : resolve_scenarios("all")) all_ids.push_back(s.id);
  EXPECT_EQ(all_ids, paper_scenario_ids());
  EXPECT_THAT([] { resolve_scenarios("uncertainty"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("scenario selector = \"uncertainty\": unknown scenario")));
  EXPECT_THAT([] { resolve_scenarios(source_path("scenarios/uncertainty.json")); },
              ::testing::ThrowsMessage<InputError>(HasSubstr(
                  "uncertainty.json: schema = \"fopid-tune/uncertainty/1\": not a scenario file")));
}

// ---- bad files: each field class ---------------------------------------------------------------

TEST(Uncertainty, BadFilesAreRefusedNamingTheFile) {
  TempDir dir;
  const std::string circle = read_file(source_path("scenarios/circle.json"));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "file is empty (expected JSON)"},
      {"{\"schema\": ", "not valid JSON: parse error"},
      {"[1, 2]", "top level = [1,2]: must be a JSON object, got array"},
      {circle, "schema: missing (a required field)"},
  };
  for (const auto& [text, message] : cases) {
    write_file(dir.file("u.json"), text);
    EXPECT_THAT([&] { load_uncertainty(dir.file("u.json")); },
                ::testing::ThrowsMessage<InputError>(HasSubstr(dir.file("u.json") + ": " + message)));
  }
  EXPECT_THAT([&] { load_uncertainty(dir.path().string()); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("is a directory, not a JSON file")));
}

struct BadField {
  std::string pointer;  // the JSON pointer of the changed field in rich_json()
  std::string value;    // its new text, written as it is (so 1e999 and NaN can be tried); "" removes it
  std::string message;
};
void PrintTo(const BadField& p, std::ostream* os) { *os << p.pointer << " = " << p.value; }

class UncertaintyField : public ::testing::TestWithParam<BadField> {};

TEST_P(UncertaintyField, OneLineNamingFileFieldValueAndRule) {
  TempDir dir;
  nlohmann::json j = rich_json();
  const nlohmann::json::json_pointer pointer(GetParam().pointer);
  std::string text;
  if (GetParam().value.empty()) {
    j[pointer.parent_pointer()].erase(pointer.back());
    text = j.dump(2);
  } else {
    j[pointer] = "@VALUE@";
    text = j.dump(2);
    text.replace(text.find("\"@VALUE@\""), 9, GetParam().value);
  }
  write_file(dir.file("bad.json"), text);
  try {
    load_uncertainty(dir.file("bad.json"));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, StartsWith(dir.file("bad.json") + ": "));
    EXPECT_THAT(what, HasSubstr(dir.file("bad.json") + ": " + GetParam().message));
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

const char* const kUncertaintyFieldCases[][3] = {
    // missing
    {"/schema", "", "schema: missing (a required field)"},
    {"/default", "", "default: missing (a required field)"},
    {"/default/mass_kg/type", "", "default.mass_kg.type: missing (a required field)"},
    {"/default/mass_kg/high", "", "default.mass_kg.high: missing"},
    {"/default/tau_max_N_m/value", "", "default.tau_max_N_m.value: missing"},
    {"/default/pose_noise/theta_rad", "", "default.pose_noise.theta_rad: missing"},
    {"/default/extra_disturbance/frequency_rad_s", "", "default.extra_disturbance.frequency_rad_s: missing"},
    {"/scenarios/line_disturbed/mass_kg/sd", "", "scenarios.line_disturbed.mass_kg.sd: missing"},
    // wrong type
    {"/schema", "1", "schema = 1: must be a string, got number"},
    {"/description", "5", "description = 5: must be a string, got number"},
    {"/default", "[]", "default = []: must be a JSON object, got array"},
    {"/default/mass_kg", "0.65", "default.mass_kg = 0.65: must be a JSON object, got number"},
    {"/default/mass_kg/type", "3", "default.mass_kg.type = 3: must be a string, got number"},
    {"/default/mass_kg/low", "\"0.52\"", "default.mass_kg.low = \"0.52\": must be a number, got string"},
    {"/default/pose_noise", "\"1 mm\"", "default.pose_noise = \"1 mm\": must be a JSON object, got string"},
    {"/default/pose_noise/x_m", "null", "default.pose_noise.x_m = null: must be a number, got null"},
    {"/default/extra_disturbance/phase_rad", "true", "default.extra_disturbance.phase_rad = true: must be a JSON object, got boolean"},
    {"/scenarios", "[]", "scenarios = []: must be a JSON object, got array"},
    {"/scenarios/line_disturbed", "7", "scenarios.line_disturbed = 7: must be a JSON object, got number"},
    // empty or inverted ranges, a mean outside its bounds, a bad scenario id
    {"/default/mass_kg/high", "0.52", "default.mass_kg.high = 0.52: must be > low (0.52): the range is empty or inverted"},
    {"/default/mass_kg/high", "0.5", "default.mass_kg.high = 0.5: must be > low (0.52)"},
    {"/default/inertia_kg_m2/low", "0.5", "default.inertia_kg_m2.high = 0.5: must be > low (0.5)"},
    {"/scenarios/line_disturbed/mass_kg/low", "0.8", "scenarios.line_disturbed.mass_kg.high = 0.75: must be > low (0.8)"},
    {"/scenarios/line_disturbed/mass_kg/mean", "0.9", "scenarios.line_disturbed.mass_kg.mean = 0.9: must lie in [low, high] = [0.55, 0.75]"},
    {"/scenarios/Circle", "{}", "scenarios.Circle: \"Circle\" is not a scenario id (ids are non-empty lower-case letters, digits, '_' or '-')"},
    {"/scenarios/", "{}", "scenarios.: \"\" is not a scenario id"},
    // negative spreads
    {"/scenarios/line_disturbed/mass_kg/sd", "-0.05", "scenarios.line_disturbed.mass_kg.sd = -0.05: must be >= 0"},
    {"/default/pose_noise/x_m", "-0.001", "default.pose_noise.x_m = -0.001: must be >= 0"},
    // NaN and infinity (JSON has neither: a literal is a syntax error, 1e999 overflows)
    {"/default/mass_kg/high", "1e999", "not valid JSON: number 1e999 at line"},
    {"/default/mass_kg/low", "NaN", "not valid JSON: parse error"},
    {"/default/pose_noise/y_m", "\"inf\"", "default.pose_noise.y_m = \"inf\": must be a number, got string"},
    {"/default/tau_max_N_m/value", "-1e999", "not valid JSON: number -1e999 at line"},
    {"/default/cg_offset_m", "{\"type\": \"uniform\", \"low\": -1e308, \"high\": 1e308}", "default.cg_offset_m.high = 1e+308: high - low must be a finite number"},
    // outside the parameter's support
    {"/default/mass_kg/low", "0", "default.mass_kg.low = 0: must be > 0"},
    {"/default/inertia_kg_m2/low", "-0.25", "default.inertia_kg_m2.low = -0.25: must be > 0"},
    {"/default/wheel_radius_right_scale/low", "0", "default.wheel_radius_right_scale.low = 0: must be > 0"},
    {"/default/tau_max_N_m/value", "0", "default.tau_max_N_m.value = 0: must be > 0"},
    {"/default/extra_disturbance/frequency_rad_s/low", "-1", "default.extra_disturbance.frequency_rad_s.low = -1: must be >= 0"},
    {"/default/extra_disturbance/amplitude_right_N_m", "{\"type\": \"log_uniform\", \"low\": 0, \"high\": 1}", "default.extra_disturbance.amplitude_right_N_m.low = 0: must be > 0 (a log-uniform range)"},
    // unknown keys (typos), unknown types, both forms of one parameter, another file's schema
    {"/colour", "\"red\"", "colour = \"red\": unknown field"},
    {"/default/mas_kg", "{\"type\": \"fixed\", \"value\": 0.6}", "default.mas_kg = {\"type\":\"fixed\",\"value\":0.6}: unknown field (known here: "},
    {"/default/mass_kg/hgh", "0.7", "default.mass_kg.hgh = 0.7: unknown field"},
    {"/default/tau_max_N_m/low", "0.1", "default.tau_max_N_m.low = 0.1: unknown field"},
    {"/default/pose_noise/z_m", "0", "default.pose_noise.z_m = 0: unknown field"},
    {"/scenarios/line_disturbed/tau_max", "0.5", "scenarios.line_disturbed.tau_max = 0.5: unknown field"},
    {"/default/mass_kg/type", "\"gauss\"", "default.mass_kg.type = \"gauss\": unknown distribution (expected one of: fixed, uniform, log_uniform, normal)"},
    {"/default/mass_kg/type", "\"\"", "default.mass_kg.type = \"\": unknown distribution"},
    {"/default/extra_disturbance/type", "\"gust\"", "default.extra_disturbance.type = \"gust\": unknown disturbance type (expected one of: none, sinusoid)"},
    {"/default/mass_scale", "{\"type\": \"fixed\", \"value\": 1}", "default.mass_scale: given with mass_kg: give one of them (the value itself, or a factor of the scenario's nominal value)"},
    {"/schema", "\"fopid-tune/result/1\"", "schema = \"fopid-tune/result/1\": not an uncertainty file of this program (expected \"fopid-tune/uncertainty/1\")"},
};

INSTANTIATE_TEST_SUITE_P(Catalogue, UncertaintyField,
                         ::testing::ValuesIn(rows<BadField>(kUncertaintyFieldCases)));

TEST(Uncertainty, TheUnknownFieldMessageListsTheOptionalKeysToo) {
  // An absent optional field is still a known one: a typo's message names it.
  nlohmann::json j = shipped_json();
  j["default"]["pose_nosie"] = j["default"]["pose_noise"];
  try {
    uncertainty_from_json(j, "u.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    for (const char* key : {"mass_scale", "pose_noise", "extra_disturbance", "wheel_radius_left_m"}) {
      EXPECT_THAT(e.what(), HasSubstr(key));
    }
  }
}

}  // namespace
}  // namespace fopid
