#include <gtest/gtest.h>

#include "hpn/studies/flow_toy_experiment.h"
#include "hpn/models/flows/flow_matching.h"
#include "hpn/models/flows/toy_distributions.h"

namespace hpn::studies {
namespace {

FlowToyOptions QuickToy(models::FlowMatchingMethod method) {
  FlowToyOptions options;
  options.training.method = method;
  options.training.iterations = 1500;
  options.eval_samples = 500;
  return options;
}

// docs/method.md §5 (a): OT-CFM's straighter paths need fewer evaluations, at a W2 at least
// as low as I-CFM's.
TEST(FlowToy, OtcfmReachesIcfmsW2WithFewerEvaluations) {
  const FlowToyResult icfm = RunFlowToy(QuickToy(models::FlowMatchingMethod::kIcfm));
  const FlowToyResult otcfm = RunFlowToy(QuickToy(models::FlowMatchingMethod::kOtcfm));
  ASSERT_TRUE(icfm.sampling.success && otcfm.sampling.success);
  EXPECT_LT(otcfm.sampling.rhs_evaluations, icfm.sampling.rhs_evaluations);
  EXPECT_LE(otcfm.w2, icfm.w2);
  // Both learned something: the source itself is far from the moons.
  std::mt19937_64 rng(0);
  const double untrained = models::Wasserstein2(models::SampleToy(models::ToyDistribution::kEightGaussians, 500, rng),
                                                otcfm.target_samples);
  EXPECT_LT(otcfm.w2, 0.5 * untrained);
  EXPECT_LT(icfm.training.loss_curve.back(), icfm.training.loss_curve.front());
  ASSERT_EQ(otcfm.trajectory.size(), 3u);
  EXPECT_GT(otcfm.training.plan_seconds, 0.0);
}

TEST(FlowToy, SameSeedSameFlowAndReportKeys) {
  FlowToyOptions options = QuickToy(models::FlowMatchingMethod::kOtcfm);
  options.training.iterations = 200;
  const FlowToyResult a = RunFlowToy(options), b = RunFlowToy(options);
  EXPECT_EQ(a.flow.field.network().parameters(), b.flow.field.network().parameters());
  EXPECT_EQ(a.w2, b.w2);
  const nlohmann::json report = a.ToJson();
  for (const char* key : {"w2", "nfe", "iterations_per_second", "plan_ms", "final_loss"}) {
    EXPECT_TRUE(report.contains(key)) << key;
  }
  options.training.seed = 1;
  EXPECT_NE(RunFlowToy(options).flow.field.network().parameters(), a.flow.field.network().parameters());
}

// Sinkhorn-paired training lowers its loss, and the checkpoints fall at their iterations.
TEST(FlowMatching, SinkhornPairingTrainsAndCheckpointsFallOnTime) {
  std::mt19937_64 rng(2);
  models::VelocityField field({2, 0, {16, 16}, models::Activation::kSelu}, rng);
  models::ToyFlowData data(models::ToyDistribution::kStandardNormal, models::ToyDistribution::kEightGaussians);
  models::FlowMatchingOptions options;
  options.pairing = models::OtPairing::kSinkhorn;
  options.iterations = 60;
  options.batch_size = 64;
  options.progress_every = 20;
  options.checkpoint_every = 25;
  std::vector<int> checkpoints;
  options.checkpoint = [&](int iteration) { checkpoints.push_back(iteration); };
  const models::FlowMatchingSummary summary = models::TrainFlowMatching(&field, data, options);
  EXPECT_EQ(checkpoints, (std::vector<int>{25, 50}));
  ASSERT_EQ(summary.loss_curve.size(), 3u);
  EXPECT_LT(summary.loss_curve.back(), summary.loss_curve.front());
}

TEST(FlowMatching, RefusesBadOptionsAndMismatchedData) {
  std::mt19937_64 rng(2);
  models::VelocityField field({3, 0, {8}}, rng);
  models::ToyFlowData data(models::ToyDistribution::kStandardNormal, models::ToyDistribution::kMoons);
  models::FlowMatchingOptions options;
  options.iterations = 2;
  EXPECT_THROW(models::TrainFlowMatching(&field, data, options), std::invalid_argument);  // 2-D data, 3-D field
  options.sigma = -1.0;
  EXPECT_THROW(options.Validate(), std::domain_error);
  EXPECT_THROW(models::ParseFlowMatchingMethod("rfm"), std::invalid_argument);
  FlowToyOptions toy;
  toy.source = models::ToyDistribution::kMoons;
  EXPECT_THROW(RunFlowToy(toy), std::invalid_argument);
}

}  // namespace
}  // namespace hpn::studies
