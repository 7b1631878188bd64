// hpn/models/networks/mixture_objective.h: maximum-likelihood training of a mixture-density habit
// network (densities/mixture_head.h, docs/method.md §2).
//
//   L = mean_i -log p(a_i | x_i),   p the mixture its output y(x_i) and the head define
//
// The network's output normaliser puts y in the actions' units: the means' rows are
// standardised like the actions, the log-scales' rows shifted by log std(a), the logits'
// rows pass through, so an untrained network starts near one Gaussian of the actions'
// spread. The components' floors are min_sigma standard deviations of the actions.
#ifndef HPN_MODELS_MIXTURE_OBJECTIVE_H_
#define HPN_MODELS_MIXTURE_OBJECTIVE_H_

#include <Eigen/Core>

#include "hpn/densities/mixture_head.h"
#include "hpn/models/networks/regression_network.h"
#include "hpn/models/networks/trainer.h"

namespace hpn::models {

class MixtureObjective : public Objective {
 public:
  // Holds references: the data must outlive the objective. validation may be empty.
  MixtureObjective(RegressionNetwork* network, const densities::MixtureHead& head, const Eigen::MatrixXd& inputs,
                   const Eigen::MatrixXd& actions, const Eigen::MatrixXd& validation_inputs,
                   const Eigen::MatrixXd& validation_actions);

  double Evaluate(const std::vector<int64_t>& batch, std::vector<Eigen::VectorXd>* gradients) override;
  double ValidationLoss() override;  // mean -log p, nats per action

 private:
  RegressionNetwork* network_;
  densities::MixtureHead head_;
  const Eigen::MatrixXd& inputs_;
  const Eigen::MatrixXd& actions_;
  const Eigen::MatrixXd& validation_inputs_;
  const Eigen::MatrixXd& validation_actions_;
  Eigen::MatrixXd batch_inputs_, batch_actions_, gradient_;
  RegressionNetwork::Workspace ws_;
};

// Normalisers from the training inputs (the first num_normalized rows; one-hot codes pass
// through) and actions, the head's floors, then Adam on the mixture's negative
// log-likelihood (early stopping on the validation loss when there is one). The network's
// output must have head's raw_dim() rows; *head gets the floors in the actions' units.
TrainSummary TrainMixture(RegressionNetwork* network, densities::MixtureHead* head, double min_sigma, const Eigen::MatrixXd& inputs,
                          const Eigen::MatrixXd& actions, const Eigen::MatrixXd& validation_inputs,
                          const Eigen::MatrixXd& validation_actions, int num_normalized, const TrainOptions& options);

}  // namespace hpn::models

#endif  // HPN_MODELS_MIXTURE_OBJECTIVE_H_
