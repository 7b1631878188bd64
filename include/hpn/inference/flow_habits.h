// hpn/inference/flow_habits.h: a flow habit model's density and point prediction, solved
// with CVODES (docs/method.md §2, §5).
//
//   l_hab(k)          = log p(a | z, u, k), the exact log-density of operator k's flow at
//                       the action given the condition [z; u] ([z; u; e_k] pooled): the
//                       augmented ODE [x, l] with the exact trace, CVODE's rtol = atol the
//                       model's flow_tolerance
//   point prediction  = the flow's image of the source's mode, x0 = 0
//
// HabitsView reads a models::HabitModel of density flow through these (model_concepts.h),
// so the scorer, operator identification and the studies take a flow habit model as any
// other. A least-squares solver cannot: a flow's density has no upper bound and no
// derivatives through its ODE here, so HabitFactor refuses it (MAP and feasible pasts
// need a gaussian or mixture habit). A batch is one ODE system whose adaptive steps keep
// a weighted RMS error over all its columns within the tolerance, so one column's error
// may reach about sqrt(N) times it, and its value moves slightly with the batch it is
// solved in (the scorer's blocks of candidates, hence --chunk): tighten flow_tolerance
// where that matters.
#ifndef HPN_INFERENCE_FLOW_HABITS_H_
#define HPN_INFERENCE_FLOW_HABITS_H_

#include <memory>

#include <Eigen/Core>

#include "hpn/models/block_log_density.h"
#include "hpn/models/habit_model.h"

namespace hpn::inference {

// One value per column. Throw std::invalid_argument for a model that is not a flow or an
// operator it does not know, std::runtime_error if a solve fails.
Eigen::VectorXd FlowHabitLogLikelihood(const models::HabitModel& habits, int operator_id,
                                       const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                                       const Eigen::MatrixXd& actions);
Eigen::MatrixXd FlowHabitPrediction(const models::HabitModel& habits, int operator_id, const Eigen::MatrixXd& states,
                                    const Eigen::MatrixXd& commands);

// The batched scorer's evaluation of operator k's flow (solved in double).
template <typename Scalar>
std::unique_ptr<models::BlockLogDensity<Scalar>> MakeFlowHabitLogDensity(const models::HabitModel& habits,
                                                                        int operator_id);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_FLOW_HABITS_H_
