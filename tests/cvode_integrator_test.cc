#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "hpn/ode/cvode_integrator.h"

namespace hpn::ode {
namespace {

// The affine flow from N(0, I) to N(mu, s^2 I): x_t = (1 - t + t s) x0 + t mu, so
// v(x, t) = (s - 1)(x - t mu) / (1 - t + t s) + mu and tr dv/dx = d (s - 1) / (1 - t + t s).
struct AffineFlow {
  Eigen::Vector2d mu{1.5, -0.5};
  double s = 0.4;
  void operator()(double t, const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> v) const {
    v = ((s - 1.0) * (x.colwise() - t * mu) / (1.0 - t + t * s)).colwise() + mu;
  }
  double Trace(double t) const { return 2.0 * (s - 1.0) / (1.0 - t + t * s); }
  double LogTarget(const Eigen::Vector2d& x) const {
    return -((x - mu) / s).squaredNorm() / 2 - std::log(2 * std::numbers::pi * s * s);
  }
};

double LogStandardNormal(const Eigen::VectorXd& x) {
  return -x.squaredNorm() / 2 - 0.5 * x.size() * std::log(2 * std::numbers::pi);
}

Eigen::MatrixXd Particles() {
  Eigen::MatrixXd x0(2, 5);
  x0 << 0.1, -1.2, 0.7, 2.0, -0.3, 0.5, 0.0, -0.9, 1.1, 0.25;
  return x0;
}

class CvodeMethods : public ::testing::TestWithParam<OdeMethod> {};

TEST_P(CvodeMethods, SamplingMatchesTheClosedForm) {
  const AffineFlow flow;
  Eigen::MatrixXd x = Particles();
  const CvodeIntegrator ode({GetParam(), 1e-10, 1e-12});
  const OdeSummary summary = ode.Integrate(flow, &x, 0.0, 1.0);
  ASSERT_TRUE(summary.success) << summary.message;
  EXPECT_GT(summary.rhs_evaluations, 0);
  const Eigen::MatrixXd expected = (flow.s * Particles()).colwise() + flow.mu;
  EXPECT_LT((x - expected).cwiseAbs().maxCoeff(), 1e-7);
}

TEST_P(CvodeMethods, LogDensityMatchesTheClosedForm) {
  const AffineFlow flow;
  const Eigen::MatrixXd x1 = (flow.s * Particles()).colwise() + flow.mu;
  const CvodeIntegrator ode({GetParam(), 1e-10, 1e-12});
  Eigen::VectorXd log_p1;
  Eigen::MatrixXd x0;
  const OdeSummary summary = ode.LogDensity(
      [&flow](double t, const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> v,
              Eigen::Ref<Eigen::VectorXd> trace) {
        flow(t, x, v);
        trace.setConstant(flow.Trace(t));
      },
      x1, LogStandardNormal, &log_p1, &x0);
  ASSERT_TRUE(summary.success) << summary.message;
  for (int i = 0; i < 5; ++i) {
    const double expected = flow.LogTarget(x1.col(i));
    EXPECT_NEAR(log_p1[i], expected, 1e-6 * std::abs(expected)) << i;
  }
  EXPECT_LT((x0 - Particles()).cwiseAbs().maxCoeff(), 1e-7);  // the round trip
}

TEST_P(CvodeMethods, OutputTimesGiveTheTrajectory) {
  const AffineFlow flow;
  Eigen::MatrixXd x = Particles();
  std::vector<Eigen::MatrixXd> snapshots;
  const CvodeIntegrator ode({GetParam(), 1e-10, 1e-12});
  ASSERT_TRUE(ode.Integrate(flow, &x, 0.0, 1.0, {0.25, 0.5}, &snapshots).success);
  ASSERT_EQ(snapshots.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const double t = k == 0 ? 0.25 : 0.5;
    const Eigen::MatrixXd expected = ((1 - t + t * flow.s) * Particles()).colwise() + t * flow.mu;
    EXPECT_LT((snapshots[k] - expected).cwiseAbs().maxCoeff(), 1e-7) << "t = " << t;
  }
  EXPECT_THROW(ode.Integrate(flow, &x, 0.0, 1.0, {0.5, 0.25}, &snapshots), std::invalid_argument);
  EXPECT_THROW(ode.Integrate(flow, &x, 0.0, 1.0, {1.0}, &snapshots), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(AdamsAndBdf, CvodeMethods, ::testing::Values(OdeMethod::kAdams, OdeMethod::kBdf));

TEST(CvodeIntegrator, TooMuchWorkIsAResultNotAnError) {
  const AffineFlow flow;
  Eigen::MatrixXd x = Particles();
  OdeOptions options;
  options.max_steps = 2;
  options.rtol = 1e-12;
  const OdeSummary summary = CvodeIntegrator(options).Integrate(flow, &x, 0.0, 1.0);
  EXPECT_FALSE(summary.success);
  EXPECT_EQ(summary.message, "CV_TOO_MUCH_WORK");
}

TEST(CvodeIntegrator, ExceptionsFromTheFieldCrossNoCallback) {
  Eigen::MatrixXd x = Particles();
  const auto throwing = [](double, const Eigen::Ref<const Eigen::MatrixXd>&, Eigen::Ref<Eigen::MatrixXd>) {
    throw std::domain_error("the field is undefined here");
  };
  EXPECT_THROW(CvodeIntegrator().Integrate(throwing, &x, 0.0, 1.0), std::domain_error);
}

TEST(CvodeIntegrator, RefusesBadInput) {
  OdeOptions options;
  options.rtol = 0.0;
  EXPECT_THROW(CvodeIntegrator{options}, std::domain_error);
  Eigen::MatrixXd x = Particles();
  x(0, 0) = std::nan("");
  EXPECT_THROW(CvodeIntegrator().Integrate(AffineFlow{}, &x, 0.0, 1.0), std::domain_error);
}

}  // namespace
}  // namespace hpn::ode
