// The hpn tool's outputs under faults: a full disk (a file-size limit) while each writer
// writes over an existing file, an output flag naming one of the command's inputs, a
// dangling symlink as the output, and SIGTERM / SIGINT in the middle of a large write.
// Nothing is lost: the old file keeps its bytes, and no temporary file is left behind.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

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

std::vector<std::string> Temporaries(const std::filesystem::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.path().filename().string().find(".tmp.") != std::string::npos) found.push_back(entry.path().string());
  }
  return found;
}

class CliFaults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    ASSERT_EQ(RunHpn("generate " + kSmallWorld + " -q --out " + Path("d.h5")).exit_code, 0);
    ASSERT_EQ(RunHpn("train dynamics --data " + Path("d.h5") + " --hidden 8 --epochs 2 -q --out " + Path("f.json"))
                  .exit_code,
              0);
    ASSERT_EQ(
        RunHpn("train habit --data " + Path("d.h5") + " --hidden 8 --epochs 2 -q --out " + Path("g.json")).exit_code,
        0);
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Path(const std::string& name) { return (*dir_ / name).string(); }

  static TempDir* dir_;
};
TempDir* CliFaults::dir_ = nullptr;

// Each writer, over an existing file, under a file-size limit its new content exceeds:
// the kernel refuses to grow the temporary file (EFBIG; the tool ignores SIGXFSZ), the
// write fails with one line and exit 1, and the old file keeps every byte.
TEST_F(CliFaults, FullDiskLeavesEveryWritersOldFileAndNoTemporary) {
  struct Writer {
    std::string name, command, out;  // command ends in --out, `out` is appended
    int limit_kib;
  };
  const std::string data = " --data " + Path("d.h5");
  const std::string big = "generate --seed 2 --operators 3 --tasks 2 --episodes 6 --steps 60 -q";
  const std::vector<Writer> writers = {
      // HDF5: a limit the file's first blocks cross, and the 200 KiB of issue 32 (once a
      // truncated file renamed over the old one, then a crash in HDF5).
      {"HDF5 dataset, 8 KiB", big + " --out", "old.h5", 8},
      {"HDF5 dataset, 200 KiB", big + " --out", "old.h5", 200},
      {"CSV dataset", big + " --out", "old.csv", 8},
      {"model file", "train dynamics" + data + " --hidden 16 --epochs 1 -q --out", "old_model.json", 4},
      {"report JSON", "assign" + data + " --habits " + Path("g.json") + " -q --out", "old_report.json", 1},
      {"rendered frames HDF5",
       "generate --seed 2 --operators 1 --tasks 1 --episodes 2 --steps 20 --render cam0 --image-size 32 -q --out",
       "old_frames.h5", 24},
  };
  for (const Writer& w : writers) {
    TempDir dir;
    const std::filesystem::path out = dir / w.out;
    // The old file: a real one of the same kind would do as well; these bytes are known.
    const std::string old = "the old " + w.name + ", which must survive\n" + std::string(3000, 'x');
    testing::WriteBytes(out, old);
    const Result r = RunCommand("bash -c 'ulimit -f " + std::to_string(w.limit_kib) + "; exec " + kToolPath + " " +
                                w.command + " " + out.string() + "'");
    EXPECT_EQ(r.exit_code, 1) << w.name << ": " << r.out;
    EXPECT_EQ(testing::CountLines(r.out), 1u) << w.name << ": " << r.out;
    EXPECT_NE(r.out.find(out.string()), std::string::npos) << w.name << ": " << r.out;
    EXPECT_EQ(ReadBytes(out), old) << w.name;
    EXPECT_EQ(Temporaries(dir.path()), std::vector<std::string>{}) << w.name;
  }
}

