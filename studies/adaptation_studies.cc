#include "hpn/studies/adaptation_studies.h"

#include <algorithm>

#include "hpn/inference/interventions.h"
#include "hpn/internal/check.h"
#include "hpn/models/arm7/arm7_world.h"
#include "hpn/report.h"
#include "hpn/studies/seeded_runs.h"

namespace hpn::studies {

namespace {

models::AdaptationResult AdaptOneSeed(const models::DynamicsModel& f_star, const Dataset& data, int operator_id,
                                      int shots, const models::AdaptationOptions& options, bool corrupt_ax2,
                                      int64_t* num_heldout = nullptr) {
  models::AdaptationSets sets = models::MakeAdaptationSets(data, operator_id, shots, options.train.seed);
  if (corrupt_ax2) sets.shots.actions *= 2.0;  // the recorded action is twice the one applied
  if (num_heldout != nullptr) *num_heldout = sets.heldout.size();
  return models::Adapt(f_star, sets.shots, sets.heldout, options);
}

// The world of an adaptation study and its f*, trained without the held-out operator.
struct HeldOutWorld {
  StudyWorld world;
  models::DynamicsModel f_star;
};
HeldOutWorld MakeHeldOutWorld(const AdaptationStudyOptions& options) {
  StudyWorld w = MakeStudyWorld(options.world, options.world_seed, {false, false, false});
  models::DynamicsModel f_star = TrainPhysicsWithout(options.world, w.data, options.held_out_operator, options.world_seed);
  return {std::move(w), std::move(f_star)};
}

AdaptationErrors Errors(const models::AdaptationResult& r) { return {r.heldout_mse, r.clean_physics_mse}; }

}  // namespace

AdaptOnceResult AdaptOnce(const models::DynamicsModel& f_star, const Dataset& data, int operator_id, int shots,
                          const models::AdaptationOptions& options, bool corrupt_ax2, const StudyContext& context) {
  models::AdaptationOptions run = options;
  run.train.progress = [&context](const models::TrainProgress& p) { context.Progress("adapt", p.epoch, p.num_epochs); };
  AdaptOnceResult out;
  models::AdaptationResult result = AdaptOneSeed(f_star, data, operator_id, shots, run, corrupt_ax2, &out.num_heldout);
  out.errors = Errors(result);
  out.report = internal::FieldsToJson(out.errors);
  out.report["regime"] = models::ToString(options.regime);
  out.report["shots"] = shots;
  out.report["operator"] = operator_id;
  out.report["seed"] = options.train.seed;
  out.report["num_heldout"] = out.num_heldout;
  out.report["summary"] = result.summary.ToJson();
  nlohmann::json config = options.ToJson();
  config["operator"] = operator_id;
  config["corrupt"] = corrupt_ax2 ? "ax2" : "none";
  StampReport(out.report, "adapt", context.command, config);
  out.interface = std::move(result.interface);
  return out;
}

AdaptationRuns AdaptOverSeeds(const models::DynamicsModel& f_star, const Dataset& data, int operator_id, int shots,
                              models::AdaptationOptions options, bool corrupt_ax2, const std::vector<uint64_t>& seeds) {
  return RepeatOverSeeds<AdaptationErrors>(seeds, SeedScope::kTraining, nullptr, [&](uint64_t seed) {
    options.train.seed = seed;
    return Errors(AdaptOneSeed(f_star, data, operator_id, shots, options, corrupt_ax2));
  });
}

nlohmann::json AdaptationStudyOptions::ToJson() const {
  return {{"world", world.ToJson()},   {"world_seed", world_seed}, {"held_out_operator", held_out_operator},
          {"seeds", seeds},            {"adaptation", adaptation.ToJson()}};
}

LowShotStudy RunLowShotStudy(const AdaptationStudyOptions& options, const std::vector<models::AdaptationRegime>& regimes,
                             const std::vector<int>& budgets, bool corrupt_ax2, const StudyContext& context) {
  const auto [w, f_star] = MakeHeldOutWorld(options);
  LowShotStudy out{regimes, budgets, {}, {}};
  nlohmann::json& report = out.report;
  int64_t done = 0;
  const int64_t total = static_cast<int64_t>(regimes.size() * budgets.size());
  for (models::AdaptationRegime regime : regimes) {
    models::AdaptationOptions adaptation = options.adaptation;
    adaptation.regime = regime;
    const std::string name = models::ToString(regime);
    std::vector<AdaptationRuns>& row = out.cells.emplace_back();
    for (int n : budgets) {
      row.push_back(AdaptOverSeeds(f_star, w.data, options.held_out_operator, n, adaptation, corrupt_ax2, options.seeds));
      const nlohmann::json& a = row.back().report;
      for (const char* key : {"heldout_mse", "clean_physics_mse"}) {
        report[key][name][std::to_string(n)] = a[key];
        report["std"][key][name][std::to_string(n)] = a["std"][key];
      }
      context.Progress("adapt", ++done, total);
    }
  }
  report["budgets"] = budgets;
  MarkSeeded(report, options.seeds, SeedScope::kTraining);
  nlohmann::json config = options.ToJson();
  config["corrupt"] = corrupt_ax2 ? "ax2" : "none";
  StampReport(report, "low_shot", context.command, config);
  return out;
}

const AdaptationRuns& LowShotStudy::at(models::AdaptationRegime regime, int budget) const {
  const auto r = std::find(regimes.begin(), regimes.end(), regime);
  const auto n = std::find(budgets.begin(), budgets.end(), budget);
  if (r == regimes.end() || n == budgets.end()) {
    hpn::internal::ThrowInvalidArgument("LowShotStudy::at", std::string("regime ") + models::ToString(regime) + " at N = " +
                                                                std::to_string(budget) +
                                                                " was not run; name it in the study's regimes and budgets.");
  }
  return cells[r - regimes.begin()][n - budgets.begin()];
}

CommandInterfaceStudy RunCommandInterfaceStudy(const AdaptationStudyOptions& options, int shots,
                                               const StudyContext& context) {
  const auto [w, f_star] = MakeHeldOutWorld(options);
  models::AdaptationOptions adaptation = options.adaptation;
  adaptation.regime = models::AdaptationRegime::kFreeze;
  CommandInterfaceStudy out;
  out.levels = {models::CommandLevel::kOracle, models::CommandLevel::kMid, models::CommandLevel::kCoarse};
  nlohmann::json& report = out.report;
  int64_t done = 0;
  for (const models::CommandLevel level : out.levels) {
    const Dataset data = models::WithCommandLevel(w.data, level, options.world_seed);
    out.by_level.push_back(AdaptOverSeeds(f_star, data, options.held_out_operator, shots, adaptation, false, options.seeds));
    const nlohmann::json& a = out.by_level.back().report;
    report["heldout_mse"][models::ToString(level)] = a["heldout_mse"];
    report["std"]["heldout_mse"][models::ToString(level)] = a["std"]["heldout_mse"];
    context.Progress("command levels", ++done, static_cast<int64_t>(out.levels.size()));
  }
  report["physics_with_true_actions"] = out.physics_with_true_actions();
  MarkSeeded(report, options.seeds, SeedScope::kTraining);
  nlohmann::json config = options.ToJson();
  config["shots"] = shots;
  StampReport(report, "command_interface", context.command, config);
  return out;
}

HingeSweep RunHingeSweep(const AdaptationStudyOptions& options, const std::vector<HingeSetting>& settings, int shots,
                         const StudyContext& context) {
  const int held_out = options.held_out_operator;
  const StudyWorld w = MakeStudyWorld(options.world, options.world_seed, {false, false, false});
  const Dataset others = Filter(w.split.train, [held_out](const Episode& e) { return e.operator_id != held_out; });
  const TransitionTable test = Filter(w.split.test, [held_out](const Episode& e) { return e.operator_id != held_out; }).Flatten();
  HingeSweep out;
  nlohmann::json& report = out.report;
  int64_t done = 0;
  for (const HingeSetting& s : settings) {
    models::DynamicsTraining training = options.world.f_training;
    training.train.seed = options.world_seed;
    training.hinge_beta = s.beta;
    training.hinge_margin = s.margin;
    const models::DynamicsModel f = models::FitDynamicsModel(others, options.world.f_spec, training).model;
    HingeSettingResult& r = out.settings.emplace_back();
    r.setting = s;
    r.shuffle_ratio = inference::ShuffleRatio(f, test, options.world_seed).ratio;
    models::AdaptationOptions adaptation = options.adaptation;
    r.runs = RepeatOverSeeds<HingeRun>(options.seeds, SeedScope::kTraining, context.ranks, [&](uint64_t seed) {
      adaptation.train.seed = seed;
      adaptation.regime = models::AdaptationRegime::kFreeze;
      const double freeze = AdaptOneSeed(f, w.data, held_out, shots, adaptation, false).heldout_mse;
      adaptation.regime = models::AdaptationRegime::kScratch;
      const double scratch = AdaptOneSeed(f, w.data, held_out, shots, adaptation, false).heldout_mse;
      return HingeRun{scratch / freeze, freeze};
    });
    const nlohmann::json& a = r.runs.report;
    report["settings"][s.name] = {{"beta", s.beta}, {"margin", s.margin}, {"shuffle_ratio", r.shuffle_ratio},
                                  {"freeze_gain", a["freeze_gain"]},
                                  {"freeze_heldout_mse", a["freeze_heldout_mse"]}};
    report["std"]["settings"][s.name] = {{"freeze_gain", a["std"]["freeze_gain"]}};
    context.Progress("hinge settings", ++done, static_cast<int64_t>(settings.size()));
  }
  MarkSeeded(report, options.seeds, SeedScope::kTraining);
  nlohmann::json config = options.ToJson();
  config["shots"] = shots;
  StampReport(report, "hinge_sweep", context.command, config);
  return out;
}

}  // namespace hpn::studies
