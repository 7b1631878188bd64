// hpn/models/pixels/scene_renderer.h: MuJoCo offscreen rendering of an MJCF scene under a
// nuisance c, in software through OSMesa (no display, no GPU).
//
// The renderer compiles its own copy of the scene and poses it from the generalised
// positions it is given: the nuisance edits that copy's light, materials and cameras,
// so nothing a physics simulation holds is ever touched. The scene names where c
// applies: the light "key", the materials "robot", "floor" and "backdrop" (each
// optional), and the cameras by name. Blur and sensor noise are applied to the frame
// after it is drawn. Same scene, qpos and c: same bytes, on one build on one machine.
//
//   hpn::models::SceneRenderer r(hpn::models::EmbeddedArm7SceneMjcf(), {.image_size = 64});
//   hpn::models::Image frame = r.Render(qpos, r.CameraIndex("cam0"), c);
//
// One renderer draws on the thread that calls it; give each thread its own.
#ifndef HPN_MODELS_SCENE_RENDERER_H_
#define HPN_MODELS_SCENE_RENDERER_H_

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "hpn/models/pixels/nuisance.h"

namespace hpn::models {

// An RGB frame: height x width x 3 bytes, row-major, top row first.
struct Image {
  int height = 0;
  int width = 0;
  std::vector<uint8_t> rgb;
};

struct RenderOptions {
  int image_size = 64;    // px, frames are square
  int supersampling = 2;  // drawn at image_size x this, then averaged down (anti-aliasing)

  // Throws std::domain_error unless 8 <= image_size and image_size x supersampling fits
  // the scene's offscreen buffer (checked by the renderer), 1 <= supersampling <= 4.
  void Validate() const;
};

class SceneRenderer {
 public:
  // Throws std::invalid_argument when the MJCF does not compile or has no camera,
  // std::domain_error for options the scene's offscreen buffer cannot hold, and
  // std::runtime_error when OSMesa cannot make a context.
  SceneRenderer(std::string_view mjcf, const RenderOptions& options);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  const RenderOptions& options() const;
  int num_qpos() const;
  const std::vector<std::string>& cameras() const;
  // Throws std::invalid_argument naming the scene's cameras when `name` is not one.
  int CameraIndex(std::string_view name) const;
  // The c the scene's own file describes (its light, materials; no jitter, blur or noise).
  const Nuisance& nominal() const;

  // Draws the scene posed at `qpos` (the MJCF's generalised positions) from camera
  // `camera` under c. Throws std::invalid_argument for a wrong qpos size or camera,
  // std::domain_error for NaN / Inf in qpos and for an invalid c.
  Image Render(const Eigen::VectorXd& qpos, int camera, const Nuisance& c);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hpn::models

#endif  // HPN_MODELS_SCENE_RENDERER_H_
