// Dataset files: first the checks both formats share, as one typed suite over HDF5 and
// CSV (here, because the HDF5 edits need this file's HDF5 link), then the HDF5-only
// checks. CSV-only checks (header, columns, number text) are in csv_dataset_io_test.cc.
#include <H5Cpp.h>

#include <cmath>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "test_util.h"

namespace hpn {
namespace testing {

void OverwriteIntAttribute(H5::H5Object& object, const char* name, int value) {
  object.removeAttr(name);
  object.createAttribute(name, H5::PredType::NATIVE_INT, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_INT, &value);
}

// Reads, edits and writes back one dataset of a file, as T values.
template <typename T>
void EditDataset(const std::filesystem::path& path, const std::string& name,
                 const H5::PredType& type, const std::function<void(std::vector<T>&)>& edit) {
  H5::H5File file(path.string(), H5F_ACC_RDWR);
  H5::DataSet dataset = file.openDataSet(name);
  std::vector<T> values(dataset.getSpace().getSimpleExtentNpoints());
  dataset.read(values.data(), type);
  edit(values);
  dataset.write(values.data(), type);
}

// How to damage a written SmallArm7Dataset() file in each format. Episode e of that
// dataset has episode id e; rows are transitions within the episode. (Outside the
// anonymous namespace, so ctest names the tests DatasetFileIo.<test><hpn::testing::CsvFile>.)
struct Hdf5File {
  static constexpr const char* kExtension = ".h5";
  static constexpr const char* kStepField = "steps";
  static constexpr const char* kPhaseField = "phases";

  static std::string Demo(int episode) { return "data/demo_" + std::to_string(episode); }

  // The row a reader names for row `row` of episode `episode`: the row in the episode.
  static int64_t ReportedRow(int /*episode*/, int row) { return row; }

  static void SetOperator(const std::filesystem::path& path, int episode, int id) {
    H5::H5File file(path.string(), H5F_ACC_RDWR);
    H5::Group demo = file.openGroup(Demo(episode));
    OverwriteIntAttribute(demo, "operator_id", id);
  }
  static void SetTask(const std::filesystem::path& path, int episode, int id) {
    H5::H5File file(path.string(), H5F_ACC_RDWR);
    H5::Group demo = file.openGroup(Demo(episode));
    OverwriteIntAttribute(demo, "task_id", id);
  }
  static void SetFormatVersion(const std::filesystem::path& path, int version) {
    H5::H5File file(path.string(), H5F_ACC_RDWR);
    H5::Group root = file.openGroup("/");
    OverwriteIntAttribute(root, "format_version", version);
  }
  // `field` is "actions", "next_states", ...; `column` the dimension.
  static void SetValue(const std::filesystem::path& path, const std::string& field,
                       int episode, int row, int column, double value) {
    EditDataset<double>(path, Demo(episode) + "/" + field, H5::PredType::NATIVE_DOUBLE,
                        [&](std::vector<double>& v) {
                          const size_t width = field == "commands" ? 4 : 7;
                          v.at(row * width + column) = value;
                        });
  }
  static void SetStep(const std::filesystem::path& path, int episode, int row, int64_t step) {
    EditDataset<int64_t>(path, Demo(episode) + "/steps", H5::PredType::NATIVE_INT64,
                         [&](std::vector<int64_t>& v) { v.at(row) = step; });
  }
  static void SetPhase(const std::filesystem::path& path, int episode, int row, int phase) {
    EditDataset<int>(path, Demo(episode) + "/phases", H5::PredType::NATIVE_INT,
                     [&](std::vector<int>& v) { v.at(row) = phase; });
  }
};

struct CsvFile {
  static constexpr const char* kExtension = ".csv";
  static constexpr const char* kStepField = "step";
  static constexpr const char* kPhaseField = "phase";
  static constexpr int kValueColumn = 5;  // after episode, operator, task, step, phase

  // The row a reader names: the file's line (1-based).
  static int64_t ReportedRow(int episode, int row) {
    return static_cast<int64_t>(SmallArm7CsvLine(episode, row)) + 1;
  }

