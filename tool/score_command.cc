// hpn score --data D --dynamics F --habits G --candidates M --generators LIST ... --out R
// (ScoreOverSeeds).
#include <cstdio>
#include <optional>

#include "commands.h"
#include "flags.h"
#include "hpn/episode_stream.h"
#include "hpn/models/flows/flow_sampling.h"
#include "hpn/job_ranks.h"
#include "hpn/report.h"
#include "hpn/studies/reverse_scoring_study.h"
#include "model_flags.h"
#include "hpn/studies/progress_bars.h"
#include "scoring_flags.h"
#include "scoring_summary.h"

namespace hpn::cli {

int RunScore(const Args& args) {
  std::string data_path, dynamics_path, habits_path, pooled_path, generators = studies::kDefaultGenerators, out,
      trials_csv, precision = studies::kDefaultPrecision, physics = "gaussian", flow_path, state_prior_path, max_memory = "256M";
  double flow_rtol = 1e-4;
  SeedsFlags seeds_flags("0");
  inference::ReverseScoringOptions scoring;
  studies::IntervalOptions intervals;
  Flags flags("score", "--data D --dynamics F --habits G [options] --out R");
  flags.Required("data", &data_path, "test dataset (.h5 or .csv)")
      .Required("dynamics", &dynamics_path, "dynamics model f (hpn train dynamics)")
      .Required("habits", &habits_path, "per-operator habit models (hpn train habit)")
      .Optional("pooled-habits", &pooled_path, "pooled habit model, for the pooled prior and habit_specific_lift");
  const studies::ScoringTargets scoring_targets{&scoring, &intervals, &generators, &precision};
  AddScoringFlags(flags, scoring_targets);
  flags
      .Add("physics", &physics, "physics factor: gaussian (f's noise model) or flow (log p(z' | z, a) of --flow)")
      .Optional("flow", &flow_path, "physics flow model (hpn flow train --data ...), for --physics flow")
      .Add("flow-rtol", &flow_rtol, "CVODE tolerances of the flow's density solve", "rtol")
      .Optional("state-prior", &state_prior_path,
                "state prior p(z) (hpn train state-prior): l_prior joins every prior's log joint and the map "
                "generator's objective; none (the default): uniform")
      .Required("out", &out, "report to write (JSON; - for standard output)")
      .Optional("trials-csv", &trials_csv, "also write one CSV row per trial")
      .Switch("quiet,q", "no progress bar or table");
  AddMaxMemoryFlag(flags, &max_memory);
  seeds_flags.Add(flags, " (trials and candidates)");
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  const std::vector<uint64_t> seeds = seeds_flags.Seeds(flags);
  ApplyScoringFlags(flags, scoring_targets);
  if (physics != "gaussian" && physics != "flow") {
    flags.Fail("--physics is '" + physics + "', but must be gaussian or flow");
  }
  if (physics == "flow" && !flags.Given("flow")) flags.Fail("--physics flow needs --flow MODEL");
  flags.CheckOutput("out", out);
  if (flags.Given("trials-csv")) flags.CheckOutput("trials-csv", trials_csv);

  const int64_t chunk_bytes = MaxMemoryFlag(flags, max_memory);
  const std::unique_ptr<EpisodeStream> stream = OpenStreamFlag(flags, "data", data_path);
  const DatasetMetadata& data = stream->metadata();
  const models::DynamicsModel f = LoadDynamicsFlag(flags, "dynamics", dynamics_path);
  const models::HabitModel g = LoadHabitsFlag(flags, "habits", habits_path, HabitKind::kPerOperator);
  CheckFits(flags, f, "dynamics", data, "data");
  CheckFits(flags, g, "habits", data, "data");
  std::optional<models::HabitModel> pooled;
  if (flags.Given("pooled-habits")) {
    pooled = LoadHabitsFlag(flags, "pooled-habits", pooled_path, HabitKind::kPooled);
    CheckFits(flags, *pooled, "pooled-habits", data, "data");
  }
  for (const std::string& path : {dynamics_path, habits_path, pooled_path}) {
    if (!path.empty()) WarnIfTrainedElsewhere(path, data);
  }
  const std::optional<densities::StateDensity> state_prior =
      LoadStatePriorFlag(flags, "state-prior", state_prior_path, data);
  if (state_prior) scoring.state_prior = &*state_prior;
  std::optional<models::FlowModel> flow;
  if (physics == "flow") {
    flow = LoadFlowFlag(flags, "flow", flow_path);
    if (flow->field.state_dim() != data.state.size() ||
        flow->field.condition_dim() != data.state.size() + data.action.size()) {
      flags.Fail("--flow is not a physics flow p(z' | z, a) of --data's dimensions");
    }
    models::FlowDensityOptions density;
    density.ode.rtol = density.ode.atol = flow_rtol;
    flags.Check([&] { density.ode.Validate(); });
    scoring.physics = models::MakeFlowPhysicsLikelihood(*flow, density);
  }

  scoring.ranks = &CurrentRanks();  // under hpn-mpi the trial chunks split over the ranks
  studies::ProgressBars bars(!quiet);
  std::optional<inference::HabitsView> pooled_view;
  if (pooled) pooled_view = *pooled;
  const studies::ScoringCorpus corpus = studies::ReadScoringCorpus(g, *stream, chunk_bytes);
  studies::ScoringRuns result = studies::ScoreOverSeeds({f, g, pooled_view}, corpus, scoring, seeds, intervals,
                                                            bars.Context("score"));
  nlohmann::json& config = result.report["config"];
  config["data"] = data_path;
  config["dynamics"] = dynamics_path;
  config["habits"] = habits_path;
  config["pooled_habits"] = pooled_path;
  studies::RecordScoringModels(config, g, pooled ? &*pooled : nullptr, state_prior ? state_prior_path : "");
  config["physics"] = physics;
  if (flow) config["flow"] = flow_path;
  WriteJsonReport(result.report, out);
  if (flags.Given("trials-csv")) studies::WriteTrialsCsv(result, trials_csv);
  if (!quiet) PrintScoringSummary(Flags::SummaryStream(out), result);
  PrintReportWarnings(result.report);
  return 0;
}

}  // namespace hpn::cli
