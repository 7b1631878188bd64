// hpn/inference/reverse_scorer.h: posterior mass over candidate pasts under operator
// priors, and the metrics of PROTOCOL §2.
//
// For each trial (a target transition of the test set, its candidate set of M pasts and
// its command u) and each prior choice P:
//
//   L_phys(m)  = l_phys(m)                       physics only
//   L_k(m)     = l_phys(m) + lambda l_hab(m; k)  operator k's habit (correct or wrong)
//   L_pool(m)  = l_phys(m) + lambda l_hab(m; any) the pooled habit (if a pooled model is given)
//   p_P(m)     = softmax_m L_P(m)                Posterior::FromLogJoint
//
// and the metrics, averaged over trials: mass_gt (p_P(m*)), mass_lift, win_rate (correct
// vs each wrong prior, compared in log space, ties 1/2) and its K x K matrix (row = true
// operator, column = prior used), top1, gt_feasible (m* inside the 99% chi-square region
// of the physics noise).
//
// Speed: the candidates of a chunk of trials are evaluated as one batch per network
// (f once, each habit once: GEMM-shaped), chunks run in parallel (oneTBB), and only a
// chunk's intermediates exist at a time. Each chunk draws from its own seeded stream,
// so results do not depend on the number of threads.
#ifndef HPN_INFERENCE_REVERSE_SCORER_H_
#define HPN_INFERENCE_REVERSE_SCORER_H_

#include <functional>
#include <memory>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/inference/candidates.h"
#include "hpn/models/dynamics_model.h"
#include "hpn/models/habit_model.h"
#include "hpn/models/mlp.h"

namespace hpn::inference {

enum class Precision { kFloat32, kFloat64 };
const char* ToString(Precision precision);
// "float32" or "float64"; std::invalid_argument otherwise.
Precision ParsePrecision(std::string_view text);

// A physics log-likelihood other than f's Gaussian: l_phys for candidate columns
// (states, actions) against next_states, one value per column. This is where a flow's
// exact density log p(z' | z, a) plugs in (PROTOCOL §5); it must be thread-safe, since
// chunks are scored in parallel.
using PhysicsLogLikelihood = std::function<Eigen::VectorXd(
    const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions, const Eigen::MatrixXd& next_states)>;

struct ReverseScoringOptions {
  CandidateOptions candidates;
  int num_trials = 1000;   // targets drawn from the test set (all of it if fewer)
  double lambda = 1.0;     // habit weight
  int chunk_size = 32;     // trials per batch
  Precision precision = Precision::kFloat64;  // of the batched network evaluation
  // When set, l_phys comes from here instead of f's Gaussian (f still drives the
  // feasible and map generators and the chi-square feasibility of the truth).
  PhysicsLogLikelihood physics;
  uint64_t seed = 0;
  std::function<void(int64_t done, int64_t total)> progress;  // called under a lock

  void Validate() const;
  nlohmann::json ToJson() const;
};

// Log joints of one trial's candidates: the batched scorer's output.
struct CandidateScores {
  Eigen::VectorXd physics;  // l_phys, M
  Eigen::MatrixXd habit;    // l_hab(m; k), K x M
  Eigen::VectorXd pooled;   // l_hab(m; any), M; empty without a pooled model
};

// Per-thread buffers of CandidateScorer::Score, reused across calls: fresh memory costs
// a page fault per 4 KiB, which at these sizes rivals the arithmetic.
template <typename Scalar>
struct ScoringBuffers {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  Matrix z, a, next, u, f_inputs, g_inputs, residual;
  models::MlpWorkspace<Scalar> f, g;
};
struct ScoringWorkspace {
  ScoringBuffers<float> f32;
  ScoringBuffers<double> f64;
};

// Scores candidate sets with the models' networks folded (normalisers absorbed) in the
// chosen precision: one batch per network, in column blocks small enough to stay in
// cache. Log-likelihoods come back in double either way.
class CandidateScorer {
 public:
  // The models must outlive the scorer; pooled may be null. A `physics` function, if
  // given, replaces f's Gaussian as l_phys.
  CandidateScorer(const models::DynamicsModel& dynamics, const models::HabitModel& habits,
                  const models::HabitModel* pooled, Precision precision = Precision::kFloat64,
                  PhysicsLogLikelihood physics = nullptr);
  ~CandidateScorer();
  CandidateScorer(const CandidateScorer&) = delete;
  CandidateScorer& operator=(const CandidateScorer&) = delete;

