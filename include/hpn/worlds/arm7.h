// hpn/worlds/arm7.h: the arm7 world (hpn/models/arm7/arm7_world.h) as a World: hpn's
// embedded default, a 7-DoF joint-space arm whose joints the action drives.
//
// Options (MakeWorld("arm7", ...)): the sizes, waypoints_per_task, command_level, the
// mid command's grid and noise, start_noise, and the difficulty: preset (default,
// droid-like), then habit_preset (distinct, subtle) over it, then each of habit_spread,
// action_noise_scale, process_noise and state_noise over both.
#ifndef HPN_WORLDS_ARM7_H_
#define HPN_WORLDS_ARM7_H_

#include "hpn/models/arm7/arm7_world.h"
#include "hpn/worlds/world.h"

namespace hpn::worlds {

class Arm7 final : public World {
 public:
  explicit Arm7(const models::Arm7Options& options);

  const models::Arm7Options& arm7_options() const { return options_; }

  const std::string& name() const override;
  Variables variables() const override;
  WorldSizes sizes() const override;
  int pose_dims() const override { return models::Arm7Dynamics::kStateDim; }  // z is the joints
  nlohmann::json options() const override;
  nlohmann::json ReportJson() const override;
  Dataset Generate(uint64_t seed) const override;
  std::unique_ptr<models::ObservationModel> Scene(const models::RenderOptions& options) const override;

 private:
  models::Arm7Options options_;
};

}  // namespace hpn::worlds

#endif  // HPN_WORLDS_ARM7_H_
