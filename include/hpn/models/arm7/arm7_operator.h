// hpn/models/arm7/arm7_operator.h: operator habits of the arm7 world, a = g(h, z, u).
//
// An operator drives the arm towards the current waypoint in task space and, in the
// null space of the task map, towards a posture of their own. What differs between
// operators (the habit h) is listed in OperatorHabit. At each step:
//
//   aim   = goal + overshoot (goal - segment_start)   for the first 60% of a segment
//         = goal                                      afterwards (correct back)
//   a0    = J^+ gain (aim - J z) + posture_gain (I - J^+ J)(posture - z)
//   a0   *= min(1, speed_fraction * vmax / max|a0|)    speed preference
//   a0   += bias
//
// and the operator's style (hpn/models/habits/operator_style.h) makes a of a0: smoothing,
// pauses, tremor and noise.
//
// The operator knows the true waypoint; the recorded command u may be lossier
// (arm7_world.h). Habits reach z' only through a.
#ifndef HPN_MODELS_ARM7_OPERATOR_H_
#define HPN_MODELS_ARM7_OPERATOR_H_

#include <random>

#include <Eigen/Core>

#include "hpn/models/arm7/arm7_dynamics.h"
#include "hpn/models/habits/operator_style.h"

namespace hpn::models {

struct OperatorHabit {
  double gain = 3.0;                 // 1/s: task-space error to velocity
  double speed_fraction = 0.6;       // largest |a_i| as a fraction of vmax_i
  Arm7Dynamics::Joints bias{};       // rad/s added to every action
  Arm7Dynamics::Joints posture{};    // preferred joint posture (rad)
  double posture_gain = 1.0;         // 1/s, null-space pull towards `posture`
  double overshoot = 0.1;            // fraction of the segment aimed past the waypoint
  OperatorStyle style;               // smoothing, pauses, tremor (rad/s), noise (rad/s)

  void Validate() const;
};

// How far apart the K operators' habits are drawn. spread is the fraction of each
// attribute's range (gain 1.5-5 1/s, ..., and the bias's and posture's scales) that the K
// values share, about the range's middle: 1 spans it all, 0 gives every operator the
// middle value. action_noise_scale multiplies every operator's action noise: variability
// within an operator, beside the differences between them.
struct HabitVariety {
  double spread = 1.0;
  double action_noise_scale = 1.0;
  void Validate() const;  // spread in [0, 1], action_noise_scale >= 0
};

// K habits: each attribute's K values are spread over its (shrunk) range, one per
// stratum in a seeded random order, so no two operators are alike by chance.
std::vector<OperatorHabit> SampleOperatorHabits(int num_operators,
                                                const Arm7Dynamics::Parameters& physics,
                                                const HabitVariety& variety, std::mt19937_64& rng);

// The policy with its memory (previous action, pause counter).
class Arm7Operator {
 public:
  Arm7Operator(const OperatorHabit& habit, const Arm7Dynamics::Parameters& physics);

  // state: 7 joints; goal and segment_start: task-space points; progress in [0, 1]
  // through the current segment; time in seconds since the episode began.
  Eigen::VectorXd Act(const Eigen::VectorXd& state, const Eigen::VectorXd& goal,
                      const Eigen::VectorXd& segment_start, double progress, double time,
                      std::mt19937_64& rng);

 private:
  OperatorHabit habit_;
  Arm7Dynamics::Parameters physics_;
  Eigen::MatrixXd task_map_;          // J
  Eigen::MatrixXd task_map_pinv_;     // J^+
  Eigen::MatrixXd null_projector_;    // I - J^+ J
  ActionPipeline style_;
};

}  // namespace hpn::models

#endif  // HPN_MODELS_ARM7_OPERATOR_H_
