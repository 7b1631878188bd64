// hpn/inference/past_problem.h: the problem of finding a past (z, a) of an observed next
// state z' (docs/method.md §2, §4), and its log joint.
//
//   maximise   l_phys(z, a) + lambda l_hab(z, a; k) + l_prior(z)      (each term optional but physics)
//   subject to (z, a) within bounds (joint and action limits)
//              (z, a) in F, the physics-feasible set             (if asked; Ipopt only)
//              z held at a given state                           (inverse dynamics)
//
// The terms are the factors of factors.h, so a solver minimises exactly the log joint the
// scorer normalises: a Ceres solution's cost is -LogJoint + LogNormalizer(). Backends
// (past_solvers.h): Ceres for the unconstrained problems (inverse dynamics, the MAP past),
// Ipopt for the habit-likely past inside F; batched inverse dynamics for many targets.
//
//   PastProblem map(f, next_state);
//   map.WithHabit(habits, k, command).WithStatePrior(next_state, 0.1);
//   SolvedPast p = SolvePast(map, next_state, Eigen::VectorXd::Zero(7));
#ifndef HPN_INFERENCE_PAST_PROBLEM_H_
#define HPN_INFERENCE_PAST_PROBLEM_H_

#include <optional>

#include <Eigen/Core>

#include "hpn/inference/feasible_set.h"
#include "hpn/inference/habit_factor.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/inference/physics_factor.h"
#include "hpn/inference/state_prior_factor.h"

namespace hpn::inference {

// Box bounds on the state and the action; an empty vector leaves that block unbounded.
struct PastBounds {
  Eigen::VectorXd state_lower, state_upper;
  Eigen::VectorXd action_lower, action_upper;
};

class PastProblem {
 public:
  // The physics term, with f's noise model. Throws as PhysicsFactor.
  PastProblem(DynamicsView dynamics, Eigen::VectorXd next_state);

  // Hold the state at `state`: only the action is free (inverse dynamics).
  PastProblem& FixState(Eigen::VectorXd state);
  // + lambda l_hab(z, a; k) with command u; operator_id may be kAnyOperator (-1).
  PastProblem& WithHabit(HabitsView habits, int operator_id, Eigen::VectorXd command, double lambda = 1.0);
  // + l_prior(z), a Gaussian of scale sigma around reference.
  PastProblem& WithStatePrior(Eigen::VectorXd reference, double sigma);
  // + l_prior(z) = log p(z), a learned state prior (it must outlive the problem), in place
  // of a Gaussian one: the term the scorer adds with the same density.
  PastProblem& WithStateDensity(const densities::StateDensity& density);
  PastProblem& WithBounds(PastBounds bounds);
  // (z, a) in F at this coverage (a constraint, so only the Ipopt backend solves it).
  PastProblem& InsideFeasibleSet(double probability = 0.99);

  int state_dim() const { return physics_.state_dim(); }
  int action_dim() const { return physics_.action_dim(); }
  const PhysicsFactor& physics() const { return physics_; }
  const std::optional<HabitFactor>& habit() const { return habit_; }
  double lambda() const { return lambda_; }
  const std::optional<StatePriorFactor>& state_prior() const { return state_prior_; }
  const std::optional<Eigen::VectorXd>& fixed_state() const { return fixed_state_; }
  const PastBounds& bounds() const { return bounds_; }
  const std::optional<FeasibleSet>& feasible_set() const { return feasible_; }

  // The bounds of [z; a] (dz + da entries), -inf / +inf where a block is unbounded.
  Eigen::VectorXd LowerBounds() const;
  Eigen::VectorXd UpperBounds() const;

  // l_phys + lambda l_hab + l_prior at (state, action), constants kept.
  double LogJoint(const Eigen::VectorXd& state, const Eigen::VectorXd& action) const;
  // The constants of LogJoint: log_normalizer(phys) + lambda log_normalizer(hab) + ...;
  // a least-squares cost C = sum of 1/2 weighted |w|^2 then has LogJoint = -C + LogNormalizer().
  double LogNormalizer() const;
  // |w_phys|^2 at (state, action): the feasible set's statistic.
  double PhysicsMahalanobis2(const Eigen::VectorXd& state, const Eigen::VectorXd& action) const;

 private:
  PhysicsFactor physics_;
  std::optional<HabitFactor> habit_;
  double lambda_ = 1.0;
  std::optional<StatePriorFactor> state_prior_;
  std::optional<Eigen::VectorXd> fixed_state_;
  PastBounds bounds_;
  std::optional<FeasibleSet> feasible_;
};

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_PAST_PROBLEM_H_
