// hpn/models/stack/stack_task.h: the stack world's tasks, sub-goals and success test.
//
// A task is a layout: nominal (x, y) places of cube A and cube B on the table; each
// episode jitters them and draws each cube's yaw. The goal is always the same: A resting
// on B. The work runs through eight phases,
//
//   approach  above A          descend  down to A        grasp  close the gripper
//   lift      A up             carry    above B          place  A down onto B
//   release   open the gripper retreat  up and away
//
// and each phase has a sub-goal: a target for the grip site (between the fingertips)
// and whether the gripper is open, computed from the state (so it follows the cubes).
// StackPhaseMachine advances the phases on conditions of the state alone; an operator
// runs one with its own aims (habits), the closed-loop commander one with the canonical
// aims. The recorded command u is the canonical sub-goal of the current phase.
#ifndef HPN_MODELS_STACK_TASK_H_
#define HPN_MODELS_STACK_TASK_H_

#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hpn/internal/enum_names.h"

namespace hpn::models {

struct StackTask {
  std::string name;
  Eigen::Vector2d cube_a{0.5, 0.12};  // nominal (x, y) of cube A, m
  Eigen::Vector2d cube_b{0.5, -0.12};
};

// Per-episode initial placement drawn around a task's nominal places.
struct StackPlacement {
  Eigen::Vector2d cube_a, cube_b;  // m
  double yaw_a = 0.0, yaw_b = 0.0;  // rad
};

// `num_tasks` layouts in the arm's workspace (x in [0.4, 0.62] m, |y| <= 0.22 m), the two
// cubes at least 0.14 m apart.
std::vector<StackTask> SampleStackTasks(int num_tasks, std::mt19937_64& rng);
// Jitter (uniform within +-`jitter` m per axis) and yaws (uniform within +-pi/4).
StackPlacement SamplePlacement(const StackTask& task, double jitter, std::mt19937_64& rng);

enum class StackPhase { kApproach, kDescend, kGrasp, kLift, kCarry, kPlace, kRelease, kRetreat };
inline constexpr int kNumStackPhases = 8;

HPN_ENUM_NAMES(StackPhase, ParseStackPhase, "stack phase", {StackPhase::kApproach, "approach"},
               {StackPhase::kDescend, "descend"}, {StackPhase::kGrasp, "grasp"}, {StackPhase::kLift, "lift"},
               {StackPhase::kCarry, "carry"}, {StackPhase::kPlace, "place"}, {StackPhase::kRelease, "release"},
               {StackPhase::kRetreat, "retreat"})

// Where a phase aims, relative to the cubes (m). Operators differ in these (habits).
struct StackAims {
  double approach_height = 0.10;  // grip site above A (and above B on retreat)
  double grasp_offset = 0.0;      // grip site relative to A's centre at the grasp
  double carry_height = 0.16;     // grip site above the table while carrying
  double place_margin = 0.004;    // gap left between A and B at the release
  int grasp_steps = 6;            // steps the closed gripper is given before lifting
  int release_steps = 5;          // steps the open gripper is given before retreating
  int phase_timeout = 60;         // steps after which a phase gives up and moves on
  // When a phase counts as reached: the grip site's horizontal / vertical distance to
  // its target (m). Approach and carry ask less than descend and place, where the grasp
  // and the stack are made.
  double approach_tolerance_xy = 0.01, approach_tolerance_z = 0.02;
  double descend_tolerance_xy = 0.008, descend_tolerance_z = 0.006;
  double lift_tolerance_z = 0.015;
  double carry_tolerance_xy = 0.008, carry_tolerance_z = 0.02;
  double place_tolerance_xy = 0.008, place_tolerance_z = 0.004;

  void Validate() const;
};

struct StackSubgoal {
  StackPhase phase = StackPhase::kApproach;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // grip site, m
  bool gripper_open = true;
};

// The sub-goal of `phase` at state z (grip site at `grip`, m) under `aims`.
StackSubgoal SubgoalOf(StackPhase phase, const Eigen::VectorXd& z, const Eigen::Vector3d& grip,
                       const StackAims& aims);

// The command u (4 values): the sub-goal's target and 1 / 0 for open / closed.
Eigen::Vector4d CommandOf(const StackSubgoal& subgoal);

class StackPhaseMachine {
 public:
  explicit StackPhaseMachine(const StackAims& aims = {}) : aims_(aims) {}

  // Advances the phase on the conditions of state z (grip position `grip`, m), and
  // returns the sub-goal to pursue now.
  StackSubgoal Update(const Eigen::VectorXd& z, const Eigen::Vector3d& grip);

  StackPhase phase() const { return phase_; }
  const StackAims& aims() const { return aims_; }

 private:
  bool Done(const Eigen::VectorXd& z, const Eigen::Vector3d& grip) const;

  StackAims aims_;
  StackPhase phase_ = StackPhase::kApproach;
  int steps_in_phase_ = 0;
};

// The success test on one state: A's centre within `horizontal` m of B's axis, its
// height above B's centre within `vertical` m of one cube size, each cube's face axis
// nearest the vertical within `tilt` rad of it (a cube rests on any face), and the
// gripper open wider than `min_opening` (so A rests, it is not held).
struct StackSuccessTest {
  double horizontal = 0.015;
  double vertical = 0.006;
  double tilt = 0.25;
  double min_opening = 0.05;
  double max_motion = 0.002;  // m, largest move of A between consecutive held states
  int hold_steps = 5;         // the test must pass on the last hold_steps states

  void Validate() const;
  bool IsStacked(const Eigen::VectorXd& z) const;
  // Success of an episode: the last hold_steps next states stacked, A still between them.
  bool Succeeded(const Eigen::MatrixXd& next_states) const;
};

}  // namespace hpn::models

#endif  // HPN_MODELS_STACK_TASK_H_
