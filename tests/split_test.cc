#include <set>

#include <gtest/gtest.h>

#include "hpn/split.h"
#include "test_util.h"

namespace hpn {
namespace {

std::set<int64_t> Groups(const Dataset& d, SplitAxis axis) {
  std::set<int64_t> groups;
  for (const Episode& e : d.episodes) {
    groups.insert(axis == SplitAxis::kEpisode    ? e.episode_id
                  : axis == SplitAxis::kOperator ? e.operator_id
                                                 : e.task_id);
  }
  return groups;
}

class SplitOnEveryAxis : public ::testing::TestWithParam<SplitAxis> {};

TEST_P(SplitOnEveryAxis, PartitionsWholeGroups) {
  const Dataset d = testing::SmallArm7Dataset();
  const DatasetSplit s = Split(d, GetParam(), 0.4, 9);
  EXPECT_EQ(s.train.episodes.size() + s.test.episodes.size(), d.episodes.size());
  const auto train = Groups(s.train, GetParam());
  const auto test = Groups(s.test, GetParam());
  EXPECT_FALSE(train.empty());
  EXPECT_FALSE(test.empty());
  for (int64_t g : test) EXPECT_FALSE(train.contains(g));
  EXPECT_EQ(test, std::set<int64_t>(s.test_groups.begin(), s.test_groups.end()));
}

TEST_P(SplitOnEveryAxis, SameSeedSameSplit) {
  const Dataset d = testing::SmallArm7Dataset();
  EXPECT_EQ(Split(d, GetParam(), 0.5, 4).test_groups, Split(d, GetParam(), 0.5, 4).test_groups);
}

INSTANTIATE_TEST_SUITE_P(Axes, SplitOnEveryAxis,
                         ::testing::Values(SplitAxis::kEpisode, SplitAxis::kOperator,
                                           SplitAxis::kTask));

TEST(Split, SeedsChooseDifferentEpisodes) {
  const Dataset d = testing::SmallArm7Dataset();
  std::set<std::vector<int64_t>> choices;
  for (uint64_t seed = 0; seed < 8; ++seed) {
    choices.insert(Split(d, SplitAxis::kEpisode, 0.25, seed).test_groups);
  }
  EXPECT_GT(choices.size(), 4u);
}

TEST(Split, HoldsOutOneOperatorOfEight) {
  models::Arm7Options o = testing::SmallArm7Options();
  o.num_operators = 8;
  const DatasetSplit s = Split(models::GenerateArm7(o, 0), SplitAxis::kOperator, 0.125, 1);
  EXPECT_EQ(s.test_groups.size(), 1u);
}

TEST(Split, RefusesBadFractionAndSingleGroup) {
  const Dataset d = testing::SmallArm7Dataset();
  EXPECT_THROW(Split(d, SplitAxis::kOperator, 0.0, 0), std::domain_error);
  EXPECT_THROW(Split(d, SplitAxis::kOperator, 1.0, 0), std::domain_error);
  const Dataset one = Filter(d, [](const Episode& e) { return e.operator_id == 0; });
  EXPECT_THROW(Split(one, SplitAxis::kOperator, 0.5, 0), std::invalid_argument);
}

}  // namespace
}  // namespace hpn