  static void EditLines(const std::filesystem::path& path,
                        const std::function<void(std::vector<std::string>&)>& edit) {
    std::vector<std::string> lines = SplitLines(ReadBytes(path));
    edit(lines);
    WriteBytes(path, JoinLines(lines));
  }
  static void SetColumnOfEpisode(const std::filesystem::path& path, int episode, size_t column,
                                 const std::string& value) {
    EditLines(path, [&](std::vector<std::string>& lines) {
      for (int row = 0; row < SmallArm7Options().steps_per_episode; ++row) {
        SetCsvField(lines.at(SmallArm7CsvLine(episode, row)), column, value);
      }
    });
  }
  static void SetCell(const std::filesystem::path& path, int episode, int row, size_t column,
                      const std::string& value) {
    EditLines(path, [&](std::vector<std::string>& lines) {
      SetCsvField(lines.at(SmallArm7CsvLine(episode, row)), column, value);
    });
  }

  static void SetOperator(const std::filesystem::path& path, int episode, int id) {
    SetColumnOfEpisode(path, episode, 1, std::to_string(id));
  }
  static void SetTask(const std::filesystem::path& path, int episode, int id) {
    SetColumnOfEpisode(path, episode, 2, std::to_string(id));
  }
  static void SetFormatVersion(const std::filesystem::path& path, int version) {
    EditLines(path, [&](std::vector<std::string>& lines) {
      lines[0] = "# hpn.dataset format_version=" + std::to_string(version);
    });
  }
  static void SetValue(const std::filesystem::path& path, const std::string& field,
                       int episode, int row, int column, double value) {
    const int offset = field == "states" ? 0 : field == "actions" ? 7 : field == "next_states" ? 14 : 21;
    std::ostringstream text;
    text << value;  // "nan", "inf"
    SetCell(path, episode, row, kValueColumn + offset + column, text.str());
  }
  static void SetStep(const std::filesystem::path& path, int episode, int row, int64_t step) {
    SetCell(path, episode, row, 3, std::to_string(step));
  }
  static void SetPhase(const std::filesystem::path& path, int episode, int row, int phase) {
    SetCell(path, episode, row, 4, std::to_string(phase));
  }
};

}  // namespace testing

namespace {

using testing::TempDir;

template <typename Format>
class DatasetFileIo : public ::testing::Test {
 protected:
  // A valid file of SmallArm7Dataset() in this format.
  std::filesystem::path Written() {
    const auto path = dir_ / (std::string("d") + Format::kExtension);
    WriteDataset(testing::SmallArm7Dataset(), path);
    return path;
  }

  // Expects ReadDataset to refuse `path` with `kind`, naming the file; returns the error.
  DatasetError ExpectRejected(const std::filesystem::path& path, DatasetErrorKind kind) {
    try {
      ReadDataset(path);
    } catch (const DatasetError& e) {
      EXPECT_EQ(e.kind(), kind) << e.what();
      EXPECT_EQ(e.where().file, path.string()) << e.what();
      return e;
    }
    ADD_FAILURE() << "the damaged file was accepted";
    return DatasetError(DatasetErrorKind::kIo, {}, "accepted");
  }

