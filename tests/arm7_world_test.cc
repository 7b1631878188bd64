#include <ceres/jet.h>

#include <cmath>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "hpn/models/arm7/arm7_world.h"
#include "hpn/models/habits/operator_style.h"
#include "test_util.h"

namespace hpn::models {
namespace {

TEST(Arm7World, SameSeedSameDataset) {
  EXPECT_TRUE(testing::BitIdentical(GenerateArm7(testing::SmallArm7Options(), 7),
                                    GenerateArm7(testing::SmallArm7Options(), 7)));
}

TEST(Arm7World, DifferentSeedsDifferentDatasets) {
  const Dataset a = GenerateArm7(testing::SmallArm7Options(), 7);
  const Dataset b = GenerateArm7(testing::SmallArm7Options(), 8);
  EXPECT_NE(a.episodes[0].actions, b.episodes[0].actions);
}

TEST(Arm7World, DefaultCorpusHasTensOfThousandsOfTransitions) {
  const Arm7Options o;
  EXPECT_EQ(o.num_operators, 8);
  EXPECT_GE(static_cast<int64_t>(o.num_episodes()) * o.steps_per_episode, 20000);
}

TEST(Arm7World, SizesFollowOptions) {
  const Arm7Options o = testing::SmallArm7Options();
  const Dataset d = GenerateArm7(o, 0);
  EXPECT_EQ(static_cast<int>(d.episodes.size()), o.num_episodes());
  EXPECT_EQ(d.num_transitions(), o.num_episodes() * o.steps_per_episode);
  std::set<std::pair<int, int>> pairs;
  for (const Episode& e : d.episodes) pairs.insert({e.operator_id, e.task_id});
  EXPECT_EQ(static_cast<int>(pairs.size()), o.num_operators * o.num_tasks);
  EXPECT_NO_THROW(ValidateDataset(d, "<memory>"));
}

TEST(Arm7World, StatesStayWithinJointLimitsAndChain) {
  const Dataset d = GenerateArm7(Arm7Options{}, 1);
  const Arm7Dynamics::Parameters p;
  for (const Episode& e : d.episodes) {
    for (int64_t t = 0; t < e.num_transitions(); ++t) {
      for (int j = 0; j < 7; ++j) {
        ASSERT_GE(e.next_states(j, t), p.lower[j]);
        ASSERT_LE(e.next_states(j, t), p.upper[j]);
      }
      if (t > 0) {
        ASSERT_EQ(e.states.col(t), e.next_states.col(t - 1));
      }
    }
  }
}

// The SCM exclusion h -/-> z': z' - f(z, a) is process noise alone, with the same
// distribution for every operator. Any operator-dependent term in the physics would
// show up as a per-operator mean or scale.
TEST(Arm7World, OperatorReachesNextStateOnlyThroughAction) {
  const Arm7Options o;
  const Dataset d = GenerateArm7(o, 2);
  const Arm7Dynamics f(o.physics);
  const double sigma = o.physics.process_noise;
  std::vector<Eigen::VectorXd> sum(o.num_operators, Eigen::VectorXd::Zero(7));
  std::vector<double> sum_sq(o.num_operators, 0.0);
  std::vector<int64_t> count(o.num_operators, 0);
  for (const Episode& e : d.episodes) {
    for (int64_t t = 0; t < e.num_transitions(); ++t) {
      const Eigen::VectorXd mean = f.Mean(e.states.col(t), e.actions.col(t));
      bool near_limit = false;
      for (int j = 0; j < 7; ++j) {
        near_limit |= mean[j] < o.physics.lower[j] + 6 * sigma ||
                      mean[j] > o.physics.upper[j] - 6 * sigma;
      }
      if (near_limit) continue;  // clipping changes the noise there
      const Eigen::VectorXd residual = e.next_states.col(t) - mean;
      sum[e.operator_id] += residual;
      sum_sq[e.operator_id] += residual.squaredNorm();
      count[e.operator_id] += 1;
    }
  }
  for (int k = 0; k < o.num_operators; ++k) {
    ASSERT_GT(count[k], 1000);
    const double n = static_cast<double>(count[k]);
    const double std_dev = std::sqrt(sum_sq[k] / (7 * n));
    EXPECT_NEAR(std_dev / sigma, 1.0, 0.03) << "operator " << k;
    // Each joint's mean residual is within 4.5 standard errors of zero.
    EXPECT_LT((sum[k] / n).cwiseAbs().maxCoeff(), 4.5 * sigma / std::sqrt(n))
        << "operator " << k;
  }
}

TEST(Arm7World, SameStateAndActionGiveSameNextStateForAnyOperator) {
  // Take operator 0's state and operator 1's action: the law does not ask whose they are.
  const Dataset d = GenerateArm7(testing::SmallArm7Options(), 4);
  const Arm7Dynamics f;
  const Episode& a = d.episodes[0];
  const Episode& b = d.episodes[2];
  ASSERT_NE(a.operator_id, b.operator_id);
  std::mt19937_64 r1(5), r2(5);
  const Eigen::VectorXd z = a.states.col(3), u = b.actions.col(3);
  EXPECT_EQ(f.Step(z, u, r1), f.Step(z, u, r2));
  EXPECT_LT((f.Step(z, u, r1) - f.Mean(z, u)).cwiseAbs().maxCoeff(),
            6 * Arm7Dynamics::Parameters{}.process_noise);
}

TEST(Arm7World, OperatorsActDifferently) {
  const Arm7Options o;
  const Arm7World world = MakeArm7World(o, 0);
  std::set<double> gains, speeds;
  for (const OperatorHabit& h : world.habits) {
    gains.insert(h.gain);
    speeds.insert(h.speed_fraction);
  }
  EXPECT_EQ(static_cast<int>(gains.size()), o.num_operators);
  EXPECT_EQ(static_cast<int>(speeds.size()), o.num_operators);

  // Same task, same start: the operators' mean speed spreads by more than 20%.
  const Dataset d = GenerateArm7(world);
  std::vector<double> speed(o.num_operators, 0.0);
  for (const Episode& e : d.episodes) speed[e.operator_id] += e.actions.colwise().norm().sum();
  const auto [lo, hi] = std::minmax_element(speed.begin(), speed.end());
  EXPECT_GT(*hi / *lo, 1.2);
}

TEST(Arm7World, SubtleHabitsAreDrawnCloserTogetherWithMoreNoise) {
  Arm7Options distinct, subtle;
  subtle.habits = VarietyOf(HabitPreset::kSubtle);
  const Arm7World a = MakeArm7World(distinct, 0), b = MakeArm7World(subtle, 0);
  const auto range = [](const Arm7World& w, auto field) {
    double lo = 1e300, hi = -1e300;
    for (const OperatorHabit& h : w.habits) lo = std::min(lo, field(h)), hi = std::max(hi, field(h));
    return hi - lo;
  };
  const auto gain = [](const OperatorHabit& h) { return h.gain; };
  const auto noise = [](const OperatorHabit& h) { return h.style.action_noise; };
  // The K gains span at most spread x the whole range (1.5-5), about its middle.
  EXPECT_LE(range(b, gain), kSubtleHabitSpread * 3.5 + 1e-12);
  EXPECT_GT(range(a, gain), 0.5 * 3.5);
  for (const OperatorHabit& h : b.habits) {
    EXPECT_NEAR(h.gain, 3.25, 0.5 * kSubtleHabitSpread * 3.5 + 1e-12);
    EXPECT_GE(h.style.action_noise, kSubtleActionNoiseScale * (0.0175 - 0.5 * kSubtleHabitSpread * 0.025) - 1e-12);
  }
  EXPECT_LT(range(b, noise), range(a, noise) * kSubtleActionNoiseScale);
  EXPECT_EQ(subtle.HabitPresetName(), "subtle");
  EXPECT_EQ(distinct.HabitPresetName(), "distinct");
  subtle.habits.spread = 0.5;
  EXPECT_EQ(subtle.HabitPresetName(), "custom");
}

TEST(Arm7World, PresetsAreRecordedAndKnobsOverrideThem) {
  const Arm7Options droid = Arm7Options::Preset(Arm7Preset::kDroidLike);
  EXPECT_EQ(droid.PresetName(), "droid-like");
  EXPECT_EQ(droid.HabitPresetName(), "subtle");
  EXPECT_EQ(droid.physics.process_noise, kDroidLikeProcessNoise);
  const nlohmann::json config =
      nlohmann::json::parse(GenerateArm7(MakeArm7World(droid, 1)).metadata.world_config_json);
  EXPECT_EQ(config["habit_preset"], "subtle");
  EXPECT_EQ(config["preset"], "droid-like");
  EXPECT_EQ(config["state_noise"].get<double>(), kDroidLikeStateNoise);

  Arm7Options o = testing::SmallArm7Options();
  Arm7Difficulty d;
  d.preset = Arm7Preset::kDroidLike;
  d.process_noise = 0.02;
  d.ApplyTo(o);
  EXPECT_EQ(o.num_operators, testing::SmallArm7Options().num_operators);  // sizes kept
  EXPECT_EQ(o.physics.process_noise, 0.02);
  EXPECT_EQ(o.state_noise, kDroidLikeStateNoise);
  EXPECT_EQ(o.PresetName(), "custom");
  EXPECT_EQ(o.HabitPresetName(), "subtle");
  d.habit_spread = 1.5;
  EXPECT_THROW(d.ApplyTo(o), std::domain_error);
}

// The sensor sees the true states with noise; the operator and the physics do not.
TEST(Arm7World, StateNoiseIsOnTheRecordOnly) {
  Arm7Options clean = testing::SmallArm7Options(), noisy = clean;
  noisy.state_noise = 0.01;
  const Dataset a = GenerateArm7(clean, 3), b = GenerateArm7(noisy, 3);
  ASSERT_EQ(a.episodes.size(), b.episodes.size());
  double sum2 = 0.0;
  int64_t n = 0;
  for (size_t i = 0; i < a.episodes.size(); ++i) {
    const Episode &x = a.episodes[i], &y = b.episodes[i];
    EXPECT_EQ(x.actions, y.actions);
    const int64_t t = y.num_transitions();
    // One draw per true state: the recorded z' of step t is the recorded z of t + 1.
    EXPECT_EQ(y.next_states.leftCols(t - 1), y.states.rightCols(t - 1));
    sum2 += (y.states - x.states).squaredNorm();
    n += y.states.size();
  }
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(n)), 0.01, 0.001);
}

