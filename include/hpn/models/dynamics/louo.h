// hpn/models/dynamics/louo.h: leave-one-user-out physics (docs/method.md §3).
//
// For each operator k, k's episodes are split in half (seeded); the second half is k's
// test set. Three dynamics models are trained with the same spec and options:
//   self           on the first half of k's episodes
//   pooled_others  on every other operator's episodes
//   single_other   on operator (k + 1) mod K's episodes
// and tested on k's held-out half. The ratios are MSE / MSE_self; the paper sees pooled
// others at 0.38x (physics transfers across operators) and a single other at ~3.9x.
//
//   LouoResult r = LeaveOneUserOut(data, options);   r.ToJson()["ratios"]["pooled_others"]
#ifndef HPN_MODELS_LOUO_H_
#define HPN_MODELS_LOUO_H_

#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/models/model_training.h"

namespace hpn::models {

struct LouoOptions {
  DynamicsSpec spec{DynamicsKind::kResidual, {64, 64}};
  DynamicsTraining training = DefaultTraining();
  std::vector<int> operators;   // empty: every operator
  uint64_t seed = 0;
  std::function<void(int done, int total)> progress;  // after each trained model

  static DynamicsTraining DefaultTraining();  // 20 epochs
  nlohmann::json ToJson() const;
};

struct LouoOperator {
  int operator_id = 0;
  int single_other = 0;
  double mse_self = 0.0, mse_pooled_others = 0.0, mse_single_other = 0.0;
};

struct LouoResult {
  std::vector<LouoOperator> operators;
  // {"ratios": {"pooled_others", "single_other"} (means over operators of MSE / MSE_self),
  //  "mse": {...}, "operators": [...]}
  nlohmann::json ToJson() const;
};

// Throws std::invalid_argument for fewer than two operators or an operator with fewer
// than two episodes.
LouoResult LeaveOneUserOut(const Dataset& data, const LouoOptions& options);

}  // namespace hpn::models

#endif  // HPN_MODELS_LOUO_H_
