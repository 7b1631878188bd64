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
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/internal/json_fields.h"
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

struct LouoResult;

// A result's figures, as its record holds them: the means over operators of MSE / MSE_self
// and of each MSE, and each operator's own.
struct LouoFigures {
  struct Operator {
    int operator_id = 0;
    int single_other = 0;
    double mse_self = 0.0, mse_pooled_others = 0.0, mse_single_other = 0.0;
    double ratio_pooled_others = 0.0, ratio_single_other = 0.0;  // over mse_self

    static constexpr auto Fields() {
      using hpn::internal::JsonField;
      return std::tuple{JsonField{"operator", &Operator::operator_id}, JsonField{"single_other", &Operator::single_other},
                        JsonField{"mse_self", &Operator::mse_self},
                        JsonField{"mse_pooled_others", &Operator::mse_pooled_others},
                        JsonField{"mse_single_other", &Operator::mse_single_other},
                        JsonField{"ratio_pooled_others", &Operator::ratio_pooled_others},
                        JsonField{"ratio_single_other", &Operator::ratio_single_other}};
    }
  };
  double ratio_pooled_others = 0.0, ratio_single_other = 0.0;
  double mse_self = 0.0, mse_pooled_others = 0.0, mse_single_other = 0.0;
  std::vector<Operator> operators;

  static LouoFigures Of(const LouoResult& result);
  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    return std::tuple{JsonField{"ratios/pooled_others", &LouoFigures::ratio_pooled_others},
                      JsonField{"ratios/single_other", &LouoFigures::ratio_single_other},
                      JsonField{"mse/self", &LouoFigures::mse_self},
                      JsonField{"mse/pooled_others", &LouoFigures::mse_pooled_others},
                      JsonField{"mse/single_other", &LouoFigures::mse_single_other},
                      JsonField{"operators", &LouoFigures::operators}};
  }
};

struct LouoResult {
  std::vector<LouoOperator> operators;
  nlohmann::json ToJson() const { return hpn::internal::FieldsToJson(LouoFigures::Of(*this)); }
};

// Throws std::invalid_argument for fewer than two operators or an operator with fewer
// than two episodes.
LouoResult LeaveOneUserOut(const Dataset& data, const LouoOptions& options);

}  // namespace hpn::models

#endif  // HPN_MODELS_LOUO_H_
