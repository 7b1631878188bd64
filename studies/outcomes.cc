#include "hpn/studies/outcomes.h"

#include <iomanip>
#include <sstream>

namespace hpn::studies {

namespace {

std::string Figure(double v) {
  std::ostringstream out;
  out << std::setprecision(3) << v;
  return out.str();
}

}  // namespace

Outcome CrossTaskHabitOutcome(const nlohmann::json& report) {
  const double win = report.at("win_rate_held_out").get<double>();
  const double ratio = report.at("habit_mse_ratio").get<double>();
  const std::string figures = "the correct operator's habit, trained without the task, wins " + Figure(win) +
                              " of the pairwise comparisons on it (in-task " +
                              Figure(report.at("win_rate_in_task").get<double>()) + "), at an action MSE ratio of " +
                              Figure(ratio) + "x";
  if (win >= 0.6 && ratio <= 1.5) return {"strong", figures + ": the habit carries to an unseen task (win >= 0.6, ratio <= 1.5)."};
  if (win > 0.55) return {"partial", figures + ": some operator identity carries to an unseen task (win > 0.55)."};
  if (win >= 0.45) return {"weak", figures + ": inconclusive across tasks (win within 0.45-0.55), as the paper finds (~0.57, ratio ~1)."};
  return {"opposite", figures + ": a wrong operator's habit ranks the held-out task's pasts better (win < 0.45)."};
}

Outcome CrossTaskPhysicsOutcome(const nlohmann::json& report) {
  const double ratio = report.at("physics_mse_ratio").get<double>();
  const double feasible = report.at("gt_feasible_held_out").get<double>();
  const bool close = ratio <= 1.5, calibrated = feasible >= 0.9;
  const std::string figures = "f trained without the task has " + Figure(ratio) + "x the MSE of f trained with it, and " +
                              Figure(feasible) + " of the task's true transitions fall inside its 99% feasible set (with it: " +
                              Figure(report.at("gt_feasible_in_task").get<double>()) + ")";
  if (close && calibrated) return {"strong", figures + ": the learned physics carries across tasks (ratio <= 1.5, gt_feasible >= 0.9)."};
  if (close || calibrated) {
    return {"partial", figures + ": the learned physics carries only in part (one of ratio <= 1.5, gt_feasible >= 0.9)."};
  }
  return {"weak", figures + ": a learned f knows only the states it saw; scoring an unseen task with it misleads "
                            "(the calibration guard warns)."};
}

Outcome MatchedStateOutcome(const nlohmann::json& report) {
  const double ratio = report.at("s_over_h").get<double>();
  const double accuracy = report.at("accuracy").get<double>(), share = report.at("neighbour_share").get<double>();
  const bool mixed = ratio <= 1.1, blind = accuracy <= share + 0.05;
  const std::string figures = "at matched states S / H is " + Figure(ratio) + " and the action names the operator " +
                              Figure(accuracy) + " of the time against the own operator's share " + Figure(share);
  if (mixed && blind) return {"strong", figures + ": matching removes the operator (S / H <= 1.1, accuracy within 0.05)."};
  if (mixed || blind) return {"partial", figures + ": matching removes part of the operator information."};
  return {"weak", figures + ": operator information survives matching (S >~ H), as the paper finds."};
}

}  // namespace hpn::studies
