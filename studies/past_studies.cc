#include "hpn/studies/past_studies.h"

#include <limits>
#include <numeric>

#include "hpn/internal/check.h"
#include "hpn/inference/reverse_scorer.h"
#include "hpn/rng.h"
#include "hpn/studies/seeded_runs.h"

namespace hpn::studies {

void PastStudyOptions::Validate() const {
  hpn::internal::CheckPositive("PastStudyOptions", "trials", trials);
  if (!map && !feasible) {
    hpn::internal::ThrowInvalidArgument("PastStudyOptions", "say which past: map, feasible or both.");
  }
  hpn::internal::CheckPositive("PastStudyOptions", "prior_sigma", prior_sigma);
  ceres.Validate();
  ipopt.Validate();
}

nlohmann::json PastStudyOptions::ToJson() const {
  return {{"trials", trials}, {"map", map}, {"feasible", feasible}, {"prior_sigma", prior_sigma},
          {"state_prior", state_prior != nullptr ? "mixture" : "gaussian around z'"},
          {"feasible_probability", feasible_probability}, {"ceres", ceres.ToJson()}, {"ipopt", ipopt.ToJson()},
          {"seed", seed}};
}

inference::PastBounds WorldPastBounds(const Dataset& data) {
  inference::PastBounds bounds;
  const nlohmann::json config = nlohmann::json::parse(data.metadata.world_config_json, nullptr, false);
  if (config.is_discarded() || !config.is_object()) return bounds;
  // A list of bounds, null where a dimension is unbounded.
  auto vector = [](const nlohmann::json& j, double unbounded) {
    Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
    for (size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = j[i].is_null() ? unbounded : j[i].get<double>();
    return v;
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (config.contains("bounds")) {  // the world lists them (stack)
    const nlohmann::json& b = config["bounds"];
    bounds.state_lower = vector(b.at("state_lower"), -kInf);
    bounds.state_upper = vector(b.at("state_upper"), kInf);
    bounds.action_lower = vector(b.at("action_lower"), -kInf);
    bounds.action_upper = vector(b.at("action_upper"), kInf);
    return bounds;
  }
  if (!config.contains("physics")) return bounds;
  const nlohmann::json& p = config["physics"];  // arm7: joint and velocity limits
  if (p.contains("lower") && p.contains("upper")) {
    bounds.state_lower = vector(p["lower"], -kInf);
    bounds.state_upper = vector(p["upper"], kInf);
  }
  if (p.contains("velocity_limit")) {
    // Commanded actions beyond the limits saturate; twice the limit bounds what is useful.
    bounds.action_upper = 2.0 * vector(p["velocity_limit"], kInf);
    bounds.action_lower = -bounds.action_upper;
  }
  return bounds;
}

PastStudy RunPastStudy(inference::DynamicsView dynamics, inference::HabitsView habits, const Dataset& data,
                       const PastStudyOptions& options, const StudyContext& context) {
  options.Validate();
  const inference::PastBounds bounds = WorldPastBounds(data);
  const TransitionTable table = data.Flatten();
  std::vector<int64_t> targets(table.size());
  std::iota(targets.begin(), targets.end(), 0);
  std::mt19937_64 rng(options.seed);
  Shuffle(targets, rng);
  targets.resize(std::min<int64_t>(options.trials, table.size()));

  PastStudy out;
  out.seed = options.seed;
  int map_converged = 0, feasible_converged = 0, inside = 0;
  double map_state_error = 0.0, feasible_state_error = 0.0;
  for (size_t i = 0; i < targets.size(); ++i) {
    const int64_t t = targets[i];
    const Eigen::VectorXd z = table.states.col(t), a = table.actions.col(t), next = table.next_states.col(t),
                          u = table.commands.col(t);
    PastTrial trial{.transition = t, .operator_id = table.operator_ids[t]};
    // Start from "no motion": the past at z' with zero action.
    const Eigen::VectorXd a0 = Eigen::VectorXd::Zero(dynamics.action_dim());
    inference::PastProblem problem(dynamics, next);
    problem.WithHabit(habits, trial.operator_id, u);
    if (options.state_prior != nullptr) {
      problem.WithStateDensity(*options.state_prior);
    } else {
      problem.WithStatePrior(next, options.prior_sigma);
    }
    const auto errors = [&](const inference::SolvedPast& p, SolvedPastError& e) {
      e.summary = p.summary;
      e.state_error = (p.state - z).norm();
      e.action_error = (p.action - a).norm();
    };
    if (options.map) {
      const inference::SolvedPast p = inference::SolvePast(problem, next, a0, options.ceres);
      trial.map.emplace();
      errors(p, *trial.map);
      trial.map->log_joint = problem.LogJoint(p.state, p.action);
      map_converged += p.summary.converged();
      map_state_error += trial.map->state_error;
    }
    if (options.feasible) {
      problem.WithBounds(bounds).InsideFeasibleSet(options.feasible_probability);
      const inference::SolvedPast p = inference::SolvePastWithIpopt(problem, next, a0, options.ipopt);
      trial.feasible.emplace();
      errors(p, *trial.feasible);
      trial.feasible->mahalanobis2 = problem.PhysicsMahalanobis2(p.state, p.action);
      trial.feasible->radius2 = problem.feasible_set()->radius2();
      feasible_converged += p.summary.converged();
      inside += problem.feasible_set()->Contains(trial.feasible->mahalanobis2, options.ipopt.constraint_tolerance);
      feasible_state_error += trial.feasible->state_error;
    }
    out.trials.push_back(std::move(trial));
    context.Progress("past", static_cast<int64_t>(i) + 1, static_cast<int64_t>(targets.size()));
  }
  const double n = static_cast<double>(targets.size());
  if (options.map) out.map = PastFigures{map_converged / n, std::nullopt, map_state_error / n};
  if (options.feasible) out.feasible = PastFigures{feasible_converged / n, inside / n, feasible_state_error / n};
  out.num_trials = static_cast<int64_t>(targets.size());
  out.report = hpn::internal::FieldsToJson(out);
  StampReport(out.report, "past", context.command, options.ToJson());
  return out;
}

AssignmentStudy RunAssignmentStudy(inference::HabitsView habits, const Dataset& data,
                                   inference::AssignmentOptions options, bool known_counts,
                                   const StudyContext& context) {
  AssignmentStudy out;
  for (const Episode& e : data.episodes) out.truth.push_back(e.operator_id);
  if (known_counts) {
    options.known_counts.assign(habits.num_operators(), 0.0);
    for (int t : out.truth) options.known_counts[t] += 1.0;
  }
  out.assignment = inference::AssignOperators(inference::EpisodeLogLikelihoods(habits, data), out.truth, options);
  out.operator_id_chance = 1.0 / habits.num_operators();
  out.report = out.assignment.ToJson();
  out.report["truth"] = out.truth;
  out.report["num_episodes"] = out.num_episodes();
  out.report["operator_id_chance"] = out.operator_id_chance;
  StampReport(out.report, "assign", context.command,
              {{"tau", options.tau}, {"known_counts", options.known_counts}, {"max_iterations", options.max_iterations}});
  return out;
}

}  // namespace hpn::studies
