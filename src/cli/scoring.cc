#include "scoring.h"

#include "commands.h"
#include "hpn/atomic_file.h"
#include "hpn/error.h"
#include "hpn/internal/comma_list.h"
#include "hpn/progress.h"
#include "hpn/report.h"
#include "seeded_report.h"

namespace hpn::cli {

SeededScoring ScoreOverSeeds(const models::DynamicsModel& dynamics, const models::HabitModel& habits,
                             const models::HabitModel* pooled, const Dataset& test,
                             inference::ReverseScoringOptions options,
                             const std::vector<uint64_t>& seeds, bool quiet) {
  SeededScoring out;
  const int64_t trials = std::min<int64_t>(options.num_trials, test.num_transitions());
  ProgressBar bar("score", trials * static_cast<int64_t>(seeds.size()), !quiet);
  const inference::OperatorIdentification identification = inference::IdentifyOperators(habits, test);
  std::vector<nlohmann::json> per_seed;
  for (size_t i = 0; i < seeds.size(); ++i) {
    options.seed = seeds[i];
    options.progress = [&bar, i, trials](int64_t done, int64_t) {
      bar.Update(static_cast<int64_t>(i) * trials + done, "trials");
    };
    out.runs.push_back(inference::ScoreReverse(dynamics, habits, pooled, test, options));
    nlohmann::json run = out.runs.back().ToJson();
    run["seed"] = seeds[i];
    run["operator_id_top1"] = identification.top1;
    run["chance"] = identification.chance;
    per_seed.push_back(run);
  }
  bar.Finish();
  out.report = SeededReport(per_seed, seeds);
  out.report["operator_identification"] = identification.ToJson();
  options.progress = nullptr;
  out.report["config"] = options.ToJson();
  out.report["config"].erase("seed");
  return out;
}

void WriteTrialsCsv(const SeededScoring& scoring, const std::vector<uint64_t>& seeds,
                    const std::string& path) {
  WriteTextFileAtomically(path, [&](std::ostream& out) {
    out << "seed,trial,transition,operator,task,true_index,mass_physics_only,mass_correct_habit,"
           "mass_wrong_habit,mass_pooled_habit,top1_physics_only,top1_correct_habit,"
           "top1_wrong_habit,wins,gt_feasible,solver_failures\n";
    for (size_t i = 0; i < scoring.runs.size(); ++i) {
      for (const inference::TrialRecord& r : scoring.runs[i].trials) {
        out << seeds[i] << ',' << r.trial << ',' << r.transition << ',' << r.operator_id << ','
            << r.task_id << ',' << r.true_index << ',' << r.mass_physics_only << ','
            << r.mass_correct_habit << ',' << r.mass_wrong_habit << ',';
        if (std::isfinite(r.mass_pooled_habit)) out << r.mass_pooled_habit;
        out << ',' << r.top1_physics_only << ',' << r.top1_correct_habit << ','
            << r.top1_wrong_habit << ',' << r.wins << ',' << r.gt_feasible << ','
            << r.solver_failures << '\n';
      }
    }
  });
}

std::vector<uint64_t> ParseSeeds(const std::string& command, const std::string& text) {
  std::vector<uint64_t> seeds;
  for (std::string_view view : hpn::internal::SplitCommaList(text)) {
    const std::string part(view);
    try {
      size_t used = 0;
      seeds.push_back(std::stoull(part, &used));
      if (used != part.size() || part.empty() || part[0] == '-') throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw UsageError{command, "--seeds must be a comma-separated list of seeds, not '" + text + "'"};
    }
  }
  return seeds;
}

}  // namespace hpn::cli
