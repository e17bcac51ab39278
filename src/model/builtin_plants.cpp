#include "fopid/model/builtin_plants.hpp"

#include <array>
#include <string>

#include "fopid/model/plant_expression.hpp"

namespace fopid {

namespace {

// Padula and Visioli's dead times L = τ/(1 − τ) are written as that quotient, so that the
// parser computes them in double precision rather than from a rounded decimal.
constexpr std::array<BuiltinPlant, 8> kPlants = {{
    {"third_order_lag", "1/(s+1)^3", "MATLAB pidtune's example; Astrom and Hagglund's test batch"},
    {"fluid_tank", "66.16*exp(-1.93*s)/(12.72*s^0.5+1)",
     "fluid tank, Monje, Vinagre, Feliu and Chen (2008), the FOTF toolbox's c9mfpid example"},
    {"dc_servo", "1.0263/(s*(0.71*s+1))", "position servo, Monje, Vinagre, Feliu and Chen (2008)"},
    {"podlubny", "1/(0.8*s^2.2+0.5*s^0.9+1)", "Podlubny (1999), Fractional-order systems and PI^lambda D^mu controllers"},
    {"padula_visioli_tau01", "exp(-(0.1/0.9)*s)/(s+1)", "Padula and Visioli (2011), FOPDT K = T = 1, tau = 0.1"},
    {"padula_visioli_tau03", "exp(-(0.3/0.7)*s)/(s+1)", "Padula and Visioli (2011), FOPDT K = T = 1, tau = 0.3"},
    {"padula_visioli_tau05", "exp(-(0.5/0.5)*s)/(s+1)", "Padula and Visioli (2011), FOPDT K = T = 1, tau = 0.5"},
    {"padula_visioli_tau07", "exp(-(0.7/0.3)*s)/(s+1)", "Padula and Visioli (2011), FOPDT K = T = 1, tau = 0.7"},
}};

}  // namespace

std::span<const BuiltinPlant> builtin_plants() { return kPlants; }

std::optional<SisoPlant> builtin_plant(std::string_view name) {
  for (const BuiltinPlant& p : kPlants) {
    if (p.name == name) {
      SisoPlant plant;
      plant.name = std::string(p.name);
      plant.transfer = parse_transfer_function(p.expression, "built-in plant " + plant.name);
      return plant;
    }
  }
  return std::nullopt;
}

}  // namespace fopid
