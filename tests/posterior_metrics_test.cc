#include "hpn/studies/posterior_metrics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "hpn/inference/reverse_scorer.h"
#include "small_models.h"

namespace hpn::studies {
namespace {

using hpn::testing::SmallModels;

// Two candidates, two operators, equal physics: every figure by hand.
GivenScores TwoByTwo() {
  GivenScores given;
  inference::CandidateScores a;
  a.physics = Eigen::Vector2d(-1.0, -1.0);
  a.habit.resize(2, 2);
  a.habit << 0.0, -std::log(3.0),  // operator 0 puts 3/4 on candidate 0
      -std::log(3.0), 0.0;         // operator 1 puts 1/4 on it
  inference::CandidateScores b = a;  // the truth at 1, operator 1: the mirror image
  given.trials = {a, b};
  given.true_index = {0, 1};
  given.operator_ids = {0, 1};
  return given;
}

TEST(PosteriorMetrics, FiguresOfATwoByTwoCaseByHand) {
  const nlohmann::json r = PosteriorMetrics(TwoByTwo(), {});
  EXPECT_EQ(r["hpn_format"], "hpn.report.posterior_metrics");
  EXPECT_NEAR(r["mass_gt"]["physics_only"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(r["mass_gt"]["correct_habit"].get<double>(), 0.75, 1e-12);
  EXPECT_NEAR(r["mass_gt"]["wrong_habit"].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR(r["mass_lift"].get<double>(), 0.25, 1e-12);
  EXPECT_TRUE(r["mass_gt"]["pooled_habit"].is_null());
  EXPECT_EQ(r["win_rate"].get<double>(), 1.0);
  EXPECT_EQ(r["win_matrix"], nlohmann::json::parse("[[0.5, 1.0], [1.0, 0.5]]"));
  EXPECT_EQ(r["top1"]["correct_habit"].get<double>(), 1.0);
  EXPECT_EQ(r["top1"]["wrong_habit"].get<double>(), 0.0);
  EXPECT_EQ(r["num_trials"], 2);
  // No distances, generators or episodes given: their figures are absent.
  EXPECT_FALSE(r.contains("gt_feasible"));
  EXPECT_FALSE(r.contains("effective_chance"));
  EXPECT_FALSE(r.contains("by_generator"));
  EXPECT_FALSE(r.contains("operator_identification"));
  ASSERT_TRUE(r.contains("intervals"));
  // The habit weight: lambda = 0 is physics only.
  PosteriorMetricsOptions zero;
  zero.lambda = 0.0;
  EXPECT_NEAR(PosteriorMetrics(TwoByTwo(), zero)["mass_lift"].get<double>(), 0.0, 1e-12);
}

TEST(PosteriorMetrics, EpisodesGiveOperatorIdentificationAndDistancesFeasibility) {
  GivenScores given = TwoByTwo();
  given.episode_ids = {7, 9};
  given.trials[0].mahalanobis2 = Eigen::Vector2d(1.0, 100.0);  // chi2_{2, 0.99} = 9.21
  given.trials[1].mahalanobis2 = Eigen::Vector2d(1.0, 2.0);
  given.state_dim = 2;
  const nlohmann::json r = PosteriorMetrics(given, {});
  // Episode 7 (operator 0): l_hab(m* = 0; k) = (0, -log 3): identified; so is episode 9.
  EXPECT_EQ(r["operator_id_top1"].get<double>(), 1.0);
  EXPECT_EQ(r["operator_identification"]["confusion"], nlohmann::json::parse("[[1, 0], [0, 1]]"));
  EXPECT_EQ(r["gt_feasible"].get<double>(), 1.0);
  EXPECT_NEAR(r["effective_chance"].get<double>(), (1.0 + 0.5) / 2.0, 1e-12);  // |F u {m*}| = 1, then 2
  given.operator_ids = {0, 0};
  given.episode_ids = {7, 7};
  given.true_index = {0, 0};
  EXPECT_NO_THROW(PosteriorMetrics(given, {}));
  given.operator_ids = {0, 1};
  EXPECT_THROW(PosteriorMetrics(given, {}), std::invalid_argument);  // one episode, two operators
}

TEST(PosteriorMetrics, RefusesBadInputNamingTheTrialAndCandidate) {
  GivenScores given = TwoByTwo();
  given.trials[1].habit(0, 1) = std::nan("");
  try {
    PosteriorMetrics(given, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trial 1, candidate 1"), std::string::npos) << e.what();
  }
  given = TwoByTwo();
  given.true_index[0] = 2;
  EXPECT_THROW(PosteriorMetrics(given, {}), std::invalid_argument);
  given = TwoByTwo();
  given.operator_ids[1] = 2;
  EXPECT_THROW(PosteriorMetrics(given, {}), std::invalid_argument);
  given = TwoByTwo();
  given.trials[0].mahalanobis2 = Eigen::Vector2d(1.0, 1.0);  // one trial with distances, one without
  given.state_dim = 2;
  EXPECT_THROW(PosteriorMetrics(given, {}), std::invalid_argument);
  EXPECT_THROW(PosteriorMetrics({}, {}), std::invalid_argument);
}

// hpn's own scorer and PosteriorMetrics on the same scores give the same figures: the
// trials ScoreReverse draws (DrawTrials) are scored here and handed over as a user's
// scores would be.
TEST(PosteriorMetrics, AgreesWithHpnsScorerOnItsOwnScores) {
  const SmallModels m;
  inference::ReverseScoringOptions options;
  options.num_trials = 30;
  options.chunk_size = 7;  // several chunks, each its own seeded stream
  options.candidates.num_candidates = 8;
  options.candidates.generators = {inference::CandidateGenerator::kDataset, inference::CandidateGenerator::kShuffled,
                                   inference::CandidateGenerator::kFeasible};
  options.seed = 3;
  const nlohmann::json reference = inference::ScoreReverse(m.f, m.g, m.pooled, m.data, options).ToJson();

  const TransitionTable table = m.data.Flatten();
  const inference::CandidateSampler sampler(table, m.f, m.pooled, inference::ActionGuess::FromMetadata(m.data.metadata),
                                            options.candidates);
  const inference::DrawnTrials drawn = inference::DrawTrials(sampler, table.size(), options);
  const std::vector<int64_t>& targets = drawn.targets;
  const std::vector<inference::CandidateSet>& sets = drawn.sets;
  Eigen::MatrixXd next(table.next_states.rows(), targets.size()), u(table.commands.rows(), targets.size());
  std::vector<const inference::CandidateSet*> pointers;
  GivenScores given;
  given.generator_names = {"dataset", "shuffled", "feasible"};
  for (size_t i = 0; i < targets.size(); ++i) {
    next.col(i) = table.next_states.col(targets[i]);
    u.col(i) = table.commands.col(targets[i]);
    pointers.push_back(&sets[i]);
    given.true_index.push_back(sets[i].true_index);
    given.operator_ids.push_back(table.operator_ids[targets[i]]);
    given.episode_ids.push_back(table.episode_ids[targets[i]]);
    std::vector<int> slots;
    for (const int source : sets[i].sources) {
      const auto g = static_cast<inference::CandidateGenerator>(source);
      slots.push_back(source < 0 ? -1 : g == inference::CandidateGenerator::kDataset ? 0
                                      : g == inference::CandidateGenerator::kShuffled ? 1 : 2);
    }
    given.generators.push_back(slots);
  }
  given.trials = inference::CandidateScorer(m.f, m.g, m.pooled).Score(pointers, next, u);
  given.state_dim = m.f.state_dim();
  PosteriorMetricsOptions metrics;
  metrics.lambda = options.lambda;
  const nlohmann::json r = PosteriorMetrics(given, metrics);

  for (const char* prior : {"physics_only", "correct_habit", "wrong_habit", "pooled_habit"}) {
    EXPECT_NEAR(r["mass_gt"][prior].get<double>(), reference["mass_gt"][prior].get<double>(), 1e-12) << prior;
    EXPECT_NEAR(r["top1"][prior].get<double>(), reference["top1"][prior].get<double>(), 1e-12) << prior;
    for (const char* g : {"dataset", "shuffled", "feasible"}) {
      EXPECT_NEAR(r["by_generator"][g]["mass_gt"][prior].get<double>(),
                  reference["by_generator"][g]["mass_gt"][prior].get<double>(), 1e-12)
          << g << " " << prior;
    }
  }
  for (const char* key : {"mass_lift", "habit_specific_lift", "win_rate", "gt_feasible", "effective_chance"}) {
    EXPECT_NEAR(r[key].get<double>(), reference[key].get<double>(), 1e-12) << key;
  }
  EXPECT_EQ(r["win_matrix"].dump(), reference["win_matrix"].dump());
  EXPECT_GT(r["operator_identification"]["num_episodes"].get<int>(), 1);
}

}  // namespace
}  // namespace hpn::studies
