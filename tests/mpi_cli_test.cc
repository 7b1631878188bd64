// hpn-mpi under mpiexec (label `mpi`): the report of distributed scoring does not depend
// on the number of ranks, data-parallel training gives one process's model up to the
// order of its sums, rank 0 alone writes, and a failing job ends with one line.
// This program never initialises MPI itself: it runs mpiexec as a user would.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "cli_util.h"
#include "test_util.h"

namespace hpn {
namespace {

using testing::ReadJsonFile;
using testing::Result;
using testing::RunCommand;
using testing::RunHpn;

// As root (CI) mpiexec needs --allow-run-as-root; 3 ranks on 2 cores need --oversubscribe.
// `timeout` turns a hang into a failure (exit 124) instead of a stuck suite, and -k kills
// an mpiexec that outlives the SIGTERM by 10 s.
std::string Mpiexec(int ranks) {
  return "timeout -k 10 300 " + std::string(HPN_MPIEXEC) + " --allow-run-as-root --oversubscribe -n " +
         std::to_string(ranks) + " ";
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Result RunMpi(int ranks, const std::string& arguments) {
  return RunCommand(Mpiexec(ranks) + HPN_MPI_TOOL_PATH + " " + arguments);
}

// The largest |a - b| over the numbers of two model files of the same shape, and the
// largest |a|; their training records are not compared.
void CompareNumbers(const nlohmann::json& a, const nlohmann::json& b, double* max_diff, double* max_abs) {
  ASSERT_EQ(a.type(), b.type());
  if (a.is_object()) {
    for (const auto& [key, value] : a.items()) {
      if (key == "training") continue;  // the record: losses, timings, the rank count
      ASSERT_TRUE(b.contains(key)) << key;
      CompareNumbers(value, b[key], max_diff, max_abs);
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) CompareNumbers(a[i], b[i], max_diff, max_abs);
  } else if (a.is_number()) {
    *max_diff = std::max(*max_diff, std::abs(a.get<double>() - b.get<double>()));
    *max_abs = std::max(*max_abs, std::abs(a.get<double>()));
  } else {
    EXPECT_EQ(a, b);
  }
}

class MpiCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    ASSERT_EQ(RunHpn("generate --seed 3 --operators 3 --tasks 2 --episodes 4 --steps 40 -q --out " + Path("d.h5"))
                  .exit_code,
              0);
    ASSERT_EQ(RunHpn("train dynamics --data " + Path("d.h5") + " --hidden 16 --epochs 3 -q --out " + Path("f.json"))
                  .exit_code,
              0);
    ASSERT_EQ(
        RunHpn("train habit --data " + Path("d.h5") + " --hidden 8 --epochs 3 -q --out " + Path("g.json")).exit_code,
        0);
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Path(const std::string& name) { return (*dir_ / name).string(); }
  static std::string Score(const std::string& out) {
    return "score --data " + Path("d.h5") + " --dynamics " + Path("f.json") + " --habits " + Path("g.json") +
           " --trials 150 --chunk 8 --seeds 0,1 -q --out " + out;
  }

  static testing::TempDir* dir_;
};
testing::TempDir* MpiCli::dir_ = nullptr;

TEST_F(MpiCli, ScoreReportIsTheSameOnOneTwoAndThreeRanks) {
  ASSERT_EQ(RunHpn(Score(Path("s.json"))).exit_code, 0);
  const std::string single = FileBytes(Path("s.json"));
  ASSERT_FALSE(single.empty());
  for (int ranks : {1, 2, 3}) {
    const std::string out = Path("s" + std::to_string(ranks) + ".json");
    const Result r = RunMpi(ranks, Score(out));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    // The score report has no timing field: every byte must agree.
    EXPECT_EQ(FileBytes(out), single) << ranks << " ranks";
  }
}

TEST_F(MpiCli, RankZeroAloneWritesAndPrints) {
  const std::string out = Path("only.json");
  const Result r = RunMpi(3, "train dynamics --data " + Path("d.h5") + " --hidden 8 --epochs 2 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out));
  EXPECT_EQ(ReadJsonFile(out)["training"]["config"]["ranks"], 3);
  for (const auto& entry : std::filesystem::directory_iterator(dir_->path())) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
  // One summary, rank 0's: the line that names the validation MSE appears once.
  ASSERT_NE(r.out.find("validation"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("validation"), r.out.rfind("validation")) << r.out;
}

// Each rank's share of a minibatch sums its own blocks, and the allreduce sums the
// shares: the rounding differs from one process's in the order of those sums.
TEST_F(MpiCli, DataParallelTrainingIsOneProcessUpToRounding) {
  for (const std::string& which : {"dynamics --hidden 32,32", "habit --hidden 16", "habit --hidden 8 --density mixture"}) {
    const std::string train = "train " + which + " --data " + Path("d.h5") + " --epochs 4 -q --out ";
    ASSERT_EQ(RunHpn(train + Path("one.json") + " --threads 1").exit_code, 0);
    for (int ranks : {2, 3}) {
      const Result r = RunMpi(ranks, train + Path("many.json"));
      ASSERT_EQ(r.exit_code, 0) << r.out;
      double max_diff = 0.0, max_abs = 0.0;
      CompareNumbers(ReadJsonFile(Path("one.json")), ReadJsonFile(Path("many.json")), &max_diff, &max_abs);
      EXPECT_GT(max_abs, 0.0);
      // float32 training (the mixture's float64): a few ulps per step, over 4 epochs of Adam.
      EXPECT_LE(max_diff, 1e-4 * max_abs) << which << " on " << ranks << " ranks";
    }
  }
}

// OT-CFM: rank 0 plans every minibatch and broadcasts the pairs, so the pairing is one
// process's; float64 steps differ only in the allreduce's order of additions.
TEST_F(MpiCli, DataParallelOtCfmIsOneProcessUpToRounding) {
  const std::string train =
      "flow train --target moons --source 8gaussians --hidden 16,16 --iterations 300 --checkpoint-every 100 -q --out ";
  ASSERT_EQ(RunHpn(train + Path("flow1.json") + " --threads 1").exit_code, 0);
  const Result r = RunMpi(3, train + Path("flow3.json"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const auto& entry : std::filesystem::directory_iterator(dir_->path())) {  // checkpoints: rank 0's, renamed
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
  nlohmann::json one = ReadJsonFile(Path("flow1.json")), three = ReadJsonFile(Path("flow3.json"));
  EXPECT_EQ(three["training"]["training"]["ranks"], 3);
  double max_diff = 0.0, max_abs = 0.0;
  CompareNumbers(one, three, &max_diff, &max_abs);
  EXPECT_GT(max_abs, 0.0);
  EXPECT_LE(max_diff, 1e-8 * max_abs);
}

// A study's seeded runs spread over the ranks and gathered in seed order: the report is
// one process's, byte for byte.
TEST_F(MpiCli, SeedSweepReportIsTheSameOnOneTwoAndThreeRanks) {
  const auto multistep = [&](const std::string& out) {
    return "multistep --data " + Path("d.h5") + " --dynamics " + Path("f.json") + " --horizons 1,3 --seeds 0,1,2,3 " +
           "-q --out " + out;
  };
  ASSERT_EQ(RunHpn(multistep(Path("m.json"))).exit_code, 0);
  for (int ranks : {2, 3}) {
    const std::string out = Path("m" + std::to_string(ranks) + ".json");
    const Result r = RunMpi(ranks, multistep(out));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(FileBytes(out), FileBytes(Path("m.json"))) << ranks << " ranks";
  }
}

TEST_F(MpiCli, ARankWithABadShardEndsTheJobWithOneLine) {
  const std::string bad = Path("bad.h5");
  std::filesystem::copy_file(Path("d.h5"), bad, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(bad, 2000);  // truncated: HDF5 cannot open it
  // MPMD: rank 0 reads the good file and goes on into the scoring's collectives, rank 1
  // fails on its file.
  const std::string good_run = std::string(HPN_MPI_TOOL_PATH) + " " + Score(Path("x.json"));
  std::string bad_run = good_run;
  bad_run.replace(bad_run.find(Path("d.h5")), Path("d.h5").size(), bad);
  const Result r = RunCommand("timeout 300 " + std::string(HPN_MPIEXEC) + " --allow-run-as-root --oversubscribe -n 1 " +
                              good_run + " : -n 1 " + bad_run);
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_NE(r.exit_code, 124) << "the job hung: " << r.out;
  EXPECT_NE(r.out.find("hpn-mpi score (rank 1 of 2): error: file '" + bad + "'"), std::string::npos) << r.out;
  // That line alone: no other rank's, no Open MPI banner about the abort.
  EXPECT_EQ(testing::CountLines(r.out), 1u) << r.out;
  EXPECT_FALSE(std::filesystem::exists(Path("x.json")));
}

// A failure every rank meets is said once, by rank 0, without Open MPI's banner.
TEST_F(MpiCli, AFailureEveryRankMeetsIsSaidOnceByRankZero) {
  std::string missing = Score(Path("never.json"));
  missing.replace(missing.find(Path("d.h5")), Path("d.h5").size(), Path("missing.h5"));
  const Result data = RunMpi(2, missing);
  EXPECT_EQ(data.exit_code, 1) << data.out;
  EXPECT_EQ(testing::CountLines(data.out), 1u) << data.out;
  EXPECT_EQ(data.out.rfind("hpn-mpi score (rank 0 of 2): error: ", 0), 0u) << data.out;
  const Result usage = RunMpi(3, "score --no-such-flag 1");
  EXPECT_EQ(usage.exit_code, 2) << usage.out;
  EXPECT_EQ(testing::CountLines(usage.out), 1u) << usage.out;
  EXPECT_EQ(usage.out.rfind("hpn-mpi score (rank 0 of 3): error: ", 0), 0u) << usage.out;
  EXPECT_FALSE(std::filesystem::exists(Path("never.json")));
}

// Rank 1 is killed once it is past MPI_Init, while rank 0 scores or waits for it in the
// gather. The marker is the rank's own: right after MPI_Init, hpn-mpi points every rank
// but 0's stderr at /dev/null (a kill at a fixed time could land inside MPI_Init, where
// the job hung about once in 34 runs under load).
TEST_F(MpiCli, AKilledRankEndsTheJob) {
  std::string run = std::string(HPN_MPI_TOOL_PATH) + " " + Score(Path("k.json"));
  const std::string seeds = "--trials 150 --chunk 8 --seeds 0,1";
  run.replace(run.find(seeds), seeds.size(), "--trials 960 --chunk 8 --seeds 0,1,2,3,4,5,6,7");  // seconds of work
  const std::string past_init =
      "while kill -0 $p 2>/dev/null && [ \"$(readlink /proc/$p/fd/2)\" != /dev/null ]; do sleep 0.01; done; ";
  const Result r = RunCommand(Mpiexec(2) + "sh -c 'if [ \"$OMPI_COMM_WORLD_RANK\" = 1 ]; then " + run +
                              " & p=$!; " + past_init + "kill -KILL $p; wait $p; else exec " + run + "; fi'");
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_NE(r.exit_code, 124) << "the job hung: " << r.out;
  EXPECT_FALSE(std::filesystem::exists(Path("k.json")));
}

}  // namespace
}  // namespace hpn
