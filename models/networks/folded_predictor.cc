#include "hpn/models/networks/folded_predictor.h"

#include "hpn/internal/check.h"
#include "hpn/models/networks/folded_network.h"

namespace hpn::models {

namespace {

template <typename Scalar>
class FoldedPredictor final : public densities::BlockPredictor<Scalar> {
 public:
  using Matrix = typename densities::BlockPredictor<Scalar>::Matrix;

  FoldedPredictor(const RegressionNetwork& network, const Eigen::VectorXd& constant_inputs)
      : network_(Fold<Scalar>(network)), constant_(constant_inputs.cast<Scalar>()) {}

  std::unique_ptr<densities::BlockPredictor<Scalar>> Clone() const override {
    return std::make_unique<FoldedPredictor>(*this);
  }

  const Matrix& Predict(const Eigen::Ref<const Matrix>& first, const Eigen::Ref<const Matrix>& second) override {
    FillInputs(first, second);
    network_.ForwardBatch(inputs_, &workspace_);
    return workspace_.output();
  }

  bool has_jacobian() const override { return true; }

  bool PredictWithJacobian(const Eigen::Ref<const Matrix>& first, const Eigen::Ref<const Matrix>& second,
                           Matrix* prediction, Matrix* jacobian, bool second_only) override {
    FillInputs(first, second);
    network_.ForwardBatch(inputs_, &workspace_);
    *prediction = workspace_.output();
    const int offset = second_only ? static_cast<int>(first.rows()) : 0;
    const int count = static_cast<int>(first.rows() + second.rows()) - offset;
    const Eigen::Index n = first.cols();
    network_.mlp.JacobianBatch(offset, count, &workspace_, jacobian);
    // The skip connection adds the identity on its first skip_dim inputs (and outputs).
    for (int j = 0; j < count; ++j) {
      const int input = offset + j;
      if (input < network_.skip_dim) jacobian->row(input).segment(j * n, n).array() += Scalar(1);
    }
    return true;
  }

 private:
  void FillInputs(const Eigen::Ref<const Matrix>& first, const Eigen::Ref<const Matrix>& second) {
    hpn::internal::CheckSizeMatch("BlockPredictor::Predict", "second.cols()", second.cols(), "first.cols()",
                                  first.cols());
    hpn::internal::CheckSizeMatch("BlockPredictor::Predict", "inputs", first.rows() + second.rows() + constant_.size(),
                                  "the network's input_dim()", network_.mlp.input_dim());
    inputs_.resize(network_.mlp.input_dim(), first.cols());
    inputs_.topRows(first.rows()) = first;
    inputs_.middleRows(first.rows(), second.rows()) = second;
    if (constant_.size() > 0) inputs_.bottomRows(constant_.size()) = constant_.replicate(1, first.cols());
  }

  FoldedNetwork<Scalar> network_;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> constant_;
  Matrix inputs_;
  MlpWorkspace<Scalar> workspace_;
};

}  // namespace

template <typename Scalar>
std::unique_ptr<densities::BlockPredictor<Scalar>> MakeFoldedPredictor(const RegressionNetwork& network,
                                                            Eigen::VectorXd constant_inputs) {
  return std::make_unique<FoldedPredictor<Scalar>>(network, constant_inputs);
}

template std::unique_ptr<densities::BlockPredictor<float>> MakeFoldedPredictor<float>(const RegressionNetwork&, Eigen::VectorXd);
template std::unique_ptr<densities::BlockPredictor<double>> MakeFoldedPredictor<double>(const RegressionNetwork&, Eigen::VectorXd);

}  // namespace hpn::models
