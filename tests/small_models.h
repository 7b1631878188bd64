// A small arm7 world with briefly trained f, per-operator habits and a pooled habit model:
// real hpn models, fast enough for unit tests of the inference code.
#ifndef HPN_TESTS_SMALL_MODELS_H_
#define HPN_TESTS_SMALL_MODELS_H_

#include "hpn/inference/candidates.h"
#include "hpn/models/model_training.h"
#include "test_util.h"

namespace hpn::testing {

struct SmallModels {
  Dataset data = SmallArm7Dataset(3);
  models::DynamicsModel f;
  models::HabitModel g;
  models::HabitModel pooled;
  SmallModels() {
    // f well enough trained that the true successors are within its reach (inverse
    // dynamics then has an exact solution, as on a real corpus).
    models::DynamicsTraining t;
    t.train.epochs = 40;
    t.train.learning_rate = 3e-3;
    f = models::FitDynamicsModel(data, {models::DynamicsKind::kResidual, {16, 16}}, t).model;
    models::HabitTraining h;
    h.train.epochs = 5;
    g = models::FitHabitModel(data, {{8}}, h).model;
    pooled = models::FitHabitModel(data, {{8}, models::Activation::kTanh, true}, h).model;
  }
  // Candidates for the transitions of `pool` (which must outlive the sampler), aimed with f.
  inference::CandidateSampler Sampler(const TransitionTable& pool, const inference::CandidateOptions& options) const {
    return {pool, f, std::nullopt, inference::ActionGuess::FromMetadata(data.metadata), options};
  }
};

}  // namespace hpn::testing

#endif  // HPN_TESTS_SMALL_MODELS_H_
