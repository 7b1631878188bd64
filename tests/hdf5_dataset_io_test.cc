#include <H5Cpp.h>

#include <cmath>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "test_util.h"

namespace hpn {
namespace {

using testing::TempDir;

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

void OverwriteIntAttribute(H5::H5Object& object, const char* name, int value) {
  object.removeAttr(name);
  object.createAttribute(name, H5::PredType::NATIVE_INT, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_INT, &value);
}

TEST(Hdf5DatasetIo, RoundTripIsBitExact) {
  TempDir dir;
  const Dataset d = testing::SmallArm7Dataset();
  WriteHdf5Dataset(d, dir / "d.h5");
  EXPECT_TRUE(testing::BitIdentical(d, ReadHdf5Dataset(dir / "d.h5")));
}

TEST(Hdf5DatasetIo, SameDatasetGivesSameBytes) {
  TempDir dir;
  WriteDataset(testing::SmallArm7Dataset(5), dir / "a.h5");
  WriteDataset(testing::SmallArm7Dataset(5), dir / "b.h5");
  EXPECT_EQ(testing::ReadBytes(dir / "a.h5"), testing::ReadBytes(dir / "b.h5"));
}

TEST(Hdf5DatasetIo, RejectsMissingFile) {
  TempDir dir;
  try {
    ReadDataset(dir / "absent.h5");
    FAIL();
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), DatasetErrorKind::kIo);
  }
}

TEST(Hdf5DatasetIo, RejectsEmptyFile) {
  TempDir dir;
  testing::WriteBytes(dir / "empty.h5", "");
  try {
    ReadDataset(dir / "empty.h5");
    FAIL();
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), DatasetErrorKind::kEmptyFile);
  }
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

TEST(Hdf5DatasetIo, RejectsNewerFormatVersion) {
  const std::string message = ExpectRejected(
      [](H5::H5File& f) {
        H5::Group root = f.openGroup("/");
        OverwriteIntAttribute(root, "format_version", kDatasetFormatVersion + 1);
      },
      DatasetErrorKind::kWrongFormat);
  EXPECT_NE(message.find("format_version"), std::string::npos);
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

TEST(Hdf5DatasetIo, RejectsMissingMetadataAttribute) {
  const std::string message = ExpectRejected(
      [](H5::H5File& f) { f.openGroup("/").removeAttr("action_names"); },
      DatasetErrorKind::kMissingField);
  EXPECT_NE(message.find("action_names"), std::string::npos);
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

TEST(Hdf5DatasetIo, RejectsNaNAndNamesTheRow) {
  const std::string message = ExpectRejected(
      [](H5::H5File& f) {
        H5::DataSet actions = f.openDataSet("data/demo_1/actions");
        std::vector<double> values(24 * 7);
        actions.read(values.data(), H5::PredType::NATIVE_DOUBLE);
        values[5 * 7 + 2] = std::numeric_limits<double>::quiet_NaN();
        actions.write(values.data(), H5::PredType::NATIVE_DOUBLE);
      },
      DatasetErrorKind::kNonFinite);
  EXPECT_NE(message.find("episode 1"), std::string::npos) << message;
  EXPECT_NE(message.find("row 5"), std::string::npos) << message;
  EXPECT_NE(message.find("'actions'"), std::string::npos) << message;
}

TEST(Hdf5DatasetIo, RejectsInfinity) {
  ExpectRejected(
      [](H5::H5File& f) {
        H5::DataSet states = f.openDataSet("data/demo_0/next_states");
        std::vector<double> values(24 * 7);
        states.read(values.data(), H5::PredType::NATIVE_DOUBLE);
        values[3] = std::numeric_limits<double>::infinity();
        states.write(values.data(), H5::PredType::NATIVE_DOUBLE);
      },
      DatasetErrorKind::kNonFinite);
}

TEST(Hdf5DatasetIo, RejectsUnknownOperator) {
  const std::string message = ExpectRejected(
      [](H5::H5File& f) {
        H5::Group demo = f.openGroup("data/demo_3");
        OverwriteIntAttribute(demo, "operator_id", 42);
      },
      DatasetErrorKind::kUnknownId);
  EXPECT_NE(message.find("operator id 42"), std::string::npos) << message;
}

TEST(Hdf5DatasetIo, RejectsUnknownTask) {
  ExpectRejected(
      [](H5::H5File& f) {
        H5::Group demo = f.openGroup("data/demo_0");
        OverwriteIntAttribute(demo, "task_id", -1);
      },
      DatasetErrorKind::kUnknownId);
}

TEST(Hdf5DatasetIo, WriteRefusesInvalidDatasetAndKeepsTarget) {
  TempDir dir;
  const auto path = dir / "d.h5";
  WriteHdf5Dataset(testing::SmallArm7Dataset(1), path);
  const std::string before = testing::ReadBytes(path);
  Dataset bad = testing::SmallArm7Dataset(2);
  bad.episodes[0].actions(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(WriteHdf5Dataset(bad, path), DatasetError);
  EXPECT_EQ(testing::ReadBytes(path), before);
}

}  // namespace
}  // namespace hpn
