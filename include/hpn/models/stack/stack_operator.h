// hpn/models/stack/stack_operator.h: scripted operators of the stack world, a = g(h, z, u).
//
// An operator runs the phase machine of hpn/models/stack/stack_task.h with aims of its own
// (approach and carry heights, grasp offset, place margin, how long it waits for the
// gripper) and tracks each sub-goal with the grip site, keeping the gripper pointing down
// and square to cube A, and pulling, in the null space of that 6-D task, towards a
// posture of its own:
//
//   v      = gain (target - grip), its norm capped at `speed` (m/s)
//   w      = 3 (rotation error), capped at 1.5 rad/s
//   a0     = J^T (J J^T + 0.02^2 I)^-1 [v; w] + posture_gain (I - J^+ J)(posture - q)
//   a      = the operator's style of a0 (hpn/models/habits/operator_style.h: smoothing,
//            pauses, tremor, noise), clamped to the joint velocity limits; the gripper
//            command is 1 (open) or 0
//
// What differs between operators (the habit h) is StackHabit. Habits reach z' only
// through a and the cubes only through the same physics.
#ifndef HPN_MODELS_STACK_OPERATOR_H_
#define HPN_MODELS_STACK_OPERATOR_H_

#include <random>
#include <vector>

#include <Eigen/Core>

#include "hpn/models/habits/operator_style.h"
#include "hpn/models/stack/stack_physics.h"
#include "hpn/models/stack/stack_task.h"

namespace hpn::models {

// The arm's resting posture at the start of an episode (rad), gripper open above the
// table; operators' preferred postures are drawn around it.
inline constexpr StackPhysics::Joints kStackHomePosture = {0.0, -0.6, 0.0, -2.4, 0.0, 1.8, 0.785};

struct StackHabit {
  StackAims aims;
  double gain = 4.0;                // 1/s: grip-site error to velocity
  double speed = 0.25;              // m/s, largest grip-site speed
  StackPhysics::Joints posture = kStackHomePosture;  // rad
  double posture_gain = 1.0;        // 1/s, null-space pull towards `posture`
  OperatorStyle style{.tremor_frequency = 5.0};  // of the joint velocities (rad/s)

  void Validate() const;
};

// K distinct habits, each attribute's K values spread over its range (hpn::Stratified).
std::vector<StackHabit> SampleStackHabits(int num_operators, std::mt19937_64& rng);

// The joint velocities (7) that move the grip site towards `target` with the gripper
// pointing down and square to cube A, under the gains of `habit` (no smoothing, pauses,
// tremor or noise): the deterministic core of an operator's action.
Eigen::VectorXd TrackingVelocity(const StackPhysics& sim, const Eigen::VectorXd& z, const Eigen::Vector3d& target,
                                 const StackHabit& habit);

// The policy with its memory (phase, previous action, pause counter).
class StackOperator {
 public:
  explicit StackOperator(const StackHabit& habit);

  // The action (8) at the simulation's current state z, `time` seconds into the episode.
  // Advances the phase first; phase() and subgoal() then describe this step.
  Eigen::VectorXd Act(const StackPhysics& sim, const Eigen::VectorXd& z, double time, std::mt19937_64& rng);

  StackPhase phase() const { return machine_.phase(); }

 private:
  StackHabit habit_;
  StackPhaseMachine machine_;
  ActionPipeline style_;
};

}  // namespace hpn::models

#endif  // HPN_MODELS_STACK_OPERATOR_H_
