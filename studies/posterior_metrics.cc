#include "hpn/studies/posterior_metrics.h"

#include <cmath>
#include <map>
#include <string>

#include "hpn/inference/feasible_set.h"
#include "hpn/inference/reverse_scorer.h"
#include "hpn/inference/scoring_metrics.h"
#include "hpn/internal/check.h"
#include "hpn/studies/seeded_runs.h"

namespace hpn::studies {

namespace {

constexpr const char* kFunction = "PosteriorMetrics";

[[noreturn]] void Fail(const std::string& message) { hpn::internal::ThrowInvalidArgument(kFunction, message); }

std::string At(size_t t) { return "trial " + std::to_string(t); }

void CheckFinite(const Eigen::Ref<const Eigen::MatrixXd>& values, const std::string& field, size_t t) {
  for (Eigen::Index m = 0; m < values.cols(); ++m) {
    for (Eigen::Index i = 0; i < values.rows(); ++i) {
      if (!std::isfinite(values(i, m))) {
        Fail(field + " is " + std::to_string(values(i, m)) + " at " + At(t) + ", candidate " + std::to_string(m) +
             ": give finite values (clip an impossible candidate's -inf to a large negative log-likelihood).");
      }
    }
  }
}

// Sizes, ranges and finiteness of everything given, named by trial and candidate.
void CheckGiven(const GivenScores& given, int k, bool has_pooled, bool has_distances) {
  const size_t n = given.trials.size();
  if (given.true_index.size() != n || given.operator_ids.size() != n) {
    Fail("true_index has " + std::to_string(given.true_index.size()) + " entries and operator " +
         std::to_string(given.operator_ids.size()) + ", but there are " + std::to_string(n) + " trials.");
  }
  if (!given.episode_ids.empty() && given.episode_ids.size() != n) {
    Fail("episode has " + std::to_string(given.episode_ids.size()) + " entries, but there are " + std::to_string(n) +
         " trials.");
  }
  if (!given.generators.empty() && given.generators.size() != n) {
    Fail("generator has " + std::to_string(given.generators.size()) + " rows, but there are " + std::to_string(n) +
         " trials.");
  }
  if (has_distances && given.state_dim < 1) Fail("state_dim must be given (dim z >= 1) with mahalanobis2.");
  for (size_t t = 0; t < n; ++t) {
    const inference::CandidateScores& s = given.trials[t];
    const Eigen::Index m = s.physics.size();
    if (m < 1) Fail(At(t) + " has no candidates.");
    if (s.habit.rows() != k || s.habit.cols() != m) {
      Fail("log_habit of " + At(t) + " is " + std::to_string(s.habit.cols()) + " candidates x " +
           std::to_string(s.habit.rows()) + " operators, expected " + std::to_string(m) + " x " + std::to_string(k) + ".");
    }
    if ((s.pooled.size() > 0) != has_pooled || (has_pooled && s.pooled.size() != m)) {
      Fail("log_pooled of " + At(t) + " has " + std::to_string(s.pooled.size()) + " candidates, expected " +
           std::to_string(has_pooled ? m : 0) + ".");
    }
    if ((s.mahalanobis2.size() > 0) != has_distances || (has_distances && s.mahalanobis2.size() != m)) {
      Fail("mahalanobis2 of " + At(t) + " has " + std::to_string(s.mahalanobis2.size()) + " candidates, expected " +
           std::to_string(has_distances ? m : 0) + ".");
    }
    CheckFinite(s.physics.transpose(), "log_physics", t);
    CheckFinite(s.habit, "log_habit", t);
    if (has_pooled) CheckFinite(s.pooled.transpose(), "log_pooled", t);
    if (has_distances) CheckFinite(s.mahalanobis2.transpose(), "mahalanobis2", t);
    if (given.true_index[t] < 0 || given.true_index[t] >= m) {
      Fail("true_index of " + At(t) + " is " + std::to_string(given.true_index[t]) + ", outside 0.." +
           std::to_string(m - 1) + ".");
    }
    if (given.operator_ids[t] < 0 || given.operator_ids[t] >= k) {
      Fail("operator of " + At(t) + " is " + std::to_string(given.operator_ids[t]) + ", outside 0.." +
           std::to_string(k - 1) + " (log_habit's operators).");
    }
    if (!given.generators.empty()) {
      if (static_cast<Eigen::Index>(given.generators[t].size()) != m) {
        Fail("generator of " + At(t) + " has " + std::to_string(given.generators[t].size()) + " slots, expected " +
             std::to_string(m) + ".");
      }
      for (const int g : given.generators[t]) {
        if (g < -1 || g >= static_cast<int>(given.generator_names.size())) {
          Fail("generator of " + At(t) + " names generator " + std::to_string(g) + ", but there are " +
               std::to_string(given.generator_names.size()) + " names.");
        }
      }
    }
  }
}

// Operator identification over the episodes' trials: sum over an episode's trials of
// the truth's l_hab(m*; k), in order of the episodes' first trials.
inference::OperatorIdentification IdentifyEpisodes(const GivenScores& given, int k) {
  std::map<int64_t, size_t> row_of;
  std::vector<int> operators;
  Eigen::MatrixXd evidence = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(given.trials.size()), k);
  for (size_t t = 0; t < given.trials.size(); ++t) {
    const auto [it, added] = row_of.emplace(given.episode_ids[t], operators.size());
    if (added) {
      operators.push_back(given.operator_ids[t]);
    } else if (operators[it->second] != given.operator_ids[t]) {
      Fail("episode " + std::to_string(given.episode_ids[t]) + " has trials of operators " +
           std::to_string(operators[it->second]) + " and " + std::to_string(given.operator_ids[t]) + " (" + At(t) +
           "): an episode is one operator's.");
    }
    evidence.row(static_cast<Eigen::Index>(it->second)) += given.trials[t].habit.col(given.true_index[t]).transpose();
  }
  return inference::IdentifyFromEvidence(evidence.topRows(static_cast<Eigen::Index>(operators.size())), operators);
}

void EraseFeasibility(nlohmann::json& j) {
  j.erase("gt_feasible");
  j.erase("effective_chance");
}

}  // namespace

