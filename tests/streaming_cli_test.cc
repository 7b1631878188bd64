// hpn score reads --data a chunk at a time: on a corpus four times the --max-memory
// budget, its peak RSS stays within what it held on a tiny corpus, plus the budget, plus
// the candidate pools the report states (plus an allowance for the pools' indexes and
// HDF5's caches), and below a read of the whole corpus at once.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_util.h"
#include "test_util.h"

extern char** environ;

namespace hpn {
namespace {

using testing::ReadJsonFile;
using testing::RunHpn;

// The tool run with `arguments` (split at spaces), its output discarded: its exit code
// and peak resident set (bytes), as the kernel accounts it to the child (wait4).
std::pair<int, int64_t> PeakRss(const std::string& arguments) {
  std::vector<std::string> words = {HPN_TOOL_PATH};
  for (size_t at = 0; at < arguments.size();) {
    const size_t space = arguments.find(' ', at);
    words.push_back(arguments.substr(at, space - at));
    at = space == std::string::npos ? arguments.size() : space + 1;
  }
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return {-1, 0};
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, int64_t{usage.ru_maxrss} * 1024};
}

TEST(StreamingScore, PeakMemoryIsTheBudgetAndThePoolsNotTheCorpus) {
  const testing::TempDir dir;
  const auto path = [&](const std::string& name) { return (dir / name).string(); };
  const std::string world = "--seed 5 --operators 3 --tasks 2 --steps 200 -q";
  ASSERT_EQ(RunHpn("generate " + world + " --episodes 2 --out " + path("tiny.h5")).exit_code, 0);
  ASSERT_EQ(RunHpn("generate " + world + " --episodes 130 --out " + path("big.h5")).exit_code, 0);
  ASSERT_EQ(RunHpn("train dynamics --data " + path("tiny.h5") + " --hidden 16 --epochs 2 -q --out " + path("f.json"))
                .exit_code,
            0);
  ASSERT_EQ(
      RunHpn("train habit --data " + path("tiny.h5") + " --hidden 8 --epochs 2 -q --out " + path("g.json")).exit_code,
      0);
  constexpr int64_t kBudget = int64_t{8} << 20;
  ASSERT_GE(static_cast<int64_t>(std::filesystem::file_size(path("big.h5"))), 4 * kBudget);
  const auto score = [&](const std::string& data, const std::string& budget, const std::string& out) {
    return "score --data " + path(data) + " --dynamics " + path("f.json") + " --habits " + path("g.json") +
           " --trials 200 -q --max-memory " + budget + " --out " + path(out);
  };
  const auto [tiny_code, tiny_rss] = PeakRss(score("tiny.h5", "8M", "tiny.json"));
  const auto [chunked_code, chunked_rss] = PeakRss(score("big.h5", "8M", "chunked.json"));
  const auto [whole_code, whole_rss] = PeakRss(score("big.h5", "1G", "whole.json"));
  ASSERT_EQ(tiny_code, 0);
  ASSERT_EQ(chunked_code, 0);
  ASSERT_EQ(whole_code, 0);
  const nlohmann::json report = ReadJsonFile(path("chunked.json"));
  const int64_t pools = report["pool_bytes"].get<int64_t>();
  // The pools are the corpus's transitions: most of this states-only file.
  EXPECT_GT(pools, 4 * kBudget / 2);
  // Beside the budget and the pools: the sampler's indexes over the pools (transitions by
  // task and phase, the trial targets, the motion medians' copies: about 40 bytes a
  // transition against the pools' 228), HDF5's caches (metadata up to 4 MiB), and the
  // allocator's freed pages, up to about one more chunk. Measured: 18 MiB beyond budget
  // and pools here, 50 MiB with a 32 MiB budget and 115 MiB of pools.
  const int64_t allowance = kBudget + pools / 4 + (int64_t{16} << 20);
  EXPECT_LE(chunked_rss - tiny_rss, kBudget + pools + allowance)
      << "tiny " << tiny_rss << ", chunked " << chunked_rss << ", pools " << pools;
  // Reading the corpus at once holds a second copy of it while the pools fill.
  EXPECT_GE(whole_rss - chunked_rss, pools / 3) << "whole " << whole_rss << ", chunked " << chunked_rss;
  // And the report is the same: the budget moves memory, never a figure.
  EXPECT_EQ(ReadJsonFile(path("whole.json")), report);
}

}  // namespace
}  // namespace hpn
