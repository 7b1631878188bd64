#include "hpn/inference/reverse_scorer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <mutex>
#include <numeric>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/internal/json_matrix.h"
#include "hpn/job_ranks.h"
#include "hpn/rng.h"

namespace hpn::inference {

void ReverseScoringOptions::Validate() const {
  candidates.Validate();
  hpn::internal::CheckPositive("ReverseScoringOptions", "num_trials", num_trials);
  hpn::internal::CheckNonNegative("ReverseScoringOptions", "lambda", lambda);
  hpn::internal::CheckInRange("ReverseScoringOptions", "calibration_threshold", calibration_threshold, 0.0, 1.0);
  hpn::internal::CheckPositive("ReverseScoringOptions", "chunk_size", chunk_size);
}

nlohmann::json ReverseScoringOptions::ToJson() const {
  nlohmann::json j = candidates.ToJson();
  j["num_trials"] = num_trials;
  j["lambda"] = lambda;
  j["calibration_threshold"] = calibration_threshold;
  j["chunk_size"] = chunk_size;
  j["precision"] = ToString(precision);
  j["state_prior"] = state_prior != nullptr ? "mixture" : "none";
  j["seed"] = seed;
  return j;
}

// The records travel between ranks as JSON (AllGatherJson: CBOR, doubles bit-exact, NaN
// kept). Every field of TrialRecord is listed: one left out would be lost on the way.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TrialRecord, trial, transition, episode_id, operator_id, task_id, true_index,
                                   num_candidates, mass_physics_only, mass_correct_habit, mass_wrong_habit,
                                   mass_pooled_habit, top1_physics_only, top1_correct_habit, top1_wrong_habit,
                                   top1_pooled_habit, wins, win_against, gt_feasible, effective_chance,
                                   solver_failures, neighbour_slots, neighbours_filled)

namespace {

using ChunkRecords = std::vector<std::vector<std::vector<TrialRecord>>>;              // [lambda][chunk]
using GeneratorChunkRecords = std::vector<std::vector<std::vector<std::vector<TrialRecord>>>>;  // [lambda][g][chunk]

// Every rank's chunks into every rank's tables, so each holds all the records, in chunk
// order, as one process would.
void GatherChunks(const JobRanks& ranks, const std::vector<int64_t>& own_chunks, ChunkRecords* chunks,
                  GeneratorChunkRecords* generator_chunks) {
  nlohmann::json mine = nlohmann::json::array();
  for (int64_t c : own_chunks) {
    nlohmann::json lambdas = nlohmann::json::array(), generators = nlohmann::json::array();
    for (size_t l = 0; l < chunks->size(); ++l) {
      lambdas.push_back((*chunks)[l][c]);
      nlohmann::json per_generator = nlohmann::json::array();
      for (const auto& g : (*generator_chunks)[l]) per_generator.push_back(g[c]);
      generators.push_back(std::move(per_generator));
    }
    mine.push_back({c, std::move(lambdas), std::move(generators)});
  }
  const std::vector<nlohmann::json> all = AllGatherJson(ranks, mine);
  for (int r = 0; r < ranks.size(); ++r) {
    if (r == ranks.rank()) continue;
    for (const nlohmann::json& entry : all[r]) {
      const int64_t c = entry[0].get<int64_t>();
      for (size_t l = 0; l < chunks->size(); ++l) {
        (*chunks)[l][c] = entry[1][l].get<std::vector<TrialRecord>>();
        for (size_t g = 0; g < (*generator_chunks)[l].size(); ++g) {
          (*generator_chunks)[l][g][c] = entry[2][l][g].get<std::vector<TrialRecord>>();
        }
      }
    }
  }
}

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
  return ScoreReverse(dynamics, habits, pooled, test.Flatten(), test.metadata, options);
}

ReverseScoringResult ScoreReverse(DynamicsView dynamics, HabitsView habits, std::optional<HabitsView> pooled,
                                  const TransitionTable& test, const DatasetMetadata& metadata,
                                  const ReverseScoringOptions& options) {
  return std::move(ScoreReverseAtLambdas(dynamics, habits, pooled, test, metadata, options, {options.lambda}).front());
}

