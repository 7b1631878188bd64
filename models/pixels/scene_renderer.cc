#include "hpn/models/pixels/scene_renderer.h"

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>

#include "hpn/internal/check.h"
#include "hpn/internal/comma_list.h"
#include "hpn/rng.h"
#include "mujoco_support.h"

namespace hpn::models {

namespace {

constexpr const char* kClass = "SceneRenderer";

struct MaterialSlot {
  int id = -1;  // -1: the scene has no such material
  Eigen::Vector3d Nuisance::*colour;
};

// Gaussian blur, separable, edges clamped; `plane` is one channel, row-major.
void Blur(std::vector<float>& plane, int height, int width, double sigma) {
  const int radius = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<float> kernel(2 * radius + 1);
  double total = 0.0;
  for (int k = -radius; k <= radius; ++k) total += kernel[k + radius] = static_cast<float>(std::exp(-0.5 * k * k / (sigma * sigma)));
  for (float& w : kernel) w = static_cast<float>(w / total);
  std::vector<float> pass(plane.size());
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      float sum = 0.0f;
      for (int k = -radius; k <= radius; ++k) sum += kernel[k + radius] * plane[r * width + std::clamp(c + k, 0, width - 1)];
      pass[r * width + c] = sum;
    }
  }
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      float sum = 0.0f;
      for (int k = -radius; k <= radius; ++k) sum += kernel[k + radius] * pass[std::clamp(r + k, 0, height - 1) * width + c];
      plane[r * width + c] = sum;
    }
  }
}

}  // namespace

void RenderOptions::Validate() const {
  internal::CheckInRange("RenderOptions", "image_size", image_size, 8, 480);
  internal::CheckInRange("RenderOptions", "supersampling", supersampling, 1, 4);
}

struct SceneRenderer::Impl {
  RenderOptions options;
  std::shared_ptr<const mjModel> compiled;  // the scene as its file says
  mjModel* model = nullptr;                 // the copy c is applied to
  mjData* data = nullptr;
  std::vector<std::string> cameras;
  Nuisance nominal;
  int key_light = -1;
  MaterialSlot materials[3] = {{-1, &Nuisance::robot_colour}, {-1, &Nuisance::floor_colour}, {-1, &Nuisance::backdrop_colour}};
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> window;  // OSMesa's default framebuffer (MuJoCo draws offscreen)
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  std::vector<unsigned char> pixels;  // as read back: bottom row first

  int drawn_size() const { return options.image_size * options.supersampling; }

  void MakeCurrent() {
    if (!OSMesaMakeCurrent(gl, window.data(), GL_UNSIGNED_BYTE, drawn_size(), drawn_size())) {
      throw std::runtime_error("SceneRenderer: OSMesaMakeCurrent failed (out of memory?).");
    }
  }

  void ReadNominal() {
    static const char* kMaterialNames[3] = {"robot", "floor", "backdrop"};
    for (int i = 0; i < 3; ++i) {
      const int id = mj_name2id(model, mjOBJ_MATERIAL, kMaterialNames[i]);
      materials[i].id = id;
      if (id >= 0) {
        nominal.*(materials[i].colour) = Eigen::Vector3d(model->mat_rgba[4 * id], model->mat_rgba[4 * id + 1], model->mat_rgba[4 * id + 2]);
      }
    }
    key_light = mj_name2id(model, mjOBJ_LIGHT, "key");
    if (key_light >= 0) {
      const Eigen::Vector3d dir(model->light_dir[3 * key_light], model->light_dir[3 * key_light + 1], model->light_dir[3 * key_light + 2]);
      const Eigen::Vector3d diffuse(model->light_diffuse[3 * key_light], model->light_diffuse[3 * key_light + 1],
                                    model->light_diffuse[3 * key_light + 2]);
      nominal.light_direction = dir.normalized();
      nominal.light_intensity = std::clamp(diffuse.maxCoeff(), 0.0, 1.5);
      nominal.light_colour = nominal.light_intensity > 0 ? Eigen::Vector3d(diffuse / nominal.light_intensity) : Eigen::Vector3d::Ones();
    }
    nominal.camera_shift.setZero();
    nominal.camera_tilt.setZero();
    nominal.blur_sigma = nominal.noise_std = nominal.noise_seed = 0.0;
    nominal.Validate();
  }

