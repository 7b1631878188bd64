#include "hpn/models/dynamics/adaptation.h"

#include <limits>
#include <numeric>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/rng.h"
#include "hpn/split.h"

namespace hpn::models {

TrainOptions AdaptationOptions::DefaultTrainOptions() {
  TrainOptions t;
  t.epochs = 400;
  t.batch_size = 256;
  t.learning_rate = 3e-3;
  t.validation_fraction = 0.0;
  return t;
}

nlohmann::json AdaptationOptions::ToJson() const {
  nlohmann::json adam = train.ToJson();
  adam["precision"] = ToString(Precision::kFloat64);  // the adaptation objective has no float32 path
  adam.erase("block_columns");                        // nor column blocks
  return {{"regime", ToString(regime)},
          {"interface_hidden", interface_hidden},
          {"interface_activation", ToString(interface_activation)},
          {"action_weight", action_weight},
          {"train", adam}};
}

Eigen::MatrixXd InterfaceInputs(const TransitionTable& t) {
  Eigen::MatrixXd x(t.states.rows() + t.commands.rows(), t.size());
  x << t.states, t.commands;
  return x;
}

RegressionNetwork MakeInterface(const TransitionTable& shots, const AdaptationOptions& options, std::mt19937_64& rng) {
  const int dz = static_cast<int>(shots.states.rows()), du = static_cast<int>(shots.commands.rows());
  MlpSpec spec{{dz + du}, options.interface_activation};
  spec.widths.insert(spec.widths.end(), options.interface_hidden.begin(), options.interface_hidden.end());
  spec.widths.push_back(static_cast<int>(shots.actions.rows()));
  RegressionNetwork g(spec, 0, rng);
  g.FitNormalizers(InterfaceInputs(shots), shots.actions, dz + du);
  return g;
}

namespace {

// L of the header, over the blocks {f parameters, g parameters}.
class AdaptationObjective : public Objective {
 public:
  // physics = false: the action term alone (behaviour cloning), f untouched.
  AdaptationObjective(DynamicsModel* f, RegressionNetwork* g, const TransitionTable& shots,
                      double action_weight, bool physics)
      : f_(f), g_(g), shots_(shots), g_inputs_(InterfaceInputs(shots)), w_(action_weight), physics_(physics) {}

  double Evaluate(const std::vector<int64_t>& batch,
                  std::vector<Eigen::VectorXd>* gradients) override {
    const int64_t n = static_cast<int64_t>(batch.size());
    const int dz = f_->state_dim(), da = f_->action_dim();
    x_.resize(g_inputs_.rows(), n);
    z_.resize(dz, n);
    next_.resize(dz, n);
    a_.resize(da, n);
    for (int64_t i = 0; i < n; ++i) {
      x_.col(i) = g_inputs_.col(batch[i]);
      z_.col(i) = shots_.states.col(batch[i]);
      next_.col(i) = shots_.next_states.col(batch[i]);
      a_.col(i) = shots_.actions.col(batch[i]);
    }
    const Eigen::MatrixXd& action = g_->ForwardBatch(x_, &g_ws_);
    const Eigen::ArrayXd g_scale2 = g_->output_normalizer().scale.array().square();
    const Eigen::MatrixXd r_action = action - a_;
    if (!physics_) {
      const double loss = (r_action.array().square().colwise() / g_scale2).sum() / (da * n);
      (*gradients)[0].setZero();
      g_->BackwardBatch((2.0 / (da * n)) * (r_action.array().colwise() / g_scale2).matrix(), &g_ws_,
                        &(*gradients)[1], nullptr);
      return loss;
    }
    const Eigen::MatrixXd& predicted = f_->network().ForwardBatch(
        DynamicsModel::Inputs(z_, action), &f_ws_);
    const Eigen::ArrayXd f_scale2 = f_->network().output_normalizer().scale.array().square();
    const Eigen::MatrixXd r_state = predicted - next_;
    const double loss =
        (r_state.array().square().colwise() / f_scale2).sum() / (dz * n) +
        w_ * (r_action.array().square().colwise() / g_scale2).sum() / (da * n);

    // Back through f (its block, and its action input), then through g.
    const Eigen::MatrixXd d_state = (2.0 / (dz * n)) * (r_state.array().colwise() / f_scale2).matrix();
    f_->network().BackwardBatch(d_state, &f_ws_, &(*gradients)[0], &f_input_gradient_);
    const Eigen::MatrixXd d_action =
        f_input_gradient_.bottomRows(da) +
        (2.0 * w_ / (da * n)) * (r_action.array().colwise() / g_scale2).matrix();
    g_->BackwardBatch(d_action, &g_ws_, &(*gradients)[1], nullptr);
    return loss;
  }

  double ValidationLoss() override { return std::numeric_limits<double>::quiet_NaN(); }