TEST(Arm7World, ActionsSaturateThroughTanh) {
  const Arm7Dynamics f;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(7);
  z[3] = -1.5;
  z[5] = 1.5;
  Eigen::VectorXd small = Eigen::VectorXd::Constant(7, 0.1), huge = Eigen::VectorXd::Constant(7, 50.0);
  const Eigen::VectorXd step_small = (f.Mean(z, small) - f.Mean(z, Eigen::VectorXd::Zero(7))) / 0.05;
  const Eigen::VectorXd step_huge = (f.Mean(z, huge) - f.Mean(z, Eigen::VectorXd::Zero(7))) / 0.05;
  EXPECT_NEAR(step_small[2], 0.1 * (1 + 0.1), 0.01);  // ~linear, coupled to neighbours
  for (int j = 0; j < 7; ++j) {
    EXPECT_LT(step_huge[j], 1.11 * Arm7Dynamics::Parameters{}.velocity_limit[j]);
  }
}

TEST(Arm7World, CommandLevelsLoseInformationAsDocumented) {
  Arm7Options o = testing::SmallArm7Options();
  const Dataset oracle = GenerateArm7(o, 6);
  o.command_level = CommandLevel::kMid;
  const Dataset mid = GenerateArm7(o, 6);
  o.command_level = CommandLevel::kCoarse;
  const Dataset coarse = GenerateArm7(o, 6);
  EXPECT_EQ(mid.metadata.command_level, "mid");
  for (size_t i = 0; i < oracle.episodes.size(); ++i) {
    const Episode& e = oracle.episodes[i];
    for (int64_t t = 1; t < e.num_transitions(); ++t) {
      if (e.phases[t] == e.phases[t - 1]) {
        ASSERT_EQ(e.commands.col(t), e.commands.col(t - 1));  // one waypoint per phase
      }
      ASSERT_EQ(coarse.episodes[i].commands.col(t), coarse.episodes[i].commands.col(0));
      ASSERT_LT((mid.episodes[i].commands.col(t) - e.commands.col(t)).cwiseAbs().maxCoeff(),
                o.mid_command_grid / 2 + 6 * o.mid_command_noise);
    }
  }
  // Coarse commands depend on the task only.
  for (const Episode& a : coarse.episodes) {
    for (const Episode& b : coarse.episodes) {
      if (a.task_id == b.task_id) {
        ASSERT_EQ(a.commands.col(0), b.commands.col(0));
      }
    }
  }
}

