// hpn/models/pixels/observation_model.h: o = r(z, c), a world's state seen by a camera under a
// nuisance c (docs/method.md §7).
//
// r poses the world's camera scene at z and renders it through SceneRenderer: arm7's
// scene (models/arm7/arm7_scene.xml, embedded) holds the arm whose joints are z; the
// stack world renders its own MJCF, posed as StackPhysics::SetState poses it (joints,
// gripper opening, cubes). r never touches a physics simulation: do(c) changes pixels
// only.
//
// A dataset's world gives its scene (hpn/worlds/world_registry.h):
//
//   auto r = hpn::worlds::SceneOfDataset(dataset.metadata, {.image_size = 64});
//   hpn::models::Image o = r->Render(z, r->CameraIndex("cam0"), c);
#ifndef HPN_MODELS_OBSERVATION_MODEL_H_
#define HPN_MODELS_OBSERVATION_MODEL_H_

#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "hpn/dataset.h"
#include "hpn/models/pixels/nuisance.h"
#include "hpn/models/pixels/scene_renderer.h"

namespace hpn::models {

// The embedded MJCF text of models/arm7/arm7_scene.xml.
std::string_view EmbeddedArm7SceneMjcf();

class ObservationModel {
 public:
  // arm7's embedded scene: z is the 7 joint angles.
  static std::unique_ptr<ObservationModel> Arm7(const RenderOptions& options);
  // The stack world's scene (`mjcf` empty: the embedded one): z as StackPhysics's.
  static std::unique_ptr<ObservationModel> Stack(const RenderOptions& options, std::string_view mjcf = {});

  int state_dim() const { return state_dim_; }
  const std::vector<std::string>& cameras() const { return renderer_->cameras(); }
  int CameraIndex(std::string_view name) const { return renderer_->CameraIndex(name); }
  const Nuisance& nominal() const { return renderer_->nominal(); }
  const RenderOptions& options() const { return renderer_->options(); }

  // o = r(z, c) from camera `camera`. Throws std::invalid_argument for a z of the wrong
  // size or an unknown camera, std::domain_error for NaN / Inf in z or an invalid c.
  Image Render(const Eigen::VectorXd& z, int camera, const Nuisance& c);

 private:
  using Pose = std::function<Eigen::VectorXd(const Eigen::VectorXd& z)>;
  ObservationModel(std::unique_ptr<SceneRenderer> renderer, int state_dim, Pose pose);

  std::unique_ptr<SceneRenderer> renderer_;
  int state_dim_;
  Pose pose_;  // z -> the scene's qpos
};

}  // namespace hpn::models

#endif  // HPN_MODELS_OBSERVATION_MODEL_H_
