// hpn/models/networks/regression_objective.h: the training objective of a RegressionNetwork.
//
//   e_i  = mean_d ((y_hat_i - y_i)_d / s_d)^2       s = the output normaliser's scale
//   L    = mean_i e_i  +  beta * mean_i max(0, margin - (e~_i - e_i))
//
// The second term is the wrong-action hinge of docs/method.md §4: e~_i is the error with the
// action rows of the inputs permuted within the minibatch, so f is pushed to do worse
// with the wrong action than with the true one. beta = 0 (the default) turns it off,
// and then this is plain mean squared error in standardised units.
//
// In the network's standardised units (StandardizedSamples) e_i is the plain mean square
// of mlp(x_i) - y_i, so the objective trains the bare Mlp, in float32 or float64, on data
// standardised once. Each minibatch is cut into column blocks of TrainOptions::block_columns,
// evaluated in parallel (gather, forward, hinge, backward per block, each with its own
// buffers, allocated once) and summed in block order.
#ifndef HPN_MODELS_REGRESSION_OBJECTIVE_H_
#define HPN_MODELS_REGRESSION_OBJECTIVE_H_

#include <memory>
#include <random>

#include <Eigen/Core>

#include "hpn/models/networks/mlp.h"
#include "hpn/models/networks/regression_network.h"
#include "hpn/models/networks/trainer.h"

namespace hpn::models {

struct WrongActionHinge {
  double beta = 0.0;
  double margin = 1.0;
  int action_offset = 0;  // first action row of the inputs
  int action_dim = 0;
};

// Samples in a network's standardised units: inputs (x - in.mean) / in.scale, targets
// (y - skip(x) - out.mean) / out.scale. One sample per column.
template <typename Scalar>
struct StandardizedSamples {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  Matrix inputs, targets;

  static StandardizedSamples From(const RegressionNetwork& network, const Eigen::MatrixXd& x,
                                  const Eigen::MatrixXd& y);
  Eigen::Index size() const { return inputs.cols(); }
};

template <typename Scalar>
class BasicRegressionObjective : public BasicObjective<Scalar> {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  // Trains *mlp (it must outlive the objective). validation may be empty.
  BasicRegressionObjective(Mlp<Scalar>* mlp, StandardizedSamples<Scalar> train, StandardizedSamples<Scalar> validation,
                           WrongActionHinge hinge, uint64_t seed, int block_columns);
  ~BasicRegressionObjective() override;

  double Evaluate(const std::vector<int64_t>& batch, std::vector<Vector>* gradients) override;
  double EvaluateShare(const std::vector<int64_t>& batch, int64_t first, int64_t count,
                       std::vector<Vector>* gradients) override;
  double ValidationLoss() override;

 private:
  struct Block;
  Block& BlockFor(int64_t columns, int64_t index);

  Mlp<Scalar>* mlp_;
  StandardizedSamples<Scalar> train_, validation_;
  WrongActionHinge hinge_;
  std::mt19937_64 rng_;
  int block_columns_;
  std::vector<int64_t> permutation_;
  std::vector<std::unique_ptr<Block>> full_blocks_;  // one per block of block_columns
  std::unique_ptr<Block> tail_block_;                // a batch's shorter last block (resized only at an epoch's end)
  std::vector<Block*> batch_blocks_;                 // this batch's blocks, in order
  std::vector<MlpWorkspace<Scalar>> validation_workspaces_;  // one per validation block, reused each epoch
};
using RegressionObjective = BasicRegressionObjective<double>;
extern template class BasicRegressionObjective<float>;
extern template class BasicRegressionObjective<double>;

// The one regression fit behind f, per-operator g, pooled g and the pixel baselines'
// readouts: normalisers from the training inputs (the first num_normalized rows; one-hot
// codes pass through) and targets, Adam on the regression objective in options.precision
// (early stopping on the validation loss when there is one); the network keeps float64
// parameters either way.
TrainSummary TrainRegression(RegressionNetwork* network, const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                             const Eigen::MatrixXd& validation_inputs, const Eigen::MatrixXd& validation_targets,
                             int num_normalized, const WrongActionHinge& hinge, const TrainOptions& options);

}  // namespace hpn::models

#endif  // HPN_MODELS_REGRESSION_OBJECTIVE_H_
