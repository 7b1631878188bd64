// hpn/studies/adaptation_studies.h: the adaptation protocol of docs/method.md §4 as studies.
//
//   AdaptOnce              one regime at one budget on a held-out operator   (`hpn adapt`)
//   AdaptOverSeeds         the same over seeds (shots, halves, g's weights)
//   RunLowShotStudy        every regime at every budget, f* trained without the held-out
//                          operator; with corrupt_ax2 the shots record 2a (the
//                          low_shot_adaptation and corrupted_adaptation notebooks)
//   RunCommandInterfaceStudy   freeze + g with u at the oracle, mid and coarse levels
//   RunHingeSweep          f with the wrong-action hinge off, moderate, over-hard
//
// Reports carry heldout_mse (mean |f(z, g(z, u)) - z'|^2 on held-out transitions of the
// held-out operator) and clean_physics_mse (the adapted f with the true, clean actions).
#ifndef HPN_STUDIES_ADAPTATION_STUDIES_H_
#define HPN_STUDIES_ADAPTATION_STUDIES_H_

#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/internal/json_fields.h"
#include "hpn/models/arm7/arm7_world.h"
#include "hpn/models/dynamics/adaptation.h"
#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/studies/study_context.h"
#include "hpn/studies/study_world.h"

namespace hpn::studies {

// One adaptation's two errors.
struct AdaptationErrors {
  double heldout_mse = 0.0;
  double clean_physics_mse = 0.0;

  HPN_JSON_FIELDS(AdaptationErrors, heldout_mse, clean_physics_mse)
};
using AdaptationRuns = SeededRuns<AdaptationErrors>;

// One adaptation: its errors, the adapted g and the report (kind "adapt").
struct AdaptOnceResult {
  AdaptationErrors errors;
  int64_t num_heldout = 0;  // held-out transitions evaluated
  models::RegressionNetwork interface;
  nlohmann::json report;
};
// Operator `operator_id`'s episodes halved by options.train.seed, `shots` shots from one
// half, evaluated on the other. Throws std::invalid_argument if the operator has too few
// episodes or transitions.
AdaptOnceResult AdaptOnce(const models::DynamicsModel& f_star, const Dataset& data, int operator_id, int shots,
                          const models::AdaptationOptions& options, bool corrupt_ax2, const StudyContext& context = {});

// The same per seed; its report holds {"heldout_mse", "clean_physics_mse"} with std.
AdaptationRuns AdaptOverSeeds(const models::DynamicsModel& f_star, const Dataset& data, int operator_id, int shots,
                              models::AdaptationOptions options, bool corrupt_ax2, const std::vector<uint64_t>& seeds);

struct AdaptationStudyOptions {
  StudyWorldOptions world = StudyWorldOptions::Default();
  uint64_t world_seed = 0;
  int held_out_operator = 3;
  std::vector<uint64_t> seeds = {0, 1, 2};
  models::AdaptationOptions adaptation;

  nlohmann::json ToJson() const;
};

// Every regime at every budget; report (kind "low_shot") holds heldout_mse[regime][N],
// clean_physics_mse[regime][N] and their std.
struct LowShotStudy {
  std::vector<models::AdaptationRegime> regimes;
  std::vector<int> budgets;
  std::vector<std::vector<AdaptationRuns>> cells;  // [regime][budget], in the orders above
  nlohmann::json report;

  // Throws std::invalid_argument for a regime or budget the study did not run.
  const AdaptationRuns& at(models::AdaptationRegime regime, int budget) const;
};
LowShotStudy RunLowShotStudy(const AdaptationStudyOptions& options, const std::vector<models::AdaptationRegime>& regimes,
                             const std::vector<int>& budgets, bool corrupt_ax2, const StudyContext& context = {});

// Freeze + g at `shots` with u at each command level (oracle, mid, coarse); report (kind
// "command_interface") holds heldout_mse[level] and physics_with_true_actions (f* with
// the recorded actions: freeze keeps f*, so every level's clean-physics error).
struct CommandInterfaceStudy {
  std::vector<models::CommandLevel> levels;
  std::vector<AdaptationRuns> by_level;
  nlohmann::json report;

  double physics_with_true_actions() const { return by_level.back().Mean(&AdaptationErrors::clean_physics_mse); }
};
CommandInterfaceStudy RunCommandInterfaceStudy(const AdaptationStudyOptions& options, int shots,
                                               const StudyContext& context = {});

struct HingeSetting {
  std::string name;
  double beta = 0.0;
  double margin = 1.0;
};
// Freeze against scratch at the shots, with one f.
struct HingeRun {
  double freeze_gain = 0.0;  // scratch / freeze held-out MSE
  double freeze_heldout_mse = 0.0;

  HPN_JSON_FIELDS(HingeRun, freeze_gain, freeze_heldout_mse)
};
// One setting: f trained without the held-out operator, its shuffle ratio, the runs.
struct HingeSettingResult {
  HingeSetting setting;
  double shuffle_ratio = 0.0;
  SeededRuns<HingeRun> runs;
};
// Per setting, in order; report (kind "hinge_sweep") holds settings.<name>.{beta, margin,
// shuffle_ratio, freeze_gain, freeze_heldout_mse} and the freeze gain's std.
struct HingeSweep {
  std::vector<HingeSettingResult> settings;
  nlohmann::json report;
};
HingeSweep RunHingeSweep(const AdaptationStudyOptions& options, const std::vector<HingeSetting>& settings, int shots,
                         const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_ADAPTATION_STUDIES_H_
