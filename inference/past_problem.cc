#include "hpn/inference/past_problem.h"

#include <limits>

#include "hpn/inference/factors.h"

namespace hpn::inference {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

void CheckBound(const char* name, const Eigen::VectorXd& bound, int size) {
  if (bound.size() == 0) return;
  hpn::internal::CheckSizeMatch("PastProblem::WithBounds", name, bound.size(), "its block's dimension", size);
  for (int i = 0; i < bound.size(); ++i) {
    if (std::isnan(bound[i])) {
      hpn::internal::ThrowDomainError("PastProblem::WithBounds", std::string(name) + "[" + std::to_string(i) + "]",
                                      "is NaN.");
    }
  }
}

Eigen::VectorXd OrConstant(const Eigen::VectorXd& bound, int size, double value) {
  return bound.size() == 0 ? Eigen::VectorXd::Constant(size, value) : bound;
}

}  // namespace

PastProblem::PastProblem(DynamicsView dynamics, Eigen::VectorXd next_state)
    : physics_(dynamics, std::move(next_state)) {}

PastProblem& PastProblem::FixState(Eigen::VectorXd state) {
  hpn::internal::CheckSizeMatch("PastProblem::FixState", "state", state.size(), "state_dim()", state_dim());
  hpn::internal::CheckAllFinite("PastProblem::FixState", "state", state);
  fixed_state_ = std::move(state);
  return *this;
}

PastProblem& PastProblem::WithHabit(HabitsView habits, int operator_id, Eigen::VectorXd command, double lambda) {
  hpn::internal::CheckSizeMatch("PastProblem::WithHabit", "the habits' state_dim()", habits.state_dim(), "state_dim()",
                                state_dim());
  hpn::internal::CheckNonNegative("PastProblem::WithHabit", "lambda", lambda);
  habit_.emplace(habits, operator_id, std::move(command));
  lambda_ = lambda;
  return *this;
}

PastProblem& PastProblem::WithStatePrior(Eigen::VectorXd reference, double sigma) {
  hpn::internal::CheckSizeMatch("PastProblem::WithStatePrior", "reference", reference.size(), "state_dim()",
                                state_dim());
  hpn::internal::CheckPositive("PastProblem::WithStatePrior", "sigma", sigma);
  state_prior_.emplace(std::move(reference), sigma);
  return *this;
}

PastProblem& PastProblem::WithStateDensity(const densities::StateDensity& density) {
  hpn::internal::CheckSizeMatch("PastProblem::WithStateDensity", "the density's dim()", density.dim(), "state_dim()",
                                state_dim());
  state_prior_.emplace(density);
  return *this;
}

PastProblem& PastProblem::WithBounds(PastBounds bounds) {
  CheckBound("state_lower", bounds.state_lower, state_dim());
  CheckBound("state_upper", bounds.state_upper, state_dim());
  CheckBound("action_lower", bounds.action_lower, action_dim());
  CheckBound("action_upper", bounds.action_upper, action_dim());
  bounds_ = std::move(bounds);
  if (!(LowerBounds().array() <= UpperBounds().array()).all()) {
    hpn::internal::ThrowDomainError("PastProblem::WithBounds", "a lower bound exceeds its upper bound.");
  }
  return *this;
}

PastProblem& PastProblem::InsideFeasibleSet(double probability) {
  feasible_.emplace(state_dim(), probability);
  return *this;
}

Eigen::VectorXd PastProblem::LowerBounds() const {
  Eigen::VectorXd lower(state_dim() + action_dim());
  lower << OrConstant(bounds_.state_lower, state_dim(), -kInfinity),
      OrConstant(bounds_.action_lower, action_dim(), -kInfinity);
  return lower;
}

Eigen::VectorXd PastProblem::UpperBounds() const {
  Eigen::VectorXd upper(state_dim() + action_dim());
  upper << OrConstant(bounds_.state_upper, state_dim(), kInfinity),
      OrConstant(bounds_.action_upper, action_dim(), kInfinity);
  return upper;
}

double PastProblem::LogJoint(const Eigen::VectorXd& state, const Eigen::VectorXd& action) const {
  hpn::internal::CheckSizeMatch("PastProblem::LogJoint", "state", state.size(), "state_dim()", state_dim());
  hpn::internal::CheckSizeMatch("PastProblem::LogJoint", "action", action.size(), "action_dim()", action_dim());
  double joint = LogLikelihood(physics_, state.data(), action.data());
  if (habit_) joint += lambda_ * LogLikelihood(*habit_, state.data(), action.data());
  if (state_prior_) joint += LogLikelihood(*state_prior_, state.data(), action.data());
  return joint;
}

double PastProblem::LogNormalizer() const {
  double constant = physics_.log_normalizer();
  if (habit_) constant += lambda_ * habit_->log_normalizer();
  if (state_prior_) constant += state_prior_->log_normalizer();
  return constant;
}

double PastProblem::PhysicsMahalanobis2(const Eigen::VectorXd& state, const Eigen::VectorXd& action) const {
  Eigen::VectorXd w(physics_.num_residuals());
  physics_(state.data(), action.data(), w.data());
  return w.squaredNorm();
}

}  // namespace hpn::inference
