#include "hpn/models/pixels/nuisance.h"

#include <algorithm>
#include <cmath>
#include <string_view>

#include <Eigen/Geometry>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

namespace {

constexpr double kMaxNoiseSeed = 9007199254740992.0;  // 2^53: every integer below is exact

void CheckColour(std::string_view function, const std::string& name, const Eigen::Vector3d& rgb) {
  static const char* kChannel[3] = {"_r", "_g", "_b"};
  for (int i = 0; i < 3; ++i) internal::CheckInRange(function, name + kChannel[i], rgb[i], 0.0, 1.0);
}

Eigen::Vector3d JitterColour(const Eigen::Vector3d& nominal, double range, std::mt19937_64& rng) {
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = std::clamp(nominal[i] + Uniform(rng, -range, range), 0.0, 1.0);
  return out;
}

Eigen::Vector3d UniformBox(double range, std::mt19937_64& rng) {
  return {Uniform(rng, -range, range), Uniform(rng, -range, range), Uniform(rng, -range, range)};
}

}  // namespace

double DrawNoiseSeed(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11); }

const std::vector<std::string>& NuisanceNames() {
  static const std::vector<std::string> kNames = {
      "light_dir_x", "light_dir_y", "light_dir_z", "light_intensity", "light_r", "light_g",
      "light_b",     "floor_r",     "floor_g",     "floor_b",         "backdrop_r", "backdrop_g",
      "backdrop_b",  "robot_r",     "robot_g",     "robot_b",         "camera_dx", "camera_dy",
      "camera_dz",   "camera_rx",   "camera_ry",   "camera_rz",       "blur_sigma", "noise_std",
      "noise_seed"};
  return kNames;
}

Eigen::VectorXd Nuisance::ToVector() const {
  Eigen::VectorXd v(kNuisanceDim);
  v << light_direction, light_intensity, light_colour, floor_colour, backdrop_colour,
      robot_colour, camera_shift, camera_tilt, blur_sigma, noise_std, noise_seed;
  return v;
}

Nuisance Nuisance::FromVector(const Eigen::VectorXd& v) {
  if (v.size() != kNuisanceDim) {
    internal::ThrowInvalidArgument("Nuisance::FromVector", "values",
                                   "has " + std::to_string(v.size()) + " entries, expected " +
                                       std::to_string(kNuisanceDim) + " (NuisanceNames()).");
  }
  Nuisance c;
  c.light_direction = v.segment<3>(0);
  c.light_intensity = v[3];
  c.light_colour = v.segment<3>(4);
  c.floor_colour = v.segment<3>(7);
  c.backdrop_colour = v.segment<3>(10);
  c.robot_colour = v.segment<3>(13);
  c.camera_shift = v.segment<3>(16);
  c.camera_tilt = v.segment<3>(19);
  c.blur_sigma = v[22];
  c.noise_std = v[23];
  c.noise_seed = v[24];
  c.Validate();
  return c;
}

void Nuisance::Validate() const {
  constexpr std::string_view kFunction = "Nuisance";
  const std::vector<std::string>& names = NuisanceNames();
  const Eigen::VectorXd v = ToVector();
  for (int i = 0; i < v.size(); ++i) internal::CheckFinite(kFunction, names[i], v[i]);
  if (light_direction.norm() < 1e-6) {
    internal::ThrowDomainError(kFunction, "light_dir", "is (nearly) zero: a light needs a direction.");
  }
  internal::CheckInRange(kFunction, "light_intensity", light_intensity, 0.0, 1.5);
  CheckColour(kFunction, "light", light_colour);
  CheckColour(kFunction, "floor", floor_colour);
  CheckColour(kFunction, "backdrop", backdrop_colour);
  CheckColour(kFunction, "robot", robot_colour);
  for (int i = 0; i < 3; ++i) {
    internal::CheckInRange(kFunction, names[16 + i], camera_shift[i], -0.5, 0.5);
    internal::CheckInRange(kFunction, names[19 + i], camera_tilt[i], -0.5, 0.5);
  }
  internal::CheckInRange(kFunction, "blur_sigma", blur_sigma, 0.0, 5.0);
  internal::CheckInRange(kFunction, "noise_std", noise_std, 0.0, 64.0);
  internal::CheckInRange(kFunction, "noise_seed", noise_seed, 0.0, kMaxNoiseSeed - 1);
  if (noise_seed != std::floor(noise_seed)) {
    internal::ThrowDomainError(kFunction, "noise_seed", "is " + internal::FormatValue(noise_seed) +
                                                             ", but must be an integer.");
  }
}

