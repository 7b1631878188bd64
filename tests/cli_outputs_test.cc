// Where the hpn tool's outputs land: standard output for "-" and /dev/stdout, through a
// symlink, never over a directory or a FIFO, and never half-written when a write fails.
// Also the edge cases a report must survive: one operator, a model trained elsewhere,
// progress in a log.
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "cli_util.h"
#include "test_util.h"

namespace hpn {
namespace {

using testing::ReadBytes;
using testing::Result;
using testing::RunCommand;
using testing::RunHpn;
using testing::kSmallWorld;
using testing::kToolPath;
using testing::TempDir;

size_t CountEntries(const std::filesystem::path& dir) {
  return std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator());
}

TEST(CliOutputs, DashWritesCsvToStdoutAndTheSummaryToStderr) {
  TempDir dir;
  const Result r = RunCommand("(cd " + dir.path().string() + " && " + kToolPath + " generate " + kSmallWorld +
                              " --out - > data.csv 2> summary.txt)");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "-"));
  EXPECT_EQ(ReadBytes(dir / "data.csv").rfind("# hpn", 0), 0u) << ReadBytes(dir / "data.csv").substr(0, 80);
  EXPECT_NE(ReadBytes(dir / "summary.txt").find("wrote"), std::string::npos);
  // What went to stdout is the dataset that a file would hold, byte for byte.
  ASSERT_EQ(RunHpn("generate " + kSmallWorld + " -q --out " + (dir / "file.csv").string()).exit_code, 0);
  EXPECT_EQ(ReadBytes(dir / "data.csv"), ReadBytes(dir / "file.csv"));
}

// The difficulty flags: a preset, knobs over it, recorded where hpn info shows them.
TEST(CliOutputs, GeneratePresetsAreRecordedAndShownByInfo) {
  TempDir dir;
  const std::string file = (dir / "d.h5").string();
  ASSERT_EQ(RunHpn("generate " + kSmallWorld + " -q --preset droid-like --process-noise 0.02 --out " + file).exit_code, 0);
  const Result info = RunHpn("info " + file + " --json");
  ASSERT_EQ(info.exit_code, 0) << info.out;
  const nlohmann::json d = nlohmann::json::parse(info.out)["difficulty"];
  EXPECT_EQ(d["habit_preset"], "subtle");
  EXPECT_EQ(d["preset"], "custom");  // droid-like's process noise was overridden
  EXPECT_EQ(d["process_noise"].get<double>(), 0.02);
  EXPECT_GT(d["state_noise"].get<double>(), 0.0);
  const Result text = RunHpn("info " + file);
  EXPECT_NE(text.out.find("habit preset subtle"), std::string::npos) << text.out;
  // A bad knob names its flag; the stack world refuses arm7's knobs.
  const Result bad = RunHpn("generate " + kSmallWorld + " --habit-spread 2 --out " + file);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.out.find("--habit-spread is 2"), std::string::npos) << bad.out;
  EXPECT_EQ(RunHpn("generate --world stack --habit-preset subtle --out " + file).exit_code, 2);
}

