// hpn past --data D --dynamics F --habits G --map|--feasible [--trials N] --out report.json
// (RunPastStudy): MAP pasts with Ceres and habit-likely pasts inside F with Ipopt.
#include <cstdio>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/models/model_io.h"
#include "hpn/report.h"
#include "hpn/studies/past_studies.h"
#include "options.h"
#include "progress_bars.h"

namespace hpn::cli {

int RunPast(const Args& args) {
  std::string data_path, dynamics_path, habits_path, out;
  studies::PastStudyOptions study;
  po::options_description options("options");
  options.add_options()
      ("data", po::value(&data_path)->required(), "dataset with the target transitions")
      ("dynamics", po::value(&dynamics_path)->required(), "dynamics model f")
      ("habits", po::value(&habits_path)->required(), "per-operator habit models")
      ("map", "solve the MAP past with Ceres")
      ("feasible", "solve the habit-likely past inside the feasible set with Ipopt")
      ("trials", po::value(&study.trials)->default_value(study.trials), "target transitions")
      ("prior-sigma", po::value(&study.prior_sigma)->default_value(study.prior_sigma), "state prior scale around z'")
      ("seed", po::value(&study.seed)->default_value(0), "seed of the target draw")
      ("out", po::value(&out)->required(), "report to write (JSON)")
      ("quiet,q", "no progress bar or summary");
  po::variables_map values;
  if (!ParseOptions("past", "--data D --dynamics F --habits G --map|--feasible --out R", args, options, values)) {
    return 0;
  }
  const bool quiet = values.count("quiet") > 0;
  study.map = values.count("map") > 0;
  study.feasible = values.count("feasible") > 0;
  if (!study.map && !study.feasible) throw UsageError{"past", "say which past: --map, --feasible or both"};
  if (study.trials < 1) throw UsageError{"past", "--trials must be at least 1"};

  const Dataset data = ReadDataset(data_path);
  const models::DynamicsModel f = models::LoadDynamicsModel(dynamics_path);
  const models::HabitModel g = models::LoadHabitModel(habits_path);
  if (g.num_operators() != data.metadata.num_operators() || f.state_dim() != data.metadata.state.size()) {
    throw UsageError{"past", "the models do not match " + data_path + "'s operators or dimensions"};
  }
  ProgressBars bars(!quiet);
  nlohmann::json report = studies::RunPastStudy(f, g, data, study, bars.Context("past"));
  report["config"]["data"] = data_path;
  report["config"]["dynamics"] = dynamics_path;
  report["config"]["habits"] = habits_path;
  WriteJsonReport(report, out);
  if (!quiet) {
    const int64_t n = report["num_trials"].get<int64_t>();
    if (study.map) {
      std::printf("MAP past (Ceres): %.0f/%lld converged, mean |z - z*| %.4g\n",
                  report["map"]["converged"].get<double>() * n, static_cast<long long>(n),
                  report["map"]["mean_state_error"].get<double>());
    }
    if (study.feasible) {
      std::printf("feasible past (Ipopt): %.0f/%lld converged, %.0f inside F, mean |z - z*| %.4g\n",
                  report["feasible"]["converged"].get<double>() * n, static_cast<long long>(n),
                  report["feasible"]["inside_feasible_set"].get<double>() * n,
                  report["feasible"]["mean_state_error"].get<double>());
    }
    std::printf("wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