TEST(Arm7World, DynamicsDifferentiatesWithJets) {
  using Jet = ceres::Jet<double, 14>;
  const Arm7Dynamics f;
  Eigen::VectorXd z(7), a(7);
  z << 0.1, -0.3, 0.2, -1.2, 0.4, 1.1, -0.2;
  a << 0.5, -0.8, 1.9, 0.1, -2.5, 0.3, 0.05;
  Jet zj[7], aj[7], out[7];
  for (int i = 0; i < 7; ++i) {
    zj[i] = Jet(z[i], i);
    aj[i] = Jet(a[i], 7 + i);
  }
  f.Mean(zj, aj, out);
  const double h = 1e-6;
  for (int k = 0; k < 14; ++k) {
    Eigen::VectorXd zp = z, zm = z, ap = a, am = a;
    if (k < 7) { zp[k] += h; zm[k] -= h; } else { ap[k - 7] += h; am[k - 7] -= h; }
    const Eigen::VectorXd numeric = (f.Mean(zp, ap) - f.Mean(zm, am)) / (2 * h);
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(out[i].v[k], numeric[i], 1e-7) << i << "," << k;
  }
}

TEST(Arm7World, RefusesBadOptions) {
  Arm7Options o;
  o.num_operators = 0;
  EXPECT_THROW(GenerateArm7(o, 0), std::domain_error);
  o = Arm7Options{};
  o.waypoints_per_task = 500;
  EXPECT_THROW(GenerateArm7(o, 0), std::invalid_argument);
  o = Arm7Options{};
  o.physics.dt = -1;
  EXPECT_THROW(GenerateArm7(o, 0), std::domain_error);
  EXPECT_THROW(ParseCommandLevel("fine"), std::invalid_argument);
}