  void Apply(const Nuisance& c, int cam) {
    if (key_light >= 0) {
      const Eigen::Vector3d dir = c.light_direction.normalized();
      for (int k = 0; k < 3; ++k) {
        model->light_dir[3 * key_light + k] = dir[k];
        model->light_diffuse[3 * key_light + k] = static_cast<float>(c.light_intensity * c.light_colour[k]);
      }
    }
    for (const MaterialSlot& slot : materials) {
      if (slot.id < 0) continue;
      for (int k = 0; k < 3; ++k) model->mat_rgba[4 * slot.id + k] = static_cast<float>((c.*(slot.colour))[k]);
    }
    for (int k = 0; k < 3; ++k) model->cam_pos[3 * cam + k] = compiled->cam_pos[3 * cam + k] + c.camera_shift[k];
    const Eigen::Quaterniond base(compiled->cam_quat[4 * cam], compiled->cam_quat[4 * cam + 1], compiled->cam_quat[4 * cam + 2],
                                  compiled->cam_quat[4 * cam + 3]);
    const double angle = c.camera_tilt.norm();
    const Eigen::Quaterniond tilt = angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, c.camera_tilt / angle))
                                              : Eigen::Quaterniond::Identity();
    const Eigen::Quaterniond q = (base * tilt).normalized();  // tilt about the camera's own axes
    model->cam_quat[4 * cam] = q.w();
    model->cam_quat[4 * cam + 1] = q.x();
    model->cam_quat[4 * cam + 2] = q.y();
    model->cam_quat[4 * cam + 3] = q.z();
  }

  Image Finish(const Nuisance& c) const {
    const int n = options.image_size, s = options.supersampling, drawn = drawn_size();
    std::vector<float> planes[3];
    for (auto& p : planes) p.assign(static_cast<size_t>(n) * n, 0.0f);
    const float scale = 1.0f / static_cast<float>(s * s);
    for (int r = 0; r < n; ++r) {
      for (int col = 0; col < n; ++col) {
        for (int dy = 0; dy < s; ++dy) {
          const int source_row = drawn - 1 - (r * s + dy);  // OpenGL's rows run bottom-up
          for (int dx = 0; dx < s; ++dx) {
            const unsigned char* px = &pixels[(static_cast<size_t>(source_row) * drawn + col * s + dx) * 3];
            for (int k = 0; k < 3; ++k) planes[k][r * n + col] += scale * px[k];
          }
        }
      }
    }
    if (c.blur_sigma > 1e-3) {
      for (auto& p : planes) Blur(p, n, n, c.blur_sigma);
    }
    Image image{n, n, std::vector<uint8_t>(static_cast<size_t>(n) * n * 3)};
    std::mt19937_64 noise(static_cast<uint64_t>(c.noise_seed));
    for (int i = 0; i < n * n; ++i) {
      for (int k = 0; k < 3; ++k) {
        double v = planes[k][i];
        if (c.noise_std > 0.0) v += c.noise_std * StandardNormal(noise);
        image.rgb[3 * static_cast<size_t>(i) + k] = static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
      }
    }
    return image;
  }

  ~Impl() {
    if (gl != nullptr) {
      // Not MakeCurrent(): a destructor must not throw; freeing without a current
      // context only leaks what OSMesaDestroyContext does not free anyway.
      OSMesaMakeCurrent(gl, window.data(), GL_UNSIGNED_BYTE, drawn_size(), drawn_size());
      mjr_freeContext(&context);
      mjv_freeScene(&scene);
      OSMesaDestroyContext(gl);
    }
    if (data != nullptr) mj_deleteData(data);
    if (model != nullptr) mj_deleteModel(model);
  }
};

