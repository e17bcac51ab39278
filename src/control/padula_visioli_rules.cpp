#include "fopid/control/padula_visioli_rules.hpp"

#include <cmath>

#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {
namespace {

// The four tables (Kp | Ti | Td), as pv_controller.m has them.
constexpr PadulaVisioliTable kSetpoint14{{0.6503, -0.9166, -0.6741}, {0.04701, -0.2611, 0.9276}, {0.3563, 1.2, 0.0003108}};
constexpr PadulaVisioliTable kSetpoint20{{0.9294, -0.9330, -0.9205}, {-0.001427, -1.0030, 1.0310}, {0.4203, 1.2290, 0.01822}};
constexpr PadulaVisioliTable kLoad14{{0.2776, -1.0950, -0.1426}, {0.6241, 0.5573, 0.0442}, {0.4793, 0.7469, -0.02393}};
constexpr PadulaVisioliTable kLoad20{{0.1804, -1.4490, 0.2319}, {0.6426, 0.8069, 0.05627}, {0.5970, 0.5568, -0.09536}};

double rule(const PadulaVisioliCoefficients& k, double x) { return k.a * std::pow(x, k.b) + k.c; }

}  // namespace

const PadulaVisioliTable& padula_visioli_table(PadulaVisioliTask task, double ms_target, const std::string& where) {
  const bool setpoint = task == PadulaVisioliTask::setpoint;
  if (ms_target == 1.4) return setpoint ? kSetpoint14 : kLoad14;
  if (ms_target == 2.0) return setpoint ? kSetpoint20 : kLoad20;
  throw InputError(where + ": ms_target = " + format_double(ms_target) + ": the rules exist for 1.4 and 2.0 only");
}

double padula_visioli_order(PadulaVisioliTask task, double ms_target, double tau, const std::string& where) {
  padula_visioli_table(task, ms_target, where);  // refuses another target
  if (task == PadulaVisioliTask::setpoint && ms_target == 1.4) return tau < 0.1 ? 1.1 : 1.2;
  if (tau < 0.1) return 1.0;
  return tau < 0.4 ? 1.1 : 1.2;
}

SeriesFopidGains padula_visioli_gains(PadulaVisioliTask task, double ms_target, double K, double T, double L,
                                      const std::string& where) {
  if (!std::isfinite(K) || K == 0) throw InputError(where + ": K = " + format_double(K) + ": must be finite and nonzero");
  if (!std::isfinite(T) || T <= 0) throw InputError(where + ": T = " + format_double(T) + ": must be > 0");
  if (!std::isfinite(L) || L <= 0) {
    throw InputError(where + ": L = " + format_double(L) + ": must be > 0 (the rules are for a plant with dead time)");
  }
  const PadulaVisioliTable& table = padula_visioli_table(task, ms_target, where);
  const double tau = L / (L + T);
  const double nu = padula_visioli_order(task, ms_target, tau, where);
  return {rule(table.kp, tau) / K, T * rule(table.ti, L / T), std::pow(T, nu) * rule(table.td, L / T), nu,
          10 * std::pow(T, nu - 1)};
}

}  // namespace fopid
