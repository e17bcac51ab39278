#pragma once
// Which outputs stand for which part of the paper (internal).
//
// The paper's figures (checked against its text): Fig. 6 is the OptiY optimiser's record, with
// (a) Kp, Kd, Ki, (b) the two orders and (c) the objective functions against the optimisation
// steps; Figs. 7–16 are, in pairs, the path and the posture errors of the circle (7, 8), the
// S-shape (9, 10), the lemniscate (11, 12), the line (13, 14) and the line with the disturbance
// (15, 16). Its text also calls the objective's figure "Figure 8", which is the circle's errors:
// the objective is drawn in Fig. 6c.
#include <optional>

#include "fopid/model/scenario.hpp"

namespace fopid {

// One of the paper's five scenarios as compiled into the library, changed at most in the two
// settings that leave its path, start and robot as the paper's: the torque limit (--tau-max)
// and the RK4 sub-steps (--substeps). A scenario with the same id but other numbers is not.
bool is_paper_scenario(const Scenario& scenario);

struct PaperFigureNumbers {
  int path = 0;
  int errors = 0;
};
// The numbers of the paper's figures of `scenario`; none unless is_paper_scenario.
std::optional<PaperFigureNumbers> paper_figures_of(const Scenario& scenario);

// Figure references of the convergence figures.
inline constexpr const char* kPaperCostFigure = "Fig. 6c";
inline constexpr const char* kPaperParametersFigure = "Fig. 6a, b";

}  // namespace fopid
