// hpn/models/habits/mixture_habits.h: mixture operator habits (docs/method.md §2),
//
//   a ~ sum_c w_c N(mu_c, diag sigma_c^2)
//
// with (w, mu, sigma) read off the network's output by a densities::MixtureHead (mixture_head.h):
// several modes, e.g. a pause beside a motion. Its point prediction (Predict,
// PredictBatch) is the mixture's mean and noise(k) a Gaussian fitted on the residuals
// around it, for the readouts that need a point (fingerprints, candidate generators); its
// likelihood is always the mixture's.
//
//   l_hab(k) = habits.LogLikelihood(k, states, commands, actions)
#ifndef HPN_MODELS_HABITS_MIXTURE_HABITS_H_
#define HPN_MODELS_HABITS_MIXTURE_HABITS_H_

#include <memory>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "hpn/densities/block_log_density.h"
#include "hpn/densities/block_predictor.h"
#include "hpn/densities/mixture_head.h"
#include "hpn/models/habits/habit_layout.h"
#include "hpn/models/networks/folded_predictor.h"
#include "hpn/models/networks/regression_network.h"

namespace hpn::models {

class MixtureHabits : public HabitLayout {
 public:
  MixtureHabits() = default;
  // Fresh networks drawn from rng; each head's floors spec.min_sigma in unit scales until
  // training sets them in the actions' units (set_mixture_head). Throws
  // std::invalid_argument as HabitLayout and for a spec whose density is not mixture.
  MixtureHabits(int state_dim, int command_dim, int action_dim, int num_operators, const HabitSpec& spec,
                std::mt19937_64& rng);

  const RegressionNetwork& network(int index) const { return networks_.at(index); }
  RegressionNetwork& mutable_network(int index) { return networks_.at(index); }
  const densities::MixtureHead& mixture_head(int index) const { return heads_.at(index); }
  void set_mixture_head(int index, densities::MixtureHead head);

  // Not the Gaussian the Habits concept assumes: HabitsView reads the density below.
  bool is_gaussian() const { return false; }

  // The mixture's mean of one sample; T may be ceres::Jet.
  template <typename T>
  void Predict(int operator_id, const T* state, const T* command, T* action) const {
    heads_[NetworkIndex(operator_id)].Mean(RawOutput(operator_id, state, command).data(), action);
  }
  Eigen::MatrixXd PredictBatch(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands) const;
  // The mean on column blocks in float or double (from copies: the predictor may outlive the model).
  template <typename Scalar>
  std::unique_ptr<densities::BlockPredictor<Scalar>> MakeBlockPredictor(int operator_id) const {
    const int index = NetworkIndex(operator_id);
    return densities::MakeFunctionPredictor<Scalar>([network = networks_[index], head = heads_[index],
                                          code = OperatorCode(operator_id)](const Eigen::MatrixXd& z,
                                                                            const Eigen::MatrixXd& u) {
      return head.MeanBlock(network.PredictBatch(WithCode(z, u, code)));
    });
  }

  // log p(action | state, command, k) of one sample, constants kept; T may be ceres::Jet.
  template <typename T>
  T LogDensity(int operator_id, const T* state, const T* command, const T* action) const {
    return heads_[NetworkIndex(operator_id)].LogDensity(RawOutput(operator_id, state, command).data(), action);
  }
  // An upper bound of LogDensity over every input, the head's (least-squares solvers
  // minimise bound - log p, hpn/inference/habit_factor.h).
  double LogDensityBound(int operator_id) const { return heads_[NetworkIndex(operator_id)].LogDensityBound(); }
  // log p(a | z, u, k) on column blocks, the network folded into Scalar, the head in double.
  template <typename Scalar>
  std::unique_ptr<densities::BlockLogDensity<Scalar>> MakeBlockLogDensity(int operator_id) const {
    const int index = NetworkIndex(operator_id);
    return std::make_unique<densities::MixtureBlockLogDensity<Scalar>>(
        MakeFoldedPredictor<Scalar>(networks_[index], OperatorCode(operator_id)), heads_[index]);
  }
  // One per column.
  Eigen::VectorXd LogLikelihood(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                                const Eigen::MatrixXd& actions) const;

 private:
  // The network's raw output [logits; means; log-scales] the head reads, of one sample and of a batch.
  template <typename T>
  std::vector<T> RawOutput(int operator_id, const T* state, const T* command) const {
    const int index = NetworkIndex(operator_id);
    const std::vector<T> x = NetworkInput(operator_id, state, command);
    std::vector<T> y(heads_[index].raw_dim());
    networks_[index].Predict(x.data(), y.data());
    return y;
  }
  Eigen::MatrixXd RawBatch(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands) const;

  std::vector<RegressionNetwork> networks_;
  std::vector<densities::MixtureHead> heads_;  // one per network
};

}  // namespace hpn::models

#endif  // HPN_MODELS_HABITS_MIXTURE_HABITS_H_
