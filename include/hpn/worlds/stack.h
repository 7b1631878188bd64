// hpn/worlds/stack.h: the stack world (hpn/models/stack/stack_world.h) as a World: a
// Franka-like arm stacks cube A on cube B in MuJoCo. The action drives the arm's joints
// and gripper; the cubes move only through contact. It has a camera scene (its MJCF)
// and a closed loop (the phase machine commands, a controller acts, success is the
// stacked test).
//
// Options (MakeWorld("stack", ...)): the sizes, command_level, the mid command's grid
// and noise, placement_jitter, start_noise, torque_noise, and mjcf (the scene's text;
// empty: the embedded models/stack/stack.xml).
#ifndef HPN_WORLDS_STACK_H_
#define HPN_WORLDS_STACK_H_

#include <optional>

#include "hpn/models/stack/stack_world.h"
#include "hpn/worlds/world.h"

namespace hpn::worlds {

class Stack final : public World {
 public:
  // Throws std::invalid_argument for options that do not validate.
  explicit Stack(const models::StackOptions& options);
  // The world of one seed as a dataset recorded it (its options, operators and tasks),
  // which Draw gives back for that seed.
  explicit Stack(models::StackWorld drawn);

  const models::StackOptions& stack_options() const { return options_; }
  // The operators and tasks of `seed`.
  models::StackWorld Draw(uint64_t seed) const;

  const std::string& name() const override;
  Variables variables() const override;
  WorldSizes sizes() const override;
  int pose_dims() const override { return models::StackPhysics::kJoints; }  // the arm's joint angles
  nlohmann::json options() const override;
  nlohmann::json ReportJson() const override;
  Dataset Generate(uint64_t seed) const override;
  std::unique_ptr<models::ObservationModel> Scene(const models::RenderOptions& options) const override;
  std::unique_ptr<ClosedLoop> ClosedLoopOf(uint64_t seed) const override;

 private:
  models::StackOptions options_;
  std::optional<models::StackWorld> drawn_;
};

}  // namespace hpn::worlds

#endif  // HPN_WORLDS_STACK_H_
