// Plant files, their shorthands, the actuator limits, the built-in benchmark plants and what
// --plant text resolves to (docs/plants.md).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/model/builtin_plants.hpp"
#include "fopid/model/plant_expression.hpp"
#include "fopid/model/siso_plant.hpp"
#include "fopid/support/errors.hpp"
#include "support/json_reader.hpp"
#include "support/term_lists.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using testing_support::TempDir;
using testing_support::terms;
using testing_support::write_file;

SisoPlant from_text(const std::string& json) { return siso_plant_from_json(parse_json_text(json, "plant.json"), "plant.json"); }
TransferFunction expression(const std::string& text) { return parse_transfer_function(text, "test"); }

TEST(SisoPlantFile, TermListsWithDelayAndLimits) {
  const SisoPlant p = from_text(R"({"name": "tank", "numerator": [[66.16, 0]], "denominator": [[12.72, 0.5], [1, 0]],
                                    "delay_s": 1.93, "u_min": -1, "u_max": 2.5})");
  EXPECT_EQ(p.name, "tank");
  EXPECT_EQ(p.transfer, expression("66.16*exp(-1.93*s)/(12.72*s^0.5+1)"));
  EXPECT_EQ(p.limits.min, -1.0);
  EXPECT_EQ(p.limits.max, 2.5);
  const SisoPlant plain = from_text(R"({"numerator": [[1, 0]], "denominator": [[1, 1], [1, 0]]})");
  EXPECT_EQ(plain.transfer.delay_s, 0.0);
  EXPECT_FALSE(plain.limits.min || plain.limits.max);
  EXPECT_EQ(plain.name, "");
}

TEST(SisoPlantFile, ShorthandsAreTheFamiliesTheyName) {
  EXPECT_EQ(from_text(R"({"fopdt": {"K": 2, "T": 3, "L": 0.5}})").transfer, expression("2*exp(-0.5*s)/(3*s+1)"));
  EXPECT_EQ(from_text(R"({"ipdt": {"K": -0.4, "L": 1}})").transfer, expression("-0.4*exp(-s)/s"));
  EXPECT_EQ(from_text(R"({"fo_fopdt": {"K": 66.16, "T": 12.72, "alpha": 0.5, "L": 1.93}})").transfer,
            expression("66.16*exp(-1.93*s)/(12.72*s^0.5+1)"));
  EXPECT_EQ(from_text(R"({"expression": "1/(s+1)^3", "u_max": 4})").transfer, expression("1/(s+1)^3"));
}

TEST(SisoPlantFile, WritesWhatItReadsBack) {
  for (const char* text : {R"({"name": "a", "numerator": [[-2, 0.63], [4, 0]], "denominator": [[2, 3.5], [1, 0]],
                                "delay_s": 0.25, "u_min": -3})",
                           R"({"fopdt": {"K": 1, "T": 1, "L": 1}, "u_min": 0, "u_max": 1})"}) {
    const SisoPlant p = from_text(text);
    EXPECT_EQ(siso_plant_from_json(siso_plant_to_json(p), "again.json"), p) << text;
  }
}

TEST(SisoPlantFile, EveryMistakeIsRefusedInOneLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"numerator": [[1, 0]], "denominator": [[1, 1]], "gain": 2})",
       "plant.json: gain = 2: unknown field (known here: delay_s, denominator, name, numerator, u_max, u_min)"},
      {R"({"numerator": [[1, 0]], "numerator": [[2, 0]], "denominator": [[1, 1]]})",
       "plant.json: numerator: key given twice in one object (each key must appear once; JSON readers disagree on "
       "which one counts)"},
      {R"({"name": "x"})", "plant.json: top level: must give exactly one of numerator (with denominator), fopdt, ipdt, "
                           "fo_fopdt, expression, got none"},
      {R"({"fopdt": {"K": 1, "T": 1, "L": 1}, "expression": "1/s"})",
       "plant.json: top level: must give exactly one of numerator (with denominator), fopdt, ipdt, fo_fopdt, expression, "
       "got fopdt, expression"},
      {R"({"numerator": [[1, 0]]})", "plant.json: denominator: missing (a required field)"},
      {R"({"fopdt": {"K": 1, "T": 1, "L": 1}, "delay_s": 2})",
       "plant.json: delay_s: only with numerator (the other forms give the whole plant)"},
      {R"({"numerator": [], "denominator": [[1, 1]]})",
       "plant.json: numerator = []: must be a non-empty array of [coefficient, exponent] pairs"},
      {R"({"numerator": [[1]], "denominator": [[1, 1]]})",
       "plant.json: numerator[0] = [1]: must be [coefficient, exponent] (two numbers)"},
      {R"({"numerator": [[1, 0]], "denominator": [[1, "s"]]})",
       "plant.json: denominator[0] = [1,\"s\"]: must be [coefficient, exponent] (two numbers)"},
      {R"({"numerator": [[0, 0]], "denominator": [[1, 1]]})",
       "plant.json: numerator[0] coefficient = 0: must be a finite nonzero number"},
      {R"({"numerator": [[1, 2]], "denominator": [[1, 1]]})",
       "plant.json: numerator exponent 2 > highest denominator exponent 1: the plant must be proper (|G| bounded at high "
       "frequency)"},
      {R"({"numerator": [[1, 0]], "denominator": [[1, 1]], "delay_s": -1})", "plant.json: delay_s = -1: must be >= 0"},
      {R"({"fopdt": {"K": 0, "T": 1, "L": 1}})", "plant.json: fopdt.K = 0: must be nonzero"},
      {R"({"fopdt": {"K": 1, "T": 0, "L": 1}})", "plant.json: fopdt.T = 0: must be > 0"},
      {R"({"fopdt": {"K": 1, "T": 1}})", "plant.json: fopdt.L: missing (a required field)"},
      {R"({"fopdt": {"K": 1, "T": 1, "L": 1, "alpha": 0.5}})",
       "plant.json: fopdt.alpha = 0.5: unknown field (known here: K, L, T)"},
      {R"({"fo_fopdt": {"K": 1, "T": 1, "alpha": 5, "L": 1}})", "plant.json: fo_fopdt.alpha = 5: must be in (0, 4]"},
      {R"({"ipdt": {"K": 1, "L": -2}})", "plant.json: ipdt.L = -2: must be >= 0"},
      {R"({"expression": "1/(s+"})",
       "plant.json: expression = \"1/(s+\": column 6: expected a number, s, exp( or '(', got the end"},
      {R"({"expression": 3})", "plant.json: expression = 3: must be a string, got number"},
      {R"({"fopdt": {"K": 1, "T": 1, "L": 1}, "u_min": 0.5})",
       "plant.json: u_min = 0.5: must be a finite number <= 0 (the loop runs in deviations from the operating point, "
       "where u = 0)"},
      {R"({"fopdt": {"K": 1, "T": 1, "L": 1}, "u_max": -1})",
       "plant.json: u_max = -1: must be a finite number >= 0 (the loop runs in deviations from the operating point, "
       "where u = 0)"},
      {R"({"fopdt": {"K": 1, "T": 1, "L": 1}, "u_min": 0, "u_max": 0})", "plant.json: u_max = 0: must be > u_min = 0"},
      {R"([1, 2])", "plant.json: top level = [1,2]: must be a JSON object, got array"},
  };
  for (const auto& [text, message] : cases) {
    try {
      from_text(text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), message) << text;
    }
  }
}

