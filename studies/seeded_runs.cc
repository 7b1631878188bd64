#include "hpn/studies/seeded_runs.h"

#include <set>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/report.h"
#include "hpn/version.h"

namespace hpn::studies {

void CheckSeeds(const std::vector<uint64_t>& seeds) {
  if (seeds.empty()) hpn::internal::ThrowInvalidArgument("CheckSeeds", "seeds", "is empty: name at least one seed.");
  std::set<uint64_t> seen;
  for (uint64_t seed : seeds) {
    if (!seen.insert(seed).second) {
      hpn::internal::ThrowInvalidArgument("CheckSeeds", "seeds",
                                          "names seed " + std::to_string(seed) +
                                              " twice; repeats would count one run as two in the std.");
    }
  }
}

nlohmann::json SeededReport(const std::vector<nlohmann::json>& per_seed, const std::vector<uint64_t>& seeds,
                            SeedScope scope) {
  hpn::internal::CheckSizeMatch("SeededReport", "per_seed", per_seed.size(), "seeds", seeds.size());
  const nlohmann::json aggregate = AggregateRuns(per_seed);
  nlohmann::json report = aggregate["mean"];
  report.erase("seed");
  report["std"] = aggregate["std"];
  if (report["std"].is_object()) report["std"].erase("seed");
  report["per_seed"] = per_seed;
  MarkSeeded(report, seeds, scope);
  return report;
}

void MarkSeeded(nlohmann::json& report, const std::vector<uint64_t>& seeds, SeedScope scope) {
  report["seeds"] = seeds;
  report["num_seeds"] = static_cast<int64_t>(seeds.size());
  report["std_over"] = ToString(scope);
}

nlohmann::json RepeatOverSeeds(const std::vector<uint64_t>& seeds, SeedScope scope,
                               const std::function<nlohmann::json(uint64_t)>& run) {
  return RepeatOverSeeds(seeds, scope, nullptr, run);
}

namespace {

// Whether a spread sweep's run is under way: collectives come from one thread
// (hpn/job_ranks.h), so one flag for the process is enough.
bool inside_spread_sweep = false;

class SpreadScope {
 public:
  explicit SpreadScope(bool spread) : was_(inside_spread_sweep) { inside_spread_sweep = was_ || spread; }
  ~SpreadScope() { inside_spread_sweep = was_; }
  SpreadScope(const SpreadScope&) = delete;
  SpreadScope& operator=(const SpreadScope&) = delete;

 private:
  bool was_;
};

}  // namespace

nlohmann::json RepeatOverSeeds(const std::vector<uint64_t>& seeds, SeedScope scope, const JobRanks* ranks,
                               const std::function<nlohmann::json(uint64_t)>& run) {
  CheckSeeds(seeds);
  const bool spread = ranks != nullptr && ranks->size() > 1 && !inside_spread_sweep;
  const int rank = spread ? ranks->rank() : 0, size = spread ? ranks->size() : 1;
  std::vector<nlohmann::json> per_seed(seeds.size());
  {
    const SpreadScope scope_of_runs(spread);
    for (size_t i = rank; i < seeds.size(); i += size) {
      per_seed[i] = run(seeds[i]);
      per_seed[i]["seed"] = seeds[i];
    }
  }
  if (spread) {
    // Every rank's records into every rank's table, in seed order.
    nlohmann::json mine = nlohmann::json::array();
    for (size_t i = rank; i < seeds.size(); i += size) mine.push_back(per_seed[i]);
    const std::vector<nlohmann::json> all = AllGatherJson(*ranks, mine);
    for (int r = 0; r < size; ++r) {
      for (size_t i = r, k = 0; i < seeds.size(); i += size, ++k) per_seed[i] = all[r][k];
    }
  }
  return SeededReport(per_seed, seeds, scope);
}

void StampReport(nlohmann::json& report, std::string_view kind, std::string_view command, nlohmann::json config) {
  report["hpn_format"] = "hpn.report." + std::string(kind);
  report["format_version"] = kReportFormatVersion;
  report["command"] = std::string(command);
  report["hpn_version"] = HPN_VERSION_STRING;
  report["config"] = std::move(config);
}

}  // namespace hpn::studies
