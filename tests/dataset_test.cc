#include <limits>

#include <nlohmann/json.hpp>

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

  // Finite but absurd: beyond the physical range, named with its field, episode and row.
  d = testing::SmallArm7Dataset();
  d.episodes[1].next_states(2, 7) = -1e308;
  EXPECT_EQ(KindOf(d), DatasetErrorKind::kOutOfRange);
  try {
    ValidateDataset(d, "f.h5");
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.where().field, "next_states");
    EXPECT_EQ(e.where().row, 7);
    EXPECT_NE(std::string(e.what()).find("1e6"), std::string::npos) << e.what();
  }
  d.episodes[1].next_states(2, 7) = kMaxPhysicalMagnitude;  // the bound itself is in range
  EXPECT_NO_THROW(ValidateDataset(d, "<memory>"));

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

// The error ValidateDataset gives `d`; fails the test if it accepts it.
DatasetError ErrorOf(const Dataset& d) {
  try {
    ValidateDataset(d, "corpus.h5");
  } catch (const DatasetError& e) {
    return e;
  }
  ADD_FAILURE() << "the dataset was accepted";
  return DatasetError(DatasetErrorKind::kIo, {}, "accepted");
}

TEST(Dataset, ValidateRejectsARepeatedStep) {
  Dataset d = testing::SmallArm7Dataset();
  d.episodes[2].steps[9] = d.episodes[2].steps[8];
  const DatasetError e = ErrorOf(d);
  EXPECT_EQ(e.kind(), DatasetErrorKind::kCorrupted);
  EXPECT_STREQ(e.what(),
               "file 'corpus.h5', episode 2, row 9, field 'steps': corrupted file: step 8 "
               "follows step 8, but steps must increase strictly within an episode (sort "
               "the episode's transitions by step and drop repeated ones)");
}

TEST(Dataset, ValidateRejectsABackwardStep) {
  Dataset d = testing::SmallArm7Dataset();
  d.episodes[0].steps[1] = -5;
  const DatasetError e = ErrorOf(d);
  EXPECT_EQ(e.where().field, "steps");
  EXPECT_EQ(e.where().row, 1);
}

TEST(Dataset, ValidateAcceptsStepsWithGaps) {
  // Strictly increasing is all that is asked: a subsampled episode keeps its step numbers.
  Dataset d = testing::SmallArm7Dataset();
  for (size_t t = 0; t < d.episodes[0].steps.size(); ++t) d.episodes[0].steps[t] = 3 * t + 100;
  EXPECT_NO_THROW(ValidateDataset(d, "<memory>"));
}

TEST(Dataset, ValidateRejectsANegativePhase) {
  Dataset d = testing::SmallArm7Dataset();
  d.episodes[1].phases[4] = -1;
  const DatasetError e = ErrorOf(d);
  EXPECT_EQ(e.kind(), DatasetErrorKind::kUnknownId);
  EXPECT_EQ(e.where().field, "phases");
  EXPECT_EQ(e.where().row, 4);
}

TEST(Dataset, ValidateRejectsAPhasePastTheTasksWaypoints) {
  Dataset d = testing::SmallArm7Dataset();  // 3 waypoints per task in world_config
  d.episodes[3].phases[23] = 3;
  const DatasetError e = ErrorOf(d);
  EXPECT_EQ(e.kind(), DatasetErrorKind::kUnknownId);
  EXPECT_STREQ(e.what(),
               "file 'corpus.h5', episode 3, row 23, field 'phases': unknown id: phase 3 is "
               "not among the 3 waypoints of task 1 in world_config (a phase is a waypoint "
               "index, 0..2)");
}

TEST(Dataset, ValidateReadsEachTasksOwnWaypointCount) {
  Dataset d = testing::SmallArm7Dataset();
  nlohmann::json config = nlohmann::json::parse(d.metadata.world_config_json);
  config["tasks"][1]["waypoints"].push_back({0.0, 0.0, 0.0, 0.0});  // task 1: 4 waypoints
  d.metadata.world_config_json = config.dump();
  d.episodes[3].phases[23] = 3;  // episode 3 has task 1
  EXPECT_NO_THROW(ValidateDataset(d, "<memory>"));
  d.episodes[0].phases[23] = 3;  // episode 0 has task 0, still 3 waypoints
  EXPECT_EQ(ErrorOf(d).where().episode, 0);
}

TEST(Dataset, ValidateBoundsPhasesOnlyWhereTheMetadataCountsWaypoints) {
  Dataset d = testing::SmallArm7Dataset();
  d.episodes[3].phases[23] = 99;
  for (const std::string config : {"", "not json", "{\"tasks\": 3}", "{\"tasks\": [{}, {}]}"}) {
    d.metadata.world_config_json = config;
    EXPECT_NO_THROW(ValidateDataset(d, "<memory>")) << config;
  }
  d.episodes[3].phases[23] = -1;  // never a waypoint index
  EXPECT_EQ(ErrorOf(d).where().field, "phases");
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
