// EpisodeStream: the same episodes as ReadDataset, one at a time, from HDF5 (frames left
// unread) and CSV; chunks by bytes; the checks ReadDataset makes; memory sizes as typed.
#include "hpn/episode_stream.h"

#include <gtest/gtest.h>

#include "hpn/argument_error.h"
#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "hpn/observations.h"
#include "hpn/studies/scoring_corpus.h"
#include "hpn/models/model_training.h"
#include "test_util.h"

namespace hpn {
namespace {

using testing::TempDir;

std::vector<Episode> ReadAll(const std::filesystem::path& path) {
  std::unique_ptr<EpisodeStream> stream = OpenEpisodeStream(path);
  std::vector<Episode> episodes;
  while (std::optional<Episode> e = stream->Next()) episodes.push_back(std::move(*e));
  EXPECT_FALSE(stream->Next().has_value());  // and stays at the end
  return episodes;
}

TEST(EpisodeStream, ReadsWhatReadDatasetReads) {
  const TempDir dir;
  const Dataset data = testing::SmallArm7Dataset();
  for (const std::string name : {"d.h5", "d.csv"}) {
    WriteDataset(data, dir / name);
    Dataset streamed;
    streamed.metadata = OpenEpisodeStream(dir / name)->metadata();
    streamed.episodes = ReadAll(dir / name);
    EXPECT_TRUE(testing::BitIdentical(streamed, ReadDataset(dir / name))) << name;
    EXPECT_EQ(OpenEpisodeStream(dir / name)->num_transitions(), data.num_transitions()) << name;
  }
}

TEST(EpisodeStream, LeavesRenderedFramesUnread) {
  const TempDir dir;
  Dataset data = testing::SmallArm7Dataset();
  data.metadata.observations = {{"cam0"}, 4, 4, {"light"}, "{}"};
  const FrameSource frames = [&](int episode, int) {
    EpisodeFrames f;
    f.height = f.width = 4;
    const int64_t n = data.episodes[episode].num_transitions() + 1;
    f.rgb.assign(n * 4 * 4 * 3, static_cast<uint8_t>(episode));
    f.nuisance = Eigen::MatrixXd::Constant(1, n, 0.5);
    return f;
  };
  WriteHdf5Dataset(data, dir / "framed.h5", frames);
  Dataset streamed;
  streamed.metadata = OpenEpisodeStream(dir / "framed.h5")->metadata();
  streamed.episodes = ReadAll(dir / "framed.h5");
  EXPECT_EQ(streamed.metadata.observations.cameras, std::vector<std::string>{"cam0"});
  EXPECT_TRUE(testing::BitIdentical(streamed, data));
}

TEST(EpisodeStream, ChunksHoldAtMostTheirBytesAndAtLeastOneEpisode) {
  const TempDir dir;
  const Dataset data = testing::SmallArm7Dataset();
  WriteDataset(data, dir / "d.h5");
  const int64_t one = EpisodeBytes(data.episodes.front());
  for (const int64_t budget : {int64_t{1}, 3 * one, int64_t{1} << 30}) {
    std::unique_ptr<EpisodeStream> stream = OpenEpisodeStream(dir / "d.h5");
    size_t total = 0;
    for (std::vector<Episode> chunk = ReadChunk(*stream, budget); !chunk.empty(); chunk = ReadChunk(*stream, budget)) {
      int64_t bytes = 0;
      for (const Episode& e : chunk) bytes += EpisodeBytes(e);
      // A chunk stops at the episode that reaches the budget.
      EXPECT_LT(bytes - EpisodeBytes(chunk.back()), budget);
      total += chunk.size();
    }
    EXPECT_EQ(total, data.episodes.size()) << budget;
  }
}

TEST(EpisodeStream, ChecksEachEpisodeAsReadDatasetDoes) {
  const TempDir dir;
  // The writer refuses NaN, so the file is edited as text: episode 2, row 3, state 1.
  WriteDataset(testing::SmallArm7Dataset(), dir / "d.csv");
  std::vector<std::string> lines = testing::SplitLines(testing::ReadBytes(dir / "d.csv"));
  testing::SetCsvField(lines[testing::SmallArm7CsvLine(2, 3)], 7, "nan");
  testing::WriteBytes(dir / "bad.csv", testing::JoinLines(lines));
  std::unique_ptr<EpisodeStream> stream = OpenEpisodeStream(dir / "bad.csv");
  ASSERT_TRUE(stream->Next().has_value());
  ASSERT_TRUE(stream->Next().has_value());
  try {
    stream->Next();
    FAIL() << "a NaN was read";
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), DatasetErrorKind::kNonFinite);
    EXPECT_NE(std::string(e.what()).find("bad.csv"), std::string::npos) << e.what();
  }
}

