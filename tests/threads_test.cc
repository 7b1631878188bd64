// The thread cap (hpn/threads.h) and the promise it rests on: the thread count never
// changes a trained model.
#include <cstdlib>

#include <gtest/gtest.h>

#include "hpn/argument_error.h"
#include "hpn/models/arm7/arm7_world.h"
#include "hpn/models/flows/flow_matching.h"
#include "hpn/models/flows/flow_model.h"
#include "hpn/models/model_io.h"
#include "hpn/models/model_training.h"
#include "hpn/models/flows/toy_distributions.h"
#include "hpn/threads.h"
#include "test_util.h"

namespace hpn {
namespace {

TEST(Threads, ALimitCapsThePoolWhileItLives) {
  const int before = CurrentThreadCount();
  {
    const ThreadLimit one(1);
    EXPECT_EQ(CurrentThreadCount(), 1);
    EXPECT_EQ(one.threads(), 1);
  }
  EXPECT_EQ(CurrentThreadCount(), before);
  EXPECT_THROW(ThreadLimit(0), std::domain_error);
}

TEST(Threads, DefaultCountReadsHpnNumThreads) {
  ::setenv("HPN_NUM_THREADS", "3", 1);
  EXPECT_EQ(DefaultThreadCount(), 3);
  ::setenv("HPN_NUM_THREADS", "two", 1);
  try {
    DefaultThreadCount();
    ADD_FAILURE() << "HPN_NUM_THREADS=two was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.argument(), "HPN_NUM_THREADS");
  }
  ::unsetenv("HPN_NUM_THREADS");
  EXPECT_EQ(DefaultThreadCount(), HardwareThreads());
}

models::Arm7Options SmallWorld() {
  models::Arm7Options o;
  o.num_operators = 3;
  o.episodes_per_operator_task = 4;
  return o;
}

// The model file of one training run under a cap of `threads`.
template <typename Train>
std::string ModelBytesOn(int threads, const Train& train) {
  const ThreadLimit limit(threads);
  testing::TempDir dir;
  const std::filesystem::path path = dir / "model.json";
  train(path);
  return testing::ReadBytes(path);
}

TEST(Threads, OneAndTwoThreadsTrainTheSameBytes) {
  const Dataset data = models::GenerateArm7(SmallWorld(), 4);
  for (hpn::Precision precision : {hpn::Precision::kFloat32, hpn::Precision::kFloat64}) {
    SCOPED_TRACE(hpn::ToString(precision));
    models::DynamicsTraining f;
    f.train.epochs = 3;
    f.train.precision = precision;
    f.train.block_columns = 64;  // several blocks per minibatch of 256
    f.hinge_beta = 0.1;
    const auto train_f = [&](const std::filesystem::path& path) {
      models::SaveDynamicsModel(models::FitDynamicsModel(data, {models::DynamicsKind::kResidual, {32, 32}}, f).model,
                                f.ToJson(), path);
    };
    EXPECT_EQ(ModelBytesOn(1, train_f), ModelBytesOn(2, train_f));

    // The per-operator habit set trains its networks concurrently, one per thread.
    models::HabitTraining g;
    g.train.epochs = 3;
    g.train.precision = precision;
    models::HabitSpec spec;
    spec.hidden = {16, 16};
    const auto train_g = [&](const std::filesystem::path& path) {
      models::SaveHabitModel(models::FitHabitModel(data, spec, g).model, g.ToJson(), path);
    };
    EXPECT_EQ(ModelBytesOn(1, train_g), ModelBytesOn(2, train_g));
  }
  // Mixture and flow habit sets: concurrent networks, and a flow's planning ahead inside them.
  for (models::HabitDensity density : {models::HabitDensity::kMixture, models::HabitDensity::kFlow}) {
    SCOPED_TRACE(models::ToString(density));
    models::HabitTraining g;
    g.train.epochs = 2;
    g.flow.iterations = 20;
    models::HabitSpec spec;
    spec.hidden = {16};
    spec.density = density;
    const auto train_g = [&](const std::filesystem::path& path) {
      models::SaveHabitModel(models::FitHabitModel(data, spec, g).model, g.ToJson(), path);
    };
    EXPECT_EQ(ModelBytesOn(1, train_g), ModelBytesOn(2, train_g));
  }
}

// OT-CFM plans the next minibatch on the other thread while this one trains: the field
// is the same when there is no other thread.
TEST(Threads, PlanningAheadChangesNoFlow) {
  Eigen::VectorXd parameters[2];
  for (int threads : {1, 2}) {
    const ThreadLimit limit(threads);
    std::mt19937_64 rng(3);
    models::FlowModel flow = models::MakeFlowModel({2, 0, {16, 16}, models::Activation::kSelu},
                                                   models::ToyDistribution::kEightGaussians, rng);
    models::ToyFlowData data(models::ToyDistribution::kEightGaussians, models::ToyDistribution::kMoons);
    models::FlowMatchingOptions options;
    options.method = models::FlowMatchingMethod::kOtcfm;
    options.iterations = 40;
    options.batch_size = 64;
    options.seed = 5;
    const models::FlowMatchingSummary summary = models::TrainFlowMatching(&flow.field, data, options);
    EXPECT_GT(summary.plan_seconds, 0.0);
    parameters[threads - 1] = flow.field.network().parameters();
  }
  EXPECT_EQ(parameters[0], parameters[1]);
}

}  // namespace
}  // namespace hpn
