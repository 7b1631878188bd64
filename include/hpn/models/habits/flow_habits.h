// hpn/models/habits/flow_habits.h: flow operator habits (docs/method.md §2, §5): one
// conditional flow per operator (per network), p(a | z, u) through a velocity field on
// [a; t; z; u] ([z; u; e_k] pooled), trained by flow matching: any shape of density.
//
//   l_hab(k)          = log p(a | z, u, k), the exact log-density of operator k's flow at
//                       the action: the augmented ODE [x, l] with the exact trace solved by
//                       CVODES (flows/flow_sampling.h), rtol = atol = spec().flow_tolerance
//   point prediction  = the flow's image of the source's mode, x0 = 0
//
// It has no Jet members: a flow's density has no upper bound and no derivatives through
// its ODE here, so a least-squares solver cannot use it (MAP and feasible pasts need a
// gaussian or mixture habit); the scorer, operator identification and the studies read
// it as any other habit. A batch is one ODE system whose adaptive steps keep a weighted
// RMS error over all its columns within the tolerance, so one column's error may reach
// about sqrt(N) times it, and its value moves slightly with the batch it is solved in
// (the scorer's blocks of candidates, hence --chunk): tighten flow_tolerance where that
// matters. noise(k) is the held-out actions' spread, a summary.
#ifndef HPN_MODELS_HABITS_FLOW_HABITS_H_
#define HPN_MODELS_HABITS_FLOW_HABITS_H_

#include <limits>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "hpn/densities/block_log_density.h"
#include "hpn/models/flows/flow_model.h"
#include "hpn/models/habits/habit_layout.h"

namespace hpn::models {

class FlowHabits : public HabitLayout {
 public:
  FlowHabits() = default;
  // Fresh fields drawn from rng, standard normal sources. Throws std::invalid_argument as
  // HabitLayout and for a spec whose density is not flow.
  FlowHabits(int state_dim, int command_dim, int action_dim, int num_operators, const HabitSpec& spec,
             std::mt19937_64& rng);

  // Flow `index`: p(a | [z; u] or [z; u; e_k]).
  const FlowModel& flow(int index) const { return flows_.at(index); }
  FlowModel& mutable_flow(int index) { return flows_.at(index); }

  // Not the Gaussian the Habits concept assumes: HabitsView reads the density below.
  bool is_gaussian() const { return false; }

  // The point prediction of one sample, and of a batch. Throw std::runtime_error if a
  // solve fails.
  void Predict(int operator_id, const double* state, const double* command, double* action) const;
  Eigen::MatrixXd PredictBatch(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands) const;

  double LogDensity(int operator_id, const double* state, const double* command, const double* action) const;
  // A flow's density has no bound.
  double LogDensityBound(int /*operator_id*/) const { return std::numeric_limits<double>::infinity(); }
  // The batched scorer's evaluation of operator k's flow (solved in double).
  template <typename Scalar>
  std::unique_ptr<densities::BlockLogDensity<Scalar>> MakeBlockLogDensity(int operator_id) const;
  // One per column.
  Eigen::VectorXd LogLikelihood(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                                const Eigen::MatrixXd& actions) const;

 private:
  std::vector<FlowModel> flows_;  // one per network
};

}  // namespace hpn::models

#endif  // HPN_MODELS_HABITS_FLOW_HABITS_H_
