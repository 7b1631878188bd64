#include "hpn/densities/block_predictor.h"

namespace hpn::densities {

namespace {

template <typename Scalar>
class FunctionPredictor final : public BlockPredictor<Scalar> {
 public:
  using Matrix = typename BlockPredictor<Scalar>::Matrix;
  explicit FunctionPredictor(BatchFunction function) : function_(std::move(function)) {}

  std::unique_ptr<BlockPredictor<Scalar>> Clone() const override { return std::make_unique<FunctionPredictor>(*this); }

  const Matrix& Predict(const Eigen::Ref<const Matrix>& first, const Eigen::Ref<const Matrix>& second) override {
    output_ = function_(first.template cast<double>(), second.template cast<double>()).template cast<Scalar>();
    return output_;
  }

 private:
  BatchFunction function_;
  Matrix output_;
};

}  // namespace

template <typename Scalar>
std::unique_ptr<BlockPredictor<Scalar>> MakeFunctionPredictor(BatchFunction function) {
  return std::make_unique<FunctionPredictor<Scalar>>(std::move(function));
}

template std::unique_ptr<BlockPredictor<float>> MakeFunctionPredictor<float>(BatchFunction);
template std::unique_ptr<BlockPredictor<double>> MakeFunctionPredictor<double>(BatchFunction);

}  // namespace hpn::densities