// The style every operator shares: a pause zeroes the smoothed action for pause_length
// steps (then smoothing restarts from 0), tremor and noise come on top.
TEST(ActionPipeline, SmoothsPausesAndAddsTremorAndNoise) {
  const Eigen::VectorXd a0 = Eigen::VectorXd::Constant(2, 1.0);
  std::mt19937_64 rng(0);
  ActionPipeline smooth({.smoothing = 0.5, .pause_probability = 0.0, .tremor_amplitude = 0.0, .action_noise = 0.0}, 2);
  EXPECT_DOUBLE_EQ(smooth.Apply(a0, 0.0, rng)[0], 0.5);   // 0.5 * 0 + 0.5 * 1
  EXPECT_DOUBLE_EQ(smooth.Apply(a0, 0.05, rng)[0], 0.75);  // 0.5 * 0.5 + 0.5 * 1
  ActionPipeline pausing({.smoothing = 0.0, .pause_probability = 1.0, .pause_length = 2, .tremor_amplitude = 0.0,
                          .action_noise = 0.0}, 2);
  EXPECT_DOUBLE_EQ(pausing.Apply(a0, 0.0, rng)[1], 1.0);  // the pause starts after this step's action
  EXPECT_DOUBLE_EQ(pausing.Apply(a0, 0.05, rng)[1], 0.0);
  EXPECT_DOUBLE_EQ(pausing.Apply(a0, 0.1, rng)[1], 0.0);
  EXPECT_DOUBLE_EQ(pausing.Apply(a0, 0.15, rng)[1], 1.0);  // over; a new one starts at once (probability 1)
  ActionPipeline tremor({.smoothing = 0.0, .pause_probability = 0.0, .tremor_amplitude = 0.1, .tremor_frequency = 5.0,
                         .action_noise = 0.0}, 2);
  const Eigen::VectorXd a = tremor.Apply(a0, 0.01, rng);
  EXPECT_DOUBLE_EQ(a[1], 1.0 + 0.1 * std::sin(2.0 * std::numbers::pi * 5.0 * 0.01 + 0.9));
  // Noise: one normal draw per dimension; the same stream gives the same action.
  const OperatorStyle noisy{.pause_probability = 0.0, .tremor_amplitude = 0.0, .action_noise = 0.1};
  std::mt19937_64 r1(3), r2(3);
  ActionPipeline n1(noisy, 2), n2(noisy, 2);
  const Eigen::VectorXd x = n1.Apply(a0, 0.0, r1);
  EXPECT_EQ(x, n2.Apply(a0, 0.0, r2));
  EXPECT_NE(x[0], x[1]);
  EXPECT_THROW(ActionPipeline({.smoothing = 1.5}, 2), std::domain_error);
  EXPECT_THROW(smooth.Apply(Eigen::VectorXd::Zero(3), 0.0, rng), std::invalid_argument);
}

}  // namespace
}  // namespace hpn::models