  TempDir dir_;
};

using Formats = ::testing::Types<testing::Hdf5File, testing::CsvFile>;
TYPED_TEST_SUITE(DatasetFileIo, Formats);

TYPED_TEST(DatasetFileIo, RoundTripIsBitExact) {
  const Dataset d = testing::SmallArm7Dataset();
  EXPECT_TRUE(testing::BitIdentical(d, ReadDataset(this->Written())));
}

TYPED_TEST(DatasetFileIo, RoundTripKeepsExtremeDoubles) {
  Dataset d = testing::SmallArm7Dataset();
  d.episodes[0].states(0, 0) = 0.1 + 0.2;
  d.episodes[0].states(1, 0) = std::numeric_limits<double>::denorm_min();
  d.episodes[0].states(2, 0) = -kMaxPhysicalMagnitude;  // the edge of the physical range
  d.episodes[0].states(3, 0) = 1.0 / 3.0;
  d.episodes[0].states(4, 0) = std::nextafter(kMaxPhysicalMagnitude, 0.0);
  const auto path = this->dir_ / (std::string("x") + TypeParam::kExtension);
  WriteDataset(d, path);
  EXPECT_TRUE(testing::BitIdentical(d, ReadDataset(path)));
  // Beyond it the writer refuses, before anything is written.
  d.episodes[0].states(2, 0) = -std::numeric_limits<double>::max();
  const auto refused = this->dir_ / (std::string("y") + TypeParam::kExtension);
  EXPECT_THROW(WriteDataset(d, refused), DatasetError);
  EXPECT_FALSE(std::filesystem::exists(refused));
}

// Two episodes with one id do not read back (a reader tells episodes apart by id): the
// writer refuses them before anything is written.
TYPED_TEST(DatasetFileIo, RefusesToWriteTwoEpisodesWithOneId) {
  Dataset d = testing::SmallArm7Dataset();
  d.episodes[2].episode_id = d.episodes[0].episode_id;
  const auto path = this->dir_ / (std::string("twice") + TypeParam::kExtension);
  try {
    WriteDataset(d, path);
    ADD_FAILURE() << "written";
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.where().field, "episode_id");
    EXPECT_EQ(e.where().episode, d.episodes[0].episode_id);
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TYPED_TEST(DatasetFileIo, SameDatasetGivesSameBytes) {
  const auto a = this->dir_ / (std::string("a") + TypeParam::kExtension);
  const auto b = this->dir_ / (std::string("b") + TypeParam::kExtension);
  WriteDataset(testing::SmallArm7Dataset(5), a);
  WriteDataset(testing::SmallArm7Dataset(5), b);
  EXPECT_EQ(testing::ReadBytes(a), testing::ReadBytes(b));
}

TYPED_TEST(DatasetFileIo, RejectsMissingFile) {
  this->ExpectRejected(this->dir_ / (std::string("absent") + TypeParam::kExtension),
                       DatasetErrorKind::kIo);
}

TYPED_TEST(DatasetFileIo, RejectsEmptyFile) {
  const auto path = this->dir_ / (std::string("empty") + TypeParam::kExtension);
  testing::WriteBytes(path, "");
  this->ExpectRejected(path, DatasetErrorKind::kEmptyFile);
}

TYPED_TEST(DatasetFileIo, RejectsNewerFormatVersion) {
  const auto path = this->Written();
  TypeParam::SetFormatVersion(path, kDatasetFormatVersion + 1);
  const DatasetError e = this->ExpectRejected(path, DatasetErrorKind::kWrongFormat);
  EXPECT_EQ(e.where().field, "format_version") << e.what();
  EXPECT_NE(std::string(e.what()).find("upgrade hpn"), std::string::npos) << e.what();
}

TYPED_TEST(DatasetFileIo, RejectsNaNAndNamesEpisodeRowAndField) {
  const auto path = this->Written();
  TypeParam::SetValue(path, "actions", 1, 5, 2, std::numeric_limits<double>::quiet_NaN());
  const DatasetError e = this->ExpectRejected(path, DatasetErrorKind::kNonFinite);
  EXPECT_EQ(e.where().row, TypeParam::ReportedRow(1, 5)) << e.what();
  EXPECT_NE(e.where().field.find("action"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("never scores NaN or Inf"), std::string::npos) << e.what();
}

TYPED_TEST(DatasetFileIo, RejectsInfinity) {
  const auto path = this->Written();
  TypeParam::SetValue(path, "next_states", 0, 0, 3, std::numeric_limits<double>::infinity());
  this->ExpectRejected(path, DatasetErrorKind::kNonFinite);
}

TYPED_TEST(DatasetFileIo, RejectsUnknownOperator) {
  const auto path = this->Written();
  TypeParam::SetOperator(path, 3, 42);
  const DatasetError e = this->ExpectRejected(path, DatasetErrorKind::kUnknownId);
  EXPECT_NE(std::string(e.what()).find("operator id 42"), std::string::npos) << e.what();
}

TYPED_TEST(DatasetFileIo, RejectsUnknownTask) {
  const auto path = this->Written();
  TypeParam::SetTask(path, 0, -1);
  const DatasetError e = this->ExpectRejected(path, DatasetErrorKind::kUnknownId);
  EXPECT_NE(e.where().field.find("task"), std::string::npos) << e.what();
}

TYPED_TEST(DatasetFileIo, RejectsRepeatedStep) {
  const auto path = this->Written();
  TypeParam::SetStep(path, 2, 7, 6);  // steps ... 5, 6, 6, 8 ...
  const DatasetError e = this->ExpectRejected(path, DatasetErrorKind::kCorrupted);
  EXPECT_EQ(e.where().field, TypeParam::kStepField) << e.what();
  EXPECT_EQ(e.where().episode, 2) << e.what();
  EXPECT_EQ(e.where().row, TypeParam::ReportedRow(2, 7)) << e.what();
  EXPECT_NE(std::string(e.what()).find("must increase strictly"), std::string::npos) << e.what();
}

TYPED_TEST(DatasetFileIo, RejectsBackwardStep) {
  const auto path = this->Written();
  TypeParam::SetStep(path, 0, 20, 3);
  const DatasetError e = this->ExpectRejected(path, DatasetErrorKind::kCorrupted);
  EXPECT_EQ(e.where().field, TypeParam::kStepField) << e.what();
  EXPECT_EQ(e.where().row, TypeParam::ReportedRow(0, 20)) << e.what();
}

TYPED_TEST(DatasetFileIo, RejectsNegativePhase) {
  const auto path = this->Written();
  TypeParam::SetPhase(path, 1, 0, -1);
  const DatasetError e = this->ExpectRejected(path, DatasetErrorKind::kUnknownId);
  EXPECT_EQ(e.where().field, TypeParam::kPhaseField) << e.what();
  EXPECT_EQ(e.where().row, TypeParam::ReportedRow(1, 0)) << e.what();
  EXPECT_NE(std::string(e.what()).find("negative"), std::string::npos) << e.what();
}

TYPED_TEST(DatasetFileIo, RejectsPhasePastTheTasksWaypoints) {
  // SmallArm7Options() has 3 waypoints per task, which world_config lists.
  const auto path = this->Written();
  TypeParam::SetPhase(path, 4, 23, 3);
  const DatasetError e = this->ExpectRejected(path, DatasetErrorKind::kUnknownId);
  EXPECT_EQ(e.where().field, TypeParam::kPhaseField) << e.what();
  EXPECT_EQ(e.where().episode, 4) << e.what();
  EXPECT_NE(std::string(e.what()).find("3 waypoints"), std::string::npos) << e.what();
}

TYPED_TEST(DatasetFileIo, RejectsModelFileAndSaysSo) {
  const auto path = this->dir_ / (std::string("f") + TypeParam::kExtension);
  testing::WriteBytes(path, "{\"action_dim\": 7, \"hpn_model\": \"dynamics\", \"networks\": []}");
  const DatasetError e = this->ExpectRejected(path, DatasetErrorKind::kWrongFormat);
  EXPECT_NE(std::string(e.what()).find("dynamics model file, not a dataset"), std::string::npos)
      << e.what();
}

TYPED_TEST(DatasetFileIo, WriteRefusesInvalidDatasetAndKeepsTarget) {
  const auto path = this->Written();
  const std::string before = testing::ReadBytes(path);
  Dataset bad = testing::SmallArm7Dataset(2);
  bad.episodes[0].actions(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(WriteDataset(bad, path), DatasetError);
  EXPECT_EQ(testing::ReadBytes(path), before);
}

// ---- HDF5 only --------------------------------------------------------------------

// Writes a valid file, lets `mutate` damage it through the HDF5 API, then expects the
// reader to refuse it with `kind`, and returns the message.
std::string ExpectRejected(const std::function<void(H5::H5File&)>& mutate,
                           DatasetErrorKind kind) {
  TempDir dir;
  const auto path = dir / "d.h5";
  WriteHdf5Dataset(testing::SmallArm7Dataset(), path);
  {
    H5::H5File file(path.string(), H5F_ACC_RDWR);
    mutate(file);
  }
  try {
    ReadHdf5Dataset(path);
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "the damaged file was accepted";
  return "";
}

TEST(Hdf5DatasetIo, RejectsTruncatedFile) {
  TempDir dir;
  WriteDataset(testing::SmallArm7Dataset(), dir / "d.h5");
  const std::string bytes = testing::ReadBytes(dir / "d.h5");
  testing::WriteBytes(dir / "cut.h5", bytes.substr(0, bytes.size() / 2));
  try {
    ReadDataset(dir / "cut.h5");
    FAIL();
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), DatasetErrorKind::kCorrupted) << e.what();
    EXPECT_NE(std::string(e.what()).find("cut.h5"), std::string::npos);
  }
}

TEST(Hdf5DatasetIo, RejectsGarbage) {
  TempDir dir;
  testing::WriteBytes(dir / "junk.h5", std::string(4096, 'x'));
  try {
    ReadDataset(dir / "junk.h5");
    FAIL();
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), DatasetErrorKind::kCorrupted);
  }
}

TEST(Hdf5DatasetIo, RejectsHdf5FileThatIsNotADataset) {
  TempDir dir;
  { H5::H5File file((dir / "other.h5").string(), H5F_ACC_TRUNC); }
  try {
    ReadDataset(dir / "other.h5");
    FAIL();
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), DatasetErrorKind::kWrongFormat);
  }
}

