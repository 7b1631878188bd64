// hpn/studies/stack_studies.h: the paper's kernel studies on the stack world
// (docs/method.md §3-§4 and §6, "stack"). Each study world is a StudyWorldOptions
// (study_world.h); the closed loop runs on any world that has one (World::ClosedLoopOf).
//
//   KernelReadouts          (a) mix / true and shuffle / true one-step ratios of f,
//                           (b) predictive spread (habit mixture, true action + noise, idle)
//   RunStackKernelStudy     (a) and (b) on stack, (b) on arm7, and (c) freeze + g vs
//                           finetune vs scratch over N adaptation transitions of a held-out
//                           operator: one-step and H-step rollout error    (stack_kernel)
//   RunStackClosedLoopStudy (d) stacked success in closed loop of g adapted on N
//                           demonstration episodes under each regime, clean and a x 2,
//                           with the scripted operator as the ceiling    (stack_closed_loop)
//   EvaluateClosedLoop      one controller over evaluation episodes of a closed loop (hpn rollout)
//
// Every study repeats the whole pipeline per seed (world, split, f, adaptation,
// evaluation episodes): std_over "pipeline".
#ifndef HPN_STUDIES_STACK_STUDIES_H_
#define HPN_STUDIES_STACK_STUDIES_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/inference/interventions.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/inference/predictive_spread.h"
#include "hpn/models/dynamics/adaptation.h"
#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/models/model_training.h"
#include "hpn/split.h"
#include "hpn/studies/study_context.h"
#include "hpn/studies/study_world.h"
#include "hpn/worlds/world.h"

namespace hpn::studies {

// Episode ids of the episodes the studies draw beyond a corpus (whose ids start at 0):
// adaptation demonstrations, and closed-loop evaluation episodes.
inline constexpr int64_t kStackDemonstrationIds = 1'000'000;
inline constexpr int64_t kStackEvaluationIds = 2'000'000;

// Epochs of `batch_size` over `transitions` that make at least `steps` Adam steps: how a
// study holds the number of steps fixed across regimes and data sizes.
int EpochsForSteps(int64_t steps, int64_t transitions, int batch_size);

// The stack studies' small world (--quick runs and tests): StudyWorldOptions::Quick on
// stack (3 operators, 2 tasks, 2 episodes each) with f 64-64 trained for 15 epochs.
StudyWorldOptions QuickStackStudyWorld();

struct KernelReadoutOptions {
  inference::InterventionOptions interventions;
  inference::PredictiveSpreadOptions spread{.dims = 7};  // the joint positions, rad^2

  nlohmann::json ToJson() const;
};

// {"mse_true", "ratios": {"mix", "shuffle"}, "predictive_spread": {...}} of f on `test`.
nlohmann::json KernelReadouts(inference::DynamicsView f, const TransitionTable& test,
                              const KernelReadoutOptions& options);

struct StackKernelStudyOptions {
  StudyWorldOptions stack = StudyWorldOptions::Default("stack");
  StudyWorldOptions arm7 = StudyWorldOptions::Default();  // for the predictive spread on arm7
  std::vector<uint64_t> seeds = {0, 1, 2};
  int held_out_operator = -1;                             // -1: the last operator
  std::vector<int> budgets = {16, 32, 64, 128, 256};      // adaptation transitions N
  std::vector<models::AdaptationRegime> regimes = {models::AdaptationRegime::kFreeze,
                                                   models::AdaptationRegime::kFinetune,
                                                   models::AdaptationRegime::kScratch};
  models::AdaptationOptions adaptation;
  int rollout_horizon = 5;
  KernelReadoutOptions readouts;

  // Throws std::invalid_argument / std::domain_error naming the bad option, before any work.
  void Validate() const;
  nlohmann::json ToJson() const;
};

// kind "stack_kernel": stack.{mse_true, ratios, predictive_spread}, arm7.predictive_spread,
// one_step_mse[regime][N], rollout_mse[regime][N] (H = rollout_horizon), each with std.
nlohmann::json RunStackKernelStudy(const StackKernelStudyOptions& options, const StudyContext& context = {});

// Makes a fresh controller for each evaluation episode (a controller keeps memory).
using ControllerFactory = std::function<worlds::Controller(int64_t episode_id)>;

// The interface g as a controller: a = g([z; u]). g must outlive the controller.
worlds::Controller InterfaceController(const models::RegressionNetwork& g);

// `episodes` closed-loop episodes (ids first_id, first_id + 1, ..., task i % T), in parallel.
std::vector<Episode> RunClosedLoop(const worlds::ClosedLoop& loop, const ControllerFactory& controller, int episodes,
                                   int64_t first_id);

// RunClosedLoop's episodes summarised: {"success_rate", "successes", "episodes",
// "records": [{episode_id, task_id, success, final_phase}]}.
nlohmann::json EvaluateClosedLoop(const worlds::ClosedLoop& loop, const ControllerFactory& controller, int episodes,
                                  int64_t first_id);

// The closed loop of a study world's world drawn from `seed`. Throws
// std::invalid_argument naming `study` when the world has none.
std::unique_ptr<worlds::ClosedLoop> ClosedLoopOf(const worlds::World& world, uint64_t seed, const char* study);

struct StackClosedLoopStudyOptions {
  StudyWorldOptions stack = StudyWorldOptions::Default("stack");  // any world with a closed loop
  std::vector<uint64_t> seeds = {0, 1, 2, 3};
  int demonstrations = 128;        // adaptation episodes N (episodes, not transitions)
  int evaluation_episodes = 40;
  // clone: behaviour cloning, g never reads f (the baseline the other three are read against).
  std::vector<models::AdaptationRegime> regimes = {models::AdaptationRegime::kFreeze,
                                                   models::AdaptationRegime::kFinetune,
                                                   models::AdaptationRegime::kScratch,
                                                   models::AdaptationRegime::kClone};
  std::vector<bool> corrupt_ax2 = {false, true};  // the variants: clean, and demos recording 2a
  models::AdaptationOptions adaptation = DefaultAdaptation();
  int adaptation_steps = 6000;     // Adam steps (batch 256) of every regime: the matched budget

  static models::AdaptationOptions DefaultAdaptation();  // g 64-64, batch 256
  void Validate() const;
  nlohmann::json ToJson() const;
};

// kind "stack_closed_loop": success_rate[variant][regime] ("clean", "ax2"), ceiling (the
// scripted operators on the same evaluation episodes), freeze_beats_scratch[variant]
// (seeds where freeze + g's success is higher), with std and per-seed records.
nlohmann::json RunStackClosedLoopStudy(const StackClosedLoopStudyOptions& options, const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_STACK_STUDIES_H_
