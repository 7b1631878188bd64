#include "hpn/job_ranks.h"

#include <algorithm>

namespace hpn {
namespace {

class SingleProcess final : public JobRanks {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<std::string> AllGather(const std::string& bytes) const override { return {bytes}; }
  void SumInPlace(std::span<double>) const override {}
  void SumInPlace(std::span<float>) const override {}
  void Broadcast(std::string*) const override {}
};

const JobRanks* installed = nullptr;

}  // namespace

const JobRanks& SingleProcessRanks() {
  static const SingleProcess single;
  return single;
}

const JobRanks& CurrentRanks() { return installed != nullptr ? *installed : SingleProcessRanks(); }

ScopedJobRanks::ScopedJobRanks(const JobRanks& ranks) : previous_(installed) { installed = &ranks; }
ScopedJobRanks::~ScopedJobRanks() { installed = previous_; }

std::vector<nlohmann::json> AllGatherJson(const JobRanks& ranks, const nlohmann::json& value) {
  const std::vector<uint8_t> packed = nlohmann::json::to_cbor(value);
  std::vector<nlohmann::json> all;
  for (const std::string& bytes : ranks.AllGather(std::string(packed.begin(), packed.end()))) {
    all.push_back(nlohmann::json::from_cbor(bytes));
  }
  return all;
}

RankShare ShareOf(int64_t n, int rank, int size) {
  const int64_t base = n / size, extra = n % size;
  return {rank * base + std::min<int64_t>(rank, extra), base + (rank < extra ? 1 : 0)};
}

}  // namespace hpn
