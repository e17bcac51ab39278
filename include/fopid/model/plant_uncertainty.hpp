#pragma once
// Plant-parameter uncertainty (docs/plants.md, "Robust tuning"): how a transfer-function plant
// may differ from the nominal one, as relative spreads of its parameters, and one draw of it.
//
// `--uncertainty K=0.2,T=0.2,L=0.1` with --plant: each named parameter is multiplied by a factor
// drawn uniformly from [1 − r, 1 + r], r its spread, 0 < r < 1 (so no sign changes). The names:
//   K       the gain: every numerator coefficient (any plant)
//   L       the dead time (a plant that has one)
//   T       the lag's coefficient, alpha its exponent: for a denominator of two terms, one of them
//           a constant, T s^alpha + c (the fopdt and fo_fopdt families, the fluid tank)
//   a<i>    the coefficient of denominator term i, b<j> of numerator term j, counted from 0 in
//           the order of the plant's term lists (as the result files write them)
// A coefficient may be named once only: K with a b<j>, or T with the lag's a<i>, is refused.
//
// The draw: the factor of parameter p in draw `key` is distribution_quantile(uniform on
// [1 − r, 1 + r], u), u = CounterKey(seed).then(stream).then(index).then(text_word(p)).uniform()
// (support/counter_random.hpp): a pure function of the key, the same on any thread, rank or
// resumed run, and a parameter's factor does not depend on which other parameters are drawn.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/model/draw.hpp"
#include "fopid/model/transfer_function.hpp"

namespace fopid {

struct PlantParameterSpread {
  std::string name;     // K, L, T, alpha, a<i>, b<j>
  double spread = 0.0;  // r: the factor is uniform on [1 − r, 1 + r]
  bool operator==(const PlantParameterSpread&) const = default;
};

struct PlantUncertainty {
  std::vector<PlantParameterSpread> parameters;  // in the order given
  // "K=0.2,T=0.2" (reads back by parse_plant_uncertainty as the same set).
  std::string to_string() const;
  // {"K": 0.2, "T": 0.2}
  nlohmann::json to_json() const;
  bool operator==(const PlantUncertainty&) const = default;
};

// `text` ("K=0.2,L=0.1") for `plant`. Throws InputError naming `where`, the item and the rule:
// an unknown name, a name the plant does not have (T on a plant without a lag term, L without a
// dead time, a<i> past the last term), a coefficient named twice, r outside (0, 1), and a spread
// whose extreme draws break the plant's rules (TransferFunction::validate: e.g. alpha pushed past
// an exponent limit or below the numerator's highest exponent).
PlantUncertainty parse_plant_uncertainty(const std::string& text, const TransferFunction& plant,
                                         const std::string& where);

struct PlantDraw {
  TransferFunction transfer;   // the drawn plant
  std::vector<double> factors;  // factor of parameters[k], in their order
};

// The draw `key` of `uncertainty` for the nominal `plant`. Pure and thread-safe.
PlantDraw draw_plant(const PlantUncertainty& uncertainty, const TransferFunction& plant, const DrawKey& key);

}  // namespace fopid
