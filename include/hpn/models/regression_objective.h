// hpn/models/regression_objective.h: the training objective of a RegressionNetwork.
//
//   e_i  = mean_d ((y_hat_i - y_i)_d / s_d)^2       s = the output normaliser's scale
//   L    = mean_i e_i  +  beta * mean_i max(0, margin - (e~_i - e_i))
//
// The second term is the wrong-action hinge of docs/method.md §4: e~_i is the error with the
// action rows of the inputs permuted within the minibatch, so f is pushed to do worse
// with the wrong action than with the true one. beta = 0 (the default) turns it off,
// and then this is plain mean squared error in standardised units.
#ifndef HPN_MODELS_REGRESSION_OBJECTIVE_H_
#define HPN_MODELS_REGRESSION_OBJECTIVE_H_

#include <random>

#include <Eigen/Core>

#include "hpn/models/regression_network.h"
#include "hpn/models/trainer.h"

namespace hpn::models {

struct WrongActionHinge {
  double beta = 0.0;
  double margin = 1.0;
  int action_offset = 0;  // first action row of the inputs
  int action_dim = 0;
};

class RegressionObjective : public Objective {
 public:
  // Holds references: the data must outlive the objective. validation may be empty.
  RegressionObjective(RegressionNetwork* network, const Eigen::MatrixXd& inputs,
                      const Eigen::MatrixXd& targets, const Eigen::MatrixXd& validation_inputs,
                      const Eigen::MatrixXd& validation_targets, WrongActionHinge hinge = {},
                      uint64_t seed = 0);

  double Evaluate(const std::vector<int64_t>& batch,
                  std::vector<Eigen::VectorXd>* gradients) override;
  double ValidationLoss() override;

 private:
  RegressionNetwork* network_;
  const Eigen::MatrixXd& inputs_;
  const Eigen::MatrixXd& targets_;
  const Eigen::MatrixXd& validation_inputs_;
  const Eigen::MatrixXd& validation_targets_;
  WrongActionHinge hinge_;
  std::mt19937_64 rng_;
  Eigen::MatrixXd batch_inputs_, batch_targets_, shuffled_inputs_, gradient_, shuffled_gradient_;
  RegressionNetwork::Workspace ws_, shuffled_ws_;
};

// The one regression fit behind f, per-operator g, pooled g and the pixel baselines'
// readouts: normalisers from the training inputs (the first num_normalized rows; one-hot
// codes pass through) and targets, Adam on the regression objective (early stopping on
// the validation loss when there is one).
TrainSummary TrainRegression(RegressionNetwork* network, const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                             const Eigen::MatrixXd& validation_inputs, const Eigen::MatrixXd& validation_targets,
                             int num_normalized, const WrongActionHinge& hinge, const TrainOptions& options);

}  // namespace hpn::models

#endif  // HPN_MODELS_REGRESSION_OBJECTIVE_H_
