// hpn/models/stack/stack_physics.h: the physics f of the stack world, MuJoCo behind hpn's
// state and action vectors (docs/method.md §6).
//
// The scene is an MJCF model (models/stack/stack.xml is embedded and is the default): a
// Franka-like 7-DoF arm with a parallel gripper on a table, and two free cubes A and B.
// The MJCF's joints joint1..joint7 (the Panda's numbering) are z's joint0..joint6.
//
//   state z (29)   joint1..7 (rad), joint1..7 velocities (rad/s), gripper opening (m),
//                  cube A position (m) and orientation quaternion (w, x, y, z), cube B the same
//   action a (8)   joint1..7 velocity commands (rad/s), gripper command in [0, 1]
//                  (the commanded opening as a fraction of the full 8 cm)
//
// One step holds a for dt seconds of MuJoCo substeps; gravity (with the Coriolis and
// centrifugal terms) on the arm's joints is cancelled every substep (as the real arm's
// controller does), so a = 0 holds the arm
// still, and an optional torque noise on the arm's joints is the process noise. Nothing
// of the operator, task or command enters a step: the SCM's exclusion h -/-> z'. MuJoCo
// is deterministic for one build of the library on one machine.
//
//   hpn::models::StackPhysics f;                      // the embedded scene
//   f.SetState(z);
//   f.Step(a, rng);
//   Eigen::VectorXd next = f.State();
#ifndef HPN_MODELS_STACK_PHYSICS_H_
#define HPN_MODELS_STACK_PHYSICS_H_

#include <array>
#include <memory>
#include <random>
#include <string>
#include <string_view>

#include <Eigen/Core>

struct mjModel_;
struct mjData_;

namespace hpn::models {

// The embedded MJCF text of models/stack/stack.xml.
std::string_view EmbeddedStackMjcf();

class StackPhysics {
 public:
  static constexpr int kJoints = 7;
  static constexpr int kStateDim = 29;
  static constexpr int kActionDim = 8;
  // Offsets into z.
  static constexpr int kJointPosition = 0, kJointVelocity = 7, kOpening = 14, kCubeA = 15, kCubeB = 22;
  static constexpr double kCubeHalfSize = 0.02;   // m, both cubes (checked against the MJCF)
  static constexpr double kMaxOpening = 0.08;     // m, both fingers fully open
  using Joints = std::array<double, kJoints>;

  struct Parameters {
    double dt = 0.05;             // s between z and z' (20 Hz control)
    double torque_noise = 0.05;   // N m, std of the torque added to each arm joint per substep, <= 5

    void Validate() const;
  };

  // Loads `mjcf` (MJCF text; empty = the embedded scene). Throws std::invalid_argument
  // with MuJoCo's message when the text does not compile, and when a joint, actuator,
  // body or site the world needs is missing, naming it.
  StackPhysics() : StackPhysics(Parameters{}) {}
  explicit StackPhysics(const Parameters& parameters, std::string_view mjcf = {});
  StackPhysics(const StackPhysics& other);
  StackPhysics& operator=(const StackPhysics& other) = delete;
  ~StackPhysics();

  const Parameters& parameters() const { return p_; }
  int substeps() const { return substeps_; }
  double timestep() const;  // s, MuJoCo's
  // Joint position and velocity limits read from the model.
  const Joints& lower() const { return lower_; }
  const Joints& upper() const { return upper_; }
  const Joints& velocity_limit() const { return velocity_limit_; }

  // The kernel state of the current simulation.
  Eigen::VectorXd State() const;
  // Sets the simulation to z: fingers at half the opening each; finger and cube
  // velocities zero (z does not carry them). Throws std::invalid_argument on a wrong size,
  // std::domain_error on NaN or Inf.
  void SetState(const Eigen::VectorXd& z);

  // One control step with action a (clamped to the command ranges). `rng` draws the
  // torque noise; with torque_noise = 0 it is not used and may be null. Throws
  // std::domain_error for a non-finite a and when the simulation diverges (MuJoCo resets
  // it then; its warning text goes to standard error).
  void Step(const Eigen::VectorXd& action, std::mt19937_64* rng);

  // The grip site between the fingertips: position (m) and rotation (world from site).
  Eigen::Vector3d GripPosition() const;
  Eigen::Matrix3d GripRotation() const;
  // d(grip position, grip rotation vector)/d(joint angles): 6 x 7, at the current state.
  Eigen::Matrix<double, 6, kJoints> GripJacobian() const;

  const mjModel_* model() const { return model_.get(); }
  mjData_* data() const { return data_.get(); }

 private:
  struct DataDeleter {
    void operator()(mjData_* d) const;
  };
  void ReadLayout();

  Parameters p_;
  std::shared_ptr<const mjModel_> model_;
  std::unique_ptr<mjData_, DataDeleter> data_;
  int substeps_ = 0;
  std::array<int, kJoints> joint_qpos_{}, joint_dof_{};
  int finger_qpos_[2] = {0, 0}, finger_dof_[2] = {0, 0};
  int cube_qpos_[2] = {0, 0}, cube_dof_[2] = {0, 0};
  int grip_site_ = 0;
  Joints lower_{}, upper_{}, velocity_limit_{};
};

}  // namespace hpn::models

#endif  // HPN_MODELS_STACK_PHYSICS_H_
