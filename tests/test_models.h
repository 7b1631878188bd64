// Small hand-built models for inference tests: linear-Gaussian dynamics and habits whose
// posteriors and MAP pasts have closed forms.
#ifndef HPN_TESTS_TEST_MODELS_H_
#define HPN_TESTS_TEST_MODELS_H_

#include <random>

#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/models/habits/habit_model.h"

namespace hpn::testing {

// z' = A z + B a + c with noise sigma_f.
inline models::DynamicsModel LinearDynamics(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                            const Eigen::VectorXd& c, const Eigen::VectorXd& sigma) {
  std::mt19937_64 rng(0);
  models::DynamicsModel f(static_cast<int>(a.rows()), static_cast<int>(b.cols()),
                          {models::DynamicsKind::kLinear}, rng);
  Eigen::MatrixXd w(a.rows(), a.cols() + b.cols());
  w << a, b;
  Eigen::VectorXd p(w.size() + c.size());
  p << Eigen::Map<const Eigen::VectorXd>(w.data(), w.size()), c;
  f.mutable_network().mutable_mlp().set_parameters(p);
  f.set_noise(densities::DiagonalGaussian(sigma));
  return f;
}

// Per-operator linear habits a = G_k z + H_k u + d_k with noise sigma_k.
inline models::HabitModel LinearHabits(const std::vector<Eigen::MatrixXd>& g,
                                       const std::vector<Eigen::MatrixXd>& h,
                                       const std::vector<Eigen::VectorXd>& d,
                                       const std::vector<Eigen::VectorXd>& sigma) {
  std::mt19937_64 rng(0);
  const int k = static_cast<int>(g.size());
  models::HabitModel model(static_cast<int>(g[0].cols()), static_cast<int>(h[0].cols()),
                           static_cast<int>(g[0].rows()), k, {{}, models::Activation::kTanh, false},
                           rng);
  for (int i = 0; i < k; ++i) {
    Eigen::MatrixXd w(g[i].rows(), g[i].cols() + h[i].cols());
    w << g[i], h[i];
    Eigen::VectorXd p(w.size() + d[i].size());
    p << Eigen::Map<const Eigen::VectorXd>(w.data(), w.size()), d[i];
    model.get_if<models::GaussianHabits>()->mutable_network(i).mutable_mlp().set_parameters(p);
    model.set_noise(i, densities::DiagonalGaussian(sigma[i]));
  }
  return model;
}

}  // namespace hpn::testing

#endif  // HPN_TESTS_TEST_MODELS_H_
