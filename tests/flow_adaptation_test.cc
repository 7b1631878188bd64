#include <gtest/gtest.h>

#include "hpn/studies/flow_adaptation.h"
#include "hpn/split.h"
#include "test_util.h"

namespace hpn::studies {
namespace {

// docs/method.md §5 (c) on the small world: operator 2 is held out of the physics flow.
class FlowAdaptationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new Dataset(testing::SmallArm7Dataset(7));
    models::PhysicsFlowOptions options;
    options.hidden = {64, 64};
    options.training.iterations = 2000;
    const TransitionTable others =
        Filter(*data_, [](const Episode& e) { return e.operator_id != 2; }).Flatten();
    flow_ = new models::FlowModel(models::FitPhysicsFlow(others, options));
  }
  static void TearDownTestSuite() {
    delete flow_;
    delete data_;
  }
  static FlowAdaptationOptions Quick(models::AdaptationRegime regime) {
    FlowAdaptationOptions o;
    o.regime = regime;
    o.interface_iterations = 600;
    o.scratch.training.iterations = 1000;
    o.max_heldout = 40;
    return o;
  }
  static Dataset* data_;
  static models::FlowModel* flow_;
};
Dataset* FlowAdaptationTest::data_ = nullptr;
models::FlowModel* FlowAdaptationTest::flow_ = nullptr;

// With N = 5 shots, a thin g in front of the frozen physics flow predicts the next state
// better than a flow trained from scratch on the same shots; neither beats the physics
// flow given the true actions.
TEST_F(FlowAdaptationTest, FreezeBeatsScratchAtFiveShots) {
  const models::AdaptationSets sets = models::MakeAdaptationSets(*data_, 2, 5, 0);
  const FlowAdaptationResult freeze = AdaptFlow(*flow_, sets.shots, sets.heldout, Quick(models::AdaptationRegime::kFreeze));
  const FlowAdaptationResult scratch =
      AdaptFlow(*flow_, sets.shots, sets.heldout, Quick(models::AdaptationRegime::kScratch));
  const FlowAdaptationResult truth = ScoreWithTrueActions(*flow_, sets.heldout, Quick(models::AdaptationRegime::kFreeze));
  EXPECT_LT(freeze.next_state_mse, scratch.next_state_mse);
  EXPECT_LT(truth.next_state_mse, freeze.next_state_mse);
  EXPECT_GT(truth.heldout_log_density, freeze.heldout_log_density);
  EXPECT_TRUE(std::isfinite(scratch.heldout_log_density));
}

TEST_F(FlowAdaptationTest, RefusesFinetuneAndEmptySets) {
  const models::AdaptationSets sets = models::MakeAdaptationSets(*data_, 2, 5, 0);
  EXPECT_THROW(AdaptFlow(*flow_, sets.shots, sets.heldout, Quick(models::AdaptationRegime::kFinetune)),
               std::invalid_argument);
  EXPECT_THROW(AdaptFlow(*flow_, TransitionTable{}, sets.heldout, Quick(models::AdaptationRegime::kFreeze)),
               std::invalid_argument);
}

}  // namespace
}  // namespace hpn::studies
