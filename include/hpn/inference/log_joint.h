// hpn/inference/log_joint.h: the log joint of a prior choice P over candidate pasts
// (docs/method.md §2), the quantity the posterior normalises and the MAP past maximises.
//
//   L_phys-only(m) = l_phys(m)
//   L_k(m)         = l_phys(m) + lambda l_hab(m; k)                 (+ l_prior(m) if given)
//
// lambda weighs the habit's log-likelihood (its constant included), never its sigmas.
#ifndef HPN_INFERENCE_LOG_JOINT_H_
#define HPN_INFERENCE_LOG_JOINT_H_

#include <Eigen/Core>

namespace hpn::inference {

// physics, habit, state_prior: one value per candidate; habit and state_prior may be null.
inline Eigen::VectorXd LogJoint(const Eigen::VectorXd& physics, const Eigen::VectorXd* habit = nullptr,
                                double lambda = 1.0, const Eigen::VectorXd* state_prior = nullptr) {
  Eigen::VectorXd joint = physics;
  if (habit != nullptr) joint += lambda * *habit;
  if (state_prior != nullptr) joint += *state_prior;
  return joint;
}

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_LOG_JOINT_H_
