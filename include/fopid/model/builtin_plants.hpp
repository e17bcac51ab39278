#pragma once
// The plants that published tuning results are quoted on, by name (`--plant fluid_tank`): the
// benchmarks of docs/plants.md, each as the expression it is defined by.
//
//   third_order_lag   1/(s+1)^3                          MATLAB pidtune's example; Åström and
//                                                        Hägglund's test batch
//   fluid_tank        66.16*exp(-1.93*s)/(12.72*s^0.5+1)  a fractional FOPDT identified on a
//                                                        laboratory tank (Monje, Vinagre, Feliu,
//                                                        Chen 2008; FOTF's c9mfpid example)
//   dc_servo          1.0263/(s*(0.71*s+1))             the position servo of the same study
//   podlubny          1/(0.8*s^2.2+0.5*s^0.9+1)          Podlubny's fractional plant (1999)
//   padula_visioli_tau01 … _tau07
//                     exp(-L*s)/(s+1), L = τ/(1 − τ)      Padula and Visioli's FOPDT cells
//                                                        (2011) for K = T = 1 and normalised
//                                                        dead time τ = 0.1, 0.3, 0.5, 0.7
#include <optional>
#include <span>
#include <string_view>

#include "fopid/model/siso_plant.hpp"

namespace fopid {

struct BuiltinPlant {
  std::string_view name;
  std::string_view expression;  // parse_transfer_function reads it
  std::string_view source;      // where it is quoted, one line
};

std::span<const BuiltinPlant> builtin_plants();
// The plant of that name (SisoPlant::name = name, no limits), or nullopt.
std::optional<SisoPlant> builtin_plant(std::string_view name);

}  // namespace fopid
