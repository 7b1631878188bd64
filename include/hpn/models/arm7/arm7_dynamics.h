// hpn/models/arm7/arm7_dynamics.h: the physics f of the arm7 world (docs/method.md §6).
//
// State z: 7 joint positions (rad) within limits; action a: 7 commanded joint
// velocities (rad/s). One step of dt seconds:
//
//   v_i   = vmax_i * tanh(a_i / vmax_i)                        saturation
//   w_i   = v_i + kappa * sum_{j = i +- 1} cos(z_i - z_j) v_j   configuration coupling
//   s     = -sag * (0, sin z_1, 0, sin(z_1 + z_3), 0, 0, 0)    gravity-like drift
//   z'    = clip(z + dt (w + s), lower, upper) + process noise  (clipped again)
//
// f depends on (z, a) only: no operator, task or command enters it, which is the SCM's
// exclusion h -/-> z'. Mean() is templated on the scalar so ceres::Jet differentiates it.
//
//   hpn::models::Arm7Dynamics f;
//   Eigen::VectorXd next = f.Step(state, action, rng);
#ifndef HPN_MODELS_ARM7_DYNAMICS_H_
#define HPN_MODELS_ARM7_DYNAMICS_H_

#include <array>
#include <cmath>
#include <random>

#include <Eigen/Core>

namespace hpn::models {

class Arm7Dynamics {
 public:
  static constexpr int kStateDim = 7;
  static constexpr int kActionDim = 7;
  using Joints = std::array<double, kStateDim>;

  struct Parameters {
    double dt = 0.05;  // s
    // Joint limits (rad) and velocity limits (rad/s) of a Franka-like arm.
    Joints lower = {-2.90, -1.76, -2.90, -3.07, -2.90, -0.02, -2.90};
    Joints upper = {2.90, 1.76, 2.90, -0.07, 2.90, 3.75, 2.90};
    Joints velocity_limit = {2.17, 2.17, 2.17, 2.17, 2.61, 2.61, 2.61};
    double coupling = 0.05;        // kappa: neighbour-joint velocity coupling
    double sag = 0.02;             // rad/s drift amplitude
    double process_noise = 1e-3;   // rad, std of the noise on z' (encoder-level)

    // Throws std::domain_error / std::invalid_argument on a bad value.
    void Validate() const;
  };

  Arm7Dynamics() : Arm7Dynamics(Parameters{}) {}
  explicit Arm7Dynamics(const Parameters& parameters);

  const Parameters& parameters() const { return p_; }

  // Noise-free f(z, a) into next_state (7 values each). T is double or ceres::Jet.
  template <typename T>
  void Mean(const T* state, const T* action, T* next_state) const;

  Eigen::VectorXd Mean(const Eigen::VectorXd& state, const Eigen::VectorXd& action) const;

  // f(z, a) plus process noise, clipped to the joint limits.
  Eigen::VectorXd Step(const Eigen::VectorXd& state, const Eigen::VectorXd& action,
                       std::mt19937_64& rng) const;

 private:
  Parameters p_;
};

template <typename T>
void Arm7Dynamics::Mean(const T* z, const T* a, T* next) const {
  using std::cos;
  using std::sin;
  using std::tanh;
  T v[kStateDim];
  for (int i = 0; i < kStateDim; ++i) {
    const T vmax(p_.velocity_limit[i]);
    v[i] = vmax * tanh(a[i] / vmax);
  }
  for (int i = 0; i < kStateDim; ++i) {
    T w = v[i];
    if (i > 0) w += T(p_.coupling) * cos(z[i] - z[i - 1]) * v[i - 1];
    if (i + 1 < kStateDim) w += T(p_.coupling) * cos(z[i] - z[i + 1]) * v[i + 1];
    if (i == 1) w -= T(p_.sag) * sin(z[1]);
    if (i == 3) w -= T(p_.sag) * sin(z[1] + z[3]);
    T x = z[i] + T(p_.dt) * w;
    if (x < T(p_.lower[i])) x = T(p_.lower[i]);
    if (x > T(p_.upper[i])) x = T(p_.upper[i]);
    next[i] = x;
  }
}

}  // namespace hpn::models

#endif  // HPN_MODELS_ARM7_DYNAMICS_H_
