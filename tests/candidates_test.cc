#include <set>

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "hpn/inference/candidates.h"
#include "hpn/inference/feasible_set.h"
#include "hpn/inference/physics_factor.h"
#include "small_models.h"

namespace hpn::inference {
namespace {

using hpn::testing::SmallModels;

CandidateSampler Sampler(const SmallModels& m, const TransitionTable& pool, const std::string& generators, int count) {
  CandidateOptions options;
  options.num_candidates = count;
  options.generators = ParseCandidateGenerators(generators);
  return CandidateSampler(pool, m.f, m.pooled, ActionGuess::FromMetadata(m.data.metadata), options);
}

// The pool with its successors replaced by f's own predictions: a world f explains
// exactly, so that every aim of the feasible generator is within f's reach.
TransitionTable ReachableBy(const models::DynamicsModel& f, TransitionTable pool) {
  pool.next_states = f.PredictBatch(pool.states, pool.actions);
  return pool;
}

// The pool column whose (state if given, action) is exactly this candidate's; -1 if none.
int64_t Source(const TransitionTable& pool, const Eigen::VectorXd& action, const Eigen::VectorXd* state = nullptr) {
  for (int64_t j = 0; j < pool.size(); ++j) {
    if (pool.actions.col(j) == action && (state == nullptr || pool.states.col(j) == *state)) return j;
  }
  return -1;
}

TEST(CandidateSampler, TheTruthSitsInItsSlot) {
  const SmallModels m;
  const TransitionTable pool = m.data.Flatten();
  const CandidateSampler sampler = Sampler(m, pool, "dataset,shuffled", 8);
  std::mt19937_64 rng(3);
  std::vector<int> slots;
  for (int64_t target : {0, 5, 17, 40}) {
    const CandidateSet set = sampler.Sample(target, rng);
    EXPECT_EQ(set.states.col(set.true_index), pool.states.col(target));
    EXPECT_EQ(set.actions.col(set.true_index), pool.actions.col(target));
    EXPECT_EQ(set.sources[set.true_index], -1);
    EXPECT_EQ(std::count(set.sources.begin(), set.sources.end(), -1), 1);
    slots.push_back(set.true_index);
  }
  EXPECT_GT(std::set<int>(slots.begin(), slots.end()).size(), 1u);  // drawn, not fixed
}

TEST(CandidateSampler, DatasetCandidatesArePastsOfTheNearestSuccessors) {
  const SmallModels m;
  const TransitionTable pool = m.data.Flatten();
  const int64_t target = 11;
  const CandidateSampler sampler = Sampler(m, pool, "dataset", 6);
  std::mt19937_64 rng(1);
  const CandidateSet set = sampler.Sample(target, rng);
  std::vector<int64_t> order(pool.size());
  std::iota(order.begin(), order.end(), 0);
  const auto distance = [&](int64_t j) { return (pool.next_states.col(j) - pool.next_states.col(target)).squaredNorm(); };
  order.erase(order.begin() + target);
  std::sort(order.begin(), order.end(), [&](int64_t a, int64_t b) { return distance(a) < distance(b); });
  const std::set<int64_t> nearest(order.begin(), order.begin() + 5);
  for (int i = 0; i < set.size(); ++i) {
    if (i == set.true_index) continue;
    const Eigen::VectorXd z = set.states.col(i);
    const int64_t j = Source(pool, set.actions.col(i), &z);
    EXPECT_TRUE(nearest.count(j)) << "candidate " << i << " from transition " << j;
  }
}

TEST(CandidateSampler, ShuffledAndOtherOperatorKeepTheStateAndBorrowAnAction) {
  const SmallModels m;
  const TransitionTable pool = m.data.Flatten();
  const int64_t target = 30;
  std::mt19937_64 rng(2);
  const CandidateSet shuffled = Sampler(m, pool, "shuffled", 8).Sample(target, rng);
  const CandidateSet other = Sampler(m, pool, "other_operator", 8).Sample(target, rng);
  for (const CandidateSet* set : {&shuffled, &other}) {
    for (int i = 0; i < set->size(); ++i) {
      if (i == set->true_index) continue;
      EXPECT_EQ(set->states.col(i), pool.states.col(target));
      const int64_t j = Source(pool, set->actions.col(i));
      ASSERT_GE(j, 0);
      EXPECT_NE(j, target);
      if (set == &other) {  // another operator's action on the same task and phase
        EXPECT_NE(pool.operator_ids[j], pool.operator_ids[target]);
        EXPECT_EQ(pool.task_ids[j], pool.task_ids[target]);
        EXPECT_EQ(pool.phases[j], pool.phases[target]);
      }
    }
  }
}

// Feasible candidates are physics-ambiguous by construction: they lie inside F about as
// often as the truth does, at states one noise scale away.
TEST(CandidateSampler, FeasibleCandidatesLieInsideTheFeasibleSet) {
  const SmallModels m;
  const TransitionTable pool = ReachableBy(m.f, m.data.Flatten());
  CandidateOptions options;
  options.num_candidates = 11;
  options.generators = {CandidateGenerator::kFeasible};
  // States a quarter of a step of motion from the truth, where the small f has seen data
  // to reach from (on a full corpus the default, one step, is within reach).
  options.ambiguity_scale = 0.25;
  const CandidateSampler sampler = m.Sampler(pool, options);
  const Eigen::VectorXd radius = sampler.ambiguity_radius();
  const FeasibleSet feasible(7);
  std::mt19937_64 rng(4);
  std::vector<int64_t> targets;
  for (int64_t t = 0; t < pool.size(); t += 7) targets.push_back(t);
  const std::vector<CandidateSet> sets = sampler.SampleChunk(targets, rng);
  int inside = 0, count = 0;
  double squared_offset = 0.0;
  for (size_t s = 0; s < sets.size(); ++s) {
    const PhysicsFactor physics(m.f, pool.next_states.col(targets[s]));
    for (int i = 0; i < sets[s].size(); ++i) {
      if (i == sets[s].true_index) continue;
      Eigen::VectorXd w(7);
      physics(sets[s].states.col(i).data(), sets[s].actions.col(i).data(), w.data());
      inside += feasible.Contains(w.squaredNorm());
      squared_offset += ((sets[s].states.col(i) - pool.states.col(targets[s])).array() / radius.array()).square().sum();
      ++count;
    }
  }
  EXPECT_GE(static_cast<double>(inside) / count, 0.95) << inside << " of " << count;
  EXPECT_NEAR(std::sqrt(squared_offset / (7.0 * count)), 1.0, 0.15);  // offsets of std r_i per dimension
}

TEST(CandidateSampler, MapCandidatesConvergeNearTheSuccessor) {
  const SmallModels m;
  const TransitionTable pool = m.data.Flatten();
  std::mt19937_64 rng(5);
  const CandidateSet set = Sampler(m, pool, "map", 4).Sample(20, rng);
  EXPECT_EQ(set.solver_failures, 0);
  const PhysicsFactor physics(m.f, pool.next_states.col(20));
  for (int i = 0; i < set.size(); ++i) {
    if (i == set.true_index) continue;
    Eigen::VectorXd w(7);
    physics(set.states.col(i).data(), set.actions.col(i).data(), w.data());
    EXPECT_LT(w.squaredNorm(), FeasibleSet(7).radius2());
  }
}

TEST(CandidateSampler, AChunkDrawsWhatSampleDrawsInTurn) {
  const SmallModels m;
  const TransitionTable pool = ReachableBy(m.f, m.data.Flatten());
  const CandidateSampler sampler = Sampler(m, pool, "dataset,shuffled,feasible,other_operator", 9);
  std::mt19937_64 a(8), b(8);
  const std::vector<CandidateSet> chunk = sampler.SampleChunk({3, 9, 27}, a);
  for (int i = 0; i < 3; ++i) {
    const CandidateSet one = sampler.Sample(std::vector<int64_t>{3, 9, 27}[i], b);
    EXPECT_EQ(one.true_index, chunk[i].true_index);
    EXPECT_EQ(one.sources, chunk[i].sources);
    EXPECT_EQ(one.states, chunk[i].states);
    // The solves differ only in the batch their GEMMs run in: rounding, which the solver's
    // tolerances (parameter_tolerance 1e-8 relative) carry to the last digits it resolves.
    EXPECT_LT((one.actions - chunk[i].actions).cwiseAbs().maxCoeff(), 1e-6 * (1 + one.actions.cwiseAbs().maxCoeff()));
  }
}

// r_i = s * median |z'_i - z_i|: one step of motion per dimension, scaled.
TEST(CandidateSampler, AmbiguityRadiusIsTheScaledMedianStep) {
  const SmallModels m;
  const TransitionTable pool = m.data.Flatten();
  CandidateOptions options;
  options.ambiguity_scale = 2.0;
  const CandidateSampler sampler = m.Sampler(pool, options);
  ASSERT_EQ(sampler.ambiguity_radius().size(), pool.states.rows());
  for (Eigen::Index d = 0; d < pool.states.rows(); ++d) {
    std::vector<double> steps;
    for (int64_t j = 0; j < pool.size(); ++j) steps.push_back(std::abs(pool.next_states(d, j) - pool.states(d, j)));
    std::sort(steps.begin(), steps.end());
    const size_t n = steps.size();
    const double median = n % 2 ? steps[n / 2] : 0.5 * (steps[n / 2 - 1] + steps[n / 2]);
    EXPECT_DOUBLE_EQ(sampler.ambiguity_radius()[d], 2.0 * median) << "dimension " << d;
  }
}

// The data with every episode twinned: a copy under another episode id whose states sit
// 1e-4 rad from the original's, so every state has a reachable neighbour elsewhere.
Dataset WithNearTwins(const Dataset& data) {
  Dataset out = data;
  for (const Episode& e : data.episodes) {
    Episode twin = e;
    twin.episode_id = e.episode_id + 100000;
    twin.states.array() += 1e-4;
    out.episodes.push_back(std::move(twin));
  }
  return out;
}

// Neighbours are states the robot really visited, in other episodes: one per episode,
// the nearest first, each with an action that reaches z' (inside F).
TEST(CandidateSampler, NeighboursAreReachingStatesOfOtherEpisodes) {
  const SmallModels m;
  const TransitionTable pool = WithNearTwins(m.data).Flatten();
  CandidateOptions options;
  options.num_candidates = 3;
  options.generators = {CandidateGenerator::kNeighbours};
  const CandidateSampler sampler = m.Sampler(pool, options);
  const FeasibleSet feasible(7);
  std::mt19937_64 rng(3);
  const int64_t target = 37;
  const CandidateSet set = sampler.Sample(target, rng);
  EXPECT_EQ(set.neighbour_slots, 2);
  ASSERT_GE(set.neighbours_filled, 1);  // at least the twin reaches z'
  EXPECT_EQ(set.size(), 1 + set.neighbours_filled);
  const PhysicsFactor physics(m.f, pool.next_states.col(target));
  std::set<int64_t> episodes;
  for (int i = 0; i < set.size(); ++i) {
    if (i == set.true_index) continue;
    EXPECT_EQ(set.sources[i], static_cast<int>(CandidateGenerator::kNeighbours));
    int64_t match = -1;
    for (int64_t j = 0; j < pool.size() && match < 0; ++j) {
      if (pool.states.col(j) == set.states.col(i)) match = j;
    }
    ASSERT_GE(match, 0) << "candidate " << i << " is not a state of the pool";
    EXPECT_NE(pool.episode_ids[match], pool.episode_ids[target]);
    EXPECT_TRUE(episodes.insert(pool.episode_ids[match]).second) << "two candidates from one episode";
    Eigen::VectorXd w(7);
    physics(set.states.col(i).data(), set.actions.col(i).data(), w.data());
    EXPECT_TRUE(feasible.Contains(w.squaredNorm())) << "candidate " << i << " does not reach z'";
  }
  // The first neighbour is the target's twin: its state 1e-4 away in every joint.
  const int first = set.true_index == 0 ? 1 : 0;
  EXPECT_NEAR((set.states.col(first) - pool.states.col(target)).cwiseAbs().maxCoeff(), 1e-4, 1e-12);
}

// Where no other episode passes within reach, neighbours slots are dropped rather than
// filled with pasts physics rules out.
TEST(CandidateSampler, NeighboursThatCannotReachAreDropped) {
  const SmallModels m;
  Dataset far = m.data;
  for (size_t e = 1; e < far.episodes.size(); ++e) far.episodes[e].states.array() += 0.5 * static_cast<double>(e);
  const TransitionTable pool = far.Flatten();
  CandidateOptions options;
  options.num_candidates = 5;
  options.generators = {CandidateGenerator::kNeighbours};
  const CandidateSampler sampler = m.Sampler(pool, options);
  std::mt19937_64 rng(1);
  const CandidateSet set = sampler.Sample(3, rng);  // in episode 0, 0.5 rad from the rest
  EXPECT_EQ(set.neighbour_slots, 4);
  EXPECT_EQ(set.neighbours_filled, 0);
  EXPECT_EQ(set.size(), 1);
  EXPECT_EQ(set.true_index, 0);
  EXPECT_EQ(set.states.col(0), pool.states.col(3));
}

// The first guess pairs each action with the state it integrates, by names and units.
TEST(ActionGuess, PairsVelocitiesWithTheStatesTheyIntegrate) {
  const ActionGuess arm7 = ActionGuess::FromMetadata(SmallModels().data.metadata);
  ASSERT_EQ(arm7.pairs.size(), 7u);
  EXPECT_EQ(arm7.pairs[3], std::make_pair(3, 3));
  DatasetMetadata stack;
  stack.dt = 0.05;
  stack.state = {{"joint0", "joint0_velocity", "gripper_opening"}, {"rad", "rad/s", "m"}};
  stack.action = {{"joint0_velocity", "gripper_command"}, {"rad/s", "1"}};
  const ActionGuess guess = ActionGuess::FromMetadata(stack);
  ASSERT_EQ(guess.pairs.size(), 1u);
  EXPECT_EQ(guess.pairs[0], std::make_pair(0, 0));  // joint0 from its velocity; not the velocity state
  const Eigen::VectorXd a = guess.Guess(Eigen::Vector3d(0.1, 0.0, 0.04), Eigen::Vector3d(0.2, 1.0, 0.02), 2);
  EXPECT_DOUBLE_EQ(a[0], (0.2 - 0.1) / 0.05);
  EXPECT_EQ(a[1], 0.0);  // the gripper command integrates nothing
  stack.dt = 0.0;
  EXPECT_THROW(ActionGuess::FromMetadata(stack), std::domain_error);
}

TEST(CandidateSampler, RefusesBadInput) {
  const SmallModels m;
  const TransitionTable pool = m.data.Flatten();
  CandidateOptions options;
  options.num_candidates = 1;
  EXPECT_THROW(CandidateSampler(pool, m.f, std::nullopt, ActionGuess{0.05, {}}, options), std::invalid_argument);
  options.num_candidates = 4;
  options.ambiguity_scale = -1.0;
  EXPECT_THROW(CandidateSampler(pool, m.f, std::nullopt, ActionGuess{0.05, {}}, options), std::domain_error);
  options.ambiguity_scale = 1.0;
  const CandidateSampler sampler(pool, m.f, std::nullopt, ActionGuess{0.05, {}}, options);
  std::mt19937_64 rng(0);
  EXPECT_THROW(sampler.Sample(pool.size(), rng), std::invalid_argument);
}

}  // namespace
}  // namespace hpn::inference