TEST(Hdf5DatasetIo, RejectsMissingDataset) {
  const std::string message = ExpectRejected(
      [](H5::H5File& f) { f.unlink("data/demo_1/actions"); },
      DatasetErrorKind::kMissingField);
  EXPECT_NE(message.find("'actions'"), std::string::npos) << message;
  EXPECT_NE(message.find("episode 1"), std::string::npos) << message;
}

TEST(Hdf5DatasetIo, RejectsMissingEpisodeGroup) {
  ExpectRejected([](H5::H5File& f) { f.unlink("data/demo_2"); },
                 DatasetErrorKind::kMissingField);
}

TEST(Hdf5DatasetIo, RejectsEpisodeCountBeyondItsGroups) {
  // Checked before the reader reserves room for that many episodes.
  const std::string message = ExpectRejected(
      [](H5::H5File& f) {
        H5::Group data = f.openGroup("data");
        data.removeAttr("num_episodes");
        const int64_t count = int64_t{1} << 60;
        data.createAttribute("num_episodes", H5::PredType::NATIVE_INT64,
                             H5::DataSpace(H5S_SCALAR))
            .write(H5::PredType::NATIVE_INT64, &count);
      },
      DatasetErrorKind::kMissingField);
  EXPECT_NE(message.find("/data holds 12 groups"), std::string::npos) << message;
}