TEST(CliOutputs, DevStdoutIsWrittenToNotReplaced) {
  TempDir dir;
  const bool was_link = std::filesystem::is_symlink("/dev/stdout");
  const Result r = RunCommand(kToolPath + " generate " + kSmallWorld + " -q --out /dev/stdout > " + (dir / "d.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(std::filesystem::is_symlink("/dev/stdout"), was_link);
  EXPECT_FALSE(std::filesystem::is_regular_file(std::filesystem::symlink_status("/dev/stdout")));
  EXPECT_EQ(RunHpn("info " + (dir / "d.csv").string()).exit_code, 0);
}

TEST(CliOutputs, SymlinkIsWrittenThrough) {
  TempDir dir;
  testing::WriteBytes(dir / "real.csv", "old");
  std::filesystem::create_symlink("real.csv", dir / "link.csv");
  ASSERT_EQ(RunHpn("generate " + kSmallWorld + " -q --out " + (dir / "link.csv").string()).exit_code, 0);
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.csv"));
  EXPECT_EQ(ReadBytes(dir / "real.csv").rfind("# hpn", 0), 0u);
  EXPECT_EQ(CountEntries(dir.path()), 2u);
}

TEST(CliOutputs, DirectoryAndFifoAreRefusedBeforeAnyWork) {
  TempDir dir;
  std::filesystem::create_directory(dir / "adir");
  ASSERT_EQ(::mkfifo((dir / "fifo.csv").c_str(), 0600), 0);
  for (const std::string target : {"adir", "fifo.csv"}) {
    // `timeout`: opening a FIFO for writing would block forever.
    const Result r = RunCommand("timeout 60 " + kToolPath + " generate " + kSmallWorld + " --out " + (dir / target).string());
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("--out"), std::string::npos) << r.out;
    EXPECT_EQ(testing::CountLines(r.out), 1u) << r.out;
  }
  EXPECT_TRUE(std::filesystem::is_directory(dir / "adir"));
  EXPECT_EQ(CountEntries(dir / "adir"), 0u);
  EXPECT_EQ(CountEntries(dir.path()), 2u);
}

// A write that fails part-way (a file-size limit: the kernel refuses to grow the file past
// 8 KiB) is an IO error, exit 1: the old target is intact and no temporary file is left.
TEST(CliOutputs, WriteFailingPartWayLeavesTheOldTargetAndNoTemporary) {
  TempDir dir;
  testing::WriteBytes(dir / "d.csv", "old content");
  const Result r = RunCommand("bash -c 'ulimit -f 8; exec " + kToolPath + " generate " + kSmallWorld + " -q --out " +
                              (dir / "d.csv").string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(testing::CountLines(r.out), 1u) << r.out;
  EXPECT_EQ(ReadBytes(dir / "d.csv"), "old content");
  EXPECT_EQ(CountEntries(dir.path()), 1u);
}

class CliReports : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    ASSERT_EQ(RunHpn("generate " + kSmallWorld + " -q --out " + Path("d.h5")).exit_code, 0);
    ASSERT_EQ(RunHpn("generate --seed 1 --operators 1 --tasks 2 --episodes 3 --steps 30 -q --out " + Path("one.h5"))
                  .exit_code,
              0);
    for (const std::string data : {"d", "one"}) {
      ASSERT_EQ(RunHpn("train dynamics --data " + Path(data + ".h5") + " --hidden 8 --epochs 3 -q --out " +
                       Path(data + "_f.json"))
                    .exit_code,
                0);
      ASSERT_EQ(RunHpn("train habit --data " + Path(data + ".h5") + " --hidden 8 --epochs 3 -q --out " +
                       Path(data + "_g.json"))
                    .exit_code,
                0);
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Path(const std::string& name) { return (*dir_ / name).string(); }
  static std::string Score(const std::string& data, const std::string& models, const std::string& rest) {
    return "score --data " + Path(data + ".h5") + " --dynamics " + Path(models + "_f.json") + " --habits " +
           Path(models + "_g.json") + " --candidates 8 --trials 6 " + rest;
  }
  static TempDir* dir_;
};
TempDir* CliReports::dir_ = nullptr;

TEST_F(CliReports, ReportToStdoutIsJsonAndTheSummaryGoesToStderr) {
  const Result r = RunCommand("(" + kToolPath + " " + Score("d", "d", "--out -") + " 2>/dev/null)");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["hpn_format"], "hpn.report.score");
  EXPECT_TRUE(report["format_version"].is_number_integer());
}

TEST_F(CliReports, OneOperatorLeavesTheWinRateUndefinedNotAnError) {
  const Result r = RunHpn(Score("one", "one", "--out " + Path("one.json")));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  // The summary's win-rate row prints n/a as its mean.
  const size_t row = r.out.find("win rate (correct vs wrong prior)");
  ASSERT_NE(row, std::string::npos) << r.out;
  EXPECT_NE(r.out.substr(row, r.out.find('\n', row) - row).find("n/a"), std::string::npos) << r.out;
  const nlohmann::json report = testing::ReadJsonFile(Path("one.json"));
  EXPECT_TRUE(report["win_rate"].is_null());
  EXPECT_TRUE(report["mass_gt"]["wrong_habit"].is_null());
  EXPECT_TRUE(report["std"]["win_rate"].is_null());  // one seed: no spread either
}

TEST_F(CliReports, AModelTrainedOnOtherDataGetsAOneLineWarning) {
  // f from the three-operator world scored on the one-operator world: the dimensions fit
  // (same arm), so it is scored, with a warning naming both worlds.
  const Result r = RunHpn("score --data " + Path("one.h5") + " --dynamics " + Path("d_f.json") + " --habits " +
                          Path("one_g.json") + " --candidates 8 --trials 6 -q --out " + Path("w.json"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  // Every warning is one line: this one, and the calibration guard's where f's noise
  // model does not cover the other world's transitions.
  size_t warnings = 0;
  for (size_t at = r.out.find("hpn score: warning: "); at != std::string::npos;
       at = r.out.find("hpn score: warning: ", at + 1)) {
    ++warnings;
  }
  EXPECT_GE(warnings, 1u) << r.out;
  EXPECT_EQ(testing::CountLines(r.out), warnings) << r.out;
  EXPECT_NE(r.out.find("was trained on arm7 (seed 1, 3 operators) but the data is arm7 (seed 1, 1 operator)"),
            std::string::npos)
      << r.out;
}

TEST_F(CliReports, ProgressInALogIsPlainLinesWithADoneLine) {
  // stderr is a pipe here, not a terminal.
  const Result r = RunHpn("train dynamics --data " + Path("d.h5") + " --hidden 8 --epochs 3 --out " + Path("f2.json"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("train f: done, 3/3"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find('\r'), std::string::npos) << r.out;
  const Result quiet = RunHpn("train dynamics --data " + Path("d.h5") + " --hidden 8 --epochs 3 -q --out " +
                              Path("f3.json"));
  EXPECT_EQ(quiet.out, "");
}

}  // namespace
}  // namespace hpn
