#include "hpn/inference/predictive_spread.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <vector>

#include "hpn/internal/check.h"
#include "hpn/rng.h"
#include "hpn/statistics.h"

namespace hpn::inference {

namespace {

// mean_j Var_s[predictions(j, s)] + mean_j sigma_j^2 over the first `dims` rows.
double PooledVariance(const Eigen::MatrixXd& predictions, const Eigen::VectorXd& sigma, int dims) {
  const Eigen::MatrixXd top = predictions.topRows(dims);
  const Eigen::VectorXd mean = top.rowwise().mean();
  const double action_part = (top.colwise() - mean).array().square().rowwise().mean().mean();
  return action_part + sigma.head(dims).array().square().mean();
}

}  // namespace

void PredictiveSpreadOptions::Validate() const {
  constexpr const char* kFunction = "PredictiveSpreadOptions";
  internal::CheckPositive(kFunction, "states", states);
  internal::CheckPositive(kFunction, "draws", draws);
  internal::CheckNonNegative(kFunction, "noise_scale", noise_scale);
  internal::CheckNonNegative(kFunction, "dims", dims);
}

nlohmann::json PredictiveSpreadOptions::ToJson() const {
  return {{"states", states}, {"draws", draws}, {"noise_scale", noise_scale}, {"dims", dims}, {"seed", seed}};
}

PredictiveSpread MeasurePredictiveSpread(DynamicsView f, const TransitionTable& data,
                                         const PredictiveSpreadOptions& options) {
  constexpr const char* kFunction = "MeasurePredictiveSpread";
  options.Validate();
  const int64_t n = data.size();
  if (n < 2) internal::ThrowInvalidArgument(kFunction, "data", "has " + std::to_string(n) + " transitions, but needs 2.");
  const int dims = options.dims == 0 ? f.state_dim() : options.dims;
  if (dims > f.state_dim()) {
    internal::ThrowInvalidArgument(kFunction, "dims", "is " + std::to_string(dims) + ", but the state has " +
                                                          std::to_string(f.state_dim()) + ".");
  }
  // The same task and phase: what else was done at this point of this task.
  std::map<std::pair<int, int>, std::vector<int64_t>> by_phase;
  for (int64_t i = 0; i < n; ++i) by_phase[{data.task_ids[i], data.phases[i]}].push_back(i);
  const Eigen::VectorXd action_std = RowMeanAndPopulationStd(data.actions).std;
  const Eigen::VectorXd& sigma = f.noise().sigma();

  std::mt19937_64 rng(options.seed);
  std::vector<int64_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  Shuffle(order, rng);
  order.resize(std::min<int64_t>(n, options.states));

  PredictiveSpread out;
  const int s = options.draws;
  Eigen::MatrixXd states(f.state_dim(), s), actions(f.action_dim(), s);
  for (const int64_t i : order) {
    const std::vector<int64_t>& same_phase = by_phase[{data.task_ids[i], data.phases[i]}];
    if (same_phase.size() < 2) {
      ++out.states_without_mixture;
      continue;
    }
    states = data.states.col(i).replicate(1, s);
    for (int d = 0; d < s; ++d) {
      int64_t j = i;
      while (j == i) j = same_phase[UniformIndex(rng, same_phase.size())];
      actions.col(d) = data.actions.col(j);
    }
    out.habit_mixture += PooledVariance(f.PredictBatch(states, actions), sigma, dims);
    for (int d = 0; d < s; ++d) {
      for (int k = 0; k < actions.rows(); ++k) {
        actions(k, d) = data.actions(k, i) + options.noise_scale * action_std[k] * StandardNormal(rng);
      }
    }
    out.true_action += PooledVariance(f.PredictBatch(states, actions), sigma, dims);
    out.idle += PooledVariance(f.PredictBatch(states.leftCols(1), Eigen::MatrixXd::Zero(f.action_dim(), 1)), sigma, dims);
    ++out.states;
  }
  if (out.states > 0) {
    out.habit_mixture /= out.states;
    out.true_action /= out.states;
    out.idle /= out.states;
  }
  return out;
}

}  // namespace hpn::inference
