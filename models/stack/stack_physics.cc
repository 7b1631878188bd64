#include "hpn/models/stack/stack_physics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "hpn/internal/check.h"
#include "hpn/rng.h"
#include "mujoco_support.h"

namespace hpn::models {

namespace {

constexpr const char* kClass = "StackPhysics";
constexpr const char* kJointNames[StackPhysics::kJoints] = {"joint1", "joint2", "joint3", "joint4",
                                                            "joint5", "joint6", "joint7"};
constexpr const char* kFingerNames[2] = {"finger_left", "finger_right"};
constexpr const char* kCubeNames[2] = {"cube_a", "cube_b"};

int WarningCount(const mjData* d) {
  int total = 0;
  for (int i = 0; i < mjNWARNING; ++i) total += d->warning[i].number;
  return total;
}

int FindId(const mjModel* m, mjtObj type, const char* name, const char* what) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) {
    internal::ThrowInvalidArgument(kClass, "mjcf", std::string("has no ") + what + " named '" + name +
                                                       "', which the stack world needs (see models/stack/stack.xml).");
  }
  return id;
}

}  // namespace

void StackPhysics::Parameters::Validate() const {
  internal::CheckPositive("StackPhysics::Parameters", "dt", dt);
  // Beyond a few N m the noise is no longer a disturbance: it throws the arm about.
  internal::CheckInRange("StackPhysics::Parameters", "torque_noise", torque_noise, 0.0, 5.0);
}

void StackPhysics::DataDeleter::operator()(mjData* d) const { mj_deleteData(d); }

StackPhysics::StackPhysics(const Parameters& parameters, std::string_view mjcf) : p_(parameters) {
  mujoco_support::RouteMujocoWarningsToStderr();
  p_.Validate();
  model_ = mujoco_support::CompileMjcf(mjcf.empty() ? EmbeddedStackMjcf() : mjcf, kClass);
  data_.reset(mj_makeData(model_.get()));
  ReadLayout();
  mj_forward(model_.get(), data_.get());
}

StackPhysics::StackPhysics(const StackPhysics& other)
    : p_(other.p_),
      model_(other.model_),
      data_(mj_copyData(nullptr, other.model_.get(), other.data_.get())),
      substeps_(other.substeps_),
      joint_qpos_(other.joint_qpos_),
      joint_dof_(other.joint_dof_),
      grip_site_(other.grip_site_),
      lower_(other.lower_),
      upper_(other.upper_),
      velocity_limit_(other.velocity_limit_) {
  std::copy(std::begin(other.finger_qpos_), std::end(other.finger_qpos_), finger_qpos_);
  std::copy(std::begin(other.finger_dof_), std::end(other.finger_dof_), finger_dof_);
  std::copy(std::begin(other.cube_qpos_), std::end(other.cube_qpos_), cube_qpos_);
  std::copy(std::begin(other.cube_dof_), std::end(other.cube_dof_), cube_dof_);
}

StackPhysics::~StackPhysics() = default;

double StackPhysics::timestep() const { return model_->opt.timestep; }

void StackPhysics::ReadLayout() {
  const mjModel* m = model_.get();
  const double steps = p_.dt / m->opt.timestep;
  substeps_ = static_cast<int>(std::lround(steps));
  if (substeps_ < 1 || std::abs(steps - substeps_) > 1e-6 * steps) {
    internal::ThrowInvalidArgument(kClass, "dt", "is " + internal::FormatValue(p_.dt) +
                                                     " s, but must be a whole number of the MJCF's timesteps (" +
                                                     internal::FormatValue(m->opt.timestep) + " s).");
  }
  if (m->nu != kJoints + 2) {
    internal::ThrowInvalidArgument(kClass, "mjcf", "has " + std::to_string(m->nu) +
                                                       " actuators, but the stack world needs 9 (joint1..7, finger_left, finger_right).");
  }
  for (int i = 0; i < kJoints; ++i) {
    const int j = FindId(m, mjOBJ_JOINT, kJointNames[i], "joint");
    const int u = FindId(m, mjOBJ_ACTUATOR, kJointNames[i], "actuator");
    if (m->actuator_trnid[2 * u] != j) {
      internal::ThrowInvalidArgument(kClass, "mjcf", std::string("actuator '") + kJointNames[i] +
                                                         "' does not drive the joint of its name.");
    }
    joint_qpos_[i] = m->jnt_qposadr[j];
    joint_dof_[i] = m->jnt_dofadr[j];
    lower_[i] = m->jnt_range[2 * j];
    upper_[i] = m->jnt_range[2 * j + 1];
    velocity_limit_[i] = m->actuator_ctrlrange[2 * u + 1];
  }
  for (int f = 0; f < 2; ++f) {
    const int j = FindId(m, mjOBJ_JOINT, kFingerNames[f], "joint");
    FindId(m, mjOBJ_ACTUATOR, kFingerNames[f], "actuator");
    finger_qpos_[f] = m->jnt_qposadr[j];
    finger_dof_[f] = m->jnt_dofadr[j];
    const int c = FindId(m, mjOBJ_JOINT, kCubeNames[f], "free joint");
    if (m->jnt_type[c] != mjJNT_FREE) {
      internal::ThrowInvalidArgument(kClass, "mjcf", std::string("joint '") + kCubeNames[f] + "' must be a free joint.");
    }
    cube_qpos_[f] = m->jnt_qposadr[c];
    cube_dof_[f] = m->jnt_dofadr[c];
    const int g = FindId(m, mjOBJ_GEOM, kCubeNames[f], "geom");
    if (m->geom_type[g] != mjGEOM_BOX || std::abs(m->geom_size[3 * g] - kCubeHalfSize) > 1e-9) {
      internal::ThrowInvalidArgument(kClass, "mjcf", std::string("geom '") + kCubeNames[f] +
                                                         "' must be a box of half size 0.02 m.");
    }
  }
  grip_site_ = FindId(m, mjOBJ_SITE, "grip", "site");
}

