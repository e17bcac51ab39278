#include "fopid/model/plant_uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "fopid/model/uncertainty.hpp"
#include "fopid/support/counter_random.hpp"
#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

// The denominator term T s^alpha of a lag T s^alpha + c: the index of the non-constant one of
// exactly two terms, none otherwise.
std::optional<std::size_t> lag_term(const TransferFunction& plant) {
  const auto& d = plant.denominator;
  if (d.size() != 2) return std::nullopt;
  if (d[1].exponent == 0.0 && d[0].exponent > 0.0) return 0;
  if (d[0].exponent == 0.0 && d[1].exponent > 0.0) return 1;
  return std::nullopt;
}

// "a3" -> 3 for prefix 'a'; none if not of that shape.
std::optional<std::size_t> term_index(const std::string& name, char prefix) {
  if (name.size() < 2 || name.size() > 4 || name[0] != prefix) return std::nullopt;
  std::size_t index = 0;
  for (std::size_t i = 1; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return std::nullopt;
    index = 10 * index + static_cast<std::size_t>(name[i] - '0');
  }
  return index;
}

// The plant with parameter `name` multiplied by `factor`.
void apply(TransferFunction& g, const std::string& name, double factor) {
  if (name == "K") {
    for (PowerTerm& t : g.numerator) t.coefficient *= factor;
  } else if (name == "L") {
    g.delay_s *= factor;
  } else if (name == "T") {
    g.denominator[*lag_term(g)].coefficient *= factor;
  } else if (name == "alpha") {
    g.denominator[*lag_term(g)].exponent *= factor;
  } else if (name[0] == 'a') {
    g.denominator[*term_index(name, 'a')].coefficient *= factor;
  } else {
    g.numerator[*term_index(name, 'b')].coefficient *= factor;
  }
}

std::string terms(std::size_t n) { return std::to_string(n) + (n == 1 ? " term" : " terms"); }

// Why `name` is not a parameter of `plant`; empty if it is.
std::string name_error(const std::string& name, const TransferFunction& plant) {
  if (name == "K") return "";
  if (name == "L") return plant.delay_s > 0.0 ? "" : "the plant has no dead time to vary";
  if (name == "T" || name == "alpha") {
    return lag_term(plant) ? "" : "T and alpha name the lag T s^alpha + c of a two-term denominator, which this plant has not";
  }
  if (const auto i = term_index(name, 'a')) {
    return *i < plant.denominator.size() ? "" : "the denominator has " + terms(plant.denominator.size()) + " (a0 …)";
  }
  if (const auto j = term_index(name, 'b')) {
    return *j < plant.numerator.size() ? "" : "the numerator has " + terms(plant.numerator.size()) + " (b0 …)";
  }
  return "unknown parameter (expected K, L, T, alpha, a<i> or b<j>)";
}

// The coefficient `name` varies, as "a1"/"b0", or "" for L, alpha and K (K: every b<j>).
std::string coefficient_of(const std::string& name, const TransferFunction& plant) {
  if (name == "T") return "a" + std::to_string(*lag_term(plant));
  if (name[0] == 'a' || name[0] == 'b') return name;
  return "";
}

}  // namespace

std::string PlantUncertainty::to_string() const {
  std::string out;
  for (const PlantParameterSpread& p : parameters) out += (out.empty() ? "" : ",") + p.name + "=" + format_double(p.spread);
  return out;
}

nlohmann::json PlantUncertainty::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const PlantParameterSpread& p : parameters) j[p.name] = p.spread;
  return j;
}

PlantUncertainty parse_plant_uncertainty(const std::string& text, const TransferFunction& plant, const std::string& where) {
  PlantUncertainty out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    start = comma + 1;
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) {
      throw InputError(where + " = \"" + text + "\": item \"" + item +
                       "\": expected NAME=R, a relative spread (e.g. K=0.2,T=0.2,L=0.1)");
    }
    PlantParameterSpread p{item.substr(0, eq), 0.0};
    const std::string broken = name_error(p.name, plant);
    if (!broken.empty()) throw InputError(where + " " + p.name + " = \"" + item.substr(eq + 1) + "\": " + broken);
    p.spread = parse_double(item.substr(eq + 1), where + " " + p.name);
    if (!(p.spread > 0.0 && p.spread < 1.0)) {
      throw InputError(where + " " + p.name + " = " + format_double(p.spread) + ": the relative spread must be in (0, 1)");
    }
    for (const PlantParameterSpread& q : out.parameters) {
      const std::string c = coefficient_of(p.name, plant), d = coefficient_of(q.name, plant);
      const bool same = q.name == p.name || (!c.empty() && c == d) || (p.name == "K" && q.name[0] == 'b') ||
                        (q.name == "K" && p.name[0] == 'b');
      if (same) {
        throw InputError(where + " " + p.name + " = " + format_double(p.spread) + ": varies the same coefficient as " +
                         q.name + "; name each coefficient once");
      }
    }
    out.parameters.push_back(p);
  }
  // The extreme draws: each parameter at both ends alone, and all at the low and the high end.
  for (std::size_t k = 0; k <= out.parameters.size(); ++k) {
    for (const double sign : {-1.0, 1.0}) {
      TransferFunction g = plant;
      for (std::size_t i = 0; i < out.parameters.size(); ++i) {
        if (k == out.parameters.size() || k == i) apply(g, out.parameters[i].name, 1.0 + sign * out.parameters[i].spread);
      }
      try {
        g.validate("the drawn plant");
      } catch (const InputError& e) {
        throw InputError(where + " = \"" + text + "\": an extreme draw breaks the plant's rules (" + e.what() + ")");
      }
    }
  }
  return out;
}

PlantDraw draw_plant(const PlantUncertainty& uncertainty, const TransferFunction& plant, const DrawKey& key) {
  const CounterKey draw = CounterKey(key.seed).then(static_cast<std::uint64_t>(key.stream)).then(key.index);
  PlantDraw out{plant, {}};
  for (const PlantParameterSpread& p : uncertainty.parameters) {
    const double u = draw.then(text_word(p.name)).uniform();
    const double factor = distribution_quantile(UniformRange{1.0 - p.spread, 1.0 + p.spread}, u);
    apply(out.transfer, p.name, factor);
    out.factors.push_back(factor);
  }
  return out;
}

}  // namespace fopid
