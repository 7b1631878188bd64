#include "hpn/inference/candidate_scorer.h"

#include <tbb/enumerable_thread_specific.h>

#include <string>

#include "hpn/inference/habit_factor.h"
#include "hpn/inference/physics_factor.h"
#include "hpn/internal/check.h"

namespace hpn::inference {

namespace {

void CheckScores(const char* what, const Eigen::MatrixXd& values) {
  if (!values.allFinite()) {
    hpn::internal::ThrowDomainError("CandidateScorer::Score",
                                    std::string("the ") + what +
                                        " model returned NaN or Inf for a candidate; check the model file and the "
                                        "candidates' range.");
  }
}

// One thread's factors and buffers, in Scalar.
template <typename Scalar>
struct Kernel {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  static constexpr int64_t kBlock = 256;  // columns per pass: a 256-wide layer's block fits in L2

  BatchedPhysicsFactor<Scalar> physics;
  std::vector<BatchedHabitFactor<Scalar>> habits;  // one per operator
  std::optional<BatchedHabitFactor<Scalar>> pooled;
  Matrix z, a, next, u;

  Kernel(DynamicsView f, HabitsView g, const std::optional<HabitsView>& any) : physics(f) {
    for (int k = 0; k < g.num_operators(); ++k) habits.emplace_back(g, k);
    if (any) pooled.emplace(*any, kAnyOperator);
  }

  std::vector<CandidateScores> Score(const std::vector<const CandidateSet*>& sets, const Eigen::MatrixXd& next_states,
                                     const Eigen::MatrixXd& commands, const PhysicsLogLikelihood& physics_override,
                                     const densities::StateDensity* state_prior) {
    const int64_t n = static_cast<int64_t>(sets.size());
    int64_t total = 0;
    for (const CandidateSet* set : sets) total += set->size();
    // All candidates side by side, each with its trial's successor and command.
    z.resize(next_states.rows(), total);
    a.resize(sets.front()->actions.rows(), total);
    next.resize(next_states.rows(), total);
    u.resize(commands.rows(), total);
    int64_t column = 0;
    for (int64_t i = 0; i < n; ++i) {
      const int64_t m = sets[i]->size();
      z.middleCols(column, m) = sets[i]->states.template cast<Scalar>();
      a.middleCols(column, m) = sets[i]->actions.template cast<Scalar>();
      next.middleCols(column, m) = next_states.col(i).template cast<Scalar>().replicate(1, m);
      u.middleCols(column, m) = commands.col(i).template cast<Scalar>().replicate(1, m);
      column += m;
    }
    const int num_operators = static_cast<int>(habits.size());
    Eigen::VectorXd l_phys(total), m2(total), l_any(pooled ? total : 0), block(kBlock);
    Eigen::MatrixXd l_hab(num_operators, total);
    for (int64_t first = 0; first < total; first += kBlock) {
      const int64_t width = std::min(kBlock, total - first);
      const auto zs = z.middleCols(first, width), as = a.middleCols(first, width);
      physics.Evaluate(zs, as, next.middleCols(first, width), m2.segment(first, width), l_phys.segment(first, width));
      for (int k = 0; k < num_operators; ++k) {
        habits[k].Evaluate(zs, u.middleCols(first, width), as, block.head(width));
        l_hab.row(k).segment(first, width) = block.head(width).transpose();
      }
      if (pooled) pooled->Evaluate(zs, u.middleCols(first, width), as, l_any.segment(first, width));
    }
    if (physics_override) {
      const Eigen::VectorXd l =
          physics_override(z.template cast<double>(), a.template cast<double>(), next.template cast<double>());
      hpn::internal::CheckSizeMatch("CandidateScorer::Score", "the physics function's output", l.size(), "candidates",
                                    total);
      l_phys = l;
    }
    Eigen::VectorXd l_prior;
    if (state_prior != nullptr) l_prior = state_prior->LogDensity(z.template cast<double>());
    CheckScores("state prior", l_prior);
    CheckScores("dynamics", l_phys);
    CheckScores("dynamics", m2);
    CheckScores("habit", l_hab);
    if (pooled) CheckScores("pooled habit", l_any);
    std::vector<CandidateScores> out(n);
    column = 0;
    for (int64_t i = 0; i < n; ++i) {
      const int64_t m = sets[i]->size();
      out[i].physics = l_phys.segment(column, m);
      out[i].mahalanobis2 = m2.segment(column, m);
      out[i].habit = l_hab.middleCols(column, m);
      if (pooled) out[i].pooled = l_any.segment(column, m);
      if (state_prior != nullptr) out[i].state_prior = l_prior.segment(column, m);
      column += m;
    }
    return out;
  }
};

}  // namespace

struct CandidateScorer::Impl {
  int dz = 0, da = 0, du = 0, num_operators = 0;
  Precision precision = Precision::kFloat64;
  PhysicsLogLikelihood physics_override;
  const densities::StateDensity* state_prior = nullptr;
  std::optional<Kernel<float>> f32;   // the prototype each thread copies
  std::optional<Kernel<double>> f64;
  mutable tbb::enumerable_thread_specific<std::optional<Kernel<float>>> local_f32;
  mutable tbb::enumerable_thread_specific<std::optional<Kernel<double>>> local_f64;