std::vector<ReverseScoringResult> ScoreReverseAtLambdas(DynamicsView dynamics, HabitsView habits,
                                                        std::optional<HabitsView> pooled, const Dataset& test,
                                                        const ReverseScoringOptions& options,
                                                        const std::vector<double>& lambdas) {
  return ScoreReverseAtLambdas(dynamics, habits, pooled, test.Flatten(), test.metadata, options, lambdas);
}

std::vector<ReverseScoringResult> ScoreReverseAtLambdas(DynamicsView dynamics, HabitsView habits,
                                                        std::optional<HabitsView> pooled, const TransitionTable& table,
                                                        const DatasetMetadata& metadata,
                                                        const ReverseScoringOptions& options,
                                                        const std::vector<double>& lambdas) {
  options.Validate();
  if (lambdas.empty()) hpn::internal::ThrowInvalidArgument("ScoreReverseAtLambdas", "lambdas", "is empty.");
  for (double lambda : lambdas) hpn::internal::CheckNonNegative("ScoreReverseAtLambdas", "lambdas", lambda);
  const size_t num_lambdas = lambdas.size();
  CheckModels(dynamics, habits, pooled, metadata);
  const CandidateSampler sampler(table, dynamics, pooled, ActionGuess::FromMetadata(metadata), options.candidates,
                                 options.state_prior);
  const CandidateScorer scorer(dynamics, habits, pooled, options.precision, options.physics, options.state_prior);
  const FeasibleSet& feasible = sampler.feasible_set();

  const std::vector<int64_t> targets = TrialTargets(table.size(), options);
  const int64_t num_trials = static_cast<int64_t>(targets.size());
  const int64_t num_chunks = (num_trials + options.chunk_size - 1) / options.chunk_size;

  // Each generator's candidates alone, with the truth (renormalised over those).
  std::vector<CandidateGenerator> generators;
  for (CandidateGenerator g : options.candidates.generators) {
    if (std::find(generators.begin(), generators.end(), g) == generators.end()) generators.push_back(g);
  }
  // [lambda][generator][chunk] and [lambda][chunk]: the scores are computed once, each
  // lambda reads them.
  GeneratorChunkRecords generator_chunks(
      num_lambdas, std::vector<std::vector<std::vector<TrialRecord>>>(
                       generators.size(), std::vector<std::vector<TrialRecord>>(num_chunks)));
  // A generator's share of M: the slots it fills in turn, plus the truth.
  const auto generator_index = [&](int source) {
    return std::find(generators.begin(), generators.end(), static_cast<CandidateGenerator>(source)) - generators.begin();
  };
  std::vector<int> generator_sizes(generators.size(), 1);
  for (CandidateGenerator g : options.candidates.SlotGenerators()) generator_sizes[generator_index(static_cast<int>(g))] += 1;

  ChunkRecords chunks(num_lambdas, std::vector<std::vector<TrialRecord>>(num_chunks));
  // This rank's chunks (all of them on one process): c % ranks == rank.
  const JobRanks& ranks = options.ranks != nullptr ? *options.ranks : SingleProcessRanks();
  std::vector<int64_t> own_chunks;
  int64_t own_trials = 0;
  for (int64_t c = ranks.rank(); c < num_chunks; c += ranks.size()) {
    own_chunks.push_back(c);
    own_trials += std::min<int64_t>(options.chunk_size, num_trials - c * options.chunk_size);
  }
  std::mutex progress_mutex;
  int64_t done = 0;
  tbb::parallel_for(size_t{0}, own_chunks.size(), [&](size_t k) {
    const int64_t c = own_chunks[k];
    const int64_t first = c * options.chunk_size;
    const int64_t last = std::min(first + options.chunk_size, num_trials);
    const std::vector<int64_t> chunk_targets(targets.begin() + first, targets.begin() + last);
    const std::vector<CandidateSet> sets = SampleTrialChunk(sampler, chunk_targets, c, options);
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
      const auto label = [&](TrialRecord r) {
        r.trial = first + i;
        r.transition = target;
        r.episode_id = table.episode_ids[target];
        r.task_id = table.task_ids[target];
        return r;
      };
      for (size_t l = 0; l < num_lambdas; ++l) {
        TrialRecord r =
            label(EvaluateTrial(scores[i], sets[i].true_index, table.operator_ids[target], lambdas[l], feasible));
        r.solver_failures = sets[i].solver_failures;
        r.neighbour_slots = sets[i].neighbour_slots;
        r.neighbours_filled = sets[i].neighbours_filled;
        chunks[l][c].push_back(std::move(r));
      }
      std::vector<int> slot_generator(sets[i].size());
      for (int m = 0; m < sets[i].size(); ++m) {
        const auto g = generator_index(sets[i].sources[m]);
        slot_generator[m] = g < static_cast<std::ptrdiff_t>(generators.size()) ? static_cast<int>(g) : -1;
      }
      const GeneratorColumns split =
          SplitByGenerator(slot_generator, sets[i].true_index, static_cast<int>(generators.size()));
      for (size_t g = 0; g < generators.size(); ++g) {
        const CandidateScores selected = SelectCandidates(scores[i], split.columns[g]);
        for (size_t l = 0; l < num_lambdas; ++l) {
          generator_chunks[l][g][c].push_back(label(EvaluateTrial(selected, split.true_column[g],
                                                                  table.operator_ids[target], lambdas[l], feasible)));
        }
      }
    }
    if (options.progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      done += last - first;
      // This rank's share, shown as the whole's progress (the ranks move alike).
      options.progress(done * num_trials / own_trials, num_trials);
    }
  });
  if (ranks.size() > 1) GatherChunks(ranks, own_chunks, &chunks, &generator_chunks);

  // Reduce in chunk order: the same sums whatever the thread count.
  const auto in_order = [](std::vector<std::vector<TrialRecord>>& pieces) {
    std::vector<TrialRecord> trials;
    for (std::vector<TrialRecord>& chunk : pieces) {
      for (TrialRecord& r : chunk) trials.push_back(std::move(r));
    }
    return trials;
  };
  const double calibration = PhysicsCalibration(dynamics, table, feasible);
  std::vector<ReverseScoringResult> results;
  for (size_t l = 0; l < num_lambdas; ++l) {
    ReverseScoringResult result = AggregateTrials(in_order(chunks[l]), habits.num_operators(),
                                                  options.candidates.num_candidates, pooled.has_value());
    for (size_t g = 0; g < generators.size(); ++g) {
      ReverseScoringResult alone = AggregateTrials(in_order(generator_chunks[l][g]), habits.num_operators(),
                                                   generator_sizes[g], pooled.has_value());
      alone.trials.clear();  // the parent keeps the per-trial records
      result.by_generator.push_back({ToString(generators[g]), std::move(alone)});
    }
    result.physics_calibration = calibration;
    result.ambiguity_radius = sampler.ambiguity_radius();
    results.push_back(std::move(result));
  }
  return results;
}

