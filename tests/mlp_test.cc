#include <ceres/jet.h>

#include <gtest/gtest.h>

#include "hpn/models/networks/mlp.h"

namespace hpn::models {
namespace {

constexpr int kNumParameters = (3 + 1) * 5 + (5 + 1) * 4 + (4 + 1) * 2;  // 54

class MlpActivations : public ::testing::TestWithParam<Activation> {
 protected:
  MlpSpec Spec() const { return {{3, 5, 4, 2}, GetParam()}; }
};

TEST_P(MlpActivations, BatchForwardMatchesSingleSample) {
  std::mt19937_64 rng(1);
  const Mlp<double> net(Spec(), rng);
  const Eigen::MatrixXd inputs = Eigen::MatrixXd::Random(3, 6);
  MlpWorkspace<double> ws;
  net.ForwardBatch(inputs, &ws);
  for (int n = 0; n < 6; ++n) {
    double out[2];
    net.Forward(inputs.col(n).data(), out);
    EXPECT_NEAR(ws.output()(0, n), out[0], 1e-14);
    EXPECT_NEAR(ws.output()(1, n), out[1], 1e-14);
  }
}

// L = sum_n c . f(x_n); BackwardBatch must give the gradient Ceres' Jets give.
TEST_P(MlpActivations, ParameterGradientMatchesCeresAutodiff) {
  ASSERT_EQ(Spec().num_parameters(), kNumParameters);
  std::mt19937_64 rng(2);
  Mlp<double> net(Spec(), rng);
  net.mutable_parameters() += 0.1 * Eigen::VectorXd::Random(kNumParameters);  // non-zero biases
  const Eigen::MatrixXd inputs = Eigen::MatrixXd::Random(3, 5);
  const Eigen::Vector2d c(0.7, -1.3);

  MlpWorkspace<double> ws;
  net.ForwardBatch(inputs, &ws);
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(kNumParameters);
  const Eigen::MatrixXd output_gradient = c.replicate(1, 5);
  net.BackwardBatch(output_gradient, &ws, &gradient);

  using Jet = ceres::Jet<double, kNumParameters>;
  std::vector<Jet> params(kNumParameters);
  for (int i = 0; i < kNumParameters; ++i) params[i] = Jet(net.parameters()[i], i);
  Jet loss(0.0);
  for (int n = 0; n < 5; ++n) {
    Jet x[3], y[2];
    for (int i = 0; i < 3; ++i) x[i] = Jet(inputs(i, n));
    Mlp<double>::ForwardWithParameters(Spec(), params.data(), x, y);
    loss += c[0] * y[0] + c[1] * y[1];
  }
  for (int i = 0; i < kNumParameters; ++i) {
    EXPECT_NEAR(gradient[i], loss.v[i], 1e-12 * (1 + std::abs(loss.v[i]))) << "parameter " << i;
  }
}

TEST_P(MlpActivations, InputGradientMatchesCentralDifferences) {
  std::mt19937_64 rng(3);
  const Mlp<double> net(Spec(), rng);
  const Eigen::MatrixXd inputs = Eigen::MatrixXd::Random(3, 4);
  const Eigen::Vector2d c(-0.4, 2.0);
  MlpWorkspace<double> ws;
  net.ForwardBatch(inputs, &ws);
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(net.num_parameters());
  Eigen::MatrixXd input_gradient;
  net.BackwardBatch(c.replicate(1, 4), &ws, &gradient, &input_gradient);
  const double h = 1e-6;
  for (int n = 0; n < 4; ++n) {
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d xp = inputs.col(n), xm = inputs.col(n);
      xp[i] += h;
      xm[i] -= h;
      double yp[2], ym[2];
      net.Forward(xp.data(), yp);
      net.Forward(xm.data(), ym);
      const double numeric = (c[0] * (yp[0] - ym[0]) + c[1] * (yp[1] - ym[1])) / (2 * h);
      EXPECT_NEAR(input_gradient(i, n), numeric, 1e-7);
    }
  }
}

TEST_P(MlpActivations, JetInputsGiveInputJacobian) {
  std::mt19937_64 rng(4);
  const Mlp<double> net(Spec(), rng);
  const Eigen::Vector3d x(0.3, -0.2, 0.9);
  using Jet = ceres::Jet<double, 3>;
  Jet xj[3] = {Jet(x[0], 0), Jet(x[1], 1), Jet(x[2], 2)}, yj[2];
  net.Forward(xj, yj);
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d xp = x, xm = x;
    xp[i] += 1e-6;
    xm[i] -= 1e-6;
    double yp[2], ym[2];
    net.Forward(xp.data(), yp);
    net.Forward(xm.data(), ym);
    for (int o = 0; o < 2; ++o) EXPECT_NEAR(yj[o].v[i], (yp[o] - ym[o]) / 2e-6, 1e-7);
  }
}