TEST(Hdf5DatasetIo, RejectsArrayWhereOneValueBelongs) {
  // Read as one int, an 8-element attribute would overrun the int.
  const std::string message = ExpectRejected(
      [](H5::H5File& f) {
        H5::Group demo = f.openGroup("data/demo_0");
        demo.removeAttr("task_id");
        const hsize_t size = 8;
        const std::vector<int> ids(8, 0);
        demo.createAttribute("task_id", H5::PredType::NATIVE_INT, H5::DataSpace(1, &size))
            .write(H5::PredType::NATIVE_INT, ids.data());
      },
      DatasetErrorKind::kDimensionMismatch);
  EXPECT_NE(message.find("'task_id'"), std::string::npos) << message;
}

TEST(Hdf5DatasetIo, RejectsShapeLargerThanTheFileCanHold) {
  // A chunked dataset that declares 2^40 rows but stores none: reading it would allocate
  // 8 TB of fill values.
  const std::string message = ExpectRejected(
      [](H5::H5File& f) {
        H5::Group demo = f.openGroup("data/demo_0");
        const int64_t rows = int64_t{1} << 40;
        demo.removeAttr("num_samples");
        demo.createAttribute("num_samples", H5::PredType::NATIVE_INT64, H5::DataSpace(H5S_SCALAR))
            .write(H5::PredType::NATIVE_INT64, &rows);
        demo.unlink("states");
        const hsize_t dims[2] = {static_cast<hsize_t>(rows), 7};
        const hsize_t chunk[2] = {1024, 7};
        H5::DSetCreatPropList properties;
        properties.setChunk(2, chunk);
        demo.createDataSet("states", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims),
                           properties);
      },
      DatasetErrorKind::kCorrupted);
  EXPECT_NE(message.find("more than a file of"), std::string::npos) << message;
}