std::vector<int64_t> TrialTargets(int64_t num_transitions, const ReverseScoringOptions& options) {
  std::vector<int64_t> targets(num_transitions);
  std::iota(targets.begin(), targets.end(), 0);
  std::mt19937_64 rng(DeriveSeed(options.seed, 0));
  Shuffle(targets, rng);
  targets.resize(std::min<int64_t>(options.num_trials, num_transitions));
  return targets;
}

std::vector<CandidateSet> SampleTrialChunk(const CandidateSampler& sampler, const std::vector<int64_t>& targets,
                                           int64_t chunk, const ReverseScoringOptions& options) {
  std::mt19937_64 rng(DeriveSeed(options.seed, 1 + chunk));
  return sampler.SampleChunk(targets, rng);
}

DrawnTrials DrawTrials(const CandidateSampler& sampler, int64_t num_transitions,
                       const ReverseScoringOptions& options) {
  options.Validate();
  DrawnTrials out;
  out.targets = TrialTargets(num_transitions, options);
  const int64_t n = static_cast<int64_t>(out.targets.size());
  const int64_t num_chunks = (n + options.chunk_size - 1) / options.chunk_size;
  std::vector<std::vector<CandidateSet>> chunks(num_chunks);
  tbb::parallel_for(int64_t{0}, num_chunks, [&](int64_t c) {
    const int64_t first = c * options.chunk_size;
    const std::vector<int64_t> targets(out.targets.begin() + first,
                                       out.targets.begin() + std::min(first + options.chunk_size, n));
    chunks[c] = SampleTrialChunk(sampler, targets, c, options);
  });
  for (std::vector<CandidateSet>& chunk : chunks) {
    for (CandidateSet& set : chunk) out.sets.push_back(std::move(set));
  }
  return out;
}

