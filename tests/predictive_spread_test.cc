// The predictive spread on a linear kernel z' = z + dt a with known noise, where each
// condition's spread has a closed form: sigma^2 + dt^2 Var(a).
#include <gtest/gtest.h>

#include "hpn/inference/predictive_spread.h"
#include "hpn/rng.h"

namespace hpn::inference {
namespace {

struct LinearIntegrator {
  double dt = 0.1;
  densities::DiagonalGaussian noise_model{Eigen::VectorXd::Constant(2, 0.01)};

  int state_dim() const { return 2; }
  int action_dim() const { return 2; }
  template <typename T>
  void Predict(const T* state, const T* action, T* next_state) const {
    for (int i = 0; i < 2; ++i) next_state[i] = state[i] + T(dt) * action[i];
  }
  Eigen::MatrixXd PredictBatch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const {
    return states + dt * actions;
  }
  const densities::DiagonalGaussian& noise() const { return noise_model; }
};

// n transitions in one phase, actions N(0, action_std^2) per dimension.
TransitionTable Table(int n, double action_std, uint64_t seed) {
  std::mt19937_64 rng(seed);
  TransitionTable t;
  t.states = Eigen::MatrixXd::Zero(2, n);
  t.actions.resize(2, n);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 2; ++d) t.actions(d, i) = action_std * StandardNormal(rng);
  }
  t.next_states = t.states + 0.1 * t.actions;
  t.commands = Eigen::MatrixXd::Zero(1, n);
  t.phases.assign(n, 0);
  t.operator_ids.assign(n, 0);
  t.task_ids.assign(n, 0);
  t.episode_ids.assign(n, 0);
  t.steps.resize(n);
  return t;
}

TEST(PredictiveSpread, MatchesTheClosedFormOfALinearKernel) {
  const LinearIntegrator f;
  const TransitionTable t = Table(4000, 2.0, 1);
  PredictiveSpreadOptions options;
  options.states = 300;
  options.draws = 200;
  options.noise_scale = 0.1;
  const PredictiveSpread s = MeasurePredictiveSpread(f, t, options);
  const double sigma2 = 0.01 * 0.01, dt2 = 0.01;
  EXPECT_NEAR(s.idle, sigma2, 1e-12 * sigma2);                        // a = 0: f's own noise alone
  EXPECT_NEAR(s.true_action, sigma2 + dt2 * 0.04, 0.1 * dt2 * 0.04);  // (0.1 x 2)^2 of noise on a
  EXPECT_NEAR(s.habit_mixture, sigma2 + dt2 * 4.0, 0.1 * dt2 * 4.0);  // the actions' own variance
  EXPECT_EQ(s.states, 300);
  EXPECT_EQ(s.states_without_mixture, 0);
}

TEST(PredictiveSpread, LeavesOutStatesAloneInTheirPhaseAndRefusesBadInput) {
  const LinearIntegrator f;
  TransitionTable t = Table(10, 1.0, 2);
  t.phases[3] = 7;  // the only transition of phase 7: no mixture to draw from
  PredictiveSpreadOptions options;
  options.states = 10;
  const PredictiveSpread s = MeasurePredictiveSpread(f, t, options);
  EXPECT_EQ(s.states, 9);
  EXPECT_EQ(s.states_without_mixture, 1);
  options.dims = 3;
  EXPECT_THROW(MeasurePredictiveSpread(f, t, options), std::invalid_argument);
  options.dims = 0;
  options.draws = 0;
  EXPECT_THROW(MeasurePredictiveSpread(f, t, options), std::domain_error);
}

}  // namespace
}  // namespace hpn::inference