// An id stored as a float must hold an integer: HDF5 alone would read 1.5 as 1 (another
// operator) and NaN as 0. An integral float is the integer it holds.
TEST(Hdf5DatasetIo, RejectsAnIdThatIsNotAnInteger) {
  const auto store_double = [](const char* field, double value) {
    return [=](H5::H5File& f) {
      H5::Group demo = f.openGroup("data/demo_1");
      demo.removeAttr(field);
      demo.createAttribute(field, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR))
          .write(H5::PredType::NATIVE_DOUBLE, &value);
    };
  };
  for (const char* field : {"operator_id", "task_id", "episode_id"}) {
    for (const double bad : {1.5, std::numeric_limits<double>::quiet_NaN(), 1e300}) {
      const std::string message = ExpectRejected(store_double(field, bad), DatasetErrorKind::kCorrupted);
      EXPECT_NE(message.find(std::string("field '") + field + "'"), std::string::npos) << message;
      EXPECT_TRUE(message.find("but must be an integer") != std::string::npos ||
                  message.find("out of the range") != std::string::npos)
          << message;
      // The episode is named once its id is known (episode 1 is demo_1).
      if (std::string(field) != "episode_id") EXPECT_NE(message.find("episode 1"), std::string::npos) << message;
    }
  }
  TempDir dir;
  WriteHdf5Dataset(testing::SmallArm7Dataset(), dir / "d.h5");
  {
    H5::H5File file((dir / "d.h5").string(), H5F_ACC_RDWR);
    store_double("operator_id", 2.0)(file);
  }
  EXPECT_EQ(ReadHdf5Dataset(dir / "d.h5").episodes[1].operator_id, 2);
}

TEST(Hdf5DatasetIo, RejectsAnIdBeyondItsIntegerType) {
  const std::string message = ExpectRejected(
      [](H5::H5File& f) {
        H5::Group demo = f.openGroup("data/demo_0");
        const int64_t id = int64_t{1} << 40;  // read as an int, HDF5 would make it INT_MAX
        demo.removeAttr("operator_id");
        demo.createAttribute("operator_id", H5::PredType::NATIVE_INT64, H5::DataSpace(H5S_SCALAR))
            .write(H5::PredType::NATIVE_INT64, &id);
      },
      DatasetErrorKind::kCorrupted);
  EXPECT_NE(message.find("field 'operator_id': corrupted file: is 1099511627776, out of the range"),
            std::string::npos)
      << message;
}

// Steps stored as floats: each must be an integer, and the one that is not is named.
TEST(Hdf5DatasetIo, RejectsAStepThatIsNotAnIntegerAndNamesItsRow) {
  const std::string message = ExpectRejected(
      [](H5::H5File& f) {
        H5::Group demo = f.openGroup("data/demo_2");
        const hsize_t size = demo.openDataSet("steps").getSpace().getSimpleExtentNpoints();
        std::vector<double> steps(size);
        for (hsize_t i = 0; i < size; ++i) steps[i] = static_cast<double>(i);
        steps[3] = 3.5;
        demo.unlink("steps");
        demo.createDataSet("steps", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &size))
            .write(steps.data(), H5::PredType::NATIVE_DOUBLE);
      },
      DatasetErrorKind::kCorrupted);
  EXPECT_NE(message.find("episode 2, row 3, field 'steps'"), std::string::npos) << message;
  EXPECT_NE(message.find("is 3.5, but must be an integer"), std::string::npos) << message;
}