double PhysicsCalibration(DynamicsView dynamics, const TransitionTable& table, const FeasibleSet& feasible) {
  // In column blocks: the temporaries stay small however large the table.
  constexpr Eigen::Index kColumns = 4096;
  int64_t inside = 0;
  for (Eigen::Index first = 0; first < table.size(); first += kColumns) {
    const Eigen::Index n = std::min(kColumns, table.size() - first);
    const Eigen::MatrixXd residuals = dynamics.PredictBatch(table.states.middleCols(first, n),
                                                            table.actions.middleCols(first, n)) -
                                      table.next_states.middleCols(first, n);
    const Eigen::VectorXd mahalanobis2 = dynamics.noise().Mahalanobis2Block(residuals);
    for (Eigen::Index i = 0; i < mahalanobis2.size(); ++i) inside += feasible.Contains(mahalanobis2[i]);
  }
  return static_cast<double>(inside) / static_cast<double>(table.size());
}

Eigen::RowVectorXd EpisodeLogLikelihood(HabitsView habits, const Episode& e) {
  Eigen::RowVectorXd l(habits.num_operators());
  for (int j = 0; j < habits.num_operators(); ++j) {
    l[j] = habits.LogLikelihood(j, e.states, e.commands, e.actions).sum();  // the whole episode at once
  }
  return l;
}

Eigen::MatrixXd EpisodeLogLikelihoods(HabitsView habits, const Dataset& data) {
  Eigen::MatrixXd l(data.episodes.size(), habits.num_operators());
  for (size_t i = 0; i < data.episodes.size(); ++i) l.row(i) = EpisodeLogLikelihood(habits, data.episodes[i]);
  return l;
}

double OwnOperatorLogLikelihood(HabitsView habits, const Dataset& data) {
  double sum = 0.0;
  for (const Episode& e : data.episodes) sum += habits.LogLikelihood(e.operator_id, e.states, e.commands, e.actions).sum();
  return sum / static_cast<double>(data.num_transitions());
}

OperatorIdentification IdentifyOperators(HabitsView habits, const Dataset& test) {
  std::vector<int> operator_ids;
  for (const Episode& e : test.episodes) operator_ids.push_back(e.operator_id);
  return IdentifyFromEvidence(EpisodeLogLikelihoods(habits, test), operator_ids);
}

OperatorIdentification IdentifyFromEvidence(const Eigen::MatrixXd& evidence, const std::vector<int>& operator_ids) {
  if (static_cast<size_t>(evidence.rows()) != operator_ids.size()) {
    hpn::internal::ThrowInvalidArgument("IdentifyFromEvidence", "the evidence has " + std::to_string(evidence.rows()) +
                                                                    " episodes, the operator ids " +
                                                                    std::to_string(operator_ids.size()) + ".");
  }
  const int k = static_cast<int>(evidence.cols());
  OperatorIdentification out;
  out.chance = 1.0 / k;
  out.confusion = Eigen::MatrixXi::Zero(k, k);
  int64_t correct = 0;
  for (size_t i = 0; i < operator_ids.size(); ++i) {
    Eigen::Index best = 0;
    evidence.row(i).maxCoeff(&best);
    if (operator_ids[i] >= 0 && operator_ids[i] < k) out.confusion(operator_ids[i], best) += 1;
    correct += best == operator_ids[i];
    out.num_episodes += 1;
  }
  out.num_correct = correct;
  out.top1 = out.num_episodes ? static_cast<double>(correct) / out.num_episodes : 0.0;
  return out;
}

OperatorIdentification PoolIdentifications(const std::vector<OperatorIdentification>& identifications) {
  if (identifications.empty()) hpn::internal::ThrowInvalidArgument("PoolIdentifications", "identifications", "is empty.");
  OperatorIdentification pooled = identifications.front();
  for (size_t i = 1; i < identifications.size(); ++i) {
    pooled.confusion += identifications[i].confusion;
    pooled.num_episodes += identifications[i].num_episodes;
    pooled.num_correct += identifications[i].num_correct;
  }
  pooled.top1 = pooled.num_episodes ? static_cast<double>(pooled.num_correct) / pooled.num_episodes : 0.0;
  return pooled;
}

nlohmann::json OperatorIdentification::ToJson() const {
  return {{"operator_id_top1", top1},
          {"operator_id_chance", chance},
          {"num_episodes", num_episodes},
          {"confusion", hpn::internal::MatrixToJsonRows(confusion)}};
}

}  // namespace hpn::inference
