#include <ceres/jet.h>

#include <gtest/gtest.h>

#include "hpn/ode/cvode_integrator.h"
#include "hpn/models/flows/velocity_field.h"
#include "hpn/rng.h"

namespace hpn::models {
namespace {

VelocityField Field(int d, int c, Activation activation = Activation::kTanh) {
  std::mt19937_64 rng(4);
  return VelocityField({d, c, {16, 16}, activation}, rng);
}

Eigen::MatrixXd Normal(int rows, int cols, uint64_t seed) {
  std::mt19937_64 rng(seed);
  return Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return StandardNormal(rng); });
}

TEST(VelocityField, BatchMatchesPerSampleAndTheExactTraceMatchesJets) {
  for (Activation activation : {Activation::kTanh, Activation::kSelu}) {
    const VelocityField field = Field(3, 2, activation);
    const Eigen::MatrixXd x = Normal(3, 6, 1), c = Normal(2, 6, 2);
    Eigen::MatrixXd v(3, 6);
    Eigen::VectorXd trace(6);
    VelocityField::Workspace ws;
    field.EvaluateBatchWithTrace(0.3, x, c, v, trace, &ws);
    for (int i = 0; i < 6; ++i) {
      using Jet = ceres::Jet<double, 3>;
      Jet xj[3], vj[3];
      for (int k = 0; k < 3; ++k) xj[k] = Jet(x(k, i), k);
      field.Evaluate(xj, 0.3, c.col(i).data(), vj);
      double jet_trace = 0;
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(v(k, i), vj[k].a, 1e-12);
        jet_trace += vj[k].v[k];
      }
      EXPECT_NEAR(trace[i], jet_trace, 1e-12) << ToString(activation) << " column " << i;
    }
  }
}

// Hutchinson with Rademacher probes is unbiased: the mean over many probes of one point
// approaches the exact trace.
TEST(VelocityField, HutchinsonAveragesToTheExactTrace) {
  const VelocityField field = Field(4, 0);
  const int probes_count = 20000;
  const Eigen::MatrixXd x = Normal(4, 1, 3).replicate(1, probes_count);
  std::mt19937_64 rng(5);
  const Eigen::MatrixXd probes =
      Eigen::MatrixXd::NullaryExpr(4, probes_count, [&] { return Uniform01(rng) < 0.5 ? -1.0 : 1.0; });
  Eigen::MatrixXd v(4, probes_count);
  Eigen::VectorXd exact(probes_count), estimate(probes_count);
  VelocityField::Workspace ws;
  field.EvaluateBatchWithTrace(0.5, x, Eigen::MatrixXd(0, probes_count), v, exact, &ws);
  field.EvaluateBatchWithTrace(0.5, x, Eigen::MatrixXd(0, probes_count), v, estimate, &ws, &probes);
  const double spread = std::sqrt((estimate.array() - estimate.mean()).square().mean() / probes_count);
  EXPECT_GT(spread, 0.0);
  EXPECT_NEAR(estimate.mean(), exact[0], 5 * spread);
}

// Sampling then the density pass returns to the starting particles, and log p1 is
// log p0 at the start minus the trace integral.
TEST(VelocityField, SamplingThenDensityRoundTrips) {
  const VelocityField field = Field(2, 1);
  const Eigen::MatrixXd x0 = Normal(2, 8, 6), c = Normal(1, 8, 7);
  Eigen::MatrixXd x1 = x0;
  const ode::CvodeIntegrator ode({ode::OdeMethod::kAdams, 1e-9, 1e-11});
  VelocityField::Workspace ws;
  ASSERT_TRUE(ode.Integrate([&](double t, const Eigen::Ref<const Eigen::MatrixXd>& x,
                                Eigen::Ref<Eigen::MatrixXd> v) { field.EvaluateBatch(t, x, c, v, &ws); },
                            &x1, 0.0, 1.0)
                  .success);
  EXPECT_GT((x1 - x0).norm(), 0.1);
  Eigen::VectorXd log_p1;
  Eigen::MatrixXd back;
  ASSERT_TRUE(ode.LogDensity([&](double t, const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> v,
                                 Eigen::Ref<Eigen::VectorXd> trace) {
                               field.EvaluateBatchWithTrace(t, x, c, v, trace, &ws);
                             },
                             x1, [](const Eigen::VectorXd& z) { return -0.5 * z.squaredNorm(); }, &log_p1, &back)
                  .success);
  EXPECT_LT((back - x0).cwiseAbs().maxCoeff(), 1e-6);
  // log p1(x1) = log p0(x0) - int_0^1 tr dv/dx dt: the trace integrated by hand along the
  // forward path (classical RK4 on [x, l], 2000 steps) gives the same density.
  constexpr int kSteps = 2000;
  const double h = 1.0 / kSteps;
  Eigen::MatrixXd x = x0;
  Eigen::VectorXd integral = Eigen::VectorXd::Zero(8);
  Eigen::MatrixXd v(2, 8);
  Eigen::VectorXd trace(8);
  auto rhs = [&](double t, const Eigen::MatrixXd& at, Eigen::MatrixXd* dx, Eigen::VectorXd* dl) {
    field.EvaluateBatchWithTrace(t, at, c, v, trace, &ws);
    *dx = v;
    *dl = trace;
  };
  Eigen::MatrixXd k1, k2, k3, k4;
  Eigen::VectorXd l1, l2, l3, l4;
  for (int s = 0; s < kSteps; ++s) {
    const double t = s * h;
    rhs(t, x, &k1, &l1);
    rhs(t + h / 2, x + h / 2 * k1, &k2, &l2);
    rhs(t + h / 2, x + h / 2 * k2, &k3, &l3);
    rhs(t + h, x + h * k3, &k4, &l4);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    integral += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
  }
  EXPECT_LT((x - x1).cwiseAbs().maxCoeff(), 1e-6);
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(log_p1[i], -0.5 * x0.col(i).squaredNorm() - integral[i], 1e-6) << "sample " << i;
  }
  EXPECT_GT(integral.cwiseAbs().maxCoeff(), 1e-3);  // the field does change the density
}

TEST(VelocityField, RefusesBadShapes) {
  const VelocityField field = Field(2, 1);
  Eigen::MatrixXd v(2, 3);
  VelocityField::Workspace ws;
  EXPECT_THROW(field.EvaluateBatch(0.0, Normal(3, 3, 1), Normal(1, 3, 1), v, &ws), std::invalid_argument);
  EXPECT_THROW(field.EvaluateBatch(0.0, Normal(2, 3, 1), Normal(2, 3, 1), v, &ws), std::invalid_argument);
  std::mt19937_64 rng(0);
  EXPECT_THROW(VelocityField({0, 0, {4}}, rng), std::domain_error);
}

}  // namespace
}  // namespace hpn::models
