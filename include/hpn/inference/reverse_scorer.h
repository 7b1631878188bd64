// hpn/inference/reverse_scorer.h: reverse scoring over a test set (docs/method.md §2).
//
// For each trial (a target transition of the test set, drawn with a seed), a candidate
// set of M pasts is drawn (candidates.h), scored by the batched kernel
// (candidate_scorer.h) and summarised by the metrics (scoring_metrics.h) under each prior
// choice P:
//
//   L_phys(m) = l_phys(m)                         physics only
//   L_k(m)    = l_phys(m) + lambda l_hab(m; k)    operator k's habit (correct or wrong)
//   L_pool(m) = l_phys(m) + lambda l_hab(m; any)  the pooled prior (if a pooled model is given)
//   p_P(m)    = softmax_m L_P(m)
//
// Trials run in chunks, in parallel (oneTBB); each chunk draws from its own seeded
// stream and results are reduced in chunk order, so they do not depend on the number of
// threads.
//
//   ReverseScoringOptions options;                      // M = 32, 1000 trials
//   ReverseScoringResult r = ScoreReverse(f, habits, pooled, test, options);
#ifndef HPN_INFERENCE_REVERSE_SCORER_H_
#define HPN_INFERENCE_REVERSE_SCORER_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/job_ranks.h"
#include "hpn/inference/candidate_scorer.h"
#include "hpn/inference/candidates.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/inference/scoring_metrics.h"

namespace hpn::inference {

struct ReverseScoringOptions {
  CandidateOptions candidates;
  int num_trials = 1000;   // targets drawn from the test set (all of it if fewer)
  double lambda = 1.0;     // habit weight
  // The report warns when physics_calibration (the scored set's true transitions inside
  // F) falls below this: f's noise model does not fit the data (studies' warnings[]).
  double calibration_threshold = 0.9;
  int chunk_size = 32;     // trials per batch
  Precision precision = Precision::kFloat64;  // of the batched network evaluation
  // When set, l_phys comes from here instead of f's Gaussian (f still drives the
  // feasible and map generators and the feasible set F).
  PhysicsLogLikelihood physics;
  // When set (it must outlive the call), l_prior(m) = log p(z_m) joins every prior
  // choice's log joint, and the map generator maximises it too; uniform otherwise.
  const densities::StateDensity* state_prior = nullptr;
  uint64_t seed = 0;
  // MPI ranks to split the trial chunks over (hpn-mpi's score command sets it): rank r
  // scores the chunks c with c % size == r, and every rank receives all the records, in
  // chunk order, so the result does not depend on the number of ranks. Null: this
  // process alone. Every rank must call with the same inputs, from the thread that
  // installed the ranks.
  const JobRanks* ranks = nullptr;
  std::function<void(int64_t done, int64_t total)> progress;  // called under a lock

  void Validate() const;
  nlohmann::json ToJson() const;
};

// Throws std::invalid_argument if the models disagree with the data's dimensions or
// operators, or the test set is too small.
ReverseScoringResult ScoreReverse(DynamicsView dynamics, HabitsView habits, std::optional<HabitsView> pooled,
                                  const Dataset& test, const ReverseScoringOptions& options);
// The same trials and candidates, scored once, read at every habit weight in `lambdas`
// (options.lambda is not read): one result per lambda, in order, each what ScoreReverse
// gives at that lambda. Throws std::invalid_argument for no lambda or a negative one.
std::vector<ReverseScoringResult> ScoreReverseAtLambdas(DynamicsView dynamics, HabitsView habits,
                                                        std::optional<HabitsView> pooled, const Dataset& test,
                                                        const ReverseScoringOptions& options,
                                                        const std::vector<double>& lambdas);
// The same on the test set's transitions alone (Dataset::Flatten, or a table gathered
// from an EpisodeStream) with its metadata: the Dataset forms call these.
std::vector<ReverseScoringResult> ScoreReverseAtLambdas(DynamicsView dynamics, HabitsView habits,
                                                        std::optional<HabitsView> pooled, const TransitionTable& test,
                                                        const DatasetMetadata& metadata,
                                                        const ReverseScoringOptions& options,
                                                        const std::vector<double>& lambdas);
ReverseScoringResult ScoreReverse(DynamicsView dynamics, HabitsView habits, std::optional<HabitsView> pooled,
                                  const TransitionTable& test, const DatasetMetadata& metadata,
                                  const ReverseScoringOptions& options);

// The trials ScoreReverse draws, for scoring them elsewhere (hpn.draw_candidates): its
// targets (a seeded sample of the num_transitions columns) and each chunk's candidate
// sets from the chunk's own seeded stream, so the same options give the same sets.
std::vector<int64_t> TrialTargets(int64_t num_transitions, const ReverseScoringOptions& options);
std::vector<CandidateSet> SampleTrialChunk(const CandidateSampler& sampler, const std::vector<int64_t>& targets,
                                           int64_t chunk, const ReverseScoringOptions& options);
struct DrawnTrials {
  std::vector<int64_t> targets;   // columns of the sampler's table, in trial order
  std::vector<CandidateSet> sets; // one per target
};
DrawnTrials DrawTrials(const CandidateSampler& sampler, int64_t num_transitions, const ReverseScoringOptions& options);

// The fraction of the table's true transitions inside F: `physics_calibration`, about
// F's coverage when f's noise model fits the data, far lower off-distribution.
double PhysicsCalibration(DynamicsView dynamics, const TransitionTable& table, const FeasibleSet& feasible);

// operator_id_top1: per test episode, argmax_k sum_t l_hab(t; k) against the truth.
struct OperatorIdentification {
  double top1 = 0.0;
  double chance = 0.0;            // 1 / K
  int64_t num_episodes = 0;
  int64_t num_correct = 0;
  Eigen::MatrixXi confusion;      // K x K: row = true operator, column = identified

  nlohmann::json ToJson() const;
};
OperatorIdentification IdentifyOperators(HabitsView habits, const Dataset& test);
// The same from the evidence (E x K, as EpisodeLogLikelihoods) and each episode's
// operator: for log-likelihoods computed elsewhere. Throws std::invalid_argument if the
// counts disagree.
OperatorIdentification IdentifyFromEvidence(const Eigen::MatrixXd& evidence, const std::vector<int>& operator_ids);
// The counts of several identifications summed (distinct episodes, e.g. one per pipeline
// world), top1 recomputed from them. Throws std::invalid_argument for none.
OperatorIdentification PoolIdentifications(const std::vector<OperatorIdentification>& identifications);

// sum_t l_hab(t; k) of every episode (E x K): operator identification's and operator
// assignment's evidence.
Eigen::MatrixXd EpisodeLogLikelihoods(HabitsView habits, const Dataset& data);
// One episode's row of that: sum_t l_hab(t; k) for each k.
Eigen::RowVectorXd EpisodeLogLikelihood(HabitsView habits, const Episode& episode);

// The mean over the data's transitions of l_hab(t; k_t) under each transition's own
// operator, nats per action: how well the habits explain held-out actions.
double OwnOperatorLogLikelihood(HabitsView habits, const Dataset& data);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_REVERSE_SCORER_H_
