#include "hpn/models/stack/stack_operator.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

namespace {

using P = StackPhysics;

double YawOf(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

// Of the yaws psi + k pi/2 (a cube looks the same every quarter turn), the nearest to `near`.
double NearestQuarterTurn(double psi, double near) {
  const double quarter = std::numbers::pi / 2;
  return psi + quarter * std::round((near - psi) / quarter);
}

}  // namespace

void StackHabit::Validate() const {
  constexpr const char* kFunction = "StackHabit";
  aims.Validate();
  internal::CheckPositive(kFunction, "gain", gain);
  internal::CheckPositive(kFunction, "speed", speed);
  internal::CheckNonNegative(kFunction, "posture_gain", posture_gain);
  style.Validate(kFunction);
}

std::vector<StackHabit> SampleStackHabits(int num_operators, std::mt19937_64& rng) {
  internal::CheckPositive("SampleStackHabits", "num_operators", num_operators);
  const int k = num_operators;
  const auto approach = Stratified(k, 0.06, 0.14, rng);
  const auto grasp_offset = Stratified(k, -0.006, 0.006, rng);
  const auto carry = Stratified(k, 0.12, 0.20, rng);
  const auto margin = Stratified(k, 0.001, 0.008, rng);
  const auto grasp_steps = Stratified(k, 4.0, 10.0, rng);
  const auto gain = Stratified(k, 2.5, 6.0, rng);
  const auto speed = Stratified(k, 0.18, 0.35, rng);
  const auto smoothing = Stratified(k, 0.0, 0.6, rng);
  const auto posture_gain = Stratified(k, 0.3, 2.0, rng);
  const auto pause_probability = Stratified(k, 0.0, 0.03, rng);
  const auto pause_length = Stratified(k, 3.0, 8.0, rng);
  const auto tremor = Stratified(k, 0.0, 0.05, rng);
  const auto tremor_frequency = Stratified(k, 3.0, 8.0, rng);
  const auto noise = Stratified(k, 0.005, 0.02, rng);
  std::vector<StackHabit> habits(k);
  for (int i = 0; i < k; ++i) {
    StackHabit& h = habits[i];
    h.aims.approach_height = approach[i];
    h.aims.grasp_offset = grasp_offset[i];
    h.aims.carry_height = carry[i];
    h.aims.place_margin = margin[i];
    h.aims.grasp_steps = static_cast<int>(grasp_steps[i]);
    h.gain = gain[i];
    h.speed = speed[i];
    h.posture_gain = posture_gain[i];
    h.style = {.smoothing = smoothing[i],
               .pause_probability = pause_probability[i],
               .pause_length = static_cast<int>(pause_length[i]),
               .tremor_amplitude = tremor[i],
               .tremor_frequency = tremor_frequency[i],
               .action_noise = noise[i]};
    for (int j = 0; j < P::kJoints; ++j) h.posture[j] = kStackHomePosture[j] + Uniform(rng, -0.4, 0.4);
  }
  return habits;
}

Eigen::VectorXd TrackingVelocity(const StackPhysics& sim, const Eigen::VectorXd& z, const Eigen::Vector3d& target,
                                 const StackHabit& habit) {
  Eigen::Vector3d v = habit.gain * (target - sim.GripPosition());
  if (v.norm() > habit.speed) v *= habit.speed / v.norm();

  // Pointing down (site z to world -z), the fingers square to cube A.
  const Eigen::Matrix3d r = sim.GripRotation();
  const Eigen::Vector4d qa = z.segment<4>(P::kCubeA + 3);
  const Eigen::Matrix3d ra = Eigen::Quaterniond(qa[0], qa[1], qa[2], qa[3]).normalized().toRotationMatrix();
  const double yaw = NearestQuarterTurn(YawOf(ra), YawOf(r));
  const Eigen::Matrix3d wanted =
      Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * Eigen::Vector3d(1, -1, -1).asDiagonal();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (int c = 0; c < 3; ++c) w += 0.5 * r.col(c).cross(wanted.col(c));
  w *= 3.0;
  if (w.norm() > 1.5) w *= 1.5 / w.norm();

  const Eigen::Matrix<double, 6, P::kJoints> j = sim.GripJacobian();
  Eigen::Matrix<double, 6, 1> twist;
  twist << v, w;
  const Eigen::Matrix<double, 6, 6> jjt = j * j.transpose() + 0.02 * 0.02 * Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Matrix<double, P::kJoints, 1> qdot = j.transpose() * jjt.ldlt().solve(twist);
  const Eigen::Matrix<double, P::kJoints, P::kJoints> null =
      Eigen::Matrix<double, P::kJoints, P::kJoints>::Identity() - j.transpose() * jjt.ldlt().solve(j);
  Eigen::Matrix<double, P::kJoints, 1> pull;
  for (int i = 0; i < P::kJoints; ++i) pull[i] = habit.posture[i] - z[P::kJointPosition + i];
  qdot += habit.posture_gain * (null * pull);
  return qdot;
}

StackOperator::StackOperator(const StackHabit& habit)
    : habit_(habit), machine_(habit.aims), style_(habit.style, P::kJoints) {
  habit_.Validate();
}

Eigen::VectorXd StackOperator::Act(const StackPhysics& sim, const Eigen::VectorXd& z, double time,
                                   std::mt19937_64& rng) {
  const StackSubgoal goal = machine_.Update(z, sim.GripPosition());
  const Eigen::VectorXd joints = style_.Apply(TrackingVelocity(sim, z, goal.target, habit_), time, rng);
  Eigen::VectorXd action(P::kActionDim);
  for (int i = 0; i < P::kJoints; ++i) action[i] = std::clamp(joints[i], -sim.velocity_limit()[i], sim.velocity_limit()[i]);
  action[P::kJoints] = goal.gripper_open ? 1.0 : 0.0;
  return action;
}

}  // namespace hpn::models