 private:
  DynamicsModel* f_;
  RegressionNetwork* g_;
  const TransitionTable& shots_;
  const Eigen::MatrixXd g_inputs_;
  double w_;
  bool physics_;
  Eigen::MatrixXd x_, z_, next_, a_, f_input_gradient_;
  RegressionNetwork::Workspace f_ws_, g_ws_;
};

double InterfaceMse(const DynamicsModel& f, const RegressionNetwork& g, const TransitionTable& t) {
  if (t.size() == 0) return 0.0;
  const Eigen::MatrixXd action = g.PredictBatch(InterfaceInputs(t));
  return (f.PredictBatch(t.states, action) - t.next_states).colwise().squaredNorm().mean();
}

}  // namespace

AdaptationSets MakeAdaptationSets(const Dataset& data, int operator_id, int shots,
                                  uint64_t seed) {
  constexpr const char* kFunction = "MakeAdaptationSets";
  hpn::internal::CheckPositive(kFunction, "shots", shots);
  const Dataset mine =
      Filter(data, [operator_id](const Episode& e) { return e.operator_id == operator_id; });
  if (mine.episodes.size() < 2) {
    hpn::internal::ThrowInvalidArgument(
        kFunction, "operator " + std::to_string(operator_id) + " has " +
                       std::to_string(mine.episodes.size()) +
                       " episode(s), but needs at least 2 (shots and held-out).");
  }
  const DatasetSplit split = Split(mine, SplitAxis::kEpisode, 0.5, seed);
  const TransitionTable pool = split.train.Flatten();
  if (shots > pool.size()) {
    hpn::internal::ThrowInvalidArgument(kFunction, "shots",
                                        "is " + std::to_string(shots) + ", but only " + std::to_string(pool.size()) +
                                            " transitions of the operator are available for shots.");
  }
  std::vector<int64_t> chosen(pool.size());
  std::iota(chosen.begin(), chosen.end(), 0);
  std::mt19937_64 rng(DeriveSeed(seed, 11));
  Shuffle(chosen, rng);
  chosen.resize(shots);
  return {pool.Select(chosen), split.test.Flatten()};
}

AdaptationResult Adapt(const DynamicsModel& pretrained, const TransitionTable& shots,
                       const TransitionTable& heldout, const AdaptationOptions& options) {
  constexpr const char* kFunction = "Adapt";
  options.train.Validate();
  if (shots.size() == 0) hpn::internal::ThrowInvalidArgument(kFunction, "there are no shots.");
  hpn::internal::CheckSizeMatch(kFunction, "shots.states.rows()", shots.states.rows(),
                                "the dynamics' state_dim()", pretrained.state_dim());
  hpn::internal::CheckSizeMatch(kFunction, "shots.actions.rows()", shots.actions.rows(),
                                "the dynamics' action_dim()", pretrained.action_dim());
  hpn::internal::CheckNonNegative(kFunction, "action_weight", options.action_weight);
  hpn::internal::CheckAllFinite(kFunction, "shots.states", shots.states);
  hpn::internal::CheckAllFinite(kFunction, "shots.actions", shots.actions);
  hpn::internal::CheckAllFinite(kFunction, "shots.next_states", shots.next_states);
  hpn::internal::CheckAllFinite(kFunction, "shots.commands", shots.commands);

  const int dz = pretrained.state_dim(), da = pretrained.action_dim();
  std::mt19937_64 rng(DeriveSeed(options.train.seed, 7));
  AdaptationResult result;
  if (options.regime == AdaptationRegime::kScratch) {
    result.dynamics = DynamicsModel(dz, da, pretrained.spec(), rng);
    result.dynamics.mutable_network().FitNormalizers(
        DynamicsModel::Inputs(shots.states, shots.actions), shots.next_states, dz + da);
    result.dynamics.set_noise(pretrained.noise());
  } else {
    result.dynamics = pretrained;
  }
  result.interface = MakeInterface(shots, options, rng);

  const bool clone = options.regime == AdaptationRegime::kClone;
  AdaptationObjective objective(&result.dynamics, &result.interface, shots, options.action_weight, !clone);
  const bool freeze = options.regime == AdaptationRegime::kFreeze || clone;
  result.summary = MinimizeWithAdam(
      {{&result.dynamics.mutable_network().mutable_mlp().mutable_parameters(), freeze},
       {&result.interface.mutable_mlp().mutable_parameters(), false}},
      shots.size(), objective, options.train);
  result.heldout_mse = InterfaceMse(result.dynamics, result.interface, heldout);
  result.clean_physics_mse =
      heldout.size() ? result.dynamics.MeanSquaredError(heldout.states, heldout.actions,
                                                        heldout.next_states)
                     : 0.0;
  return result;
}

double InterfaceRolloutMse(const DynamicsModel& f, const RegressionNetwork& g, const TransitionTable& t, int horizon,
                           int64_t* windows) {
  hpn::internal::CheckPositive("InterfaceRolloutMse", "horizon", horizon);
  // Window starts: `horizon` columns of one episode with consecutive steps.
  std::vector<int64_t> starts;
  for (int64_t i = 0; i + horizon <= t.size(); ++i) {
    bool consecutive = true;
    for (int k = 1; k < horizon && consecutive; ++k) {
      consecutive = t.episode_ids[i + k] == t.episode_ids[i] && t.steps[i + k] == t.steps[i] + k;
    }
    if (consecutive) starts.push_back(i);
  }
  if (windows != nullptr) *windows = static_cast<int64_t>(starts.size());
  if (starts.empty()) return std::numeric_limits<double>::quiet_NaN();  // no window: undefined, not perfect
  const int64_t n = static_cast<int64_t>(starts.size());
  Eigen::MatrixXd z(t.states.rows(), n), u(t.commands.rows(), n), truth(t.states.rows(), n);
  for (int64_t w = 0; w < n; ++w) z.col(w) = t.states.col(starts[w]);
  for (int k = 0; k < horizon; ++k) {
    for (int64_t w = 0; w < n; ++w) u.col(w) = t.commands.col(starts[w] + k);
    Eigen::MatrixXd x(z.rows() + u.rows(), n);
    x << z, u;
    z = f.PredictBatch(z, g.PredictBatch(x));
  }
  for (int64_t w = 0; w < n; ++w) truth.col(w) = t.next_states.col(starts[w] + horizon - 1);
  return (z - truth).colwise().squaredNorm().mean();
}

}  // namespace hpn::models
