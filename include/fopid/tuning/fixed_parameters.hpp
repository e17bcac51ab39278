#pragma once
// Parameters held at a value during a search: the controller structures inside the FOPID
// family. `a=1,b=1` is the integer PID, `Ki=0,a=1` the PD^b, `Kd=0,b=1` the PI^a.
//
// A fixed parameter stays in the search's five-dimensional point, with its box collapsed to the
// value (lower = upper = value). Every optimiser then stays correct without knowing about it:
// each evaluates only points inside Problem::bounds() (so the fixed coordinate is the value,
// exactly), the EA draws its initial population inside the box and repairs mutants back into it
// (a zero-width interval gives the value), NLopt removes a dimension whose bounds are equal
// before its own search (and its default populations count only the free ones), and histories,
// best points and result files keep the five parameters the rest of the tool reads. Removing the
// dimension instead would need every optimiser, history and file to map between the two
// vectors. The cost: an optimiser whose moves act on all coordinates (the EA's crossover) may
// now and then spend an evaluation on a trial that only changed a fixed coordinate back.
#include <array>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "fopid/control/gains.hpp"
#include "fopid/tuning/problem.hpp"

namespace fopid {

struct FixedParameters {
  std::array<std::optional<double>, kParameterCount> value{};  // kParameterNames order

  bool empty() const;
  // Collapses the box of every fixed parameter to its value. Throws InputError prefixed by
  // `where` if a value lies outside `bounds` ("--fix a = 3: must lie inside the bounds [0, 1]").
  void apply_to_bounds(Bounds& bounds, const std::string& where) const;
  // The point with every fixed coordinate set to its value.
  ParameterVector apply_to_point(ParameterVector point) const;
  // These and `other` together; throws InputError prefixed by `where` for a parameter in both.
  FixedParameters merged_with(const FixedParameters& other, const std::string& where) const;
  // {"a": 1, "b": 1} in kParameterNames order; {} when none is fixed.
  nlohmann::json to_json() const;
  // "a=1,b=1" (values in their shortest exact form); "" when none is fixed.
  std::string to_string() const;
};

// "NAME=VALUE,..." with NAME one of Kp, Ki, Kd, a, b, each at most once, VALUE a finite number
// that keeps the rule of every parameter (gains >= 0, orders in [0, 2]); "" is no parameter
// fixed. Throws InputError prefixed by `where` naming the item and the rule.
FixedParameters parse_fixed_parameters(const std::string& text, const std::string& where);

}  // namespace fopid
