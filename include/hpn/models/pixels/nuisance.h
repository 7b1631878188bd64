// hpn/models/pixels/nuisance.h: the nuisance c of o = r(z, c) (docs/method.md §7).
//
// c is everything that changes pixels without changing the robot: the key light's
// direction, intensity and colour, the floor, backdrop and robot colours, a jitter of
// the camera's pose, and the image's blur and sensor noise. It never enters the physics
// (the renderer works on its own copy of the scene), so do(c) changes the image only.
//
// On disk c is a vector of P = 25 float64 values per frame, named by NuisanceNames().
//
//   std::mt19937_64 rng(seed);
//   hpn::models::Nuisance c = hpn::models::NuisanceRanges{}.Sample(rng);
//   Eigen::VectorXd stored = c.ToVector();
#ifndef HPN_MODELS_NUISANCE_H_
#define HPN_MODELS_NUISANCE_H_

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace hpn::models {

struct Nuisance {
  Eigen::Vector3d light_direction{-0.3, 0.3, -1.0};   // direction the key light shines (normalised when used)
  double light_intensity = 0.8;                       // diffuse strength of the key light, 0..1.5
  Eigen::Vector3d light_colour{1.0, 1.0, 1.0};        // RGB multiplier of the key light
  Eigen::Vector3d floor_colour{0.55, 0.45, 0.35};     // RGB of the floor or table
  Eigen::Vector3d backdrop_colour{0.35, 0.40, 0.50};  // RGB of the backdrop walls
  Eigen::Vector3d robot_colour{0.92, 0.92, 0.95};     // RGB of the arm's links
  Eigen::Vector3d camera_shift{0.0, 0.0, 0.0};        // m, added to the camera's position
  Eigen::Vector3d camera_tilt{0.0, 0.0, 0.0};         // rad, a small rotation (axis-angle) of the camera
  double blur_sigma = 0.0;                            // pixels, Gaussian blur of the rendered frame
  double noise_std = 0.0;                             // additive Gaussian sensor noise, in 0..255 units
  double noise_seed = 0.0;                            // an integer below 2^53: the noise pattern

  // The P values in NuisanceNames()'s order, and back. FromVector throws
  // std::invalid_argument for a wrong size, std::domain_error for a value out of its range.
  Eigen::VectorXd ToVector() const;
  static Nuisance FromVector(const Eigen::VectorXd& values);
  // Throws std::domain_error naming the first field out of range (colours in [0, 1],
  // intensity in [0, 1.5], a non-zero light direction, shift within 0.5 m, tilt within
  // 0.5 rad, blur within 5 px, noise within 64, seed a non-negative integer below 2^53).
  void Validate() const;
};

// light_dir_x, light_dir_y, light_dir_z, light_intensity, light_r, light_g, light_b,
// floor_r, ..., backdrop_r, ..., robot_r, ..., camera_dx, camera_dy, camera_dz,
// camera_rx, camera_ry, camera_rz, blur_sigma, noise_std, noise_seed.
const std::vector<std::string>& NuisanceNames();
inline constexpr int kNuisanceDim = 25;

// A noise pattern's seed: 53 random bits, exact as a double.
double DrawNoiseSeed(std::mt19937_64& rng);

// How far a drawn c strays from the nominal one (Nuisance{}): the appearance
// intervention do(c) and the training corpus's variation both draw from it.
struct NuisanceRanges {
  double light_angle = 0.6;       // rad, the key light turns by up to this about a random axis
  double light_intensity = 0.3;   // +- around the nominal intensity
  double light_tint = 0.2;        // each light RGB multiplier in [1 - tint, 1]
  double colour = 0.15;           // each floor / backdrop / robot RGB component +- this (clamped to [0, 1])
  double camera_shift = 0.02;     // m, each axis +- this
  double camera_tilt = 0.02;      // rad, each axis +- this
  double blur_sigma = 0.8;        // px, drawn in [0, this]
  double noise_std = 4.0;         // drawn in [0, this], 0..255 units

  // Throws std::domain_error for a negative range or one beyond Nuisance's limits.
  void Validate() const;
  // A c drawn around `nominal`: every field independently, uniform within its range.
  Nuisance Sample(std::mt19937_64& rng, const Nuisance& nominal = {}) const;
  // Every range times `scale` (0: None()). Throws std::domain_error for a negative or
  // non-finite scale.
  NuisanceRanges Scaled(double scale) const;
  // {"light_angle": ..., ...}: every field by name.
  nlohmann::json ToJson() const;
  // What ToJson wrote (a rendered dataset's render_config.nuisance_ranges). Throws
  // std::invalid_argument for a missing or non-numeric field, and what Validate throws.
  static NuisanceRanges FromJson(const nlohmann::json& j);
  // Ranges of zero: Sample returns `nominal` with no blur or noise (blur and noise are
  // drawn in [0, range], not around the nominal), and a fresh noise seed.
  static NuisanceRanges None();
};

}  // namespace hpn::models

#endif  // HPN_MODELS_NUISANCE_H_