nlohmann::json PosteriorMetricsOptions::ToJson() const {
  return {{"lambda", lambda}, {"feasible_probability", feasible_probability}, {"intervals", intervals.ToJson()}};
}

nlohmann::json PosteriorMetrics(const GivenScores& given, const PosteriorMetricsOptions& options) {
  hpn::internal::CheckNonNegative(kFunction, "lambda", options.lambda);
  options.intervals.Validate();
  if (given.trials.empty()) Fail("there are no trials.");
  const int k = static_cast<int>(given.trials.front().habit.rows());
  if (k < 1) Fail("log_habit has no operators.");
  const bool has_pooled = given.trials.front().pooled.size() > 0;
  const bool has_distances = given.trials.front().mahalanobis2.size() > 0;
  CheckGiven(given, k, has_pooled, has_distances);
  // Without distances F is not known: zeros make every candidate "feasible", and the
  // two figures that read F are left out of the report.
  const inference::FeasibleSet feasible(has_distances ? given.state_dim : 1, options.feasible_probability);
  const int num_generators = static_cast<int>(given.generator_names.size());
  std::vector<inference::TrialRecord> records;
  std::vector<std::vector<inference::TrialRecord>> generator_records(given.generators.empty() ? 0 : num_generators);
  int max_candidates = 0;
  std::vector<int> generator_sizes(num_generators, 0);
  for (size_t t = 0; t < given.trials.size(); ++t) {
    // Zero distances where none were given (a copy only then).
    inference::CandidateScores without_distances;
    if (!has_distances) {
      without_distances = given.trials[t];
      without_distances.mahalanobis2 = Eigen::VectorXd::Zero(without_distances.physics.size());
    }
    const inference::CandidateScores& s = has_distances ? given.trials[t] : without_distances;
    const auto label = [&](inference::TrialRecord r) {
      r.trial = static_cast<int64_t>(t);
      r.episode_id = given.episode_ids.empty() ? static_cast<int64_t>(t) : given.episode_ids[t];
      return r;
    };
    records.push_back(label(inference::EvaluateTrial(s, given.true_index[t], given.operator_ids[t], options.lambda, feasible)));
    max_candidates = std::max(max_candidates, static_cast<int>(s.physics.size()));
    if (given.generators.empty()) continue;
    const inference::GeneratorColumns split = inference::SplitByGenerator(given.generators[t], given.true_index[t], num_generators);
    for (int g = 0; g < num_generators; ++g) {
      generator_sizes[g] = std::max(generator_sizes[g], static_cast<int>(split.columns[g].size()));
      generator_records[g].push_back(label(inference::EvaluateTrial(inference::SelectCandidates(s, split.columns[g]),
                                                                    split.true_column[g], given.operator_ids[t],
                                                                    options.lambda, feasible)));
    }
  }
  inference::ReverseScoringResult result = inference::AggregateTrials(std::move(records), k, max_candidates, has_pooled);
  for (size_t g = 0; g < generator_records.size(); ++g) {
    inference::ReverseScoringResult alone =
        inference::AggregateTrials(std::move(generator_records[g]), k, generator_sizes[g], has_pooled);
    alone.trials.clear();
    result.by_generator.push_back({given.generator_names[g], std::move(alone)});
  }
  nlohmann::json report = result.ToJson();
  if (!has_distances) {
    EraseFeasibility(report);
    if (report.contains("by_generator")) {
      for (auto& [name, figures] : report["by_generator"].items()) EraseFeasibility(figures);
    }
  }
  std::vector<inference::OperatorIdentification> identifications;
  if (!given.episode_ids.empty()) {
    identifications.push_back(IdentifyEpisodes(given, k));
    report["operator_id_top1"] = identifications.back().top1;
    report["operator_id_chance"] = identifications.back().chance;
    report["operator_identification"] = identifications.back().ToJson();
  }
  report["intervals"] = ScoringIntervals({result}, identifications, true, options.intervals).ToJson();
  nlohmann::json config = options.ToJson();
  config["num_trials"] = static_cast<int64_t>(given.trials.size());
  config["state_dim"] = has_distances ? nlohmann::json(given.state_dim) : nlohmann::json(nullptr);
  config["generators"] = given.generator_names;
  config["episodes_given"] = !given.episode_ids.empty();
  StampReport(report, "posterior_metrics", "posterior_metrics", config);
  return report;
}

}  // namespace hpn::studies
