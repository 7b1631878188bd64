// CSV-only checks: the header, the columns and the text of numbers and ids. The checks
// both formats share run in the typed suite DatasetFileIo (hdf5_dataset_io_test.cc).
#include <functional>

#include <gtest/gtest.h>

#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "test_util.h"

namespace hpn {
namespace {

using testing::SmallArm7CsvLine;
using testing::TempDir;

// Writes a valid CSV, edits its lines, expects `kind`; returns the error.
DatasetError ExpectRejected(const std::function<void(std::vector<std::string>&)>& edit,
                            DatasetErrorKind kind) {
  TempDir dir;
  const auto path = dir / "d.csv";
  WriteCsvDataset(testing::SmallArm7Dataset(), path);
  std::vector<std::string> lines = testing::SplitLines(testing::ReadBytes(path));
  edit(lines);
  testing::WriteBytes(path, testing::JoinLines(lines));
  try {
    ReadCsvDataset(path);
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    return e;
  }
  ADD_FAILURE() << "the damaged file was accepted";
  return DatasetError(DatasetErrorKind::kIo, {}, "accepted");
}

// Columns before the first value: episode, operator, task, step, phase, success.
constexpr int kIdColumns = 6;

// The error for value `text` in the second state column of line 5.
DatasetError ExpectValueRejected(const std::string& text, DatasetErrorKind kind) {
  return ExpectRejected([&](auto& lines) { testing::SetCsvField(lines[4], kIdColumns + 1, text); }, kind);
}

std::string Message(const DatasetError& e) { return e.what(); }

// An edit that replaces `from` with `to` in the metadata line.
std::function<void(std::vector<std::string>&)> InMetadata(const std::string& from,
                                                          const std::string& to) {
  return [=](std::vector<std::string>& lines) {
    lines[1].replace(lines[1].find(from), from.size(), to);
  };
}

TEST(CsvDatasetIo, HeaderNamesEveryColumn) {
  TempDir dir;
  WriteCsvDataset(testing::SmallArm7Dataset(), dir / "d.csv");
  const auto lines = testing::SplitLines(testing::ReadBytes(dir / "d.csv"));
  ASSERT_GE(lines.size(), 4u);
  EXPECT_EQ(lines[2].rfind("episode,operator,task,step,phase,success,state.joint0,", 0), 0u);
  EXPECT_NE(lines[2].find("next_state.joint6,command.goal0"), std::string::npos);
  EXPECT_EQ(lines.size(), 3u + 3 * 2 * 2 * 24);  // one row per transition
}

TEST(CsvDatasetIo, RejectsHeaderWithoutRows) {
  ExpectRejected([](auto& lines) { lines.resize(3); }, DatasetErrorKind::kEmptyFile);
}

TEST(CsvDatasetIo, RejectsForeignCsv) {
  ExpectRejected([](auto& lines) { lines[0] = "a,b,c"; }, DatasetErrorKind::kWrongFormat);
}

TEST(CsvDatasetIo, RejectsMissingMetadataKey) {
  const DatasetError e =
      ExpectRejected(InMetadata("\"task_names\"", "\"task_nomen\""), DatasetErrorKind::kMissingField);
  EXPECT_NE(Message(e).find("task_names"), std::string::npos);
}

TEST(CsvDatasetIo, RejectsMissingColumn) {
  const DatasetError e = ExpectRejected(
      [](auto& lines) { lines[2] = lines[2].substr(0, lines[2].rfind(',')); },
      DatasetErrorKind::kMissingField);
  EXPECT_NE(Message(e).find("command.goal3"), std::string::npos) << e.what();
}

TEST(CsvDatasetIo, RejectsRowWithWrongFieldCount) {
  const DatasetError e = ExpectRejected([](auto& lines) { lines[10] += ",0.5"; },
                                        DatasetErrorKind::kDimensionMismatch);
  EXPECT_NE(Message(e).find("row 11"), std::string::npos) << e.what();
}

TEST(CsvDatasetIo, RejectsTruncatedFile) {
  // Cut in the middle of a row, as an interrupted copy would.
  ExpectRejected([](auto& lines) {
                   lines.back() = lines.back().substr(0, lines.back().size() / 2);
                 },
                 DatasetErrorKind::kDimensionMismatch);
}

TEST(CsvDatasetIo, RejectsNaNAndNamesLineAndColumn) {
  const DatasetError e = ExpectRejected(
      [](auto& lines) { testing::SetCsvField(lines[7], kIdColumns + 7 + 1, "nan"); },
      DatasetErrorKind::kNonFinite);
  EXPECT_NE(Message(e).find("row 8"), std::string::npos) << e.what();
  EXPECT_NE(Message(e).find("action.joint1_velocity"), std::string::npos) << e.what();
  EXPECT_NE(Message(e).find("'nan' is non-finite"), std::string::npos) << e.what();
}

TEST(CsvDatasetIo, SaysInfinityTextIsNonFinite) {
  for (const char* text : {"inf", "-inf", "infinity", "NaN"}) {
    const DatasetError e = ExpectValueRejected(text, DatasetErrorKind::kNonFinite);
    EXPECT_NE(Message(e).find("is non-finite"), std::string::npos) << e.what();
    EXPECT_EQ(Message(e).find("not a number"), std::string::npos) << e.what();
  }
}

TEST(CsvDatasetIo, SaysAnOverflowingValueOverflowsADouble) {
  for (const char* text : {"1e999", "-1e999", "1000e306", "0.001e312"}) {
    const DatasetError e = ExpectValueRejected(text, DatasetErrorKind::kNonFinite);
    EXPECT_NE(Message(e).find("overflows a double"), std::string::npos) << e.what();
    EXPECT_EQ(Message(e).find("not a number"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().field, "state.joint1");
    EXPECT_EQ(e.where().row, 5);
  }
}

TEST(CsvDatasetIo, SaysAnUnderflowingValueUnderflowsADouble) {
  for (const char* text : {"1e-999", "0.0001e-321", "2e-324"}) {
    const DatasetError e = ExpectValueRejected(text, DatasetErrorKind::kCorrupted);
    EXPECT_NE(Message(e).find("underflows a double"), std::string::npos) << e.what();
  }
}

TEST(CsvDatasetIo, RejectsUnparsableNumber) {
  const DatasetError e = ExpectValueRejected("0.3x", DatasetErrorKind::kCorrupted);
  EXPECT_NE(Message(e).find("'0.3x' is not a number"), std::string::npos) << e.what();
}

TEST(CsvDatasetIo, SaysAnIntegerOutOfRangeIsOutOfRange) {
  const DatasetError e = ExpectRejected(
      [](auto& lines) { testing::SetCsvField(lines[4], 3, "99999999999999999999"); },
      DatasetErrorKind::kCorrupted);
  EXPECT_NE(Message(e).find("outside the range of a 64-bit integer"), std::string::npos)
      << e.what();
  EXPECT_EQ(e.where().field, "step");
}

TEST(CsvDatasetIo, ReportsAnUnknownTaskOnOneRowAgainstTheTaskColumn) {
  // Only a later row of episode 1 is damaged: the reader used to call this an operator
  // change, in column 'operator'.
  const DatasetError e = ExpectRejected(
      [](auto& lines) { testing::SetCsvField(lines.at(SmallArm7CsvLine(1, 9)), 2, "7"); },
      DatasetErrorKind::kUnknownId);
  EXPECT_EQ(e.where().field, "task") << e.what();
  EXPECT_EQ(e.where().row, static_cast<int64_t>(SmallArm7CsvLine(1, 9)) + 1) << e.what();
  EXPECT_NE(Message(e).find("task id 7 is not among the 2 tasks"), std::string::npos) << e.what();
}

TEST(CsvDatasetIo, ReportsAnUnknownOperatorOnOneRowAgainstTheOperatorColumn) {
  const DatasetError e = ExpectRejected(
      [](auto& lines) { testing::SetCsvField(lines.at(SmallArm7CsvLine(2, 3)), 1, "-4"); },
      DatasetErrorKind::kUnknownId);
  EXPECT_EQ(e.where().field, "operator") << e.what();
}

TEST(CsvDatasetIo, ReportsATaskChangeWithinAnEpisodeAgainstTheTaskColumn) {
  // Episode 0 has task 0; task 1 exists, but not for this episode.
  const DatasetError e = ExpectRejected(
      [](auto& lines) { testing::SetCsvField(lines.at(SmallArm7CsvLine(0, 12)), 2, "1"); },
      DatasetErrorKind::kCorrupted);
  EXPECT_EQ(e.where().field, "task") << e.what();
  EXPECT_EQ(e.where().episode, 0) << e.what();
}

TEST(CsvDatasetIo, RejectsARepeatedRow) {
  // A row pasted twice, as a careless merge would.
  const DatasetError e = ExpectRejected(
      [](auto& lines) {
        const size_t at = SmallArm7CsvLine(3, 10);
        lines.insert(lines.begin() + at + 1, lines[at]);
      },
      DatasetErrorKind::kCorrupted);
  EXPECT_EQ(e.where().field, "step") << e.what();
  EXPECT_EQ(e.where().row, static_cast<int64_t>(SmallArm7CsvLine(3, 10)) + 2) << e.what();
}

TEST(CsvDatasetIo, RejectsDimensionMismatchBetweenMetadataAndColumns) {
  // The metadata names a fifth command dimension the columns do not have.
  const DatasetError e = ExpectRejected(
      [](auto& lines) {
        size_t at = lines[1].find("\"goal3\"");
        lines[1].insert(at + 7, ",\"goal4\"");
        at = lines[1].find("\"command_units\":[");
        lines[1].insert(at + 17, "\"rad\",");
      },
      DatasetErrorKind::kMissingField);
  EXPECT_NE(Message(e).find("command.goal4"), std::string::npos) << e.what();
}

TEST(CsvDatasetIo, RejectsAFloatWhereTheMetadataHasAnInteger) {
  // JSON 1e30 would be cast to int, which is undefined behaviour.
  const DatasetError e = ExpectRejected(
      InMetadata("\"format_version\":" + std::to_string(kDatasetFormatVersion), "\"format_version\":1e30"), DatasetErrorKind::kCorrupted);
  EXPECT_EQ(e.where().field, "metadata.format_version") << e.what();
}

TEST(CsvDatasetIo, SuccessIsOneZeroOrEmptyAndOnePerEpisode) {
  const DatasetError bad = ExpectRejected([](auto& lines) { testing::SetCsvField(lines[4], 5, "yes"); },
                                          DatasetErrorKind::kCorrupted);
  EXPECT_EQ(bad.where().field, "success") << bad.what();
  // Line 4 is an episode's first row, line 5 its second.
  const DatasetError mixed = ExpectRejected([](auto& lines) { testing::SetCsvField(lines[4], 5, "1"); },
                                            DatasetErrorKind::kCorrupted);
  EXPECT_NE(Message(mixed).find("differs from the episode's first row"), std::string::npos) << mixed.what();
}

}  // namespace
}  // namespace hpn
