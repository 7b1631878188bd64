// hpn/models/model_training.h: fitting f and g on a dataset (docs/method.md §1, §4).
//
// Both split the dataset's episodes into training and validation sets (the options'
// validation_fraction, seeded), fit the normalisers on the training set, minimise the
// regression objective with Adam (early stopping on the validation loss), and then fit
// the noise scale on the validation residuals, so the likelihood is calibrated on data
// the network did not see.
//
//   hpn::models::DynamicsTraining t;
//   t.train.seed = 0;
//   t.hinge.beta = 0.1;                       // optional wrong-action hinge
//   auto fit = hpn::models::FitDynamicsModel(data, {DynamicsKind::kResidual}, t);
#ifndef HPN_MODELS_MODEL_TRAINING_H_
#define HPN_MODELS_MODEL_TRAINING_H_

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>

#include "hpn/dataset.h"
#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/models/flows/flow_matching.h"
#include "hpn/models/habits/habit_model.h"
#include "hpn/models/networks/regression_objective.h"
#include "hpn/models/networks/trainer.h"
#include "hpn/progress.h"

namespace hpn::models {

struct DynamicsTraining {
  TrainOptions train;
  double hinge_beta = 0.0;     // 0 = off
  double hinge_margin = 1.0;   // in standardised squared-error units

  nlohmann::json ToJson() const;
};

struct DynamicsFit {
  DynamicsModel model;
  TrainSummary summary;
  double validation_mse = 0.0;  // mean |f(z, a) - z'|^2 on the validation episodes
  int64_t num_train = 0;
  int64_t num_validation = 0;
};

// Throws std::invalid_argument if the dataset has too few episodes to split.
DynamicsFit FitDynamicsModel(const Dataset& data, const DynamicsSpec& spec,
                             const DynamicsTraining& training);
// The same from the data's transitions alone (Dataset::Flatten, or ReadTransitionTable
// from an EpisodeStream), split by their episode ids as the Dataset form splits episodes:
// the same model. The table is consumed, so that only the split's copies stay.
DynamicsFit FitDynamicsModel(TransitionTable transitions, const DatasetMetadata& metadata, const DynamicsSpec& spec,
                             const DynamicsTraining& training);

struct HabitTraining {
  TrainOptions train;  // gaussian and mixture: epochs, batches, Adam, early stopping
  double any_operator_fraction = 0.25;  // pooled: share of samples given the "any" code
  // flow: flow matching (its seed is train.seed's, per operator as the networks'):
  // icfm (OT pairing would make x0 depend on the condition), path width 0.05 in the
  // actions' standard deviations, 3000 iterations of batch 256.
  FlowMatchingOptions flow = DefaultFlowTraining();

  static FlowMatchingOptions DefaultFlowTraining();
  // What each network's progress counts to: a flow's iterations, a network's epochs.
  int ProgressSteps(const HabitSpec& spec) const {
    return spec.density == HabitDensity::kFlow ? flow.iterations : train.epochs;
  }
  nlohmann::json ToJson() const;
};

struct HabitFit {
  HabitModel model;
  std::vector<TrainSummary> summaries;  // one per network
};

// Per-operator networks train concurrently, one per thread (each is its own problem with
// its own seed, so the model does not depend on the thread count); training.train.progress
// is then called from several threads, one call at a time, with TrainProgress::network set.
HabitFit FitHabitModel(const Dataset& data, const HabitSpec& spec, const HabitTraining& training);

// Operator k's noise summary from held-out transitions (one per column), as FitHabitModel
// fits it: the residuals around the point prediction, or a flow's held-out actions'
// spread. Throws as the model's PredictBatch.
densities::DiagonalGaussian HeldOutNoise(const HabitModel& model, int operator_id, const Eigen::MatrixXd& states,
                              const Eigen::MatrixXd& commands, const Eigen::MatrixXd& actions);

// The precision habits of `spec`'s density train in: `asked` (nullopt: the default,
// float32) for Gaussian habits; float64 for mixture and flow habits, whose fits have no
// float32 path (throws hpn::InvalidArgument on "precision" when float32 is asked for them).
Precision HabitPrecision(const HabitSpec& spec, std::optional<Precision> asked);

// One progress bar over `networks` networks trained at once: a TrainOptions::progress that
// counts each network's latest epoch into *bar. Calls must not overlap (FitHabitModel's do not).
std::function<void(const TrainProgress&)> ProgressOverNetworks(ProgressBar* bar, int networks);

}  // namespace hpn::models

#endif  // HPN_MODELS_MODEL_TRAINING_H_
