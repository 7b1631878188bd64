// hpn past --data D --dynamics F --habits G --map|--feasible [--trials N] --out report.json
// (RunPastStudy): MAP pasts with Ceres and habit-likely pasts inside F with Ipopt.
#include <cstdio>
#include <optional>

#include "commands.h"
#include "flags.h"
#include "hpn/report.h"
#include "hpn/studies/past_studies.h"
#include "model_flags.h"
#include "hpn/studies/progress_bars.h"

namespace hpn::cli {

int RunPast(const Args& args) {
  std::string data_path, dynamics_path, habits_path, out, state_prior_path;
  studies::PastStudyOptions study;
  Flags flags("past", "--data D --dynamics F --habits G --map|--feasible --out R");
  flags.Required("data", &data_path, "dataset with the target transitions")
      .Required("dynamics", &dynamics_path, "dynamics model f")
      .Required("habits", &habits_path, "per-operator habit models")
      .Switch("map", "solve the MAP past with Ceres")
      .Switch("feasible", "solve the habit-likely past inside the feasible set with Ipopt")
      .Add("trials", &study.trials, "target transitions")
      .Add("prior-sigma", &study.prior_sigma, "state prior scale around z'")
      .Optional("state-prior", &state_prior_path,
                "a learned state prior p(z) (hpn train state-prior) instead; none: the Gaussian around z'")
      .Add("seed", &study.seed, "seed of the target draw")
      .Required("out", &out, "report to write (JSON; - for standard output)")
      .Switch("quiet,q", "no progress bar or summary");
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  study.map = flags.Given("map");
  study.feasible = flags.Given("feasible");
  if (!study.map && !study.feasible) flags.Fail("say which past: --map, --feasible or both");
  flags.Check([&] { study.Validate(); });
  flags.CheckOutput("out", out);

  const Dataset data = ReadDatasetFlag(flags, "data", data_path);
  const models::DynamicsModel f = LoadDynamicsFlag(flags, "dynamics", dynamics_path);
  const models::HabitModel g = LoadHabitsFlag(flags, "habits", habits_path, HabitKind::kPerOperator);
  CheckFits(flags, f, "dynamics", data.metadata, "data");
  CheckFits(flags, g, "habits", data.metadata, "data");
  if (!inference::HabitsView(g).has_derivatives()) {
    flags.Fail("--habits is a flow habit model, which has no least-squares form: MAP and feasible pasts need a "
               "gaussian or mixture habit (hpn train habit --density)");
  }
  const std::optional<densities::StateDensity> state_prior =
      LoadStatePriorFlag(flags, "state-prior", state_prior_path, data.metadata);
  if (state_prior) {
    if (!flags.Defaulted("prior-sigma")) flags.Fail("--prior-sigma is the Gaussian prior's scale: give it or --state-prior");
    study.state_prior = &*state_prior;
  }
  studies::ProgressBars bars(!quiet);
  const studies::PastStudy past = studies::RunPastStudy(f, g, data, study, bars.Context("past"));
  nlohmann::json report = past.report;
  report["config"]["data"] = data_path;
  report["config"]["dynamics"] = dynamics_path;
  report["config"]["habits"] = habits_path;
  report["config"]["state_prior_model"] = state_prior ? state_prior_path : "";
  WriteJsonReport(report, out);
  if (!quiet) {
    std::FILE* summary = Flags::SummaryStream(out);
    const int64_t n = past.num_trials;
    if (past.map) {
      std::fprintf(summary, "MAP past (Ceres): %.0f/%lld converged, mean |z - z*| %.4g\n", past.map->converged * n,
                   static_cast<long long>(n), past.map->mean_state_error);
    }
    if (past.feasible) {
      std::fprintf(summary, "feasible past (Ipopt): %.0f/%lld converged, %.0f inside F, mean |z - z*| %.4g\n",
                   past.feasible->converged * n, static_cast<long long>(n), *past.feasible->inside_feasible_set * n,
                   past.feasible->mean_state_error);
    }
    std::fprintf(summary, "wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
