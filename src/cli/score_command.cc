// hpn score --data D --dynamics F --habits G --candidates M --generators LIST ... --out R
#include <cstdio>
#include <optional>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/inference/flow_sampling.h"
#include "hpn/models/model_io.h"
#include "hpn/report.h"
#include "hpn/studies/reverse_scoring_study.h"
#include "options.h"
#include "progress_bars.h"

namespace hpn::cli {

int RunScore(const Args& args) {
  std::string data_path, dynamics_path, habits_path, pooled_path, generators, seeds_text, out, trials_csv;
  inference::ReverseScoringOptions scoring;
  po::options_description options("options");
  options.add_options()
      ("data", po::value(&data_path)->required(), "test dataset (.h5 or .csv)")
      ("dynamics", po::value(&dynamics_path)->required(), "dynamics model f (hpn train dynamics)")
      ("habits", po::value(&habits_path)->required(), "per-operator habit models (hpn train habit)")
      ("pooled-habits", po::value(&pooled_path), "pooled habit model, for the pooled prior")
      ("candidates", po::value(&scoring.candidates.num_candidates)->default_value(32),
       "candidates per trial M, the truth included")
      ("generators", po::value(&generators)->default_value("dataset,shuffled,feasible"),
       "comma list of dataset, shuffled, other_operator, feasible, map")
      ("trials", po::value(&scoring.num_trials)->default_value(scoring.num_trials),
       "trials per seed (targets drawn from the data)")
      ("lambda", po::value(&scoring.lambda)->default_value(scoring.lambda), "habit weight")
      ("chunk", po::value(&scoring.chunk_size)->default_value(scoring.chunk_size),
       "trials scored per batch (bounds memory)")
      ("precision", po::value<std::string>()->default_value("float64"), "float32 or float64 network evaluation")
      ("physics", po::value<std::string>()->default_value("gaussian"),
       "physics factor: gaussian (f's noise model) or flow (log p(z' | z, a) of --flow)")
      ("flow", po::value<std::string>(), "physics flow model (hpn flow train --data ...), for --physics flow")
      ("flow-rtol", po::value<double>()->default_value(1e-4), "CVODE tolerances of the flow's density solve")
      ("seed", po::value<uint64_t>(), "one seed (same as --seeds S)")
      ("seeds", po::value(&seeds_text)->default_value("0"), "comma list of seeds: mean and std")
      ("out", po::value(&out)->required(), "report to write (JSON)")
      ("trials-csv", po::value(&trials_csv), "also write one CSV row per trial")
      ("quiet,q", "no progress bar or table");
  po::variables_map values;
  if (!ParseOptions("score", "--data D --dynamics F --habits G [options] --out R", args, options, values)) return 0;
  const bool quiet = values.count("quiet") > 0;
  const std::vector<uint64_t> seeds = values.count("seed") ? std::vector<uint64_t>{values["seed"].as<uint64_t>()}
                                                           : ParseSeeds("score", seeds_text);
  try {
    scoring.candidates.generators = inference::ParseCandidateGenerators(generators);
    scoring.precision = inference::ParsePrecision(values["precision"].as<std::string>());
    scoring.Validate();
  } catch (const std::exception& e) {
    throw UsageError{"score", e.what()};
  }
  const Dataset data = ReadDataset(data_path);
  const models::DynamicsModel f = models::LoadDynamicsModel(dynamics_path);
  const models::HabitModel g = models::LoadHabitModel(habits_path);
  std::optional<models::HabitModel> pooled;
  if (values.count("pooled-habits")) pooled = models::LoadHabitModel(pooled_path);
  const std::string physics = values["physics"].as<std::string>();
  std::optional<models::FlowModel> flow;
  if (physics == "flow") {
    if (!values.count("flow")) throw UsageError{"score", "--physics flow needs --flow MODEL"};
    flow = models::LoadFlowModel(values["flow"].as<std::string>());
    if (flow->field.state_dim() != data.metadata.state.size() ||
        flow->field.condition_dim() != data.metadata.state.size() + data.metadata.action.size()) {
      throw UsageError{"score", "--flow is not a physics flow p(z' | z, a) of this dataset's dimensions"};
    }
    inference::FlowDensityOptions density;
    density.ode.rtol = density.ode.atol = values["flow-rtol"].as<double>();
    scoring.physics = inference::MakeFlowPhysicsLikelihood(*flow, density);
  } else if (physics != "gaussian") {
    throw UsageError{"score", "--physics must be gaussian or flow, not '" + physics + "'"};
  }

  ProgressBars bars(!quiet);
  std::optional<inference::HabitsView> pooled_view;
  if (pooled) pooled_view = *pooled;
  studies::ScoringRuns result = studies::ScoreOverSeeds({f, g, pooled_view}, data, scoring, seeds, bars.Context("score"));
  nlohmann::json& config = result.report["config"];
  config["data"] = data_path;
  config["dynamics"] = dynamics_path;
  config["habits"] = habits_path;
  config["pooled_habits"] = pooled_path;
  config["physics"] = physics;
  if (flow) config["flow"] = values["flow"].as<std::string>();
  WriteJsonReport(result.report, out);
  if (values.count("trials-csv")) studies::WriteTrialsCsv(result, trials_csv);
  if (!quiet) {
    const nlohmann::json& r = result.report;
    std::printf("mass on the true past: physics only %.3f, correct habit %.3f, wrong habit %.3f "
                "(lift %+.3f); win rate %.3f; top1 physics %.3f vs chance %.3f; gt feasible %.3f; "
                "wrote %s\n",
                r["mass_gt"]["physics_only"].get<double>(), r["mass_gt"]["correct_habit"].get<double>(),
                r["mass_gt"]["wrong_habit"].get<double>(), r["mass_lift"].get<double>(), r["win_rate"].get<double>(),
                r["top1"]["physics_only"].get<double>(), r["top1"]["chance"].get<double>(),
                r["gt_feasible"].get<double>(), out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
