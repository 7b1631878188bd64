// hpn/inference/candidates.h: candidate pasts of an observed successor
// (docs/method.md §2.3).
//
// For a target transition (z*, a*) -> z'*, a candidate set holds M pasts (z_m, a_m), one
// of which is the truth. The others must be physics-ambiguous, or the habit prior has
// nothing to do. Generators, combinable:
//
//   dataset          pasts of other transitions whose successor is nearest z'*
//   shuffled         (z*, a_j) with a_j the action of a random other transition
//   other_operator   (z*, a_j) with a_j another operator's action on the same task and
//                    phase, at the state nearest z* among `other_operator_draws` draws
//   feasible         z_m = z* + r .* N(0, I), a_m by inverse dynamics so that f(z_m, a_m)
//                    hits z'* + eps, eps a draw of the physics noise S_f: as likely under
//                    physics as the truth, so physics alone cannot tell them apart
//   neighbours       z_m = the state nearest z* of another episode (one per episode, the
//                    nearest episodes first) from which f reaches z'* (inverse dynamics
//                    as for feasible, the result inside F): states the robot really
//                    visited, no radius to tune
//   map              the MAP past under physics (+ the pooled habit, if given) and a state
//                    prior around z'*, started at a dataset neighbour
//
// The ambiguity radius r (per state dimension) is r_i = s * median over the pool of
// |z'_i - z_i|: pasts one step of motion apart, whatever each dimension's unit. The scale
// s (`ambiguity_scale`) is the knob that sets how close feasible pasts are, and so how
// much any action prior centred near the truth helps; studies sweep it. The state spaces
// hpn generates are Euclidean (joint angles); a world with orientations would perturb
// them in their tangent space.
//
// The M - 1 non-true slots go to the generators in turn; the truth takes a uniformly
// drawn slot. Neighbours slots that no reaching state fills are dropped, so a set with
// neighbours may hold fewer than M pasts. The slot is kept in the CandidateSet for metrics only: the scorer never
// reads it. SampleChunk draws a chunk of targets in order and solves all their feasible
// and neighbours candidates' inverse dynamics as one batch (past_solvers.h).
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

#include "hpn/dataset.h"
#include "hpn/densities/state_density.h"
#include "hpn/inference/feasible_set.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/inference/past_solvers.h"
#include "hpn/internal/enum_names.h"

namespace hpn::inference {

enum class CandidateGenerator { kDataset, kShuffled, kOtherOperator, kFeasible, kNeighbours, kMap };

HPN_ENUM_NAMES(CandidateGenerator, ParseCandidateGenerator, "generator", {CandidateGenerator::kDataset, "dataset"}, {CandidateGenerator::kShuffled, "shuffled"}, {CandidateGenerator::kOtherOperator, "other_operator"}, {CandidateGenerator::kFeasible, "feasible"}, {CandidateGenerator::kNeighbours, "neighbours"}, {CandidateGenerator::kMap, "map"})
// A comma-separated list of the above.
std::vector<CandidateGenerator> ParseCandidateGenerators(std::string_view text);

struct CandidateSet {
  Eigen::MatrixXd states;    // state_dim x M
  Eigen::MatrixXd actions;   // action_dim x M
  std::vector<int> sources;  // per slot: the generator (as int), -1 for the truth
  int true_index = 0;        // for metrics only
  int solver_failures = 0;   // feasible / map solves that did not converge (kept anyway)
  int neighbour_slots = 0;   // neighbours slots of the set, and how many a state that
  int neighbours_filled = 0; // reaches z' filled (the others are dropped: size() < M)

  int size() const { return static_cast<int>(states.cols()); }
};

struct CandidateOptions {
  int num_candidates = 32;  // M, truth included
  std::vector<CandidateGenerator> generators = {CandidateGenerator::kDataset,
                                                CandidateGenerator::kShuffled,
                                                CandidateGenerator::kFeasible};
  double ambiguity_scale = 1.0;         // s: feasible pasts' state spread, in steps of motion
  int other_operator_draws = 8;         // other_operator: random matches, the nearest kept
  int neighbour_tries = 2;              // neighbours: nearest other-episode states solved per
                                        // slot; the nearest that reach z' (inside F) are kept
  double feasible_probability = 0.99;   // coverage of F: neighbours' reach, and the metrics'
                                        // gt_feasible and effective_chance
  double map_lambda = 1.0;              // map: the pooled habit's weight
  double map_prior_sigma = 0.1;         // map: the state prior's scale around z' (state units), without a learned one
  PastSolverOptions solver;             // feasible and map solves

  // Throws std::invalid_argument for M < 2, no generators or a negative scale.
  void Validate() const;
  nlohmann::json ToJson() const;
  // The generator of each of the M - 1 slots besides the truth: the generators in turn.
  std::vector<CandidateGenerator> SlotGenerators() const;
};

// Where the feasible solves start: which state dimensions an action integrates, read off
// a dataset's names and units. An action `<name>_velocity` in `<unit>/s` drives the state
// `<name>` in `<unit>` (arm7's joints; stack's joints, not its gripper command), and the
// first guess for it is (z'_<name> - z_<name>) / dt; every other action starts at 0.
struct ActionGuess {
  double dt = 0.0;                          // s between z and z'
  std::vector<std::pair<int, int>> pairs;   // (action index, state index)

  // Throws std::invalid_argument for a non-positive dt.
  static ActionGuess FromMetadata(const DatasetMetadata& metadata);
  Eigen::VectorXd Guess(const Eigen::VectorXd& start, const Eigen::VectorXd& next, int action_dim) const;
};

// Draws candidate sets for targets of one transition pool (typically the test set).
class CandidateSampler {
 public:
  // The pool and the models must outlive the sampler. `pooled` (may be empty) drives
  // the map generator; so does `state_prior` (may be null) when scoring reads one: the
  // map past then maximises l_phys + map_lambda l_hab(any) + l_prior (the scorer's pooled
  // objective when map_lambda is its lambda) in place of the Gaussian pull towards z'.
  // Throws std::invalid_argument for the map generator with flow habits as `pooled`.
  CandidateSampler(const TransitionTable& pool, DynamicsView dynamics, std::optional<HabitsView> pooled,
                   ActionGuess guess, CandidateOptions options, const densities::StateDensity* state_prior = nullptr);

  // r_i = ambiguity_scale * median over the pool of |z'_i - z_i|.
  const Eigen::VectorXd& ambiguity_radius() const { return radius_; }
  // F at the options' feasible_probability, for f's state dimension.
  const FeasibleSet& feasible_set() const { return feasible_; }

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
  // For up to `count` episodes other than the target's: each one's state nearest the
  // target's, in steps of motion (|z_i - z*_i| / median |z'_i - z_i|), nearest first.
  // A brute-force scan: pools are thousands of low-dimensional states, where a k-d tree
  // would save little.
  std::vector<int64_t> NearestStatesOfOtherEpisodes(int64_t target, int count) const;

  const TransitionTable& pool_;
  DynamicsView dynamics_;
  std::optional<HabitsView> pooled_;
  const densities::StateDensity* state_prior_;
  ActionGuess guess_;
  CandidateOptions options_;
  Eigen::VectorXd motion_;  // median |z'_i - z_i| over the pool, per dimension
  Eigen::ArrayXd unit_;     // motion_, floored: a dimension that never moves makes any difference in it far
  Eigen::VectorXd radius_;  // ambiguity_scale * motion_
  FeasibleSet feasible_;
  std::map<std::pair<int, int>, std::vector<int64_t>> by_task_phase_;
};

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_CANDIDATES_H_
