#include "hpn/inference/reverse_scorer.h"

#include <tbb/parallel_for.h>

#include <mutex>
#include <numeric>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/internal/json_matrix.h"
#include "hpn/rng.h"

namespace hpn::inference {

void ReverseScoringOptions::Validate() const {
  candidates.Validate();
  hpn::internal::CheckPositive("ReverseScoringOptions", "num_trials", num_trials);
  hpn::internal::CheckNonNegative("ReverseScoringOptions", "lambda", lambda);
  hpn::internal::CheckPositive("ReverseScoringOptions", "chunk_size", chunk_size);
  FeasibleSet(1, feasible_probability);  // throws for a probability outside (0, 1)
}

nlohmann::json ReverseScoringOptions::ToJson() const {
  nlohmann::json j = candidates.ToJson();
  j["num_trials"] = num_trials;
  j["lambda"] = lambda;
  j["chunk_size"] = chunk_size;
  j["feasible_probability"] = feasible_probability;
  j["precision"] = ToString(precision);
  j["seed"] = seed;
  return j;
}

namespace {

void CheckModels(DynamicsView dynamics, HabitsView habits, const std::optional<HabitsView>& pooled,
                 const DatasetMetadata& md) {
  constexpr const char* kFunction = "ScoreReverse";
  if (dynamics.state_dim() != md.state.size() || dynamics.action_dim() != md.action.size()) {
    hpn::internal::ThrowInvalidArgument(kFunction, "the dynamics model's dimensions disagree with the data.");
  }
  for (const HabitsView* g : std::initializer_list<const HabitsView*>{&habits, pooled ? &*pooled : nullptr}) {
    if (g == nullptr) continue;
    if (g->state_dim() != md.state.size() || g->command_dim() != md.command.size() ||
        g->action_dim() != md.action.size()) {
      hpn::internal::ThrowInvalidArgument(kFunction, "the habit model's dimensions disagree with the data.");
    }
  }
  if (habits.num_operators() != md.num_operators()) {
    hpn::internal::ThrowInvalidArgument(kFunction, "the habit model knows " + std::to_string(habits.num_operators()) +
                                                       " operators, the data has " +
                                                       std::to_string(md.num_operators()) + ".");
  }
}

}  // namespace

ReverseScoringResult ScoreReverse(DynamicsView dynamics, HabitsView habits, std::optional<HabitsView> pooled,
                                  const Dataset& test, const ReverseScoringOptions& options) {
  options.Validate();
  CheckModels(dynamics, habits, pooled, test.metadata);
  const TransitionTable table = test.Flatten();
  const CandidateSampler sampler(table, dynamics, pooled, test.metadata.dt, options.candidates);
  const CandidateScorer scorer(dynamics, habits, pooled, options.precision, options.physics);
  const FeasibleSet feasible(dynamics.state_dim(), options.feasible_probability);

  // Targets: a seeded sample of the test transitions.
  std::vector<int64_t> targets(table.size());
  std::iota(targets.begin(), targets.end(), 0);
  std::mt19937_64 rng(DeriveSeed(options.seed, 0));
  Shuffle(targets, rng);
  targets.resize(std::min<int64_t>(options.num_trials, table.size()));
  const int64_t num_trials = static_cast<int64_t>(targets.size());
  const int64_t num_chunks = (num_trials + options.chunk_size - 1) / options.chunk_size;

  std::vector<std::vector<TrialRecord>> chunks(num_chunks);
  std::mutex progress_mutex;
  int64_t done = 0;
  tbb::parallel_for(int64_t{0}, num_chunks, [&](int64_t c) {
    std::mt19937_64 chunk_rng(DeriveSeed(options.seed, 1 + c));
    const int64_t first = c * options.chunk_size;
    const int64_t last = std::min(first + options.chunk_size, num_trials);
    const std::vector<int64_t> chunk_targets(targets.begin() + first, targets.begin() + last);
    const std::vector<CandidateSet> sets = sampler.SampleChunk(chunk_targets, chunk_rng);
    Eigen::MatrixXd next(table.next_states.rows(), last - first), u(table.commands.rows(), last - first);
    std::vector<const CandidateSet*> pointers;
    for (int64_t i = 0; i < last - first; ++i) {
      next.col(i) = table.next_states.col(chunk_targets[i]);
      u.col(i) = table.commands.col(chunk_targets[i]);
      pointers.push_back(&sets[i]);
    }
    const std::vector<CandidateScores> scores = scorer.Score(pointers, next, u);
    for (int64_t i = 0; i < last - first; ++i) {
      const int64_t target = chunk_targets[i];
      TrialRecord r = EvaluateTrial(scores[i], sets[i].true_index, table.operator_ids[target], options.lambda, feasible);
      r.trial = first + i;
      r.transition = target;
      r.task_id = table.task_ids[target];
      r.solver_failures = sets[i].solver_failures;
      chunks[c].push_back(std::move(r));
    }
    if (options.progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      done += last - first;
      options.progress(done, num_trials);
    }
  });

  // Reduce in chunk order: the same sums whatever the thread count.
  std::vector<TrialRecord> trials;
  for (std::vector<TrialRecord>& chunk : chunks) {
    for (TrialRecord& r : chunk) trials.push_back(std::move(r));
  }
  return AggregateTrials(std::move(trials), habits.num_operators(), options.candidates.num_candidates,
                         pooled.has_value());
}

Eigen::MatrixXd EpisodeLogLikelihoods(HabitsView habits, const Dataset& data) {
  const int k = habits.num_operators();
  Eigen::MatrixXd l(data.episodes.size(), k);
  for (size_t i = 0; i < data.episodes.size(); ++i) {
    const Episode& e = data.episodes[i];
    for (int j = 0; j < k; ++j) {
      // The habit factor's residual a - g_k(z, u), for the whole episode at once.
      l(i, j) = habits.noise(j).LogLikelihood(e.actions - habits.PredictBatch(j, e.states, e.commands)).sum();
    }
  }
  return l;
}

OperatorIdentification IdentifyOperators(HabitsView habits, const Dataset& test) {
  const int k = habits.num_operators();
  OperatorIdentification out;
  out.chance = 1.0 / k;
  out.confusion = Eigen::MatrixXi::Zero(k, k);
  const Eigen::MatrixXd evidence = EpisodeLogLikelihoods(habits, test);
  int64_t correct = 0;
  for (size_t i = 0; i < test.episodes.size(); ++i) {
    const Episode& e = test.episodes[i];
    Eigen::Index best = 0;
    evidence.row(i).maxCoeff(&best);
    if (e.operator_id >= 0 && e.operator_id < k) out.confusion(e.operator_id, best) += 1;
    correct += best == e.operator_id;
    out.num_episodes += 1;
  }
  out.top1 = out.num_episodes ? static_cast<double>(correct) / out.num_episodes : 0.0;
  return out;
}

nlohmann::json OperatorIdentification::ToJson() const {
  return {{"operator_id_top1", top1},
          {"operator_id_chance", chance},
          {"num_episodes", num_episodes},
          {"confusion", hpn::internal::MatrixToJsonRows(confusion)}};
}

}  // namespace hpn::inference
