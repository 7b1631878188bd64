#include "hpn/models/pixels/observation_model.h"

#include <mujoco/mujoco.h>

#include "hpn/internal/check.h"
#include "hpn/models/stack/stack_physics.h"

namespace hpn::models {

ObservationModel::ObservationModel(std::unique_ptr<SceneRenderer> renderer, int state_dim, Pose pose)
    : renderer_(std::move(renderer)), state_dim_(state_dim), pose_(std::move(pose)) {}

std::unique_ptr<ObservationModel> ObservationModel::Arm7(const RenderOptions& options) {
  auto renderer = std::make_unique<SceneRenderer>(EmbeddedArm7SceneMjcf(), options);
  constexpr int kJoints = 7;
  if (renderer->num_qpos() != kJoints) {
    internal::ThrowInvalidArgument("ObservationModel::Arm7", "scene", "has " + std::to_string(renderer->num_qpos()) +
                                                                          " joint coordinates, but arm7 has 7 joints.");
  }
  return std::unique_ptr<ObservationModel>(
      new ObservationModel(std::move(renderer), kJoints, [](const Eigen::VectorXd& z) { return z; }));
}

std::unique_ptr<ObservationModel> ObservationModel::Stack(const RenderOptions& options, std::string_view mjcf) {
  auto renderer = std::make_unique<SceneRenderer>(mjcf.empty() ? EmbeddedStackMjcf() : mjcf, options);
  // The physics is used only to pose the scene as the world does; it never steps.
  auto poser = std::make_shared<StackPhysics>(StackPhysics::Parameters{}, mjcf);
  const int nq = renderer->num_qpos();
  return std::unique_ptr<ObservationModel>(new ObservationModel(
      std::move(renderer), StackPhysics::kStateDim, [poser, nq](const Eigen::VectorXd& z) {
        poser->SetState(z);
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(poser->data()->qpos, nq));
      }));
}

Image ObservationModel::Render(const Eigen::VectorXd& z, int camera, const Nuisance& c) {
  if (z.size() != state_dim_) {
    internal::ThrowInvalidArgument("ObservationModel::Render", "z", "has " + std::to_string(z.size()) +
                                                                        " values, but the world's state has " +
                                                                        std::to_string(state_dim_) + ".");
  }
  internal::CheckAllFinite("ObservationModel::Render", "z", z);
  return renderer_->Render(pose_(z), camera, c);
}

}  // namespace hpn::models