SceneRenderer::SceneRenderer(std::string_view mjcf, const RenderOptions& options) : impl_(std::make_unique<Impl>()) {
  mujoco_support::RouteMujocoWarningsToStderr();
  options.Validate();
  Impl& r = *impl_;
  r.options = options;
  r.compiled = mujoco_support::CompileMjcf(mjcf, kClass);
  const int offscreen = std::min(r.compiled->vis.global.offwidth, r.compiled->vis.global.offheight);
  if (r.drawn_size() > offscreen) {
    internal::ThrowDomainError(kClass, "image_size x supersampling",
                               "is " + std::to_string(r.drawn_size()) + " px, but the scene's offscreen buffer is " +
                                   std::to_string(offscreen) + " px (<visual><global offwidth offheight>).");
  }
  if (r.compiled->ncam < 1) internal::ThrowInvalidArgument(kClass, "mjcf", "has no camera to render from.");
  r.model = mj_copyModel(nullptr, r.compiled.get());
  r.data = mj_makeData(r.model);
  for (int i = 0; i < r.model->ncam; ++i) {
    const char* name = mj_id2name(r.model, mjOBJ_CAMERA, i);
    r.cameras.push_back(name != nullptr ? name : "camera" + std::to_string(i));
  }
  r.ReadNominal();
  r.gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (r.gl == nullptr) throw std::runtime_error("SceneRenderer: OSMesa could not create a context.");
  r.window.assign(static_cast<size_t>(r.drawn_size()) * r.drawn_size() * 4, 0);
  r.MakeCurrent();
  mjv_defaultScene(&r.scene);
  mjv_defaultCamera(&r.camera);
  mjv_defaultOption(&r.option);
  mjr_defaultContext(&r.context);
  mjv_makeScene(r.model, &r.scene, 1000);
  mjr_makeContext(r.model, &r.context, mjFONTSCALE_50);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  r.camera.type = mjCAMERA_FIXED;
  r.pixels.resize(static_cast<size_t>(r.drawn_size()) * r.drawn_size() * 3);
}

SceneRenderer::~SceneRenderer() = default;

const RenderOptions& SceneRenderer::options() const { return impl_->options; }
int SceneRenderer::num_qpos() const { return impl_->model->nq; }
const std::vector<std::string>& SceneRenderer::cameras() const { return impl_->cameras; }
const Nuisance& SceneRenderer::nominal() const { return impl_->nominal; }

int SceneRenderer::CameraIndex(std::string_view name) const {
  const auto& cams = impl_->cameras;
  const auto it = std::find(cams.begin(), cams.end(), name);
  if (it == cams.end()) {
    internal::ThrowInvalidArgument(kClass, "camera", "'" + std::string(name) + "' is not in the scene (it has " +
                                                         internal::CommaList(cams) + ").");
  }
  return static_cast<int>(it - cams.begin());
}

Image SceneRenderer::Render(const Eigen::VectorXd& qpos, int camera, const Nuisance& c) {
  Impl& r = *impl_;
  if (qpos.size() != r.model->nq) {
    internal::ThrowInvalidArgument("SceneRenderer::Render", "qpos", "has " + std::to_string(qpos.size()) +
                                                                        " values, but the scene has " +
                                                                        std::to_string(r.model->nq) + ".");
  }
  if (camera < 0 || camera >= r.model->ncam) {
    internal::ThrowInvalidArgument("SceneRenderer::Render", "camera", "is " + std::to_string(camera) + ", but the scene has " +
                                                                          std::to_string(r.model->ncam) + " cameras.");
  }
  internal::CheckAllFinite("SceneRenderer::Render", "qpos", qpos);
  c.Validate();
  r.Apply(c, camera);
  std::copy(qpos.data(), qpos.data() + qpos.size(), r.data->qpos);
  mj_kinematics(r.model, r.data);
  mj_comPos(r.model, r.data);
  mj_camlight(r.model, r.data);
  r.MakeCurrent();
  r.camera.fixedcamid = camera;
  mjv_updateScene(r.model, r.data, &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
  const mjrRect viewport{0, 0, r.drawn_size(), r.drawn_size()};
  mjr_render(viewport, &r.scene, &r.context);
  mjr_readPixels(r.pixels.data(), nullptr, viewport, &r.context);
  return r.Finish(c);
}

}  // namespace hpn::models