void NuisanceRanges::Validate() const {
  constexpr std::string_view kFunction = "NuisanceRanges";
  internal::CheckInRange(kFunction, "light_angle", light_angle, 0.0, 3.2);
  internal::CheckInRange(kFunction, "light_intensity", light_intensity, 0.0, 0.75);
  internal::CheckInRange(kFunction, "light_tint", light_tint, 0.0, 1.0);
  internal::CheckInRange(kFunction, "colour", colour, 0.0, 1.0);
  internal::CheckInRange(kFunction, "camera_shift", camera_shift, 0.0, 0.5);
  internal::CheckInRange(kFunction, "camera_tilt", camera_tilt, 0.0, 0.5);
  internal::CheckInRange(kFunction, "blur_sigma", blur_sigma, 0.0, 5.0);
  internal::CheckInRange(kFunction, "noise_std", noise_std, 0.0, 64.0);
}

Nuisance NuisanceRanges::Sample(std::mt19937_64& rng, const Nuisance& nominal) const {
  Nuisance c = nominal;
  // The light turns about a random axis by an angle uniform in [0, light_angle].
  Eigen::Vector3d axis(StandardNormal(rng), StandardNormal(rng), StandardNormal(rng));
  axis /= std::max(axis.norm(), 1e-12);
  const double angle = Uniform(rng, 0.0, light_angle);
  c.light_direction = Eigen::AngleAxisd(angle, axis) * nominal.light_direction;
  c.light_intensity = std::clamp(nominal.light_intensity + Uniform(rng, -light_intensity, light_intensity), 0.0, 1.5);
  for (int i = 0; i < 3; ++i) c.light_colour[i] = nominal.light_colour[i] * (1.0 - Uniform(rng, 0.0, light_tint));
  c.floor_colour = JitterColour(nominal.floor_colour, colour, rng);
  c.backdrop_colour = JitterColour(nominal.backdrop_colour, colour, rng);
  c.robot_colour = JitterColour(nominal.robot_colour, colour, rng);
  c.camera_shift = nominal.camera_shift + UniformBox(camera_shift, rng);
  c.camera_tilt = nominal.camera_tilt + UniformBox(camera_tilt, rng);
  c.blur_sigma = Uniform(rng, 0.0, blur_sigma);
  c.noise_std = Uniform(rng, 0.0, noise_std);
  c.noise_seed = DrawNoiseSeed(rng);
  return c;
}

namespace {

// The one list of the ranges' fields, for Scaled and ToJson.
template <typename Ranges, typename F>
void ForEachRange(Ranges& r, F&& f) {
  f("light_angle", r.light_angle);
  f("light_intensity", r.light_intensity);
  f("light_tint", r.light_tint);
  f("colour", r.colour);
  f("camera_shift", r.camera_shift);
  f("camera_tilt", r.camera_tilt);
  f("blur_sigma", r.blur_sigma);
  f("noise_std", r.noise_std);
}

}  // namespace

NuisanceRanges NuisanceRanges::Scaled(double scale) const {
  if (!(scale >= 0.0 && std::isfinite(scale))) {
    hpn::internal::ThrowDomainError("NuisanceRanges::Scaled", "scale", "is " + hpn::internal::FormatValue(scale) +
                                                                         ", but must be finite and at least 0.");
  }
  NuisanceRanges r = *this;
  ForEachRange(r, [scale](const char*, double& range) { range *= scale; });
  return r;
}

nlohmann::json NuisanceRanges::ToJson() const {
  nlohmann::json j = nlohmann::json::object();
  ForEachRange(*this, [&j](const char* name, const double& range) { j[name] = range; });
  return j;
}

NuisanceRanges NuisanceRanges::FromJson(const nlohmann::json& j) {
  NuisanceRanges r;
  ForEachRange(r, [&j](const char* name, double& range) {
    if (!j.is_object() || !j.contains(name) || !j[name].is_number()) {
      hpn::internal::ThrowInvalidArgument("NuisanceRanges::FromJson", name, "is missing or not a number.");
    }
    range = j[name].get<double>();
  });
  r.Validate();
  return r;
}

NuisanceRanges NuisanceRanges::None() { return NuisanceRanges{}.Scaled(0.0); }

}  // namespace hpn::models
