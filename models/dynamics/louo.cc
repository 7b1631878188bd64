#include "hpn/models/dynamics/louo.h"

#include <string>

#include "hpn/internal/check.h"
#include "hpn/rng.h"
#include "hpn/split.h"

namespace hpn::models {

DynamicsTraining LouoOptions::DefaultTraining() {
  DynamicsTraining t;
  t.train.epochs = 20;
  return t;
}

nlohmann::json LouoOptions::ToJson() const {
  return {{"kind", ToString(spec.kind)}, {"hidden", spec.hidden}, {"training", training.ToJson()},
          {"operators", operators}, {"seed", seed}};
}

LouoFigures LouoFigures::Of(const LouoResult& result) {
  LouoFigures f;
  double others = 0.0, single = 0.0, self = 0.0, mse_others = 0.0, mse_single = 0.0;
  for (const LouoOperator& o : result.operators) {
    others += o.mse_pooled_others / o.mse_self;
    single += o.mse_single_other / o.mse_self;
    self += o.mse_self;
    mse_others += o.mse_pooled_others;
    mse_single += o.mse_single_other;
    f.operators.push_back({o.operator_id, o.single_other, o.mse_self, o.mse_pooled_others, o.mse_single_other,
                           o.mse_pooled_others / o.mse_self, o.mse_single_other / o.mse_self});
  }
  const double n = static_cast<double>(result.operators.size());
  f.ratio_pooled_others = others / n;
  f.ratio_single_other = single / n;
  f.mse_self = self / n;
  f.mse_pooled_others = mse_others / n;
  f.mse_single_other = mse_single / n;
  return f;
}

LouoResult LeaveOneUserOut(const Dataset& data, const LouoOptions& options) {
  constexpr const char* kFunction = "LeaveOneUserOut";
  const int k_total = data.metadata.num_operators();
  if (k_total < 2) hpn::internal::ThrowInvalidArgument(kFunction, "needs at least two operators.");
  std::vector<int> operators = options.operators;
  if (operators.empty()) {
    for (int k = 0; k < k_total; ++k) operators.push_back(k);
  }
  const auto of = [&](int k) { return Filter(data, [k](const Episode& e) { return e.operator_id == k; }); };
  LouoResult result;
  int done = 0;
  const int total = 3 * static_cast<int>(operators.size());
  for (int k : operators) {
    if (k < 0 || k >= k_total) {
      hpn::internal::ThrowInvalidArgument(kFunction, "operator " + std::to_string(k) + " is not in the dataset.");
    }
    const Dataset mine = of(k);
    if (mine.episodes.size() < 2) {
      hpn::internal::ThrowInvalidArgument(kFunction, "operator " + std::to_string(k) + " has fewer than 2 episodes.");
    }
    const DatasetSplit halves = Split(mine, SplitAxis::kEpisode, 0.5, DeriveSeed(options.seed, k));
    const TransitionTable test = halves.test.Flatten();
    LouoOperator r;
    r.operator_id = k;
    r.single_other = (k + 1) % k_total;
    DynamicsTraining training = options.training;
    training.train.seed = DeriveSeed(options.seed, 100 + k);
    const auto mse = [&](const Dataset& train) {
      const DynamicsModel f = FitDynamicsModel(train, options.spec, training).model;
      if (options.progress) options.progress(++done, total);
      return f.MeanSquaredError(test.states, test.actions, test.next_states);
    };
    r.mse_self = mse(halves.train);
    r.mse_pooled_others = mse(Filter(data, [k](const Episode& e) { return e.operator_id != k; }));
    r.mse_single_other = mse(of(r.single_other));
    result.operators.push_back(r);
  }
  return result;
}

}  // namespace hpn::models
