// hpn/models/habit_model.h: operator habits p(a | z, u, k), one density per operator
// (docs/method.md §1-2), of one of two kinds:
//
//   gaussian   a ~ N(g_k(z, u), S_k): the network predicts the mean, S_k is diagonal
//   mixture    a ~ sum_c w_c N(mu_c, diag sigma_c^2), with (w, mu, sigma) read off the
//              network's output by a MixtureHead (mixture_head.h): several modes, e.g. a
//              pause beside a motion
//   flow       a conditional flow per operator, p(a | z, u) through a velocity field on
//              [a; t; z; u] (flow_model.h), trained by flow matching: any shape of density
//
// A flow habit's density and point prediction need CVODES, which lives in hpn::inference:
// there a HabitsView of the model evaluates them (hpn/inference/flow_habits.h); this
// class stores and trains the flows, and its own evaluating members refuse a flow model.
//
//
//   per operator   K networks, g_k([z; u])
//   pooled         one network g([z; u; e_k]) with e_k the one-hot code of operator k
//                  among K + 1 codes; its first layer's columns for e_k are the operator
//                  embedding. The last code, kAnyOperator, stands for "an operator we do
//                  not know": training gives it a share of every operator's samples, so
//                  it is the pooled habit prior.
//
// A mixture model's point prediction (Predict, PredictBatch) is the mixture's mean and its
// noise(k) a Gaussian fitted on the residuals around it, for the readouts that need a
// point (fingerprints, candidate generators); its likelihood is always the mixture's.
//
//   l_hab(k) = log p(a | z, u, k) = model.LogLikelihood(k, states, commands, actions)
#ifndef HPN_MODELS_HABIT_MODEL_H_
#define HPN_MODELS_HABIT_MODEL_H_

#include <random>
#include <vector>

#include <Eigen/Core>

#include "hpn/internal/enum_names.h"
#include "hpn/models/block_log_density.h"
#include "hpn/models/block_predictor.h"
#include "hpn/models/diagonal_gaussian.h"
#include "hpn/models/flow_model.h"
#include "hpn/models/mixture_head.h"
#include "hpn/models/regression_network.h"

namespace hpn::models {

enum class HabitDensity { kGaussian, kMixture, kFlow };
HPN_ENUM_NAMES(HabitDensity, ParseHabitDensity, "habit density", {HabitDensity::kGaussian, "gaussian"},
               {HabitDensity::kMixture, "mixture"}, {HabitDensity::kFlow, "flow"})

struct HabitSpec {
  std::vector<int> hidden = {64, 64};
  Activation activation = Activation::kTanh;
  bool pooled = false;
  HabitDensity density = HabitDensity::kGaussian;
  int components = 3;       // mixture: C
  double min_sigma = 0.01;  // mixture: each component's scale floor, in standard deviations of the actions
  double flow_tolerance = 1e-5;  // flow: CVODE's rtol = atol when its log-density is solved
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
  // Rows of Inputs(): [z; u], and a pooled model's K + 1 operator code rows.
  int input_dim() const { return state_dim_ + command_dim_ + (spec_.pooled ? num_operators_ + 1 : 0); }
  const HabitSpec& spec() const { return spec_; }
  bool pooled() const { return spec_.pooled; }
  HabitDensity density() const { return spec_.density; }
  bool is_gaussian() const { return spec_.density == HabitDensity::kGaussian; }
  bool is_mixture() const { return spec_.density == HabitDensity::kMixture; }
  bool is_flow() const { return spec_.density == HabitDensity::kFlow; }

  // Networks (flows for a flow model): K of them per operator, one pooled.
  int num_networks() const { return static_cast<int>(is_flow() ? flows_.size() : networks_.size()); }
  const RegressionNetwork& network(int index) const { return networks_.at(index); }
  RegressionNetwork& mutable_network(int index) { return networks_.at(index); }

  // A flow model's flow `index`: p(a | [z; u] or [z; u; e_k]).
  const FlowModel& flow(int index) const { return flows_.at(index); }
  FlowModel& mutable_flow(int index) { return flows_.at(index); }

  // A mixture model's head of network `index` (its floors are set by training).
  const MixtureHead& mixture_head(int index) const { return heads_.at(index); }
  void set_mixture_head(int index, MixtureHead head);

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
  // The network inputs after [z; u]: empty per operator, the one-hot code of operator k
  // (kAnyOperator: the last of K + 1) for a pooled model.
  Eigen::VectorXd OperatorCode(int operator_id) const;

  Eigen::MatrixXd PredictBatch(int operator_id, const Eigen::MatrixXd& states,
                               const Eigen::MatrixXd& commands) const;