// The same writers with room to write: the limit above is what made them fail.
TEST_F(CliFaults, TheSameWritesSucceedWithoutTheLimit) {
  TempDir dir;
  testing::WriteBytes(dir / "old.h5", "old");
  ASSERT_EQ(RunHpn("generate --seed 2 --operators 3 --tasks 2 --episodes 6 --steps 60 -q --out " +
                   (dir / "old.h5").string())
                .exit_code,
            0);
  EXPECT_GT(std::filesystem::file_size(dir / "old.h5"), 200u * 1024u);
  EXPECT_EQ(RunHpn("info " + (dir / "old.h5").string()).exit_code, 0);
}

// --out naming a file the command reads, by its path, another spelling of it, a symlink
// or a hard link, is a usage error before any work; the input keeps its bytes.
TEST_F(CliFaults, AnOutputNamingAnInputIsRefused) {
  TempDir dir;
  std::filesystem::copy_file(Path("d.h5"), dir / "d.h5");
  std::filesystem::copy_file(Path("f.json"), dir / "f.json");
  std::filesystem::create_symlink(dir / "d.h5", dir / "link.h5");
  std::filesystem::create_hard_link(dir / "f.json", dir / "hard.json");
  const std::string d = (dir / "d.h5").string(), f = (dir / "f.json").string();
  const std::string d_bytes = ReadBytes(d), f_bytes = ReadBytes(f);
  const std::string score = "score --data " + d + " --dynamics " + f + " --habits " + Path("g.json") +
                            " --trials 20 --seeds 0 -q";
  struct Case {
    std::string command, flags;  // the output flag and the input it aliases, as named in the message
  };
  const std::vector<Case> cases = {
      {"train dynamics --data " + d + " --hidden 8 --epochs 1 -q --out " + d, "--out and --data"},
      {"train dynamics --data " + d + " --hidden 8 --epochs 1 -q --out " + (dir / "." / "d.h5").string(),
       "--out and --data"},
      {"train habit --data " + d + " --hidden 8 --epochs 1 -q --out " + (dir / "link.h5").string(),
       "--out and --data"},
      {score + " --out " + f, "--out and --dynamics"},
      {score + " --out " + (dir / "hard.json").string(), "--out and --dynamics"},
      {score + " --out " + (dir / "r.json").string() + " --trials-csv " + d, "--trials-csv and --data"},
  };
  for (const Case& c : cases) {
    const Result r = RunHpn(c.command);
    EXPECT_EQ(r.exit_code, 2) << c.command << ": " << r.out;
    EXPECT_EQ(testing::CountLines(r.out), 1u) << r.out;
    EXPECT_NE(r.out.find(c.flags + " name the same file"), std::string::npos) << r.out;
  }
  EXPECT_EQ(ReadBytes(d), d_bytes);
  EXPECT_EQ(ReadBytes(f), f_bytes);
  EXPECT_FALSE(std::filesystem::exists(dir / "r.json"));
  EXPECT_EQ(Temporaries(dir.path()), std::vector<std::string>{});
}

// A dangling symlink as --out: the model lands at its target, and the link stays a link.
TEST_F(CliFaults, ADanglingSymlinkOutputIsWrittenThroughToItsTarget) {
  TempDir dir;
  std::filesystem::create_directory(dir / "models");
  std::filesystem::create_symlink("models/f.json", dir / "link.json");
  const Result r = RunHpn("train dynamics --data " + Path("d.h5") + " --hidden 8 --epochs 1 -q --out " +
                          (dir / "link.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.json"));
  ASSERT_TRUE(std::filesystem::is_regular_file(std::filesystem::symlink_status(dir / "models" / "f.json")));
  EXPECT_EQ(testing::ReadJsonFile(dir / "models" / "f.json")["hpn_model"], "dynamics");
}

