#pragma once
// A single-input plant as the user gives it (docs/plants.md): a transfer function and optional
// actuator limits, from `--plant` text (a built-in name, a JSON file or an expression).
//
// The loop runs in deviation variables from rest at the operating point: u = 0 there, so the
// limits must bracket it (u_min <= 0 <= u_max, u_min < u_max).
//
// The plant file (strict, like every file of the tool: unknown keys, keys given twice, wrong types
// and out-of-range numbers are refused in one line naming the field):
//   {"name": "tank",                                   optional
//    "numerator": [[66.16, 0]],                        [coefficient, exponent] pairs …
//    "denominator": [[12.72, 0.5], [1, 0]],
//    "delay_s": 1.93,                                  … with the dead time L (default 0)
//    "u_min": -1, "u_max": 1}                          optional, each
// or, instead of numerator, denominator and delay_s, exactly one of
//    "fopdt":    {"K": .., "T": .., "L": ..}            K e^{−Ls} / (T s + 1)
//    "ipdt":     {"K": .., "L": ..}                     K e^{−Ls} / s
//    "fo_fopdt": {"K": .., "T": .., "alpha": .., "L": ..}   K e^{−Ls} / (T s^α + 1)
//    "expression": "66.16*exp(-1.93*s)/(12.72*s^0.5+1)"  (plant_expression.hpp)
// with K nonzero, T > 0, L >= 0 and α in (0, kMaxFractionalPlantExponent].
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "fopid/model/transfer_function.hpp"

namespace fopid {

struct ActuatorLimits {
  std::optional<double> min;  // u_min, <= 0; none: unlimited below
  std::optional<double> max;  // u_max, >= 0; none: unlimited above

  // Throws InputError "<where>: u_min = 1: must be <= 0 (…)".
  void validate(const std::string& where) const;
  bool operator==(const ActuatorLimits&) const = default;
};

struct SisoPlant {
  std::string name;  // a label for outputs: the built-in's name, the file's "name", or ""
  TransferFunction transfer;
  ActuatorLimits limits;

  void validate(const std::string& where) const;
  bool operator==(const SisoPlant&) const = default;
};

// The plant of a parsed JSON document; `file` names it in messages. Throws InputError.
SisoPlant siso_plant_from_json(const nlohmann::json& j, const std::string& file);
// The term-list form (read back by siso_plant_from_json as the same plant), limits null if none.
nlohmann::json siso_plant_to_json(const SisoPlant& plant);

// `--plant` text: a built-in plant's name (builtin_plants.hpp), else a JSON file (a name ending
// in ".json", or any existing regular file), else an expression (parse_transfer_function).
// `where` names the source in messages ("--plant"). Throws InputError.
SisoPlant parse_siso_plant(const std::string& text, const std::string& where);

}  // namespace fopid
