// hpn/models/dynamics/adaptation.h: the freeze / finetune / scratch protocol (docs/method.md §4).
//
// A thin interface g: [z; u] -> a (one hidden layer of 32 by default) is fitted on N adaptation
// transitions of a held-out operator or task, through the physics f:
//
//   L = mean_i  |(f(z_i, g(z_i, u_i)) - z'_i) / s_f|^2 / d_z
//       + w * mean_i |(g(z_i, u_i) - a_i) / s_a|^2 / d_a          (where a is recorded)
//
// with s_f, s_a the output scales of f and g. The three regimes differ only in where
// f starts and whether its parameter block is held constant:
//
//   freeze     f = f*, constant           finetune   f from f*, trained with g
//   scratch    f from random initialisation (normalisers from the N shots), trained
//
// One code path (MinimizeWithAdam over the blocks {f, g}); freezing is the `constant`
// flag on f's block. A fourth regime is the host-boundary baseline:
//
//   clone      g by behaviour cloning alone (the action term, weight 1): f is never read
//              and stays f*
//
//   AdaptationOptions options;
//   options.regime = AdaptationRegime::kFreeze;
//   AdaptationResult r = Adapt(f_star, shots, heldout, options);
//   r.heldout_mse;          // mean |f(z, g(z, u)) - z'|^2 on the held-out transitions
//   r.clean_physics_mse;    // mean |f(z, a) - z'|^2 with the true (clean) actions
#ifndef HPN_MODELS_ADAPTATION_H_
#define HPN_MODELS_ADAPTATION_H_

#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/internal/enum_names.h"
#include "hpn/dataset.h"
#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/models/networks/regression_network.h"
#include "hpn/models/networks/trainer.h"

namespace hpn::models {

enum class AdaptationRegime { kFreeze, kFinetune, kScratch, kClone };

HPN_ENUM_NAMES(AdaptationRegime, ParseAdaptationRegime, "regime", {AdaptationRegime::kFreeze, "freeze"}, {AdaptationRegime::kFinetune, "finetune"}, {AdaptationRegime::kScratch, "scratch"}, {AdaptationRegime::kClone, "clone"})

struct AdaptationOptions {
  AdaptationRegime regime = AdaptationRegime::kFreeze;
  std::vector<int> interface_hidden = {32};  // empty: g is linear
  Activation interface_activation = Activation::kTanh;
  double action_weight = 1.0;              // w; 0 ignores recorded actions
  TrainOptions train = DefaultTrainOptions();

  // Full-batch Adam for a few hundred steps, no validation split: N is small.
  static TrainOptions DefaultTrainOptions();
  nlohmann::json ToJson() const;
};

struct AdaptationResult {
  DynamicsModel dynamics;        // f after adaptation (f* itself under freeze)
  RegressionNetwork interface;   // g
  TrainSummary summary;
  double heldout_mse = 0.0;
  double clean_physics_mse = 0.0;
};

// The held-out-operator protocol: operator K's episodes are split in half (seeded);
// `shots` transitions drawn from the first half are the adaptation set, the second half
// is the held-out set. Throws std::invalid_argument if K has fewer than 2 episodes or
// fewer than `shots` transitions in its first half.
struct AdaptationSets {
  TransitionTable shots;
  TransitionTable heldout;
};
AdaptationSets MakeAdaptationSets(const Dataset& data, int operator_id, int shots,
                                  uint64_t seed);

// [z; u] of every transition: the interface's input.
Eigen::MatrixXd InterfaceInputs(const TransitionTable& table);

// A fresh thin interface g: [z; u] -> a with options' widths, normalisers fitted on the
// shots, weights drawn from rng.
RegressionNetwork MakeInterface(const TransitionTable& shots, const AdaptationOptions& options, std::mt19937_64& rng);

// shots: the N adaptation transitions (actions as recorded, possibly corrupted);
// heldout: clean transitions of the same operator or task, not among the shots.
// Throws std::invalid_argument if shots is empty or dimensions disagree with f*.
AdaptationResult Adapt(const DynamicsModel& pretrained, const TransitionTable& shots,
                       const TransitionTable& heldout, const AdaptationOptions& options);

// mean |z_hat_{t+H} - z_{t+H}|^2 over every window of `horizon` consecutive transitions
// of one episode in `table` (same episode id, consecutive steps), unrolling
// z_hat_{k+1} = f(z_hat_k, g(z_hat_k, u_k)) from the recorded z_t with the recorded
// commands. 0 windows give 0. Throws std::invalid_argument for horizon < 1.
double InterfaceRolloutMse(const DynamicsModel& f, const RegressionNetwork& g, const TransitionTable& table,
                           int horizon, int64_t* windows = nullptr);

}  // namespace hpn::models

#endif  // HPN_MODELS_ADAPTATION_H_