TEST(SisoPlantFile, ANonFiniteNumberIsRefusedByTheReader) {
  TempDir dir;
  write_file(dir.file("p.json"), R"({"numerator": [[1e999, 0]], "denominator": [[1, 1]]})");
  try {
    parse_siso_plant(dir.file("p.json"), "--plant");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("number 1e999 at line 1, column 17 is out of range (numbers must be finite)"),
              std::string::npos)
        << e.what();
  }
}

TEST(BuiltinPlants, TheBenchmarksByName) {
  EXPECT_GE(builtin_plants().size(), 8u);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"third_order_lag", "1/(s+1)^3"},
      {"fluid_tank", "66.16*exp(-1.93*s)/(12.72*s^0.5+1)"},
      {"dc_servo", "1.0263/(s*(0.71*s+1))"},
      {"podlubny", "1/(0.8*s^2.2+0.5*s^0.9+1)"},
  };
  for (const auto& [name, text] : expected) {
    const std::optional<SisoPlant> p = builtin_plant(name);
    ASSERT_TRUE(p) << name;
    EXPECT_EQ(p->name, name);
    EXPECT_EQ(p->transfer, expression(text)) << name;
  }
  // Padula and Visioli's cells: K = T = 1, L = τ/(1 − τ).
  for (const auto& [name, tau] : std::vector<std::pair<std::string, double>>{
           {"padula_visioli_tau01", 0.1}, {"padula_visioli_tau03", 0.3}, {"padula_visioli_tau05", 0.5}, {"padula_visioli_tau07", 0.7}}) {
    const std::optional<SisoPlant> p = builtin_plant(name);
    ASSERT_TRUE(p) << name;
    EXPECT_NEAR(p->transfer.delay_s, tau / (1 - tau), 1e-15) << name;
    EXPECT_EQ(p->transfer.numerator, terms({1, 0}));
    EXPECT_EQ(p->transfer.denominator, terms({1, 1, 1, 0}));
  }
  for (const BuiltinPlant& b : builtin_plants()) {
    EXPECT_TRUE(builtin_plant(b.name)) << b.name;
    EXPECT_FALSE(b.source.empty()) << b.name;
  }
  EXPECT_FALSE(builtin_plant("no_such_plant"));
}

TEST(ParseSisoPlant, ANameThenAFileThenAnExpression) {
  EXPECT_EQ(parse_siso_plant("fluid_tank", "--plant").name, "fluid_tank");
  TempDir dir;
  write_file(dir.file("plant.json"), R"({"name": "lag", "fopdt": {"K": 1, "T": 2, "L": 0.5}})");
  EXPECT_EQ(parse_siso_plant(dir.file("plant.json"), "--plant").name, "lag");
  write_file(dir.file("plant"), R"({"ipdt": {"K": 1, "L": 1}})");  // any existing file, whatever its name
  EXPECT_EQ(parse_siso_plant(dir.file("plant"), "--plant").transfer, expression("exp(-s)/s"));
  const SisoPlant e = parse_siso_plant("2/(s+1)", "--plant");
  EXPECT_EQ(e.transfer, expression("2/(s+1)"));
  EXPECT_EQ(e.name, "");
  try {
    parse_siso_plant(dir.file("missing.json"), "--plant");
    ADD_FAILURE();
  } catch (const InputError& err) {
    EXPECT_EQ(std::string(err.what()), dir.file("missing.json") + ": file not found");
  }
  try {
    parse_siso_plant("1/(s+q)", "--plant");
    ADD_FAILURE();
  } catch (const InputError& err) {
    EXPECT_EQ(std::string(err.what()), "--plant = \"1/(s+q)\": column 6: unknown name 'q' (the variable is s, the one "
                                       "function exp)");
  }
}

}  // namespace
}  // namespace fopid