// A model file edited by hand: a repeated key is refused (nlohmann would keep the last),
// a value of the wrong type is named by file and field, and no message carries the JSON
// library's tags ("[json.exception.type_error.302] ...").
TEST_F(CliFaults, AModelFilesRepeatedKeyOrWrongTypeIsOneLineNamingTheField) {
  TempDir dir;
  const std::string text = ReadBytes(Path("f.json"));
  const auto score_with = [&](const std::string& model_text) {
    testing::WriteBytes(dir / "e.json", model_text);
    return RunHpn("score --data " + Path("d.h5") + " --dynamics " + (dir / "e.json").string() + " --habits " +
                  Path("g.json") + " --trials 20 --seeds 0 -q --out " + (dir / "r.json").string());
  };
  const Result repeated = score_with("{\"state_dim\": -1, " + text.substr(text.find('{') + 1));
  EXPECT_EQ(repeated.exit_code, 1) << repeated.out;
  EXPECT_EQ(testing::CountLines(repeated.out), 1u) << repeated.out;
  EXPECT_NE(repeated.out.find("field 'state_dim'"), std::string::npos) << repeated.out;
  EXPECT_NE(repeated.out.find("appears more than once"), std::string::npos) << repeated.out;

  nlohmann::json model = nlohmann::json::parse(text);
  model["kind"] = 3;
  const Result wrong_type = score_with(model.dump());
  EXPECT_EQ(wrong_type.exit_code, 1) << wrong_type.out;
  EXPECT_NE(wrong_type.out.find("field 'kind'"), std::string::npos) << wrong_type.out;
  // A training record of other types only informs a warning: no warning, no error.
  model = nlohmann::json::parse(text);
  model["training"]["dataset"]["world"] = 5;
  const Result record = score_with(model.dump());
  EXPECT_EQ(record.exit_code, 0) << record.out;
  for (const Result& r : {repeated, wrong_type, record}) {
    EXPECT_EQ(r.out.find("[json.exception"), std::string::npos) << r.out;
  }
}

// Starts the tool on `arguments` (output discarded) and returns its pid.
pid_t StartHpn(const std::string& arguments) {
  const pid_t pid = fork();
  if (pid == 0) {
    ::signal(SIGINT, SIG_DFL);  // as from a terminal, whatever this test inherited
    const std::string command = "exec " + kToolPath + " " + arguments + " > /dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// SIGTERM or SIGINT while a large HDF5 file is being written: the signal is sent as soon
// as the temporary file appears, with the write in flight. The tool must remove the
// temporary file and die of the signal; the old file keeps its bytes.
void ExpectInterruptLeavesNothing(int signal_number, const std::string& generate) {
  TempDir dir;
  const std::filesystem::path out = dir / "big.h5";
  testing::WriteBytes(out, "old");
  const pid_t pid = StartHpn(generate + " -q --out " + out.string());
  ASSERT_GT(pid, 0);
  bool seen = false;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!seen && std::chrono::steady_clock::now() < deadline) {
    seen = !Temporaries(dir.path()).empty();
    if (!seen && waitpid(pid, &status, WNOHANG) == pid) break;  // ended before writing
    if (!seen) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  ASSERT_TRUE(seen) << "the temporary file never appeared";
  ASSERT_EQ(::kill(pid, signal_number), 0);
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  // Killed in flight: a tool that had finished would have exited 0 instead.
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << status << ": the write was over before the signal";
  EXPECT_EQ(WTERMSIG(status), signal_number);
  EXPECT_EQ(Temporaries(dir.path()), std::vector<std::string>{});
  EXPECT_EQ(ReadBytes(out), "old");
}

const std::string kLargeDataset = "generate --seed 4 --operators 4 --tasks 4 --episodes 20 --steps 200";
const std::string kRendered =
    "generate --seed 4 --operators 1 --tasks 1 --episodes 4 --steps 40 --render cam0 --image-size 48";

TEST(CliInterrupts, SigtermDuringALargeHdf5WriteLeavesNoTemporary) {
  ExpectInterruptLeavesNothing(SIGTERM, kLargeDataset);
}
TEST(CliInterrupts, SigintDuringALargeHdf5WriteLeavesNoTemporary) {
  ExpectInterruptLeavesNothing(SIGINT, kLargeDataset);
}
// Frames are rendered while the file is written: the temporary lives for seconds.
TEST(CliInterrupts, SigtermWhileRenderingFramesLeavesNoTemporary) { ExpectInterruptLeavesNothing(SIGTERM, kRendered); }

}  // namespace
}  // namespace hpn
