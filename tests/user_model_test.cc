// A user's own dynamics and habits, written by hand against the shapes of
// hpn/inference/model_concepts.h (no hpn model class): the sampler, the scorer, the past
// solvers and the interventions take them as they take hpn's models.
#include <gtest/gtest.h>

#include <variant>

#include "hpn/inference/habit_factor.h"
#include "hpn/inference/interventions.h"
#include "hpn/inference/past_solvers.h"
#include "hpn/inference/reverse_scorer.h"
#include "test_util.h"

namespace hpn::inference {
namespace {

// z' = z + dt tanh(a): a saturating velocity integrator, with a known noise.
struct TanhIntegrator {
  double dt = 0.05;
  densities::DiagonalGaussian noise_model{Eigen::VectorXd::Constant(7, 1e-3)};

  int state_dim() const { return 7; }
  int action_dim() const { return 7; }
  template <typename T>
  void Predict(const T* state, const T* action, T* next_state) const {
    using std::tanh;
    for (int i = 0; i < 7; ++i) next_state[i] = state[i] + T(dt) * tanh(action[i]);
  }
  Eigen::MatrixXd PredictBatch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const {
    return states + dt * actions.array().tanh().matrix();
  }
  const densities::DiagonalGaussian& noise() const { return noise_model; }
};

// Each operator heads for its command at its own gain: a_k = gain_k (u - y(z)), y = first 4 joints.
struct GainHabits {
  std::vector<double> gains;
  densities::DiagonalGaussian noise_model{Eigen::VectorXd::Constant(7, 0.3)};

  int state_dim() const { return 7; }
  int command_dim() const { return 4; }
  int action_dim() const { return 7; }
  int num_operators() const { return static_cast<int>(gains.size()); }
  template <typename T>
  void Predict(int k, const T* state, const T* command, T* action) const {
    for (int i = 0; i < 7; ++i) action[i] = i < 4 ? T(gains[k]) * (command[i] - state[i]) : T(0);
  }
  Eigen::MatrixXd PredictBatch(int k, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands) const {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(7, states.cols());
    a.topRows(4) = gains[k] * (commands - states.topRows(4));
    return a;
  }
  const densities::DiagonalGaussian& noise(int) const { return noise_model; }
};

TEST(UserModels, PlugIntoTheScorerThePastSolversAndTheInterventions) {
  static_assert(Dynamics<TanhIntegrator>);
  static_assert(Habits<GainHabits>);
  const Dataset data = hpn::testing::SmallArm7Dataset(2);
  const TanhIntegrator f;
  const GainHabits g{std::vector<double>(data.metadata.num_operators(), 1.0)};

  ReverseScoringOptions options;
  options.num_trials = 12;
  options.candidates.num_candidates = 6;
  options.candidates.generators = ParseCandidateGenerators("dataset,shuffled,feasible");
  const ReverseScoringResult r = ScoreReverse(f, g, std::nullopt, data, options);
  EXPECT_EQ(r.trials.size(), 12u);
  EXPECT_EQ(r.solver_failures, 0);  // the feasible generator's inverse dynamics ran on Jets
  EXPECT_GE(r.mass_gt_physics_only, 0.0);
  EXPECT_LE(r.mass_gt_physics_only, 1.0);

  // Inverse dynamics without an analytic Jacobian: the batch falls back to Ceres with Jets.
  const Eigen::VectorXd z = Eigen::VectorXd::Constant(7, 0.1), a = Eigen::VectorXd::Constant(7, 0.4);
  const Eigen::VectorXd next = f.PredictBatch(z, a);
  const std::vector<SolvedPast> solved = SolveInverseDynamicsBatch(f, z, next, Eigen::VectorXd::Zero(7));
  EXPECT_TRUE(solved[0].summary.converged()) << solved[0].summary.message;
  EXPECT_LT((solved[0].action - a).cwiseAbs().maxCoeff(), 1e-6);
  PastProblem map(f, next);
  map.WithHabit(g, 0, Eigen::VectorXd::Constant(4, 0.5)).WithStatePrior(next, 0.1);
  EXPECT_TRUE(SolvePast(map, next, Eigen::VectorXd::Zero(7)).summary.IsSolutionUsable());

  const InterventionReport ratios = RunInterventions(f, data.Flatten(), {});
  EXPECT_GT(ratios.shuffle.ratio, 1.0);  // the integrator uses its action
}

// Habits evaluated in double only (a user's sampler-based density, say): no Jet members.
struct DoubleOnlyHabits {
  GainHabits gains;
  int state_dim() const { return 7; }
  int command_dim() const { return 4; }
  int action_dim() const { return 7; }
  int num_operators() const { return gains.num_operators(); }
  void Predict(int k, const double* state, const double* command, double* action) const {
    gains.Predict(k, state, command, action);
  }
  Eigen::MatrixXd PredictBatch(int k, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands) const {
    return gains.PredictBatch(k, states, commands);
  }
  const densities::DiagonalGaussian& noise(int k) const { return gains.noise(k); }
};

// A holder of several habit types (as hpn's HabitModel is) converts as the one it holds.
struct EitherHabits {
  std::variant<GainHabits, DoubleOnlyHabits> held;
  const std::variant<GainHabits, DoubleOnlyHabits>& alternatives() const { return held; }
};

TEST(UserModels, HabitsWithoutJetsScoreButTheLeastSquaresSolversRefuseThem) {
  static_assert(Habits<DoubleOnlyHabits>);
  const Dataset data = hpn::testing::SmallArm7Dataset(2);
  const TanhIntegrator f;
  const GainHabits with{std::vector<double>(data.metadata.num_operators(), 1.0)};
  const DoubleOnlyHabits without{with};
  EXPECT_TRUE(HabitsView(with).has_derivatives());
  EXPECT_FALSE(HabitsView(without).has_derivatives());

  ReverseScoringOptions options;
  options.num_trials = 12;
  options.candidates.num_candidates = 6;
  options.candidates.generators = ParseCandidateGenerators("dataset,shuffled");
  const ReverseScoringResult a = ScoreReverse(f, with, std::nullopt, data, options);
  const ReverseScoringResult b = ScoreReverse(f, without, std::nullopt, data, options);
  ASSERT_EQ(a.trials.size(), b.trials.size());
  for (size_t i = 0; i < a.trials.size(); ++i) EXPECT_EQ(a.trials[i].mass_correct_habit, b.trials[i].mass_correct_habit) << i;
  EXPECT_THROW(HabitFactor(without, 0, Eigen::VectorXd::Zero(4)), std::invalid_argument);

  // The view reads the type the holder holds.
  EXPECT_FALSE(HabitsView(EitherHabits{without}).has_derivatives());
  EXPECT_TRUE(HabitsView(EitherHabits{with}).has_derivatives());
}

}  // namespace
}  // namespace hpn::inference