  // next_states and commands hold one column per set. Throws std::invalid_argument on
  // an empty set or sizes that disagree, std::domain_error if a candidate or a model's
  // output is NaN or Inf.
  std::vector<CandidateScores> Score(const std::vector<const CandidateSet*>& sets,
                                     const Eigen::MatrixXd& next_states,
                                     const Eigen::MatrixXd& commands,
                                     ScoringWorkspace* workspace = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// CandidateScorer in float64, for one call.
std::vector<CandidateScores> ScoreCandidateSets(const models::DynamicsModel& dynamics,
                                                const models::HabitModel& habits,
                                                const models::HabitModel* pooled,
                                                const std::vector<const CandidateSet*>& sets,
                                                const Eigen::MatrixXd& next_states,
                                                const Eigen::MatrixXd& commands);

struct TrialRecord {
  int64_t trial = 0;
  int64_t transition = 0;      // column of the test table
  int operator_id = 0;
  int task_id = 0;
  int true_index = 0;
  double mass_physics_only = 0.0;
  double mass_correct_habit = 0.0;
  double mass_wrong_habit = 0.0;   // mean over wrong operators
  double mass_pooled_habit = 0.0;  // NaN without a pooled model
  bool top1_physics_only = false;
  bool top1_correct_habit = false;
  double top1_wrong_habit = 0.0;   // fraction of wrong operators whose top1 is m*
  bool top1_pooled_habit = false;
  double wins = 0.0;               // wrong operators beaten (ties 1/2)
  bool gt_feasible = false;
  int solver_failures = 0;
};

struct ReverseScoringResult {
  int num_operators = 0;
  int num_candidates = 0;
  double mass_gt_physics_only = 0.0;
  double mass_gt_correct_habit = 0.0;
  double mass_gt_wrong_habit = 0.0;
  double mass_gt_pooled_habit = 0.0;  // NaN without a pooled model
  double mass_lift = 0.0;
  double win_rate = 0.0;
  Eigen::MatrixXd win_matrix;         // K x K; a row of NaN for an operator with no trial
  double top1_physics_only = 0.0;
  double top1_correct_habit = 0.0;
  double top1_wrong_habit = 0.0;
  double top1_pooled_habit = 0.0;
  double top1_chance = 0.0;           // 1 / M
  double gt_feasible = 0.0;
  int64_t solver_failures = 0;
  std::vector<TrialRecord> trials;

  // PROTOCOL §7 keys: mass_gt.{physics_only,correct_habit,wrong_habit,pooled_habit},
  // mass_lift, win_rate, win_matrix, top1.{...}, gt_feasible, ...
  nlohmann::json ToJson() const;
};

// Throws std::invalid_argument if the models disagree with the data's dimensions or
// operators, or the test set is too small.
ReverseScoringResult ScoreReverse(const models::DynamicsModel& dynamics,
                                  const models::HabitModel& habits, const models::HabitModel* pooled,
                                  const Dataset& test, const ReverseScoringOptions& options);

// operator_id_top1: per test episode, argmax_k sum_t l_hab(t; k) against the truth.
struct OperatorIdentification {
  double top1 = 0.0;
  double chance = 0.0;            // 1 / K
  int64_t num_episodes = 0;
  Eigen::MatrixXi confusion;      // K x K: row = true operator, column = identified

  nlohmann::json ToJson() const;
};
OperatorIdentification IdentifyOperators(const models::HabitModel& habits, const Dataset& test);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_REVERSE_SCORER_H_