  template <typename Scalar>
  Kernel<Scalar>& Local(const std::optional<Kernel<Scalar>>& prototype,
                        tbb::enumerable_thread_specific<std::optional<Kernel<Scalar>>>& locals) const {
    std::optional<Kernel<Scalar>>& mine = locals.local();
    if (!mine) mine.emplace(*prototype);
    return *mine;
  }
};

CandidateScorer::CandidateScorer(DynamicsView dynamics, HabitsView habits, std::optional<HabitsView> pooled,
                                 Precision precision, PhysicsLogLikelihood physics,
                                 const densities::StateDensity* state_prior)
    : impl_(std::make_unique<Impl>()) {
  constexpr const char* kFunction = "CandidateScorer";
  hpn::internal::CheckSizeMatch(kFunction, "the habits' state_dim()", habits.state_dim(), "the dynamics' state_dim()",
                                dynamics.state_dim());
  hpn::internal::CheckSizeMatch(kFunction, "the habits' action_dim()", habits.action_dim(),
                                "the dynamics' action_dim()", dynamics.action_dim());
  if (pooled) {
    hpn::internal::CheckSizeMatch(kFunction, "the pooled habits' command_dim()", pooled->command_dim(),
                                  "the habits' command_dim()", habits.command_dim());
    hpn::internal::CheckSizeMatch(kFunction, "the pooled habits' state_dim()", pooled->state_dim(),
                                  "the dynamics' state_dim()", dynamics.state_dim());
  }
  if (state_prior != nullptr) {
    hpn::internal::CheckSizeMatch(kFunction, "the state prior's dim()", state_prior->dim(), "the dynamics' state_dim()",
                                  dynamics.state_dim());
  }
  Impl& i = *impl_;
  i.state_prior = state_prior;
  i.dz = dynamics.state_dim();
  i.da = dynamics.action_dim();
  i.du = habits.command_dim();
  i.num_operators = habits.num_operators();
  i.precision = precision;
  i.physics_override = std::move(physics);
  if (precision == Precision::kFloat32) {
    i.f32.emplace(dynamics, habits, pooled);
  } else {
    i.f64.emplace(dynamics, habits, pooled);
  }
}

CandidateScorer::~CandidateScorer() = default;

int CandidateScorer::num_operators() const { return impl_->num_operators; }

bool CandidateScorer::has_pooled() const {
  return impl_->f32 ? impl_->f32->pooled.has_value() : impl_->f64->pooled.has_value();
}

std::vector<CandidateScores> CandidateScorer::Score(const std::vector<const CandidateSet*>& sets,
                                                    const Eigen::MatrixXd& next_states,
                                                    const Eigen::MatrixXd& commands) const {
  constexpr const char* kFunction = "CandidateScorer::Score";
  const Impl& i = *impl_;
  const int64_t n = static_cast<int64_t>(sets.size());
  if (n == 0) hpn::internal::ThrowInvalidArgument(kFunction, "there are no candidate sets.");
  hpn::internal::CheckSizeMatch(kFunction, "next_states.cols()", next_states.cols(), "sets", n);
  hpn::internal::CheckSizeMatch(kFunction, "commands.cols()", commands.cols(), "sets", n);
  hpn::internal::CheckSizeMatch(kFunction, "next_states.rows()", next_states.rows(), "the dynamics' state_dim()", i.dz);
  hpn::internal::CheckSizeMatch(kFunction, "commands.rows()", commands.rows(), "the habits' command_dim()", i.du);
  hpn::internal::CheckAllFinite(kFunction, "next_states", next_states);
  hpn::internal::CheckAllFinite(kFunction, "commands", commands);
  for (const CandidateSet* s : sets) {
    if (s->size() == 0) hpn::internal::ThrowInvalidArgument(kFunction, "a candidate set is empty.");
    hpn::internal::CheckSizeMatch(kFunction, "candidate states' rows", s->states.rows(), "state_dim", i.dz);
    hpn::internal::CheckSizeMatch(kFunction, "candidate actions' rows", s->actions.rows(), "action_dim", i.da);
    hpn::internal::CheckAllFinite(kFunction, "candidate states", s->states);
    hpn::internal::CheckAllFinite(kFunction, "candidate actions", s->actions);
  }
  return i.precision == Precision::kFloat32
             ? i.Local(i.f32, i.local_f32).Score(sets, next_states, commands, i.physics_override, i.state_prior)
             : i.Local(i.f64, i.local_f64).Score(sets, next_states, commands, i.physics_override, i.state_prior);
}

}  // namespace hpn::inference
