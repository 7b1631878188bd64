#include <cmath>
#include <limits>
#include <filesystem>
#include <numbers>
#include <set>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "hpn/dataset_io.h"
#include "hpn/models/stack/stack_world.h"
#include "test_util.h"

namespace hpn::models {
namespace {

using P = StackPhysics;

StackOptions SmallStackOptions() {
  StackOptions o = StackOptions::Small();
  o.num_operators = 2;
  o.episodes_per_operator_task = 1;
  return o;
}

// A resting scene: the arm at home, gripper open, A and B where asked.
Eigen::VectorXd Scene(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tilt_a = 0.0) {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(P::kStateDim);
  for (int i = 0; i < P::kJoints; ++i) z[i] = kStackHomePosture[i];
  z[P::kOpening] = P::kMaxOpening;
  const Eigen::Quaterniond qa(Eigen::AngleAxisd(tilt_a, Eigen::Vector3d::UnitX()));
  z.segment<3>(P::kCubeA) = a;
  z.segment<4>(P::kCubeA + 3) << qa.w(), qa.x(), qa.y(), qa.z();
  z.segment<3>(P::kCubeB) = b;
  z[P::kCubeB + 3] = 1.0;
  return z;
}

Eigen::VectorXd Still() {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(P::kActionDim);
  a[P::kJoints] = 1.0;
  return a;
}

TEST(StackPhysics, ReleasedCubeFallsAndRests) {
  StackPhysics f(StackPhysics::Parameters{.torque_noise = 0.0});
  f.SetState(Scene({0.5, 0.1, 0.15}, {0.5, -0.1, 0.02}));
  Eigen::VectorXd z;
  for (int t = 0; t < 20; ++t) f.Step(Still(), nullptr);  // 1 s
  z = f.State();
  EXPECT_NEAR(z[P::kCubeA + 2], P::kCubeHalfSize, 1e-3);  // on the table
  f.Step(Still(), nullptr);
  EXPECT_LT((f.State().segment<3>(P::kCubeA) - z.segment<3>(P::kCubeA)).norm(), 1e-4);  // at rest
  EXPECT_NEAR(f.State()[P::kCubeB + 2], P::kCubeHalfSize, 1e-3);  // B undisturbed
}

TEST(StackPhysics, StillActionHoldsTheArm) {
  StackPhysics f(StackPhysics::Parameters{.torque_noise = 0.0});
  const Eigen::VectorXd z0 = Scene({0.5, 0.1, 0.02}, {0.5, -0.1, 0.02});
  f.SetState(z0);
  for (int t = 0; t < 40; ++t) f.Step(Still(), nullptr);
  EXPECT_LT((f.State().head<P::kJoints>() - z0.head<P::kJoints>()).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(StackPhysics, GripperHoldsALiftedCube) {
  // A scripted operator grasps and lifts; then the arm stops with the gripper closed.
  const StackWorld world = MakeStackWorld(SmallStackOptions(), 0);
  StackPhysics sim(world.options.physics);
  std::mt19937_64 rng(1);
  Eigen::VectorXd z = StartEpisode(world, 0, sim, rng);
  StackOperator op(world.habits[0]);
  int t = 0;
  for (; t < 200 && op.phase() != StackPhase::kCarry; ++t) {
    sim.Step(op.Act(sim, z, 0.05 * t, rng), &rng);
    z = sim.State();
  }
  ASSERT_EQ(op.phase(), StackPhase::kCarry);
  const double lifted = z[P::kCubeA + 2];
  EXPECT_GT(lifted, 0.08);
  Eigen::VectorXd closed = Eigen::VectorXd::Zero(P::kActionDim);  // joints still, gripper closed
  for (int s = 0; s < 40; ++s) sim.Step(closed, &rng);
  EXPECT_NEAR(sim.State()[P::kCubeA + 2], lifted, 0.01);  // 2 s later, still in the hand
  EXPECT_LT((sim.State().segment<3>(P::kCubeA) - sim.GripPosition()).norm(), 0.02);
}

TEST(StackPhysics, SetStateReadsBack) {
  StackPhysics f;
  const Eigen::VectorXd z = Scene({0.45, 0.05, 0.02}, {0.55, -0.1, 0.02}, 0.3);
  f.SetState(z);
  EXPECT_LT((f.State() - z).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_THROW(f.SetState(Eigen::VectorXd::Zero(7)), std::invalid_argument);
  EXPECT_THROW(f.Step(Eigen::VectorXd::Zero(7), nullptr), std::invalid_argument);
}

// NaN and Inf are refused at the boundary; a step the simulation cannot take (MuJoCo would
// reset it silently) throws instead of recording a jump back to the start.
TEST(StackPhysics, RefusesNonFiniteInputAndDivergence) {
  StackPhysics f(StackPhysics::Parameters{.torque_noise = 0.0});
  Eigen::VectorXd z = Scene({0.5, 0.1, 0.02}, {0.5, -0.1, 0.02});
  Eigen::VectorXd bad = z;
  bad[3] = std::nan("");
  EXPECT_THROW(f.SetState(bad), std::domain_error);
  f.SetState(z);
  Eigen::VectorXd a = Still();
  a[0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(f.Step(a, nullptr), std::domain_error);
  z[P::kJointVelocity] = 1e30;  // a joint spinning beyond anything the solver can integrate
  f.SetState(z);
  EXPECT_THROW(f.Step(Still(), nullptr), std::domain_error);
  EXPECT_THROW(StackPhysics(StackPhysics::Parameters{.torque_noise = 50.0}), std::domain_error);
}

TEST(StackPhysics, BadMjcfGivesOneLineError) {
  auto message = [](const std::string& mjcf) {
    try {
      StackPhysics f(StackPhysics::Parameters{}, mjcf);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string corrupted = message("<mujoco><worldbody><body></mujoco>");
  EXPECT_NE(corrupted.find("does not compile"), std::string::npos) << corrupted;
  EXPECT_EQ(corrupted.find('\n'), std::string::npos) << corrupted;
  std::string no_site(EmbeddedStackMjcf());
  no_site.replace(no_site.find("name=\"grip\""), 11, "name=\"pinch\"");
  EXPECT_NE(message(no_site).find("site named 'grip'"), std::string::npos) << message(no_site);
  std::string big_cube(EmbeddedStackMjcf());
  const size_t at = big_cube.find("size=\"0.02 0.02 0.02\"");
  big_cube.replace(at, 21, "size=\"0.03 0.03 0.03\"");
  EXPECT_NE(message(big_cube).find("half size 0.02"), std::string::npos) << message(big_cube);
}

TEST(StackSuccess, ConstructedStates) {
  const StackSuccessTest test;
  const Eigen::Vector3d b(0.5, -0.1, 0.02);
  EXPECT_TRUE(test.IsStacked(Scene(b + Eigen::Vector3d(0.005, 0, 0.04), b)));                     // stacked
  EXPECT_FALSE(test.IsStacked(Scene(b + Eigen::Vector3d(0, 0, 0.04), b, std::numbers::pi / 4)));  // toppled
  EXPECT_FALSE(test.IsStacked(Scene(b + Eigen::Vector3d(0, 0, 0.07), b)));                        // hovering
  EXPECT_FALSE(test.IsStacked(Scene(b + Eigen::Vector3d(0.03, 0, 0.04), b)));                     // off the edge
  EXPECT_FALSE(test.IsStacked(Scene({0.4, 0.1, 0.02}, b)));                                       // side by side
  Eigen::VectorXd held = Scene(b + Eigen::Vector3d(0, 0, 0.04), b);
  held[P::kOpening] = 0.04;                                                                       // still gripped
  EXPECT_FALSE(test.IsStacked(held));
  // A quarter turn is still upright: a cube rests on any face.
  EXPECT_TRUE(test.IsStacked(Scene(b + Eigen::Vector3d(0, 0, 0.04), b, std::numbers::pi / 2)));

  const Eigen::VectorXd stacked = Scene(b + Eigen::Vector3d(0, 0, 0.04), b);
  Eigen::MatrixXd window = stacked.replicate(1, test.hold_steps);
  EXPECT_TRUE(test.Succeeded(window));
  window(P::kCubeA, test.hold_steps - 1) += 0.006;  // A still sliding
  EXPECT_FALSE(test.Succeeded(window));
  EXPECT_FALSE(test.Succeeded(stacked.replicate(1, test.hold_steps - 1)));  // too short to tell
}

TEST(StackWorld, SameSeedSameBytesWhateverTheThreads) {
  const Dataset a = GenerateStack(SmallStackOptions(), 5);
  Dataset b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    b = GenerateStack(SmallStackOptions(), 5);
  }
  EXPECT_TRUE(testing::BitIdentical(a, b));
  const Dataset c = GenerateStack(SmallStackOptions(), 6);
  EXPECT_NE(a.episodes[0].actions, c.episodes[0].actions);
}

TEST(StackWorld, LayoutNamesAndSuccess) {
  const StackOptions o = SmallStackOptions();
  const Dataset d = GenerateStack(o, 0);
  EXPECT_EQ(d.metadata.world, "stack");
  EXPECT_EQ(d.metadata.state.size(), P::kStateDim);
  EXPECT_EQ(d.metadata.action.size(), P::kActionDim);
  EXPECT_EQ(d.metadata.state.names[P::kOpening], "gripper_opening");
  EXPECT_EQ(d.metadata.state.units[P::kCubeA], "m");
  EXPECT_EQ(static_cast<int>(d.episodes.size()), o.num_episodes());
  EXPECT_NO_THROW(ValidateDataset(d, "<memory>"));
  for (const Episode& e : d.episodes) {
    ASSERT_TRUE(e.success.has_value());
    for (int64_t t = 1; t < e.num_transitions(); ++t) ASSERT_EQ(e.states.col(t), e.next_states.col(t - 1));
    EXPECT_GE(*std::min_element(e.phases.begin(), e.phases.end()), 0);
    EXPECT_LT(*std::max_element(e.phases.begin(), e.phases.end()), kNumStackPhases);
  }
  // The world config carries what remakes the world, the MJCF included.
  const nlohmann::json config = nlohmann::json::parse(d.metadata.world_config_json);
  EXPECT_EQ(config["mjcf"].get<std::string>(), std::string(EmbeddedStackMjcf()));
  const StackWorld again = StackWorldFromJson(config);
  EXPECT_TRUE(testing::BitIdentical(GenerateStack(again), d));
}

TEST(StackWorld, ConfigWithAMissingFieldIsRefused) {
  nlohmann::json config = StackWorldToJson(MakeStackWorld(SmallStackOptions(), 0));
  config.erase("success");
  try {
    StackWorldFromJson(config);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("success"), std::string::npos) << e.what();
  }
  config = StackWorldToJson(MakeStackWorld(SmallStackOptions(), 0));
  config["mjcf"] = "<mujoco>";
  EXPECT_THROW(GenerateStack(StackWorldFromJson(config)), std::invalid_argument);
}

// The SCM exclusion h -/-> z': replaying a recorded (z, a) through the physics leaves a
// residual that does not depend on whose episode it came from (the physics is never told).
TEST(StackWorld, ResidualOfThePhysicsDoesNotDependOnTheOperator) {
  StackOptions o = SmallStackOptions();
  o.episodes_per_operator_task = 2;
  const Dataset d = GenerateStack(o, 2);
  StackPhysics f(o.physics);
  std::vector<double> total(o.num_operators, 0.0), count(o.num_operators, 0.0);
  std::mt19937_64 rng(9);
  for (const Episode& e : d.episodes) {
    for (int64_t t = 0; t < e.num_transitions(); t += 10) {
      f.SetState(e.states.col(t));
      f.Step(e.actions.col(t), &rng);
      total[e.operator_id] += (f.State() - e.next_states.col(t)).head<P::kJoints>().squaredNorm();
      count[e.operator_id] += 1;
    }
  }
  const double r0 = total[0] / count[0], r1 = total[1] / count[1];
  EXPECT_GT(r0, 0.0);
  EXPECT_LT(std::max(r0, r1) / std::min(r0, r1), 4.0) << r0 << " " << r1;
}

TEST(StackWorld, ScriptedOperatorsBeatARandomController) {
  const StackWorld world = MakeStackWorld(SmallStackOptions(), 1);
  int scripted = 0, random = 0;
  const int episodes = 4;
  for (int i = 0; i < episodes; ++i) {
    const int64_t id = 1000 + i;
    scripted += *ClosedLoopEpisode(world, id, i % 2, ScriptedStackController(world, i % 2, 7 + i)).success;
    random += *ClosedLoopEpisode(world, id, i % 2, RandomStackController(world, 7 + i)).success;
  }
  EXPECT_GE(scripted, 3);
  EXPECT_LT(random, scripted);
}

TEST(StackWorld, DatasetRoundTripsWithSuccess) {
  const Dataset d = GenerateStack(SmallStackOptions(), 0);
  const testing::TempDir dir;
  for (const char* name : {"stack.h5", "stack.csv"}) {
    const std::string path = (dir.path() / name).string();
    WriteDataset(d, path);
    EXPECT_TRUE(testing::BitIdentical(ReadDataset(path), d)) << name;
  }
}

TEST(DatasetFormat, VersionOneFilesStillRead) {
  for (const char* name : {"arm7_format_v1.h5", "arm7_format_v1.csv"}) {
    const Dataset d = ReadDataset(std::string(HPN_SOURCE_DIR) + "/tests/data/" + name);
    EXPECT_EQ(d.metadata.format_version, 1) << name;
    EXPECT_EQ(d.episodes.size(), 2u) << name;
    EXPECT_FALSE(d.episodes[0].success.has_value()) << name;
  }
}

}  // namespace
}  // namespace hpn::models
