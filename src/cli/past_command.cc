// hpn past --data D --dynamics F --habits G --map|--feasible [--trials N] --out report.json
//
// For N target transitions (seeded), finds the MAP past (Ceres: physics + the true
// operator's habit + a state prior around z') and/or the most habit-likely past inside
// the physics-feasible set (Ipopt, joint and action limits of the world as bounds), and
// reports per trial whether the solve converged, its cost, and its distance to the truth.
#include <cmath>
#include <cstdio>
#include <numeric>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/inference/constrained_solvers.h"
#include "hpn/inference/past_solvers.h"
#include "hpn/models/model_io.h"
#include "hpn/progress.h"
#include "hpn/report.h"
#include "hpn/rng.h"
#include "hpn/version.h"
#include "options.h"

namespace hpn::cli {

namespace {

// Joint limits and velocity limits from an arm7 file's world_config, if present.
void WorldBounds(const Dataset& data, inference::FeasiblePastOptions* options) {
  const nlohmann::json config = nlohmann::json::parse(data.metadata.world_config_json, nullptr, false);
  if (config.is_discarded() || !config.contains("physics")) return;
  const auto& p = config["physics"];
  auto vector = [](const nlohmann::json& j) {
    const auto v = j.get<std::vector<double>>();
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), v.size()));
  };
  if (p.contains("lower") && p.contains("upper")) {
    options->state_lower = vector(p["lower"]);
    options->state_upper = vector(p["upper"]);
  }
  if (p.contains("velocity_limit")) {
    // Commanded actions beyond the limits saturate; twice the limit bounds what is useful.
    options->action_upper = 2.0 * vector(p["velocity_limit"]);
    options->action_lower = -options->action_upper;
  }
}

}  // namespace

int RunPast(const Args& args) {
  std::string data_path, dynamics_path, habits_path, out;
  int trials = 20;
  uint64_t seed = 0;
  inference::PastSolverOptions map_options;
  inference::FeasiblePastOptions feasible_options;
  po::options_description options("options");
  options.add_options()
      ("data", po::value(&data_path)->required(), "dataset with the target transitions")
      ("dynamics", po::value(&dynamics_path)->required(), "dynamics model f")
      ("habits", po::value(&habits_path)->required(), "per-operator habit models")
      ("map", "solve the MAP past with Ceres")
      ("feasible", "solve the habit-likely past inside the feasible set with Ipopt")
      ("trials", po::value(&trials)->default_value(trials), "target transitions")
      ("prior-sigma", po::value(&map_options.prior_sigma)->default_value(map_options.prior_sigma),
       "state prior scale around z'")
      ("seed", po::value(&seed)->default_value(0), "seed of the target draw")
      ("out", po::value(&out)->required(), "report to write (JSON)")
      ("quiet,q", "no progress bar or summary");
  po::variables_map values;
  if (!ParseOptions("past", "--data D --dynamics F --habits G --map|--feasible --out R", args,
                    options, values)) {
    return 0;
  }
  const bool quiet = values.count("quiet") > 0;
  const bool do_map = values.count("map") > 0, do_feasible = values.count("feasible") > 0;
  if (!do_map && !do_feasible) throw UsageError{"past", "say which past: --map, --feasible or both"};
  if (trials < 1) throw UsageError{"past", "--trials must be at least 1"};
  feasible_options.prior_sigma = map_options.prior_sigma;

  const Dataset data = ReadDataset(data_path);
  const models::DynamicsModel f = models::LoadDynamicsModel(dynamics_path);
  const models::HabitModel g = models::LoadHabitModel(habits_path);
  if (g.num_operators() != data.metadata.num_operators() || f.state_dim() != data.metadata.state.size()) {
    throw UsageError{"past", "the models do not match " + data_path + "'s operators or dimensions"};
  }
  WorldBounds(data, &feasible_options);
  const TransitionTable table = data.Flatten();
  std::vector<int64_t> targets(table.size());
  std::iota(targets.begin(), targets.end(), 0);
  std::mt19937_64 rng(seed);
  Shuffle(targets, rng);
  targets.resize(std::min<int64_t>(trials, table.size()));

  nlohmann::json records = nlohmann::json::array();
  int map_converged = 0, feasible_converged = 0, inside = 0;
  double map_state_error = 0.0, feasible_state_error = 0.0;
  ProgressBar bar("past", static_cast<int64_t>(targets.size()), !quiet);
  for (size_t i = 0; i < targets.size(); ++i) {
    const int64_t t = targets[i];
    const Eigen::VectorXd z = table.states.col(t), a = table.actions.col(t),
                          next = table.next_states.col(t), u = table.commands.col(t);
    const int k = table.operator_ids[t];
    nlohmann::json record = {{"transition", t}, {"operator", k}};
    // Start from "no motion": the past at z' with zero action.
    const Eigen::VectorXd a0 = Eigen::VectorXd::Zero(f.action_dim());
    if (do_map) {
      const inference::SolvedPast p = inference::SolveMapPast(f, &g, k, next, u, next, next, a0, map_options);
      map_converged += p.summary.converged;
      map_state_error += (p.state - z).norm();
      record["map"] = {{"summary", p.summary.ToJson()},
                       {"state_error", (p.state - z).norm()},
                       {"action_error", (p.action - a).norm()}};
    }
    if (do_feasible) {
      const inference::FeasiblePast p =
          inference::SolveFeasiblePast(f, g, k, next, u, next, next, a0, feasible_options);
      feasible_converged += p.summary.converged;
      inside += p.mahalanobis2 <= p.radius2 * (1 + 1e-6);
      feasible_state_error += (p.state - z).norm();
      record["feasible"] = {{"summary", p.summary.ToJson()},
                            {"mahalanobis2", p.mahalanobis2},
                            {"radius2", p.radius2},
                            {"state_error", (p.state - z).norm()},
                            {"action_error", (p.action - a).norm()}};
    }
    records.push_back(record);
    bar.Update(static_cast<int64_t>(i) + 1);
  }
  bar.Finish();
  const double n = static_cast<double>(targets.size());
  nlohmann::json report = {
      {"command", "past"},
      {"hpn_version", HPN_VERSION_STRING},
      {"seed", seed},
      {"config", {{"data", data_path}, {"dynamics", dynamics_path}, {"habits", habits_path},
                  {"trials", trials}, {"prior_sigma", map_options.prior_sigma},
                  {"map", do_map}, {"feasible", do_feasible}}},
      {"trials", records}};
  if (do_map) {
    report["map"] = {{"converged", map_converged / n}, {"mean_state_error", map_state_error / n}};
  }
  if (do_feasible) {
    report["feasible"] = {{"converged", feasible_converged / n}, {"inside_feasible_set", inside / n},
                          {"mean_state_error", feasible_state_error / n}};
  }
  WriteJsonReport(report, out);
  if (!quiet) {
    if (do_map) {
      std::printf("MAP past (Ceres): %d/%zu converged, mean |z - z*| %.4g\n", map_converged,
                  targets.size(), map_state_error / n);
    }
    if (do_feasible) {
      std::printf("feasible past (Ipopt): %d/%zu converged, %d inside F, mean |z - z*| %.4g\n",
                  feasible_converged, targets.size(), inside, feasible_state_error / n);
    }
    std::printf("wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
