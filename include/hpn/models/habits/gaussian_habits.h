// hpn/models/habits/gaussian_habits.h: Gaussian operator habits (docs/method.md §2),
//
//   a ~ N(g_k(z, u), S_k)
//
// the network predicts the mean, S_k = noise(k) is diagonal. Its density is the one the
// Habits concept assumes (hpn/inference/model_concepts.h), so it offers no density of
// its own: a HabitsView reads it through Predict and noise(k).
//
//   l_hab(k) = habits.LogLikelihood(k, states, commands, actions)
#ifndef HPN_MODELS_HABITS_GAUSSIAN_HABITS_H_
#define HPN_MODELS_HABITS_GAUSSIAN_HABITS_H_

#include <memory>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "hpn/densities/block_predictor.h"
#include "hpn/models/habits/habit_layout.h"
#include "hpn/models/networks/folded_predictor.h"
#include "hpn/models/networks/regression_network.h"

namespace hpn::models {

class GaussianHabits : public HabitLayout {
 public:
  GaussianHabits() = default;
  // Fresh networks drawn from rng, unit noise. Throws std::invalid_argument as HabitLayout
  // and for a spec whose density is not gaussian.
  GaussianHabits(int state_dim, int command_dim, int action_dim, int num_operators, const HabitSpec& spec,
                 std::mt19937_64& rng);

  const RegressionNetwork& network(int index) const { return networks_.at(index); }
  RegressionNetwork& mutable_network(int index) { return networks_.at(index); }

  // g_k(z, u) of one sample; T may be ceres::Jet (derivatives w.r.t. state and command).
  template <typename T>
  void Predict(int operator_id, const T* state, const T* command, T* action) const {
    const std::vector<T> x = NetworkInput(operator_id, state, command);
    networks_[NetworkIndex(operator_id)].Predict(x.data(), action);
  }
  Eigen::MatrixXd PredictBatch(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands) const;
  // The mean on column blocks in float or double, the network folded with operator k's code.
  template <typename Scalar>
  std::unique_ptr<densities::BlockPredictor<Scalar>> MakeBlockPredictor(int operator_id) const {
    return MakeFoldedPredictor<Scalar>(networks_[NetworkIndex(operator_id)], OperatorCode(operator_id));
  }
  // log N(a; g_k(z, u), S_k), one per column.
  Eigen::VectorXd LogLikelihood(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                                const Eigen::MatrixXd& actions) const;

 private:
  std::vector<RegressionNetwork> networks_;
};

}  // namespace hpn::models

#endif  // HPN_MODELS_HABITS_GAUSSIAN_HABITS_H_