TEST(EpisodeStream, RefusesACsvWhoseEpisodesInterleave) {
  const TempDir dir;
  const Dataset data = testing::SmallArm7Dataset();
  WriteDataset(data, dir / "d.csv");
  std::vector<std::string> lines = testing::SplitLines(testing::ReadBytes(dir / "d.csv"));
  // Episode 0's last row moved behind episode 1's first.
  const size_t last_of_0 = testing::SmallArm7CsvLine(0, testing::SmallArm7Options().steps_per_episode - 1);
  std::swap(lines[last_of_0], lines[last_of_0 + 1]);
  testing::WriteBytes(dir / "mixed.csv", testing::JoinLines(lines));
  EXPECT_EQ(ReadDataset(dir / "mixed.csv").episodes.size(), data.episodes.size());  // the whole reader copes
  try {
    ReadAll(dir / "mixed.csv");
    FAIL() << "interleaved episodes were streamed";
  } catch (const DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("not contiguous"), std::string::npos) << e.what();
  }
}

TEST(EpisodeStream, RefusesAModelFileAndAMissingOne) {
  const TempDir dir;
  EXPECT_THROW(OpenEpisodeStream(dir / "none.h5"), DatasetError);
  testing::WriteBytes(dir / "f.json", "{\"hpn_model\": \"dynamics\"}");
  EXPECT_THROW(OpenEpisodeStream(dir / "f.json"), DatasetError);
}

TEST(EpisodeStream, ScoringCorpusIsTheDatasetsWhateverTheChunk) {
  const TempDir dir;
  const Dataset data = testing::SmallArm7Dataset();
  WriteDataset(data, dir / "d.h5");
  models::HabitTraining briefly;
  briefly.train.epochs = 2;
  const models::HabitModel g = models::FitHabitModel(data, {{8}}, briefly).model;
  const studies::ScoringCorpus whole = studies::MakeScoringCorpus(g, data);
  for (const int64_t budget : {int64_t{1}, int64_t{1} << 30}) {
    const std::unique_ptr<EpisodeStream> stream = OpenEpisodeStream(dir / "d.h5");
    const studies::ScoringCorpus streamed = studies::ReadScoringCorpus(g, *stream, budget);
    EXPECT_EQ(streamed.table.states, whole.table.states);
    EXPECT_EQ(streamed.table.commands, whole.table.commands);
    EXPECT_EQ(streamed.table.episode_ids, whole.table.episode_ids);
    EXPECT_EQ(streamed.table.Bytes(), whole.table.Bytes());
    EXPECT_EQ(streamed.identification.confusion, whole.identification.confusion);
    EXPECT_EQ(streamed.num_episodes, whole.num_episodes);
  }
}

TEST(ParseByteSize, ReadsSuffixesAsPowersOf1024) {
  EXPECT_EQ(ParseByteSize("1000", "m"), 1000);
  EXPECT_EQ(ParseByteSize("64K", "m"), 64 << 10);
  EXPECT_EQ(ParseByteSize("512M", "m"), int64_t{512} << 20);
  EXPECT_EQ(ParseByteSize("2g", "m"), int64_t{2} << 30);
  for (const char* bad : {"", "0", "-1", "1.5G", "12X", "M", "99999999999G"}) {
    EXPECT_THROW(ParseByteSize(bad, "max_memory"), InvalidArgument) << bad;
  }
}

}  // namespace
}  // namespace hpn
