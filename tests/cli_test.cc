// Runs the hpn tool as a user would: exit codes, one-line errors, outputs.
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_util.h"

namespace hpn {
namespace {

struct Result {
  int exit_code;
  std::string out;  // stdout and stderr together
};

Result RunHpn(const std::string& arguments) {
  const std::string command = std::string(HPN_TOOL_PATH) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  Result result{-1, ""};
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) result.out.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

size_t CountLines(const std::string& text) {
  return std::count(text.begin(), text.end(), '\n');
}

constexpr const char* kSmall = "--operators 3 --tasks 2 --episodes 2 --steps 30";

TEST(Cli, GenerateThenInfoJson) {
  testing::TempDir dir;
  const std::string file = (dir / "d.h5").string();
  const Result gen = RunHpn(std::string("generate --world arm7 --seed 4 --out ") + file + " " + kSmall);
  ASSERT_EQ(gen.exit_code, 0) << gen.out;
  const Result info = RunHpn("info " + file + " --json");
  ASSERT_EQ(info.exit_code, 0) << info.out;
  const nlohmann::json j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["num_operators"], 3);
  EXPECT_EQ(j["num_tasks"], 2);
  EXPECT_EQ(j["num_episodes"], 12);
  EXPECT_EQ(j["num_transitions"], 360);
  EXPECT_EQ(j["seed"], 4);
}

TEST(Cli, GenerateIsByteReproducibleInBothFormats) {
  testing::TempDir dir;
  for (const std::string ext : {".h5", ".csv"}) {
    const std::string a = (dir / ("a" + ext)).string(), b = (dir / ("b" + ext)).string();
    ASSERT_EQ(RunHpn("generate --seed 9 --out " + a + " " + kSmall).exit_code, 0);
    ASSERT_EQ(RunHpn("generate --seed 9 --out " + b + " " + kSmall).exit_code, 0);
    EXPECT_EQ(testing::ReadBytes(a), testing::ReadBytes(b)) << ext;
  }
}

TEST(Cli, InfoTextListsOperatorsAndTasks) {
  testing::TempDir dir;
  const std::string file = (dir / "d.csv").string();
  ASSERT_EQ(RunHpn("generate --out " + file + " --command coarse " + kSmall).exit_code, 0);
  const Result info = RunHpn("info " + file);
  ASSERT_EQ(info.exit_code, 0) << info.out;
  EXPECT_NE(info.out.find("op2"), std::string::npos);
  EXPECT_NE(info.out.find("task1"), std::string::npos);
  EXPECT_NE(info.out.find("command level coarse"), std::string::npos);
}

TEST(Cli, EveryCommandHasHelp) {
  for (const std::string command : {"", "generate ", "info ", "demo "}) {
    const Result r = RunHpn(command + "--help");
    EXPECT_EQ(r.exit_code, 0) << command << r.out;
    EXPECT_NE(r.out.find("usage: hpn"), std::string::npos) << command;
  }
}

TEST(Cli, ErrorsAreOneLineAndNonZero) {
  testing::TempDir dir;
  const std::string bad = (dir / "bad.h5").string();
  testing::WriteBytes(bad, "not hdf5 at all");
  for (const std::string& arguments : std::vector<std::string>{
           "info " + bad, "info " + (dir / "absent.csv").string(), "generate --out x.txt",
        "generate --world moon --out " + (dir / "m.h5").string(), "generate",
        "generate --out " + (dir / "y.h5").string() + " --operators 0", "frobnicate",
        "generate --out " + (dir / "z.h5").string() + " --command fine"}) {
    const Result r = RunHpn(arguments);
    EXPECT_NE(r.exit_code, 0) << arguments;
    EXPECT_EQ(CountLines(r.out), 1u) << arguments << ": " << r.out;
    EXPECT_NE(r.out.find("error"), std::string::npos) << arguments;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "y.h5"));
}

TEST(Cli, CorruptedFileErrorNamesTheFile) {
  testing::TempDir dir;
  const std::string bad = (dir / "bad.h5").string();
  testing::WriteBytes(bad, std::string(2048, '\0'));
  const Result r = RunHpn("info " + bad);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(bad), std::string::npos) << r.out;
}

}  // namespace
}  // namespace hpn
