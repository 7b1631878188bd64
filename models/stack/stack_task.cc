#include "hpn/models/stack/stack_task.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <utility>

#include <Eigen/Geometry>

#include "hpn/internal/check.h"
#include "hpn/models/stack/stack_physics.h"
#include "hpn/rng.h"

namespace hpn::models {

namespace {

using P = StackPhysics;
constexpr double kCubeSize = 2 * P::kCubeHalfSize;

Eigen::Vector3d CubePosition(const Eigen::VectorXd& z, int cube) {
  return z.segment<3>(cube == 0 ? P::kCubeA : P::kCubeB);
}

Eigen::Matrix3d CubeRotation(const Eigen::VectorXd& z, int cube) {
  const int o = (cube == 0 ? P::kCubeA : P::kCubeB) + 3;
  return Eigen::Quaterniond(z[o], z[o + 1], z[o + 2], z[o + 3]).normalized().toRotationMatrix();
}

// |cos| of the angle between the world's vertical and the cube's face axis nearest it: a
// cube rests on any of its faces.
double Uprightness(const Eigen::Matrix3d& rotation) { return rotation.row(2).cwiseAbs().maxCoeff(); }

}  // namespace

std::vector<StackTask> SampleStackTasks(int num_tasks, std::mt19937_64& rng) {
  internal::CheckPositive("SampleStackTasks", "num_tasks", num_tasks);
  std::vector<StackTask> tasks;
  for (int i = 0; i < num_tasks; ++i) {
    StackTask t;
    t.name = "task" + std::to_string(i);
    do {
      t.cube_a = {Uniform(rng, 0.40, 0.62), Uniform(rng, -0.22, 0.22)};
      t.cube_b = {Uniform(rng, 0.40, 0.62), Uniform(rng, -0.22, 0.22)};
    } while ((t.cube_a - t.cube_b).norm() < 0.14);
    tasks.push_back(t);
  }
  return tasks;
}

StackPlacement SamplePlacement(const StackTask& task, double jitter, std::mt19937_64& rng) {
  StackPlacement p;
  p.cube_a = task.cube_a + Eigen::Vector2d(Uniform(rng, -jitter, jitter), Uniform(rng, -jitter, jitter));
  p.cube_b = task.cube_b + Eigen::Vector2d(Uniform(rng, -jitter, jitter), Uniform(rng, -jitter, jitter));
  p.yaw_a = Uniform(rng, -std::numbers::pi / 4, std::numbers::pi / 4);
  p.yaw_b = Uniform(rng, -std::numbers::pi / 4, std::numbers::pi / 4);
  return p;
}

void StackAims::Validate() const {
  constexpr const char* kFunction = "StackAims";
  internal::CheckInRange(kFunction, "approach_height", approach_height, 0.03, 0.3);
  internal::CheckInRange(kFunction, "grasp_offset", grasp_offset, -0.012, 0.012);
  internal::CheckInRange(kFunction, "carry_height", carry_height, 0.1, 0.4);
  internal::CheckInRange(kFunction, "place_margin", place_margin, 0.0, 0.03);
  internal::CheckPositive(kFunction, "grasp_steps", grasp_steps);
  internal::CheckPositive(kFunction, "release_steps", release_steps);
  internal::CheckPositive(kFunction, "phase_timeout", phase_timeout);
  for (const auto& [name, value] : std::initializer_list<std::pair<const char*, double>>{
           {"approach_tolerance_xy", approach_tolerance_xy}, {"approach_tolerance_z", approach_tolerance_z},
           {"descend_tolerance_xy", descend_tolerance_xy}, {"descend_tolerance_z", descend_tolerance_z},
           {"lift_tolerance_z", lift_tolerance_z}, {"carry_tolerance_xy", carry_tolerance_xy},
           {"carry_tolerance_z", carry_tolerance_z}, {"place_tolerance_xy", place_tolerance_xy},
           {"place_tolerance_z", place_tolerance_z}}) {
    internal::CheckPositive(kFunction, name, value);
  }
}

StackSubgoal SubgoalOf(StackPhase phase, const Eigen::VectorXd& z, const Eigen::Vector3d& grip,
                       const StackAims& aims) {
  const Eigen::Vector3d a = CubePosition(z, 0), b = CubePosition(z, 1);
  // Where the grip site must go for A to sit `gap` above B: A moves with the hand.
  const Eigen::Vector3d on_b = grip + (b + Eigen::Vector3d(0, 0, kCubeSize + aims.place_margin) - a);
  StackSubgoal s;
  s.phase = phase;
  switch (phase) {
    case StackPhase::kApproach: s.target = a + Eigen::Vector3d(0, 0, aims.approach_height); break;
    case StackPhase::kDescend: s.target = a + Eigen::Vector3d(0, 0, aims.grasp_offset); break;
    case StackPhase::kGrasp:
      s.target = a + Eigen::Vector3d(0, 0, aims.grasp_offset);
      s.gripper_open = false;
      break;
    case StackPhase::kLift:
      s.target = {a.x(), a.y(), aims.carry_height};
      s.gripper_open = false;
      break;
    case StackPhase::kCarry:
      s.target = {on_b.x(), on_b.y(), aims.carry_height};
      s.gripper_open = false;
      break;
    case StackPhase::kPlace:
      s.target = on_b;
      s.gripper_open = false;
      break;
    case StackPhase::kRelease: s.target = grip; break;
    case StackPhase::kRetreat:
      s.target = {grip.x(), grip.y(), b.z() + kCubeSize + aims.approach_height};
      break;
  }
  return s;
}

Eigen::Vector4d CommandOf(const StackSubgoal& subgoal) {
  return {subgoal.target.x(), subgoal.target.y(), subgoal.target.z(), subgoal.gripper_open ? 1.0 : 0.0};
}

bool StackPhaseMachine::Done(const Eigen::VectorXd& z, const Eigen::Vector3d& grip) const {
  const StackSubgoal s = SubgoalOf(phase_, z, grip, aims_);
  const Eigen::Vector3d error = s.target - grip;
  const double horizontal = error.head<2>().norm(), vertical = std::abs(error.z());
  const StackAims& a = aims_;
  switch (phase_) {
    case StackPhase::kApproach: return horizontal < a.approach_tolerance_xy && vertical < a.approach_tolerance_z;
    case StackPhase::kDescend: return horizontal < a.descend_tolerance_xy && vertical < a.descend_tolerance_z;
    case StackPhase::kGrasp: return steps_in_phase_ >= a.grasp_steps;
    case StackPhase::kLift: return vertical < a.lift_tolerance_z;
    case StackPhase::kCarry: return horizontal < a.carry_tolerance_xy && vertical < a.carry_tolerance_z;
    case StackPhase::kPlace: return horizontal < a.place_tolerance_xy && vertical < a.place_tolerance_z;
    case StackPhase::kRelease: return steps_in_phase_ >= aims_.release_steps;
    case StackPhase::kRetreat: return false;
  }
  return false;
}

StackSubgoal StackPhaseMachine::Update(const Eigen::VectorXd& z, const Eigen::Vector3d& grip) {
  if (phase_ != StackPhase::kRetreat && (Done(z, grip) || steps_in_phase_ >= aims_.phase_timeout)) {
    phase_ = static_cast<StackPhase>(static_cast<int>(phase_) + 1);
    steps_in_phase_ = 0;
  }
  ++steps_in_phase_;
  return SubgoalOf(phase_, z, grip, aims_);
}

void StackSuccessTest::Validate() const {
  constexpr const char* kFunction = "StackSuccessTest";
  internal::CheckPositive(kFunction, "horizontal", horizontal);
  internal::CheckPositive(kFunction, "vertical", vertical);
  internal::CheckInRange(kFunction, "tilt", tilt, 0.0, std::numbers::pi / 4);
  internal::CheckNonNegative(kFunction, "min_opening", min_opening);
  internal::CheckPositive(kFunction, "max_motion", max_motion);
  internal::CheckPositive(kFunction, "hold_steps", hold_steps);
}

bool StackSuccessTest::IsStacked(const Eigen::VectorXd& z) const {
  const Eigen::Vector3d a = CubePosition(z, 0), b = CubePosition(z, 1);
  const double cos_tilt = std::cos(tilt);
  return (a - b).head<2>().norm() <= horizontal && std::abs(a.z() - b.z() - kCubeSize) <= vertical &&
         Uprightness(CubeRotation(z, 0)) >= cos_tilt && Uprightness(CubeRotation(z, 1)) >= cos_tilt &&
         z[P::kOpening] >= min_opening;
}

bool StackSuccessTest::Succeeded(const Eigen::MatrixXd& next_states) const {
  const int64_t t = next_states.cols();
  if (t < hold_steps) return false;
  for (int64_t c = t - hold_steps; c < t; ++c) {
    if (!IsStacked(next_states.col(c))) return false;
    if (c > t - hold_steps &&
        (next_states.col(c).segment<3>(P::kCubeA) - next_states.col(c - 1).segment<3>(P::kCubeA)).norm() > max_motion) {
      return false;
    }
  }
  return true;
}

}  // namespace hpn::models
