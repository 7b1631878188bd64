// hpn/inference/candidates.h: candidate pasts of an observed successor (PROTOCOL §2).
//
// For a target transition (z*, a*) -> z'*, a candidate set holds M pasts (z_m, a_m), one
// of which is the truth. The others must be physics-ambiguous, or the habit prior has
// nothing to do. Generators, combinable:
//
//   dataset          pasts of other transitions whose successor is nearest z'*
//   shuffled         (z*, a_j) with a_j the action of a random other transition
//   other_operator   (z*, a_j) with a_j another operator's action on the same task and
//                    phase, at the state nearest z*
//   feasible         z_m = z* + noise, a_m by inverse dynamics so that f(z_m, a_m) hits
//                    z'* + eps, eps a draw of the physics noise S_f: as likely under physics
//                    as the truth, so physics alone cannot tell them apart
//   map              the MAP past under physics (+ the pooled habit, if given) and a state
//                    prior around z'*, started at a dataset neighbour
//
// The M - 1 non-true slots go to the generators in turn; the truth takes a uniformly
// drawn slot. The slot is kept in the CandidateSet for metrics only: the scorer never
// reads it. SampleChunk draws a chunk of targets in order and solves all their feasible
// candidates' inverse dynamics as one batch (past_solvers.h).
#ifndef HPN_INFERENCE_CANDIDATES_H_
#define HPN_INFERENCE_CANDIDATES_H_

#include <map>
#include <optional>
#include <random>
#include <utility>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <nlohmann/json.hpp>

#include "hpn/internal/enum_names.h"
#include "hpn/dataset.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/inference/past_solvers.h"

namespace hpn::inference {

enum class CandidateGenerator { kDataset, kShuffled, kOtherOperator, kFeasible, kMap };

HPN_ENUM_NAMES(CandidateGenerator, ParseCandidateGenerator, "generator", {CandidateGenerator::kDataset, "dataset"}, {CandidateGenerator::kShuffled, "shuffled"}, {CandidateGenerator::kOtherOperator, "other_operator"}, {CandidateGenerator::kFeasible, "feasible"}, {CandidateGenerator::kMap, "map"})
// A comma-separated list of the above.
std::vector<CandidateGenerator> ParseCandidateGenerators(std::string_view text);

struct CandidateSet {
  Eigen::MatrixXd states;    // state_dim x M
  Eigen::MatrixXd actions;   // action_dim x M
  std::vector<int> sources;  // per slot: the generator (as int), -1 for the truth
  int true_index = 0;        // for metrics only
  int solver_failures = 0;   // feasible / map solves that did not converge (kept anyway)

  int size() const { return static_cast<int>(states.cols()); }
};

struct CandidateOptions {
  int num_candidates = 32;  // M, truth included
  std::vector<CandidateGenerator> generators = {CandidateGenerator::kDataset,
                                                CandidateGenerator::kShuffled,
                                                CandidateGenerator::kFeasible};
  double feasible_state_noise = 0.02;   // std of z_m - z* for feasible pasts (state units)
  int other_operator_draws = 8;         // other_operator: random matches, the nearest kept
  double map_lambda = 1.0;              // map: the pooled habit's weight
  double map_prior_sigma = 0.1;         // map: the state prior's scale around z' (state units)
  PastSolverOptions solver;             // feasible and map solves

  // Throws std::invalid_argument for M < 2 or no generators.
  void Validate() const;
  nlohmann::json ToJson() const;
};

// Draws candidate sets for targets of one transition pool (typically the test set).
class CandidateSampler {
 public:
  // The pool and the models must outlive the sampler. `pooled` (may be empty) drives
  // the map generator.
  CandidateSampler(const TransitionTable& pool, DynamicsView dynamics, std::optional<HabitsView> pooled, double dt,
                   CandidateOptions options);

  // Candidates for pool transition `target`.
  CandidateSet Sample(int64_t target, std::mt19937_64& rng) const;
  // Candidates for each target, drawn in order from rng (the same draws as Sample of each
  // in turn), the feasible solves of all of them batched.
  std::vector<CandidateSet> SampleChunk(const std::vector<int64_t>& targets, std::mt19937_64& rng) const;

 private:
  // The `count` transitions other than `target` whose successor is nearest its own.
  std::vector<int64_t> NearestSuccessors(int64_t target, int count) const;
  // Another operator's transition on the same task and phase, at the state nearest the
  // target's; -1 if there is none.
  int64_t OtherOperatorMatch(int64_t target, std::mt19937_64& rng) const;

  const TransitionTable& pool_;
  DynamicsView dynamics_;
  std::optional<HabitsView> pooled_;
  double dt_;
  CandidateOptions options_;
  std::map<std::pair<int, int>, std::vector<int64_t>> by_task_phase_;
};

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_CANDIDATES_H_