TEST(Hdf5DatasetIo, RejectsMissingMetadataAttribute) {
  const std::string message = ExpectRejected(
      [](H5::H5File& f) { f.openGroup("/").removeAttr("action_names"); },
      DatasetErrorKind::kMissingField);
  EXPECT_NE(message.find("action_names"), std::string::npos);
}

// Text that is not UTF-8 would read, then fail as JSON when the dataset is written (the
// CSV metadata, robomimic's env_args): the reader refuses it, naming the attribute.
TEST(Hdf5DatasetIo, RejectsTextThatIsNotUtf8) {
  for (const std::string bad : {"\xff", "arm\xc0\xafseven", "\xed\xa0\x80", "\xe2\x82"}) {
    const std::string message = ExpectRejected(
        [&](H5::H5File& f) {
          H5::Group root = f.openGroup("/");
          root.removeAttr("world");
          const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
          const char* text = bad.c_str();
          root.createAttribute("world", type, H5::DataSpace(H5S_SCALAR)).write(type, &text);
        },
        DatasetErrorKind::kCorrupted);
    EXPECT_NE(message.find("field 'world': corrupted file: is not UTF-8 text"), std::string::npos) << message;
  }
  const std::string message = ExpectRejected(
      [](H5::H5File& f) {
        H5::Group root = f.openGroup("/");
        root.removeAttr("task_names");
        const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
        const hsize_t size = 2;
        const char* names[] = {"reach", "gr\xe9" "b"};  // Latin-1, not UTF-8
        root.createAttribute("task_names", type, H5::DataSpace(1, &size)).write(type, names);
      },
      DatasetErrorKind::kCorrupted);
  EXPECT_NE(message.find("field 'task_names'"), std::string::npos) << message;
}

// UTF-8 beyond ASCII reads as it was written.
TEST(Hdf5DatasetIo, ReadsUtf8Names) {
  testing::TempDir dir;
  Dataset d = testing::SmallArm7Dataset(2);
  d.metadata.operator_names[0] = "J\xc3\xbcrgen \xe2\x9c\x93 \xf0\x9f\xa4\x96";
  WriteDataset(d, dir / "u.h5");
  EXPECT_EQ(ReadDataset(dir / "u.h5").metadata.operator_names[0], d.metadata.operator_names[0]);
}

TEST(Hdf5DatasetIo, RejectsDimensionMismatch) {
  const std::string message = ExpectRejected(
      [](H5::H5File& f) {
        H5::Group demo = f.openGroup("data/demo_0");
        demo.unlink("states");
        const hsize_t dims[2] = {24, 6};  // one joint short
        std::vector<double> zeros(24 * 6, 0.0);
        demo.createDataSet("states", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims))
            .write(zeros.data(), H5::PredType::NATIVE_DOUBLE);
      },
      DatasetErrorKind::kDimensionMismatch);
  EXPECT_NE(message.find("'states'"), std::string::npos) << message;
  EXPECT_NE(message.find("(24, 6)"), std::string::npos) << message;
}

TEST(Hdf5DatasetIo, NamesTheRowWithinTheEpisode) {
  TempDir dir;
  WriteDataset(testing::SmallArm7Dataset(), dir / "d.h5");
  testing::Hdf5File::SetValue(dir / "d.h5", "actions", 1, 5, 2, std::numeric_limits<double>::quiet_NaN());
  try {
    ReadDataset(dir / "d.h5");
    FAIL();
  } catch (const DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("episode 1, row 5, field 'actions'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hpn
