// hpn/studies/outcomes.h: the outcome of each readout (strong / partial / weak /
// opposite), defined once: a study's notebook and the ladder read the same rule.
//
//   strong    the effect the paper expects, clearly
//   partial   the expected direction, but small or not on every part of the readout
//   weak      inconclusive: no clear effect either way
//   opposite  a clear effect against the expected direction
//
// Each rule takes the study's report (its mean figures at the top level) and returns the
// level with one sentence saying why, with the thresholds in it.
#ifndef HPN_STUDIES_OUTCOMES_H_
#define HPN_STUDIES_OUTCOMES_H_

#include <string>

#include <nlohmann/json.hpp>

namespace hpn::studies {

struct Outcome {
  std::string level;   // strong, partial, weak or opposite
  std::string reason;  // one sentence, with the figures and thresholds
};

// cross_task, habits: does an operator's habit carry to a task it never saw? strong: the
// held-out win rate >= 0.6 with a habit MSE ratio <= 1.5; partial: win rate > 0.55;
// weak: within 0.45-0.55 (the paper's ~0.57 with a ratio near 1 is "weak"); opposite: < 0.45.
Outcome CrossTaskHabitOutcome(const nlohmann::json& report);
// cross_task, physics: does f carry to a task it never saw, as the SCM's shared f says?
// strong: MSE ratio <= 1.5 and gt_feasible_held_out >= 0.9; partial: one of the two;
// weak: neither.
Outcome CrossTaskPhysicsOutcome(const nlohmann::json& report);

// matched_state: does matching on (z, u) remove the operator (state-conditional purity)?
// strong: S / H <= 1.1 and the 1-NN accuracy within 0.05 of the own operator's share;
// partial: one of the two; weak: neither, operator information survives matching (the
// paper's S >~ H).
Outcome MatchedStateOutcome(const nlohmann::json& report);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_OUTCOMES_H_
