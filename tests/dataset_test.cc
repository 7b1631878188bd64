#include <limits>

#include <gtest/gtest.h>

#include "hpn/dataset.h"
#include "hpn/error.h"
#include "test_util.h"

namespace hpn {
namespace {

DatasetErrorKind KindOf(const Dataset& d) {
  try {
    ValidateDataset(d, "<memory>");
  } catch (const DatasetError& e) {
    return e.kind();
  }
  ADD_FAILURE() << "the dataset was accepted";
  return DatasetErrorKind::kIo;
}

TEST(Dataset, FlattenKeepsEveryTransitionInOrder) {
  const Dataset d = testing::SmallArm7Dataset();
  const TransitionTable table = d.Flatten();
  ASSERT_EQ(table.size(), d.num_transitions());
  const Transition t = d.transition(2, 5);
  const int64_t column = 2 * 24 + 5;
  EXPECT_EQ(table.states.col(column), t.state);
  EXPECT_EQ(table.actions.col(column), t.action);
  EXPECT_EQ(table.next_states.col(column), t.next_state);
  EXPECT_EQ(table.commands.col(column), t.command);
  EXPECT_EQ(table.operator_ids[column], t.operator_id);
  EXPECT_EQ(table.episode_ids[column], t.episode_id);
  EXPECT_EQ(table.steps[column], 5);
}

TEST(Dataset, TransitionRefusesOutOfRangeIndex) {
  const Dataset d = testing::SmallArm7Dataset();
  EXPECT_THROW(d.transition(-1, 0), std::invalid_argument);
  EXPECT_THROW(d.transition(0, 24), std::invalid_argument);
}

TEST(Dataset, MetadataNamesEveryDimensionWithUnits) {
  const DatasetMetadata& m = testing::SmallArm7Dataset().metadata;
  EXPECT_EQ(m.state.size(), 7);
  EXPECT_EQ(m.state.units, std::vector<std::string>(7, "rad"));
  EXPECT_EQ(m.action.units, std::vector<std::string>(7, "rad/s"));
  EXPECT_EQ(m.command.size(), 4);
  EXPECT_EQ(m.num_operators(), 3);
  EXPECT_EQ(m.seed, 3u);
  EXPECT_EQ(m.world, "arm7");
}

TEST(Dataset, ValidateAcceptsGeneratedData) {
  EXPECT_NO_THROW(ValidateDataset(testing::SmallArm7Dataset(), "<memory>"));
}

TEST(Dataset, ValidateRejectsEachProblem) {
  Dataset d = testing::SmallArm7Dataset();
  d.episodes[1].actions(3, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(KindOf(d), DatasetErrorKind::kNonFinite);

  d = testing::SmallArm7Dataset();
  d.episodes[0].commands.conservativeResize(3, Eigen::NoChange);
  EXPECT_EQ(KindOf(d), DatasetErrorKind::kDimensionMismatch);

  d = testing::SmallArm7Dataset();
  d.episodes[0].operator_id = 3;
  EXPECT_EQ(KindOf(d), DatasetErrorKind::kUnknownId);

  d = testing::SmallArm7Dataset();
  d.episodes[0].task_id = 2;
  EXPECT_EQ(KindOf(d), DatasetErrorKind::kUnknownId);

  d = testing::SmallArm7Dataset();
  d.episodes.clear();
  EXPECT_EQ(KindOf(d), DatasetErrorKind::kEmptyFile);

  d = testing::SmallArm7Dataset();
  d.metadata.format_version = kDatasetFormatVersion + 1;
  EXPECT_EQ(KindOf(d), DatasetErrorKind::kWrongFormat);

  d = testing::SmallArm7Dataset();
  d.metadata.state.units.pop_back();
  EXPECT_EQ(KindOf(d), DatasetErrorKind::kDimensionMismatch);
}

TEST(Dataset, ErrorMessageSaysWhereAndWhat) {
  Dataset d = testing::SmallArm7Dataset();
  d.episodes[1].next_states(0, 7) = std::numeric_limits<double>::infinity();
  try {
    ValidateDataset(d, "corpus.h5");
    FAIL();
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.where().file, "corpus.h5");
    EXPECT_EQ(e.where().field, "next_states");
    EXPECT_EQ(e.where().episode, d.episodes[1].episode_id);
    EXPECT_EQ(e.where().row, 7);
    EXPECT_STREQ(e.what(),
                 "file 'corpus.h5', episode 1, row 7, field 'next_states': non-finite "
                 "value: column 0 is inf (remove or repair the transition; hpn never "
                 "scores NaN or Inf)");
  }
}

}  // namespace
}  // namespace hpn
