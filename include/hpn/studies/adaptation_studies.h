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
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/models/dynamics/adaptation.h"
#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/studies/study_context.h"
#include "hpn/studies/study_world.h"

namespace hpn::studies {

// One adaptation: operator `operator_id`'s episodes halved by options.train.seed, `shots`
// shots from one half, evaluated on the other. kind "adapt". The adapted g goes to
// `interface` when given. Throws std::invalid_argument if the operator has too few
// episodes or transitions.
nlohmann::json AdaptOnce(const models::DynamicsModel& f_star, const Dataset& data, int operator_id, int shots,
                         const models::AdaptationOptions& options, bool corrupt_ax2, const StudyContext& context = {},
                         models::RegressionNetwork* interface = nullptr);

// The same per seed: {"heldout_mse", "clean_physics_mse"} with std over the seeds.
nlohmann::json AdaptOverSeeds(const models::DynamicsModel& f_star, const Dataset& data, int operator_id, int shots,
                              models::AdaptationOptions options, bool corrupt_ax2, const std::vector<uint64_t>& seeds);

struct AdaptationStudyOptions {
  StudyWorldOptions world = StudyWorldOptions::Default();
  uint64_t world_seed = 0;
  int held_out_operator = 3;
  std::vector<uint64_t> seeds = {0, 1, 2};
  models::AdaptationOptions adaptation;

  nlohmann::json ToJson() const;
};

// heldout_mse[regime][N], clean_physics_mse[regime][N] and their std. kind "low_shot".
nlohmann::json RunLowShotStudy(const AdaptationStudyOptions& options, const std::vector<models::AdaptationRegime>& regimes,
                               const std::vector<int>& budgets, bool corrupt_ax2, const StudyContext& context = {});

// heldout_mse[level] of freeze + g at `shots`, and physics_with_true_actions (f* with the
// recorded actions). kind "command_interface".
nlohmann::json RunCommandInterfaceStudy(const AdaptationStudyOptions& options, int shots,
                                        const StudyContext& context = {});

struct HingeSetting {
  std::string name;
  double beta = 0.0;
  double margin = 1.0;
};
// Per setting: shuffle_ratio of f trained without the held-out operator, freeze_gain
// (scratch / freeze held-out MSE at `shots`) with its std. kind "hinge_sweep".
nlohmann::json RunHingeSweep(const AdaptationStudyOptions& options, const std::vector<HingeSetting>& settings, int shots,
                             const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_ADAPTATION_STUDIES_H_
