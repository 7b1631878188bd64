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
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/inference/interventions.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/inference/predictive_spread.h"
#include "hpn/internal/json_fields.h"
#include "hpn/models/dynamics/adaptation.h"
#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/models/model_training.h"
#include "hpn/split.h"
#include "hpn/studies/seeded_runs.h"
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

// f's one-step readouts on a test set.
struct KernelReadout {
  double mse_true = 0.0;
  double mix_ratio = 0.0;      // mix / true
  double shuffle_ratio = 0.0;  // shuffle / true
  inference::PredictiveSpread predictive_spread;

  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    return std::tuple{JsonField{"mse_true", &KernelReadout::mse_true}, JsonField{"ratios/mix", &KernelReadout::mix_ratio},
                      JsonField{"ratios/shuffle", &KernelReadout::shuffle_ratio},
                      JsonField{"predictive_spread", &KernelReadout::predictive_spread}};
  }
};
KernelReadout KernelReadouts(inference::DynamicsView f, const TransitionTable& test, const KernelReadoutOptions& options);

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

// One pipeline seed. Regimes by their models::ToString names, N as its decimal.
struct StackKernelRun {
  KernelReadout stack;
  inference::PredictiveSpread arm7_spread;
  std::map<std::string, std::map<std::string, double>> one_step_mse;  // [regime][N], held out
  std::map<std::string, std::map<std::string, double>> rollout_mse;   // [regime][N], H = rollout_horizon

  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    return std::tuple{JsonField{"stack", &StackKernelRun::stack},
                      JsonField{"arm7/predictive_spread", &StackKernelRun::arm7_spread},
                      JsonField{"one_step_mse", &StackKernelRun::one_step_mse},
                      JsonField{"rollout_mse", &StackKernelRun::rollout_mse}};
  }
};

// The runs over the pipeline seeds; report (kind "stack_kernel") holds their figures with
// std, the budgets and the held-out operator.
using StackKernelStudy = SeededRuns<StackKernelRun>;
StackKernelStudy RunStackKernelStudy(const StackKernelStudyOptions& options, const StudyContext& context = {});

// Makes a fresh controller for each evaluation episode (a controller keeps memory).
using ControllerFactory = std::function<worlds::Controller(int64_t episode_id)>;

// The interface g as a controller: a = g([z; u]). g must outlive the controller.
worlds::Controller InterfaceController(const models::RegressionNetwork& g);

// `episodes` closed-loop episodes (ids first_id, first_id + 1, ..., task i % T), in parallel.
std::vector<Episode> RunClosedLoop(const worlds::ClosedLoop& loop, const ControllerFactory& controller, int episodes,
                                   int64_t first_id);

// One closed-loop episode's end.
struct ClosedLoopEpisode {
  int64_t episode_id = 0;
  int task_id = 0;
  bool success = false;
  std::string final_phase;  // the commander's phase at the last step (ClosedLoop::PhaseName)

  HPN_JSON_FIELDS(ClosedLoopEpisode, episode_id, task_id, success, final_phase)
};

// RunClosedLoop's episodes summarised.
struct ClosedLoopEvaluation {
  double success_rate = 0.0;
  int64_t successes = 0;
  int episodes = 0;
  std::vector<ClosedLoopEpisode> records;

  HPN_JSON_FIELDS(ClosedLoopEvaluation, success_rate, successes, episodes, records)
};
ClosedLoopEvaluation EvaluateClosedLoop(const worlds::ClosedLoop& loop, const ControllerFactory& controller,
                                        int episodes, int64_t first_id);

// The closed loop of a study world's world drawn from `seed`. Throws
// std::invalid_argument naming `study` when the world has none.
std::unique_ptr<worlds::ClosedLoop> ClosedLoopOf(const worlds::World& world, uint64_t seed, const char* study);

// What the closed-loop studies share: the world, the pipeline seeds, the demonstrations g
// is adapted on and the closed-loop episodes it is evaluated on.
struct ClosedLoopAdaptationOptions {
  StudyWorldOptions stack = StudyWorldOptions::Default("stack");  // any world with a closed loop
  std::vector<uint64_t> seeds = {0, 1, 2, 3};
  int demonstrations = 128;        // adaptation episodes N (episodes, not transitions)
  int evaluation_episodes = 40;
  models::AdaptationOptions adaptation = DefaultAdaptation();
  int adaptation_steps = 6000;     // Adam steps (batch 256) of every regime: the matched budget

  static models::AdaptationOptions DefaultAdaptation();  // g 64-64, batch 256
  // Throws std::invalid_argument / std::domain_error naming `who` and the bad option.
  void Validate(const char* who) const;
  nlohmann::json ToJson() const;
};

struct StackClosedLoopStudyOptions : ClosedLoopAdaptationOptions {
  // clone: behaviour cloning, g never reads f (the baseline the other three are read against).
  std::vector<models::AdaptationRegime> regimes = {models::AdaptationRegime::kFreeze,
                                                   models::AdaptationRegime::kFinetune,
                                                   models::AdaptationRegime::kScratch,
                                                   models::AdaptationRegime::kClone};
  std::vector<bool> corrupt_ax2 = {false, true};  // the variants: clean, and demos recording 2a

  void Validate() const;
  nlohmann::json ToJson() const;
};

// The name of a closed-loop study's demonstration variant: "clean", or "ax2" (the demos
// record 2a for the a applied).
const char* ClosedLoopVariant(bool corrupt_ax2);

// One regime's g in closed loop, and its one-step error through f on held-out episodes.
struct ClosedLoopRegime : ClosedLoopEvaluation {
  double heldout_mse = 0.0;

  static constexpr auto Fields() {
    return std::tuple_cat(ClosedLoopEvaluation::Fields(),
                          std::tuple{hpn::internal::JsonField{"heldout_mse", &ClosedLoopRegime::heldout_mse}});
  }
};

// One pipeline seed. Variants are "clean" and "ax2", regimes their models::ToString names.
struct StackClosedLoopRun {
  ClosedLoopEvaluation ceiling;  // the scripted operators on the same evaluation episodes
  std::map<std::string, std::map<std::string, ClosedLoopRegime>> regimes;  // [variant][regime]
  // [variant]: 1 when freeze + g stacked more often; none when no variant ran both regimes
  std::optional<std::map<std::string, int>> freeze_beats_scratch;

  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    return std::tuple{JsonField{"ceiling", &StackClosedLoopRun::ceiling},
                      JsonField{"regimes", &StackClosedLoopRun::regimes},
                      JsonField{"freeze_beats_scratch", &StackClosedLoopRun::freeze_beats_scratch,
                                hpn::internal::WhenEmpty::kOmitted}};
  }
};

// The runs over the pipeline seeds; report (kind "stack_closed_loop") holds
// regimes[variant][regime].{success_rate, heldout_mse, ...} and ceiling with std, and
// freeze_beats_scratch[variant] as the number of seeds freeze + g won (the per-episode
// records only in per_seed).
using StackClosedLoopStudy = SeededRuns<StackClosedLoopRun>;
StackClosedLoopStudy RunStackClosedLoopStudy(const StackClosedLoopStudyOptions& options,
                                             const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_STACK_STUDIES_H_
