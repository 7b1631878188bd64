#include <gtest/gtest.h>

#include "hpn/densities/block_predictor.h"
#include "hpn/models/networks/folded_network.h"
#include "hpn/models/networks/folded_predictor.h"
#include "hpn/models/networks/mlp.h"
#include "small_models.h"

namespace hpn::models {
namespace {

// A residual network with non-trivial normalisers: the folded network is the same function.
RegressionNetwork NormalisedNetwork() {
  std::mt19937_64 rng(4);
  RegressionNetwork network({{5, 16, 16, 3}, Activation::kTanh}, 3, rng);
  Eigen::MatrixXd inputs = Eigen::MatrixXd::Random(5, 50) * 3.0;
  inputs.row(1).array() += 10.0;
  const Eigen::MatrixXd targets = inputs.topRows(3) + 0.1 * Eigen::MatrixXd::Random(3, 50);
  network.FitNormalizers(inputs, targets, 5);
  return network;
}

TEST(FoldedNetwork, IsTheRegressionNetworkInDoubleAndFloat) {
  const RegressionNetwork network = NormalisedNetwork();
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(5, 20) + Eigen::MatrixXd::Constant(5, 20, 0.5);
  const Eigen::MatrixXd expected = network.PredictBatch(x);
  const FoldedNetwork<double> f64 = Fold<double>(network);
  const FoldedNetwork<float> f32 = Fold<float>(network);
  MlpWorkspace<double> ws64;
  MlpWorkspace<float> ws32;
  f64.ForwardBatch(x, &ws64);
  f32.ForwardBatch(x.cast<float>(), &ws32);
  EXPECT_LT((ws64.output() - expected).cwiseAbs().maxCoeff(), 1e-12 * (1 + expected.cwiseAbs().maxCoeff()));
  EXPECT_LT((ws32.output().cast<double>() - expected).cwiseAbs().maxCoeff(), 1e-5 * (1 + expected.cwiseAbs().maxCoeff()));
}

TEST(BlockPredictor, JacobianMatchesCentralDifferences) {
  const RegressionNetwork network = NormalisedNetwork();
  auto predictor = MakeFoldedPredictor<double>(network);
  ASSERT_TRUE(predictor->has_jacobian());
  const Eigen::MatrixXd first = Eigen::MatrixXd::Random(3, 4), second = Eigen::MatrixXd::Random(2, 4);
  Eigen::MatrixXd prediction, jacobian;
  ASSERT_TRUE(predictor->PredictWithJacobian(first, second, &prediction, &jacobian));
  ASSERT_EQ(jacobian.rows(), 3);
  ASSERT_EQ(jacobian.cols(), 5 * 4);
  EXPECT_LT((prediction - network.PredictBatch((Eigen::MatrixXd(5, 4) << first, second).finished())).cwiseAbs().maxCoeff(),
            1e-12);
  const double h = 1e-6;
  for (int j = 0; j < 5; ++j) {
    Eigen::MatrixXd plus(5, 4);
    plus << first, second;
    Eigen::MatrixXd minus = plus;
    plus.row(j).array() += h;
    minus.row(j).array() -= h;
    const Eigen::MatrixXd numeric = (network.PredictBatch(plus) - network.PredictBatch(minus)) / (2 * h);
    EXPECT_LT((jacobian.middleCols(j * 4, 4) - numeric).cwiseAbs().maxCoeff(), 1e-6) << "input " << j;
  }
}

TEST(BlockPredictor, ClonesAreIndependentAndFunctionsHaveNoJacobian) {
  const RegressionNetwork network = NormalisedNetwork();
  auto predictor = MakeFoldedPredictor<float>(network);
  auto clone = predictor->Clone();
  const Eigen::MatrixXf a = Eigen::MatrixXf::Random(3, 2), b = Eigen::MatrixXf::Random(2, 2);
  const Eigen::MatrixXf first = predictor->Predict(a, b);
  clone->Predict(Eigen::MatrixXf::Zero(3, 7), Eigen::MatrixXf::Zero(2, 7));  // its own buffers
  EXPECT_EQ(predictor->Predict(a, b), first);
  auto function = densities::MakeFunctionPredictor<double>([](const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
    return Eigen::MatrixXd(x + y);
  });
  EXPECT_FALSE(function->has_jacobian());
  EXPECT_EQ(function->Predict(Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(2, 1))(0, 0), 2.0);
  EXPECT_THROW(predictor->Predict(Eigen::MatrixXf::Zero(3, 2), Eigen::MatrixXf::Zero(2, 3)), std::invalid_argument);
}

}  // namespace
}  // namespace hpn::models
