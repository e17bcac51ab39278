#include "fopid/model/siso_plant.hpp"

#include <cmath>
#include <filesystem>
#include <vector>

#include "fopid/model/builtin_plants.hpp"
#include "fopid/model/plant_expression.hpp"
#include "fopid/support/errors.hpp"
#include "support/json_reader.hpp"
#include "support/text.hpp"

namespace fopid {

void ActuatorLimits::validate(const std::string& where) const {
  const std::string reason = " (the loop runs in deviations from the operating point, where u = 0)";
  if (min && !(std::isfinite(*min) && *min <= 0.0)) {
    throw InputError(where + ": u_min = " + format_double(*min) + ": must be a finite number <= 0" + reason);
  }
  if (max && !(std::isfinite(*max) && *max >= 0.0)) {
    throw InputError(where + ": u_max = " + format_double(*max) + ": must be a finite number >= 0" + reason);
  }
  if (min && max && !(*min < *max)) {
    throw InputError(where + ": u_max = " + format_double(*max) + ": must be > u_min = " + format_double(*min));
  }
}

void SisoPlant::validate(const std::string& where) const {
  transfer.validate(where);
  limits.validate(where);
}

namespace {

// [[coefficient, exponent], …]: a non-empty array of pairs of numbers.
std::vector<PowerTerm> read_terms(const ObjectReader& reader, const std::string& key) {
  const nlohmann::json& list = reader.field(key);
  if (!list.is_array() || list.empty()) {
    reader.fail(key, " = " + json_excerpt(list) + ": must be a non-empty array of [coefficient, exponent] pairs");
  }
  std::vector<PowerTerm> terms;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const nlohmann::json& pair = list[i];
    if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number() || !pair[1].is_number()) {
      reader.fail(key + "[" + std::to_string(i) + "]",
                  " = " + json_excerpt(pair) + ": must be [coefficient, exponent] (two numbers)");
    }
    terms.push_back({pair[0].get<double>(), pair[1].get<double>()});
  }
  return terms;
}

double nonzero_gain(const ObjectReader& reader) {
  const double K = reader.number("K", NumberRule::any());
  if (K == 0.0) reader.fail("K", " = 0: must be nonzero");
  return K;
}

// K e^{−Ls} / (T s^α + 1), α = 1 for fopdt.
TransferFunction first_order(const ObjectReader& reader, bool fractional) {
  TransferFunction g;
  const double K = nonzero_gain(reader);
  const double T = reader.number("T", NumberRule::positive());
  const double alpha =
      fractional ? reader.number("alpha", {0.0, false, kMaxFractionalPlantExponent, true}) : 1.0;
  g.delay_s = reader.number("L", NumberRule::non_negative());
  reader.finish();
  g.numerator = {{K, 0.0}};
  g.denominator = {{T, alpha}, {1.0, 0.0}};
  return g;
}

const char* const kForms[] = {"numerator", "fopdt", "ipdt", "fo_fopdt", "expression"};

}  // namespace

SisoPlant siso_plant_from_json(const nlohmann::json& j, const std::string& file) {
  const ObjectReader reader(j, file, "");
  SisoPlant plant;
  plant.name = reader.optional_string("name").value_or("");
  std::string given;
  int forms = 0;
  for (const char* form : kForms) {
    if (reader.has(form)) {
      given += (given.empty() ? "" : ", ") + std::string(form);
      ++forms;
    }
  }
  if (forms != 1) {
    throw InputError(file + ": top level: must give exactly one of numerator (with denominator), fopdt, ipdt, "
                     "fo_fopdt, expression" + (forms == 0 ? std::string(", got none") : ", got " + given));
  }
  if (!reader.has("numerator") && (reader.has("denominator") || reader.has("delay_s"))) {
    const std::string key = reader.has("denominator") ? "denominator" : "delay_s";
    reader.fail(key, ": only with numerator (the other forms give the whole plant)");
  }
  if (reader.has("numerator")) {
    plant.transfer.numerator = read_terms(reader, "numerator");
    plant.transfer.denominator = read_terms(reader, "denominator");
    plant.transfer.delay_s = reader.optional_number("delay_s", NumberRule::non_negative()).value_or(0.0);
  } else if (reader.has("fopdt")) {
    plant.transfer = first_order(reader.object("fopdt"), false);
  } else if (reader.has("fo_fopdt")) {
    plant.transfer = first_order(reader.object("fo_fopdt"), true);
  } else if (reader.has("ipdt")) {
    const ObjectReader ipdt = reader.object("ipdt");
    plant.transfer.numerator = {{nonzero_gain(ipdt), 0.0}};
    plant.transfer.denominator = {{1.0, 1.0}};
    plant.transfer.delay_s = ipdt.number("L", NumberRule::non_negative());
    ipdt.finish();
  } else {
    plant.transfer = parse_transfer_function(reader.string("expression"), reader.where("expression"));
  }
  plant.limits.min = reader.optional_number("u_min", NumberRule::any());
  plant.limits.max = reader.optional_number("u_max", NumberRule::any());
  reader.finish();
  plant.validate(file);
  return plant;
}

nlohmann::json siso_plant_to_json(const SisoPlant& plant) {
  const auto terms = [](const std::vector<PowerTerm>& list) {
    nlohmann::json out = nlohmann::json::array();
    for (const PowerTerm& t : list) out.push_back({t.coefficient, t.exponent});
    return out;
  };
  const auto limit = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"name", plant.name},
          {"numerator", terms(plant.transfer.numerator)},
          {"denominator", terms(plant.transfer.denominator)},
          {"delay_s", plant.transfer.delay_s},
          {"u_min", limit(plant.limits.min)},
          {"u_max", limit(plant.limits.max)}};
}

SisoPlant parse_siso_plant(const std::string& text, const std::string& where) {
  if (std::optional<SisoPlant> builtin = builtin_plant(text)) return *builtin;
  std::error_code ec;
  const bool json_name = text.size() > 5 && text.compare(text.size() - 5, 5, ".json") == 0;
  if (json_name || std::filesystem::is_regular_file(text, ec)) {
    return siso_plant_from_json(read_json_file(text), text);
  }
  SisoPlant plant;
  plant.transfer = parse_transfer_function(text, where);
  return plant;
}

}  // namespace fopid