Eigen::VectorXd StackPhysics::State() const {
  const mjData* d = data_.get();
  Eigen::VectorXd z(kStateDim);
  for (int i = 0; i < kJoints; ++i) {
    z[kJointPosition + i] = d->qpos[joint_qpos_[i]];
    z[kJointVelocity + i] = d->qvel[joint_dof_[i]];
  }
  z[kOpening] = d->qpos[finger_qpos_[0]] + d->qpos[finger_qpos_[1]];
  for (int c = 0; c < 2; ++c) {
    for (int k = 0; k < 7; ++k) z[kCubeA + 7 * c + k] = d->qpos[cube_qpos_[c] + k];
  }
  return z;
}

void StackPhysics::SetState(const Eigen::VectorXd& z) {
  if (z.size() != kStateDim) {
    internal::ThrowInvalidArgument("StackPhysics::SetState", "z", "has " + std::to_string(z.size()) +
                                                                      " values, but the stack state has 29.");
  }
  internal::CheckAllFinite("StackPhysics::SetState", "z", z);
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  for (int i = 0; i < kJoints; ++i) {
    d->qpos[joint_qpos_[i]] = z[kJointPosition + i];
    d->qvel[joint_dof_[i]] = z[kJointVelocity + i];
  }
  for (int f = 0; f < 2; ++f) d->qpos[finger_qpos_[f]] = 0.5 * z[kOpening];
  for (int c = 0; c < 2; ++c) {
    Eigen::Quaterniond q(z[kCubeA + 7 * c + 3], z[kCubeA + 7 * c + 4], z[kCubeA + 7 * c + 5], z[kCubeA + 7 * c + 6]);
    q.normalize();
    for (int k = 0; k < 3; ++k) d->qpos[cube_qpos_[c] + k] = z[kCubeA + 7 * c + k];
    d->qpos[cube_qpos_[c] + 3] = q.w();
    d->qpos[cube_qpos_[c] + 4] = q.x();
    d->qpos[cube_qpos_[c] + 5] = q.y();
    d->qpos[cube_qpos_[c] + 6] = q.z();
  }
  for (int f = 0; f < 2; ++f) d->ctrl[kJoints + f] = d->qpos[finger_qpos_[f]];
  mj_forward(m, d);
}

void StackPhysics::Step(const Eigen::VectorXd& action, std::mt19937_64* rng) {
  if (action.size() != kActionDim) {
    internal::ThrowInvalidArgument("StackPhysics::Step", "a", "has " + std::to_string(action.size()) +
                                                                  " values, but the stack action has 8.");
  }
  internal::CheckAllFinite("StackPhysics::Step", "a", action);
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  for (int i = 0; i < kJoints; ++i) d->ctrl[i] = std::clamp(action[i], -velocity_limit_[i], velocity_limit_[i]);
  const double finger = 0.5 * kMaxOpening * std::clamp(action[kJoints], 0.0, 1.0);
  for (int f = 0; f < 2; ++f) d->ctrl[kJoints + f] = finger;
  const bool noisy = p_.torque_noise > 0.0;
  if (noisy && rng == nullptr) {
    internal::ThrowInvalidArgument("StackPhysics::Step", "rng", "is null, but torque_noise is positive.");
  }
  const int warnings = WarningCount(d);
  for (int s = 0; s < substeps_; ++s) {
    // mj_step1 computes the position- and velocity-dependent terms: qfrc_bias is gravity
    // plus the Coriolis and centrifugal forces at this state, all of which are cancelled.
    mj_step1(m, d);
    for (int i = 0; i < kJoints; ++i) {
      const int dof = joint_dof_[i];
      d->qfrc_applied[dof] = d->qfrc_bias[dof] + (noisy ? p_.torque_noise * StandardNormal(*rng) : 0.0);
    }
    mj_step2(m, d);
  }
  // MuJoCo resets a simulation that diverges (NaN or huge accelerations) and counts a
  // warning: a step that did so is not a transition.
  if (WarningCount(d) != warnings) {
    internal::ThrowDomainError("StackPhysics::Step", "the simulation diverged (MuJoCo reset it): the action, the "
                                                     "state or the torque noise is too large for the scene.");
  }
  // mj_step2 integrates the state but leaves the kinematics at the substep before: bring
  // the site positions and Jacobians up to the state State() returns.
  mj_kinematics(m, d);
  mj_comPos(m, d);
}

Eigen::Vector3d StackPhysics::GripPosition() const {
  return Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * grip_site_);
}

Eigen::Matrix3d StackPhysics::GripRotation() const {
  // MuJoCo stores rotation matrices row-major.
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data_->site_xmat + 9 * grip_site_);
}

Eigen::Matrix<double, 6, StackPhysics::kJoints> StackPhysics::GripJacobian() const {
  const mjModel* m = model_.get();
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp(3, m->nv), jacr(3, m->nv);
  mj_jacSite(m, data_.get(), jacp.data(), jacr.data(), grip_site_);
  Eigen::Matrix<double, 6, kJoints> j;
  for (int i = 0; i < kJoints; ++i) {
    j.block<3, 1>(0, i) = jacp.col(joint_dof_[i]);
    j.block<3, 1>(3, i) = jacr.col(joint_dof_[i]);
  }
  return j;
}

}  // namespace hpn::models
