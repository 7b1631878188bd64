#include "hpn/job_ranks.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "hpn/atomic_file.h"
#include "test_util.h"

namespace hpn {
namespace {

TEST(ShareOf, CoversTheItemsInOrderAndEvenly) {
  for (int64_t n : {0, 1, 7, 256, 257}) {
    for (int size : {1, 2, 3, 64}) {
      int64_t next = 0;
      for (int rank = 0; rank < size; ++rank) {
        const RankShare share = ShareOf(n, rank, size);
        EXPECT_EQ(share.first, next) << n << " " << size;
        EXPECT_GE(share.count, n / size);
        EXPECT_LE(share.count, n / size + 1);
        next += share.count;
      }
      EXPECT_EQ(next, n);
    }
  }
}

// Rank 1 of 2, without MPI: enough to see what a non-root rank does on its own.
class SecondOfTwo final : public JobRanks {
 public:
  int rank() const override { return 1; }
  int size() const override { return 2; }
  std::vector<std::string> AllGather(const std::string&) const override { return {}; }
  void SumInPlace(std::span<double>) const override {}
  void SumInPlace(std::span<float>) const override {}
  void Broadcast(std::string*) const override {}
};

TEST(JobRanks, OnlyRankZeroWritesOutputs) {
  const testing::TempDir dir;
  EXPECT_TRUE(IsRootRank());
  {
    const SecondOfTwo second;
    const ScopedJobRanks installed(second);
    EXPECT_FALSE(IsRootRank());
    WriteTextFileAtomically(dir / "report.json", [](std::ostream& out) { out << "{}"; });
    WriteFileAtomically(dir / "model.h5", [](const std::filesystem::path& p) { std::ofstream(p) << "x"; });
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  EXPECT_TRUE(IsRootRank());  // the scope restored one process
  WriteTextFileAtomically(dir / "report.json", [](std::ostream& out) { out << "{}"; });
  EXPECT_TRUE(std::filesystem::exists(dir / "report.json"));
}

}  // namespace
}  // namespace hpn
