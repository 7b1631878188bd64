#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "hpn/inference/posterior.h"

namespace hpn::inference {
namespace {

TEST(Posterior, MatchesBruteForceNormalisation) {
  Eigen::VectorXd log_joint(4);
  log_joint << -1.0, 0.5, -3.0, 0.0;
  const Posterior p = Posterior::FromLogJoint(log_joint);
  const double z = std::exp(-1.0) + std::exp(0.5) + std::exp(-3.0) + std::exp(0.0);
  for (int m = 0; m < 4; ++m) EXPECT_NEAR(p.Mass(m), std::exp(log_joint[m]) / z, 1e-15);
  EXPECT_NEAR(p.log_normalizer(), std::log(z), 1e-15);
  EXPECT_EQ(p.Argmax(), 1);
}

TEST(Posterior, StableForHugeGaps) {
  Eigen::VectorXd log_joint(3);
  log_joint << -1e4, 0.0, -2e4;
  const Posterior p = Posterior::FromLogJoint(log_joint);
  EXPECT_EQ(p.Mass(1), 1.0);
  EXPECT_DOUBLE_EQ(p.log_probabilities()[0], -1e4);
  EXPECT_TRUE(std::isfinite(p.log_probabilities()[2]));

  log_joint << 1e4, 1e4 - std::log(3.0), -5e3;  // far above exp's range
  const Posterior q = Posterior::FromLogJoint(log_joint);
  EXPECT_NEAR(q.Mass(0), 0.75, 1e-12);
  EXPECT_NEAR(q.Mass(1), 0.25, 1e-12);
}

TEST(Posterior, NegativeInfinityMeansZeroMass) {
  Eigen::VectorXd log_joint(2);
  log_joint << -std::numeric_limits<double>::infinity(), 2.0;
  const Posterior p = Posterior::FromLogJoint(log_joint);
  EXPECT_EQ(p.Mass(0), 0.0);
  EXPECT_EQ(p.Mass(1), 1.0);
}

TEST(Posterior, RefusesBadInput) {
  EXPECT_THROW(Posterior::FromLogJoint(Eigen::VectorXd()), std::invalid_argument);
  Eigen::VectorXd bad(2);
  bad << 0.0, std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Posterior::FromLogJoint(bad), std::domain_error);
  bad << 0.0, std::numeric_limits<double>::infinity();
  EXPECT_THROW(Posterior::FromLogJoint(bad), std::domain_error);
  bad.setConstant(-std::numeric_limits<double>::infinity());
  EXPECT_THROW(Posterior::FromLogJoint(bad), std::domain_error);
  EXPECT_EQ(LogSumExp(bad), -std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace hpn::inference