  // The point prediction of one sample (the mean); T may be ceres::Jet (derivatives
  // w.r.t. state and command).
  template <typename T>
  void Predict(int operator_id, const T* state, const T* command, T* action) const {
    RefuseFlow("HabitModel::Predict");
    const int index = NetworkIndex(operator_id);
    const std::vector<T> x = NetworkInput(operator_id, state, command);
    if (is_gaussian()) {
      networks_[index].Predict(x.data(), action);
      return;
    }
    std::vector<T> y(heads_[index].raw_dim());
    networks_[index].Predict(x.data(), y.data());
    heads_[index].Mean(y.data(), action);
  }

  // log p(action | state, command, k) of one sample, constants kept; T may be ceres::Jet.
  template <typename T>
  T LogDensity(int operator_id, const T* state, const T* command, const T* action) const;
  // An upper bound of LogDensity over every input: the Gaussian's log-normaliser, the
  // mixture head's bound (least-squares solvers minimise bound - log p, factors.h); +inf
  // for a flow, whose density has no bound.
  double LogDensityBound(int operator_id) const;

  // The mean on column blocks (states, commands) in float or double: folded for a
  // Gaussian model, the mixture's mean otherwise.
  template <typename Scalar>
  std::unique_ptr<BlockPredictor<Scalar>> MakeBlockPredictor(int operator_id) const {
    RefuseFlow("HabitModel::MakeBlockPredictor");
    if (is_gaussian()) {
      return MakeFoldedPredictor<Scalar>(networks_[NetworkIndex(operator_id)], OperatorCode(operator_id));
    }
    // The mixture's mean, from copies of the network, head and code (the predictor may outlive the model).
    const int index = NetworkIndex(operator_id);
    return MakeFunctionPredictor<Scalar>([network = networks_[index], head = heads_[index],
                                          code = OperatorCode(operator_id)](const Eigen::MatrixXd& z,
                                                                            const Eigen::MatrixXd& u) {
      Eigen::MatrixXd x(z.rows() + u.rows() + code.size(), z.cols());
      x << z, u, code.replicate(1, z.cols());
      return head.MeanBlock(network.PredictBatch(x));
    });
  }
  // log p(a | z, u, k) on column blocks: the batched scorer's evaluation of operator k's
  // habit (or kAnyOperator's), its network folded into Scalar.
  template <typename Scalar>
  std::unique_ptr<BlockLogDensity<Scalar>> MakeBlockLogDensity(int operator_id) const {
    RefuseFlow("HabitModel::MakeBlockLogDensity");
    const int index = NetworkIndex(operator_id);
    auto folded = MakeFoldedPredictor<Scalar>(networks_[index], OperatorCode(operator_id));
    if (is_gaussian()) return std::make_unique<GaussianBlockLogDensity<Scalar>>(std::move(folded), noise(operator_id));
    return std::make_unique<MixtureBlockLogDensity<Scalar>>(std::move(folded), heads_[index]);
  }

  // log p(action | state, command, k), one per column.
  Eigen::VectorXd LogLikelihood(int operator_id, const Eigen::MatrixXd& states,
                                const Eigen::MatrixXd& commands,
                                const Eigen::MatrixXd& actions) const;

 private:
  void CheckOperator(const char* function, int operator_id) const;
  // Throws std::logic_error for a flow model (its evaluation is hpn::inference's).
  void RefuseFlow(const char* function) const;
  template <typename T>
  std::vector<T> NetworkInput(int operator_id, const T* state, const T* command) const {
    std::vector<T> x(state, state + state_dim_);
    x.insert(x.end(), command, command + command_dim_);
    for (double c : OperatorCode(operator_id)) x.push_back(T(c));
    return x;
  }

  int state_dim_ = 0;
  int command_dim_ = 0;
  int action_dim_ = 0;
  int num_operators_ = 0;
  HabitSpec spec_;
  std::vector<RegressionNetwork> networks_;
  std::vector<DiagonalGaussian> noise_;  // K entries, plus kAnyOperator's when pooled
  std::vector<MixtureHead> heads_;       // mixture: one per network
  std::vector<FlowModel> flows_;         // flow: one per network, in place of the networks
};

template <typename T>
T HabitModel::LogDensity(int operator_id, const T* state, const T* command, const T* action) const {
  RefuseFlow("HabitModel::LogDensity");
  const int index = NetworkIndex(operator_id);
  const std::vector<T> x = NetworkInput(operator_id, state, command);
  if (!is_gaussian()) {
    std::vector<T> y(heads_[index].raw_dim());
    networks_[index].Predict(x.data(), y.data());
    return heads_[index].LogDensity(y.data(), action);
  }
  std::vector<T> r(action_dim_);
  networks_[index].Predict(x.data(), r.data());
  for (int i = 0; i < action_dim_; ++i) r[i] = action[i] - r[i];  // r = a - g_k(z, u)
  return noise(operator_id).LogDensityOfResidual(r.data());
}

}  // namespace hpn::models

#endif  // HPN_MODELS_HABIT_MODEL_H_
