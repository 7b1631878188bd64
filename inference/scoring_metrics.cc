#include "hpn/inference/scoring_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hpn/inference/log_joint.h"
#include "hpn/inference/posterior.h"
#include "hpn/inference/trial_metrics.h"
#include "hpn/internal/check.h"
#include "hpn/internal/json_matrix.h"

namespace hpn::inference {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json NumberOrNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace

TrialRecord EvaluateTrial(const CandidateScores& s, int true_index, int operator_id, double lambda,
                          const FeasibleSet& feasible) {
  constexpr const char* kFunction = "EvaluateTrial";
  const int k = static_cast<int>(s.habit.rows());
  hpn::internal::CheckInRange(kFunction, "true_index", true_index, 0, static_cast<int>(s.physics.size()) - 1);
  hpn::internal::CheckInRange(kFunction, "operator_id", operator_id, 0, k - 1);
  TrialRecord r;
  r.true_index = true_index;
  r.operator_id = operator_id;
  r.num_candidates = static_cast<int>(s.physics.size());
  // The state prior, when there is one, is part of every prior choice's log joint.
  const Eigen::VectorXd* prior = s.state_prior.size() > 0 ? &s.state_prior : nullptr;
  const Posterior physics = Posterior::FromLogJoint(LogJoint(s.physics, nullptr, 1.0, prior));
  r.mass_physics_only = physics.Mass(true_index);
  r.top1_physics_only = physics.Argmax() == true_index;
  // log p_j(m*) under every operator's prior, compared in log space.
  Eigen::VectorXd log_mass(k), mass(k);
  Eigen::VectorXi top1(k);
  for (int j = 0; j < k; ++j) {
    const Eigen::VectorXd habit = s.habit.row(j).transpose();
    const Posterior p = Posterior::FromLogJoint(LogJoint(s.physics, &habit, lambda, prior));
    log_mass[j] = p.log_probabilities()[true_index];
    mass[j] = std::exp(log_mass[j]);
    top1[j] = p.Argmax() == true_index;
  }
  r.mass_correct_habit = mass[operator_id];
  r.top1_correct_habit = top1[operator_id];
  // With one operator there is no wrong habit: NaN, reported as null.
  r.mass_wrong_habit = k > 1 ? (mass.sum() - mass[operator_id]) / (k - 1) : kNaN;
  r.top1_wrong_habit = k > 1 ? static_cast<double>(top1.sum() - top1[operator_id]) / (k - 1) : kNaN;
  r.win_against.resize(k);
  for (int j = 0; j < k; ++j) {
    r.win_against[j] = log_mass[operator_id] > log_mass[j] ? 1.0 : log_mass[operator_id] == log_mass[j] ? 0.5 : 0.0;
    if (j != operator_id) r.wins += r.win_against[j];
  }
  r.mass_pooled_habit = kNaN;
  if (s.pooled.size() > 0) {
    const Posterior p = Posterior::FromLogJoint(LogJoint(s.physics, &s.pooled, lambda, prior));
    r.mass_pooled_habit = p.Mass(true_index);
    r.top1_pooled_habit = p.Argmax() == true_index;
  }
  r.gt_feasible = feasible.Contains(s.mahalanobis2[true_index]);
  int inside = 0;
  for (int m = 0; m < s.mahalanobis2.size(); ++m) inside += m == true_index || feasible.Contains(s.mahalanobis2[m]);
  r.effective_chance = 1.0 / inside;
  return r;
}

CandidateScores SelectCandidates(const CandidateScores& s, const std::vector<int>& columns) {
  const Eigen::Map<const Eigen::VectorXi> index(columns.data(), static_cast<Eigen::Index>(columns.size()));
  CandidateScores out;
  out.physics = s.physics(index);
  out.mahalanobis2 = s.mahalanobis2(index);
  out.habit = s.habit(Eigen::all, index);
  if (s.pooled.size() > 0) out.pooled = s.pooled(index);
  if (s.state_prior.size() > 0) out.state_prior = s.state_prior(index);
  return out;
}

GeneratorColumns SplitByGenerator(const std::vector<int>& slot_generator, int true_index, int num_generators) {
  GeneratorColumns out;
  out.columns.resize(num_generators);
  out.true_column.assign(num_generators, 0);
  for (int m = 0; m < static_cast<int>(slot_generator.size()); ++m) {
    if (m == true_index) {
      for (int g = 0; g < num_generators; ++g) {
        out.true_column[g] = static_cast<int>(out.columns[g].size());
        out.columns[g].push_back(m);
      }
    } else if (slot_generator[m] >= 0 && slot_generator[m] < num_generators) {
      out.columns[slot_generator[m]].push_back(m);
    }
  }
  return out;
}

ReverseScoringResult AggregateTrials(std::vector<TrialRecord> trials, int num_operators, int num_candidates,
                                     bool has_pooled) {
  if (trials.empty()) hpn::internal::ThrowInvalidArgument("AggregateTrials", "there are no trials.");
  const int k = num_operators;
  const double n = static_cast<double>(trials.size());
  ReverseScoringResult result;
  result.num_operators = k;
  result.num_candidates = num_candidates;
  for (const TrialMetric& metric : TrialMetrics()) {
    double sum = 0.0;
    if (metric.defined(k, has_pooled)) {
      for (const TrialRecord& r : trials) sum += metric.value(r, k);
    }
    result.*metric.mean = metric.defined(k, has_pooled) ? sum / n : kNaN;
  }
  Eigen::MatrixXd wins = Eigen::MatrixXd::Zero(k, k);
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(k);
  double slots = 0.0, filled = 0.0;
  for (const TrialRecord& r : trials) {
    slots += r.neighbour_slots;
    filled += r.neighbours_filled;
    result.solver_failures += r.solver_failures;
    counts[r.operator_id] += 1;
    for (int j = 0; j < k; ++j) wins(r.operator_id, j) += r.win_against[j];
  }
  if (slots > 0) result.neighbours_fill = filled / slots;
  result.win_matrix = wins;
  for (int i = 0; i < k; ++i) {
    result.win_matrix.row(i) = counts[i] > 0 ? Eigen::RowVectorXd(wins.row(i) / counts[i])
                                             : Eigen::RowVectorXd::Constant(k, kNaN);
  }
  result.trials = std::move(trials);
  return result;
}

nlohmann::json ReverseScoringResult::ToJson() const {
  nlohmann::json j;
  for (const TrialMetric& metric : TrialMetrics()) {
    std::string pointer = std::string("/") + metric.key;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    // A figure that is always defined stays a number (a NaN there is an error the report
    // writer refuses); one outside its scope is null.
    const double value = this->*metric.mean;
    j[nlohmann::json::json_pointer(pointer)] =
        metric.scope == MetricScope::kAlways ? nlohmann::json(value) : NumberOrNull(value);
  }
  j["win_matrix"] = hpn::internal::MatrixToJsonRows(win_matrix);
  j["num_trials"] = static_cast<int64_t>(trials.size());
  j["num_candidates"] = num_candidates;
  j["num_operators"] = num_operators;
  j["solver_failures"] = solver_failures;
  if (std::isfinite(physics_calibration)) j["physics_calibration"] = physics_calibration;
  if (std::isfinite(neighbours_fill)) j["neighbours_fill"] = neighbours_fill;
  if (!by_generator.empty()) {
    nlohmann::json& by = j["by_generator"];
    for (const GeneratorScoring& g : by_generator) {
      nlohmann::json figures = g.result.ToJson();
      figures.erase("num_trials");  // the parent's; the generator's share of M is its own
      by[g.generator] = std::move(figures);
    }
  }
  return j;
}

}  // namespace hpn::inference