// The batched tangent J(x) u agrees with Ceres Jets through the per-sample forward.
TEST_P(MlpActivations, TangentBatchMatchesJets) {
  std::mt19937_64 rng(6);
  const Mlp<double> net(Spec(), rng);
  const Eigen::MatrixXd inputs = Eigen::MatrixXd::Random(3, 5), directions = Eigen::MatrixXd::Random(3, 5);
  MlpWorkspace<double> ws;
  net.ForwardBatch(inputs, &ws);
  Eigen::MatrixXd tangents;
  net.TangentBatch(directions, &ws, &tangents);
  ASSERT_EQ(tangents.rows(), 2);
  for (int c = 0; c < 5; ++c) {
    using Jet = ceres::Jet<double, 1>;
    Jet x[3], y[2];
    for (int i = 0; i < 3; ++i) x[i] = Jet(inputs(i, c), Eigen::Matrix<double, 1, 1>(directions(i, c)));
    net.Forward(x, y);
    for (int o = 0; o < 2; ++o) EXPECT_NEAR(tangents(o, c), y[o].v[0], 1e-12);
  }
}

TEST_P(MlpActivations, FloatCastAgreesWithDouble) {
  std::mt19937_64 rng(5);
  const Mlp<double> net(Spec(), rng);
  const Mlp<float> fast = net.Cast<float>();
  const Eigen::MatrixXd inputs = Eigen::MatrixXd::Random(3, 8);
  MlpWorkspace<double> wd;
  MlpWorkspace<float> wf;
  net.ForwardBatch(inputs, &wd);
  fast.ForwardBatch(inputs.cast<float>(), &wf);
  EXPECT_LT((wd.output() - wf.output().cast<double>()).cwiseAbs().maxCoeff(), 1e-5);
}

INSTANTIATE_TEST_SUITE_P(All, MlpActivations,
                         ::testing::Values(Activation::kTanh, Activation::kRelu,
                                           Activation::kSilu, Activation::kSelu),
                         [](const auto& param_info) { return std::string(ToString(param_info.param)); });

TEST(Mlp, SameSeedSameInitialisation) {
  std::mt19937_64 a(9), b(9);
  EXPECT_EQ(Mlp<double>({{4, 8, 2}}, a).parameters(), Mlp<double>({{4, 8, 2}}, b).parameters());
}

TEST(Mlp, RefusesBadShapes) {
  EXPECT_THROW(Mlp<double>(MlpSpec{{4}}), std::invalid_argument);
  EXPECT_THROW(Mlp<double>(MlpSpec{{4, 0, 2}}), std::invalid_argument);
  Mlp<double> net(MlpSpec{{2, 3}});
  MlpWorkspace<double> ws;
  EXPECT_THROW(net.ForwardBatch(Eigen::MatrixXd::Zero(3, 2), &ws), std::invalid_argument);
  EXPECT_THROW(net.set_parameters(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(ParseActivation("gelu"), std::invalid_argument);
}

}  // namespace
}  // namespace hpn::models
