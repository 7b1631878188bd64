// hpn/models/habit_model.h: operator habits g_k(state, command) -> action, with a
// diagonal Gaussian noise S_k per operator (docs/method.md §1-2).
//
//   per operator   K networks, g_k([z; u])
//   pooled         one network g([z; u; e_k]) with e_k the one-hot code of operator k
//                  among K + 1 codes; its first layer's columns for e_k are the operator
//                  embedding. The last code, kAnyOperator, stands for "an operator we do
//                  not know": training gives it a share of every operator's samples, so
//                  it is the pooled habit prior.
//
//   l_hab(k) = log N(a; g_k(z, u), S_k) = model.LogLikelihood(k, states, commands, actions)
#ifndef HPN_MODELS_HABIT_MODEL_H_
#define HPN_MODELS_HABIT_MODEL_H_

#include <random>
#include <vector>

#include <Eigen/Core>

#include "hpn/models/block_predictor.h"
#include "hpn/models/diagonal_gaussian.h"
#include "hpn/models/regression_network.h"

namespace hpn::models {

struct HabitSpec {
  std::vector<int> hidden = {64, 64};
  Activation activation = Activation::kTanh;
  bool pooled = false;
};

class HabitModel {
 public:
  // The operator id that selects the pooled prior of a pooled model.
  static constexpr int kAnyOperator = -1;

  HabitModel() = default;
  HabitModel(int state_dim, int command_dim, int action_dim, int num_operators,
             const HabitSpec& spec, std::mt19937_64& rng);

  int state_dim() const { return state_dim_; }
  int command_dim() const { return command_dim_; }
  int action_dim() const { return action_dim_; }
  int num_operators() const { return num_operators_; }
  const HabitSpec& spec() const { return spec_; }
  bool pooled() const { return spec_.pooled; }

  // Networks: K of them per operator, one pooled.
  int num_networks() const { return static_cast<int>(networks_.size()); }
  const RegressionNetwork& network(int index) const { return networks_.at(index); }
  RegressionNetwork& mutable_network(int index) { return networks_.at(index); }

  // Noise of operator k (0..K-1), or of kAnyOperator for a pooled model.
  const DiagonalGaussian& noise(int operator_id) const;
  void set_noise(int operator_id, DiagonalGaussian noise);

  // The network inputs for operator k: [z; u] or [z; u; e_k]. Throws
  // std::invalid_argument for an operator the model does not know.
  Eigen::MatrixXd Inputs(int operator_id, const Eigen::MatrixXd& states,
                         const Eigen::MatrixXd& commands) const;
  // The same into a preallocated matrix (resized if its shape differs), so a hot loop
  // can reuse its memory.
  void FillInputs(int operator_id, const Eigen::Ref<const Eigen::MatrixXd>& states,
                  const Eigen::Ref<const Eigen::MatrixXd>& commands, Eigen::MatrixXd* inputs) const;
  // Which network serves operator k.
  int NetworkIndex(int operator_id) const;

  Eigen::MatrixXd PredictBatch(int operator_id, const Eigen::MatrixXd& states,
                               const Eigen::MatrixXd& commands) const;

  // One sample; T may be ceres::Jet (derivatives w.r.t. state and command).
  template <typename T>
  void Predict(int operator_id, const T* state, const T* command, T* action) const {
    const int index = NetworkIndex(operator_id);
    std::vector<T> x(state, state + state_dim_);
    x.insert(x.end(), command, command + command_dim_);
    for (double c : OperatorCode(operator_id)) x.push_back(T(c));
    networks_[index].Predict(x.data(), action);
  }

  // g_k on column blocks (states, commands) in float or double, folded: the batched
  // scorer's evaluation of operator k's habit (or kAnyOperator's).
  template <typename Scalar>
  std::unique_ptr<BlockPredictor<Scalar>> MakeBlockPredictor(int operator_id) const {
    return MakeFoldedPredictor<Scalar>(networks_[NetworkIndex(operator_id)], OperatorCode(operator_id));
  }

  // log N(action; g_k(state, command), S_k), one per column.
  Eigen::VectorXd LogLikelihood(int operator_id, const Eigen::MatrixXd& states,
                                const Eigen::MatrixXd& commands,
                                const Eigen::MatrixXd& actions) const;

 private:
  void CheckOperator(const char* function, int operator_id) const;
  // The network inputs after [z; u]: empty per operator, the one-hot code of operator k
  // (kAnyOperator: the last of K + 1) for a pooled model.
  Eigen::VectorXd OperatorCode(int operator_id) const;

  int state_dim_ = 0;
  int command_dim_ = 0;
  int action_dim_ = 0;
  int num_operators_ = 0;
  HabitSpec spec_;
  std::vector<RegressionNetwork> networks_;
  std::vector<DiagonalGaussian> noise_;  // K entries, plus kAnyOperator's when pooled
};

}  // namespace hpn::models

#endif  // HPN_MODELS_HABIT_MODEL_H_
