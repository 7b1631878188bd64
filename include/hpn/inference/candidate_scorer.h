// hpn/inference/candidate_scorer.h: the batched kernel of reverse scoring.
//
// For candidate sets (each M pasts (z_m, a_m) of one observed successor z' with its
// command u) it returns every candidate's log-likelihood under every factor:
//
//   physics        l_phys(m)       = log N(z'; f(z_m, a_m), S_f)     (or a flow density)
//   mahalanobis2   |w_phys(m)|^2   (f's Gaussian: the statistic of the feasible set F)
//   habit          l_hab(m; k)     = log p(a_m | z_m, u, k)          for every operator k
//   pooled         l_hab(m; any)   of a pooled prior, if one is given
//   state_prior    l_prior(m)      = log p(z_m) of a learned state prior, if one is given
//
// through the batched modes of PhysicsFactor and HabitFactor: all candidates of a call
// side by side, each network evaluated once per column block small enough to stay in
// cache, in float32 or float64 (log-likelihoods come back in double either way). Score()
// is thread-safe: each thread evaluates with its own copy of the factors and buffers.
//
//   CandidateScorer scorer(f, habits, pooled, Precision::kFloat32);
//   std::vector<CandidateScores> s = scorer.Score(sets, next_states, commands);
#ifndef HPN_INFERENCE_CANDIDATE_SCORER_H_
#define HPN_INFERENCE_CANDIDATE_SCORER_H_

#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "hpn/densities/state_density.h"
#include "hpn/inference/candidates.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/internal/enum_names.h"
#include "hpn/precision.h"

namespace hpn::inference {

// A physics log-likelihood other than f's Gaussian: l_phys for candidate columns
// (states, actions) against next_states, one value per column. This is where a flow's
// exact density log p(z' | z, a) plugs in (docs/method.md §5); it must be thread-safe.
using PhysicsLogLikelihood = std::function<Eigen::VectorXd(
    const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions, const Eigen::MatrixXd& next_states)>;

// Log-likelihoods of one candidate set.
struct CandidateScores {
  Eigen::VectorXd physics;       // l_phys, M
  Eigen::VectorXd mahalanobis2;  // |w|^2 under f's Gaussian, M
  Eigen::MatrixXd habit;         // l_hab(m; k), K x M
  Eigen::VectorXd pooled;        // l_hab(m; any), M; empty without a pooled prior
  Eigen::VectorXd state_prior;   // l_prior(m), M; empty without a state prior (uniform)
};

class CandidateScorer {
 public:
  // The models must outlive the scorer. A `physics` function, if given, replaces f's
  // Gaussian as l_phys (mahalanobis2 stays f's); a `state_prior`, if given, scores each
  // candidate's state. Throws std::invalid_argument if the models' dimensions disagree.
  CandidateScorer(DynamicsView dynamics, HabitsView habits, std::optional<HabitsView> pooled = std::nullopt,
                  Precision precision = Precision::kFloat64, PhysicsLogLikelihood physics = nullptr,
                  const densities::StateDensity* state_prior = nullptr);
  ~CandidateScorer();
  CandidateScorer(const CandidateScorer&) = delete;
  CandidateScorer& operator=(const CandidateScorer&) = delete;

  int num_operators() const;
  bool has_pooled() const;

  // next_states and commands hold one column per set. Throws std::invalid_argument on
  // an empty set or sizes that disagree, std::domain_error if a candidate or a model's
  // output is NaN or Inf.
  std::vector<CandidateScores> Score(const std::vector<const CandidateSet*>& sets, const Eigen::MatrixXd& next_states,
                                     const Eigen::MatrixXd& commands) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_CANDIDATE_SCORER_H_
