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
  return CandidateSampler(pool, m.f, m.pooled, m.data.metadata.dt, options);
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
  // States a few noise scales from the truth, where the small f has seen data to reach
  // from (on a full corpus the default 0.02 rad is within reach).
  options.feasible_state_noise = 0.005;
  const CandidateSampler sampler(pool, m.f, std::nullopt, m.data.metadata.dt, options);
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
      squared_offset += (sets[s].states.col(i) - pool.states.col(targets[s])).squaredNorm();
      ++count;
    }
  }
  EXPECT_GE(static_cast<double>(inside) / count, 0.95) << inside << " of " << count;
  EXPECT_NEAR(std::sqrt(squared_offset / (7.0 * count)), 0.005, 0.0008);  // the state noise's std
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

TEST(CandidateSampler, RefusesBadInput) {
  const SmallModels m;
  const TransitionTable pool = m.data.Flatten();
  CandidateOptions options;
  options.num_candidates = 1;
  EXPECT_THROW(CandidateSampler(pool, m.f, std::nullopt, 0.05, options), std::invalid_argument);
  options.num_candidates = 4;
  options.feasible_state_noise = -1.0;
  EXPECT_THROW(CandidateSampler(pool, m.f, std::nullopt, 0.05, options), std::domain_error);
  options.feasible_state_noise = 0.02;
  const CandidateSampler sampler(pool, m.f, std::nullopt, 0.05, options);
  std::mt19937_64 rng(0);
  EXPECT_THROW(sampler.Sample(pool.size(), rng), std::invalid_argument);
}

}  // namespace
}  // namespace hpn::inference
