#pragma once
// Padula and Visioli's tuning rules for the series FOPID on a FOPDT plant (F. Padula, A. Visioli,
// "Tuning rules for optimal PID and fractional-order PID controllers", J. Process Control
// 21 (2011) 69–81), as transcribed in the public implementation pv_controller.m
// (github.com/mariuszmatusiak/pvfopid); not checked against the paper's own text.
//
// Plant G(s) = K e^{−Ls}/(T s + 1), normalised dead time τ = L/(L + T). Controller (the
// fopid_series form of siso_controller.hpp)
//   C(s) = Kp (Ti s + 1)/(Ti s) · (Td s^ν + 1)/((Td/N) s^ν + 1)
// with, for (a, b, c) per gain from the table of the task and the Ms target,
//   Kp = (a τ^b + c)/K,   Ti = T (a (L/T)^b + c),   Td = T^ν (a (L/T)^b + c),   N = 10 T^(ν−1)
// (Kp in τ, Ti and Td in L/T: the only reading with which the fitted controllers reach their Ms
// targets). ν: set point at Ms 1.4: 1.1 if τ < 0.1, else 1.2; the other three tables: 1.0 if
// τ < 0.1, 1.1 if τ < 0.4, else 1.2 (strict inequalities). The rules minimise the IAE of a unit
// step of the set point (setpoint) or of a load at the plant input (load) subject to a maximum
// sensitivity of 1.4 or 2.0; they were fitted for about 0.05 <= τ <= 0.8.
#include <string>

namespace fopid {

enum class PadulaVisioliTask { setpoint, load };

struct PadulaVisioliCoefficients {  // (a, b, c) of one gain's rule
  double a, b, c;
};

struct PadulaVisioliTable {  // one task at one Ms target
  PadulaVisioliCoefficients kp, ti, td;
};

struct SeriesFopidGains {  // Kp, Ti, Td, nu, N of fopid_series
  double Kp, Ti, Td, nu, N;
};

// The coefficient table of a task at Ms target 1.4 or 2.0 (exactly; anything else is refused:
// InputError "<where>: ms_target = 1.7: the rules exist for 1.4 and 2.0 only").
const PadulaVisioliTable& padula_visioli_table(PadulaVisioliTask task, double ms_target, const std::string& where);

// ν of the rule at normalised dead time tau (the thresholds above).
double padula_visioli_order(PadulaVisioliTask task, double ms_target, double tau, const std::string& where);

// The rule's controller for K e^{−Ls}/(T s + 1). Refused in one line naming the value: K = 0 or
// not finite, T <= 0, L <= 0 (the rules have no meaning without dead time), ms_target not 1.4/2.0.
// τ is computed as L/(L + T); a caller with an exact τ in mind (τ = 0.1 sits on a threshold)
// must make sure L/(L + T) rounds to it.
SeriesFopidGains padula_visioli_gains(PadulaVisioliTask task, double ms_target, double K, double T, double L,
                                      const std::string& where);

}  // namespace fopid
