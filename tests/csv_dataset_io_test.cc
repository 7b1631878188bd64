#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "test_util.h"

namespace hpn {
namespace {

using testing::TempDir;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  return text;
}

// Writes a valid CSV, edits its lines, expects `kind`; returns the message.
std::string ExpectRejected(const std::function<void(std::vector<std::string>&)>& edit,
                           DatasetErrorKind kind) {
  TempDir dir;
  const auto path = dir / "d.csv";
  WriteCsvDataset(testing::SmallArm7Dataset(), path);
  std::vector<std::string> lines = Lines(testing::ReadBytes(path));
  edit(lines);
  testing::WriteBytes(path, Join(lines));
  try {
    ReadCsvDataset(path);
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "the damaged file was accepted";
  return "";
}

// Replaces field `column` of line `line`.
void SetField(std::vector<std::string>& lines, size_t line, size_t column,
              const std::string& value) {
  std::vector<std::string> fields;
  std::istringstream in(lines[line]);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  fields.at(column) = value;
  std::string joined;
  for (size_t i = 0; i < fields.size(); ++i) joined += (i ? "," : "") + fields[i];
  lines[line] = joined;
}

TEST(CsvDatasetIo, RoundTripIsBitExact) {
  TempDir dir;
  const Dataset d = testing::SmallArm7Dataset();
  WriteCsvDataset(d, dir / "d.csv");
  EXPECT_TRUE(testing::BitIdentical(d, ReadCsvDataset(dir / "d.csv")));
}

TEST(CsvDatasetIo, RoundTripKeepsExtremeDoubles) {
  TempDir dir;
  Dataset d = testing::SmallArm7Dataset();
  d.episodes[0].states(0, 0) = 0.1 + 0.2;
  d.episodes[0].states(1, 0) = std::numeric_limits<double>::denorm_min();
  d.episodes[0].states(2, 0) = -std::numeric_limits<double>::max();
  d.episodes[0].states(3, 0) = 1.0 / 3.0;
  WriteCsvDataset(d, dir / "d.csv");
  EXPECT_TRUE(testing::BitIdentical(d, ReadCsvDataset(dir / "d.csv")));
}

TEST(CsvDatasetIo, HeaderNamesEveryColumn) {
  TempDir dir;
  WriteCsvDataset(testing::SmallArm7Dataset(), dir / "d.csv");
  const auto lines = Lines(testing::ReadBytes(dir / "d.csv"));
  ASSERT_GE(lines.size(), 4u);
  EXPECT_EQ(lines[2].rfind("episode,operator,task,step,phase,state.joint0,", 0), 0u);
  EXPECT_NE(lines[2].find("next_state.joint6,command.goal0"), std::string::npos);
  EXPECT_EQ(lines.size(), 3u + 3 * 2 * 2 * 24);  // one row per transition
}

TEST(CsvDatasetIo, RejectsEmptyFile) {
  TempDir dir;
  testing::WriteBytes(dir / "e.csv", "");
  try {
    ReadDataset(dir / "e.csv");
    FAIL();
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), DatasetErrorKind::kEmptyFile);
  }
}

TEST(CsvDatasetIo, RejectsHeaderWithoutRows) {
  ExpectRejected([](auto& lines) { lines.resize(3); }, DatasetErrorKind::kEmptyFile);
}

TEST(CsvDatasetIo, RejectsForeignCsv) {
  ExpectRejected([](auto& lines) { lines[0] = "a,b,c"; }, DatasetErrorKind::kWrongFormat);
}

TEST(CsvDatasetIo, RejectsNewerFormatVersion) {
  ExpectRejected([](auto& lines) { lines[0] = "# hpn.dataset format_version=2"; },
                 DatasetErrorKind::kWrongFormat);
}

TEST(CsvDatasetIo, RejectsMissingMetadataKey) {
  const std::string message = ExpectRejected(
      [](auto& lines) {
        const size_t at = lines[1].find("\"task_names\"");
        lines[1].replace(at, 12, "\"task_nomen\"");
      },
      DatasetErrorKind::kMissingField);
  EXPECT_NE(message.find("task_names"), std::string::npos);
}

TEST(CsvDatasetIo, RejectsMissingColumn) {
  const std::string message = ExpectRejected(
      [](auto& lines) { lines[2] = lines[2].substr(0, lines[2].rfind(',')); },
      DatasetErrorKind::kMissingField);
  EXPECT_NE(message.find("command.goal3"), std::string::npos) << message;
}

TEST(CsvDatasetIo, RejectsRowWithWrongFieldCount) {
  const std::string message = ExpectRejected(
      [](auto& lines) { lines[10] += ",0.5"; }, DatasetErrorKind::kDimensionMismatch);
  EXPECT_NE(message.find("row 11"), std::string::npos) << message;
}

TEST(CsvDatasetIo, RejectsTruncatedFile) {
  // Cut in the middle of a row, as an interrupted copy would.
  ExpectRejected([](auto& lines) {
                   lines.back() = lines.back().substr(0, lines.back().size() / 2);
                 },
                 DatasetErrorKind::kDimensionMismatch);
}

TEST(CsvDatasetIo, RejectsNaNAndNamesLineAndColumn) {
  const std::string message = ExpectRejected(
      [](auto& lines) { SetField(lines, 7, 5 + 7 + 1, "nan"); },
      DatasetErrorKind::kNonFinite);
  EXPECT_NE(message.find("row 8"), std::string::npos) << message;
  EXPECT_NE(message.find("action.joint1_velocity"), std::string::npos) << message;
}

TEST(CsvDatasetIo, RejectsInfinity) {
  ExpectRejected([](auto& lines) { SetField(lines, 4, 6, "inf"); },
                 DatasetErrorKind::kNonFinite);
}

TEST(CsvDatasetIo, RejectsUnparsableNumber) {
  ExpectRejected([](auto& lines) { SetField(lines, 4, 6, "0.3x"); },
                 DatasetErrorKind::kCorrupted);
}

TEST(CsvDatasetIo, RejectsUnknownOperator) {
  ExpectRejected(
      [](auto& lines) {
        for (size_t i = 3; i < lines.size(); ++i) {
          if (lines[i].rfind("0,", 0) == 0) SetField(lines, i, 1, "9");
        }
      },
      DatasetErrorKind::kUnknownId);
}

TEST(CsvDatasetIo, RejectsUnknownTask) {
  ExpectRejected(
      [](auto& lines) {
        for (size_t i = 3; i < lines.size(); ++i) {
          if (lines[i].rfind("1,", 0) == 0) SetField(lines, i, 2, "7");
        }
      },
      DatasetErrorKind::kUnknownId);
}

TEST(CsvDatasetIo, RejectsDimensionMismatchBetweenMetadataAndColumns) {
  // The metadata names a fifth command dimension the columns do not have.
  const std::string message = ExpectRejected(
      [](auto& lines) {
        size_t at = lines[1].find("\"goal3\"");
        lines[1].insert(at + 7, ",\"goal4\"");
        at = lines[1].find("\"command_units\":[");
        lines[1].insert(at + 17, "\"rad\",");
      },
      DatasetErrorKind::kMissingField);
  EXPECT_NE(message.find("command.goal4"), std::string::npos) << message;
}

}  // namespace
}  // namespace hpn
