// hpn/studies/seeded_runs.h: a study repeated over seeds, and the stamp every report carries
// (docs/method.md §8).
//
// A seeded report holds the mean of every figure at the top level, "std" beside it (over
// the seeds), "per_seed" (each run's own figures), "seeds", "num_seeds" and "std_over",
// which says what a seed repeats:
//
//   pipeline     world draw, split, every model's training and the candidates
//   training     splits, models' training and draws, on one world
//   candidates   only the trials and candidate draws (world and models fixed)
//   draws        only an evaluation's own draws (permutations, windows, scrambles)
//
// Integer figures that every run shares (counts: trials, episodes, operators) stay
// integers at the top level, without a std.
//
//   nlohmann::json report = RepeatOverSeeds({0, 1, 2}, SeedScope::kCandidates,
//                                           [&](uint64_t seed) { return OneRun(seed); });
//   StampReport(report, "score", "score", options.ToJson());
#ifndef HPN_STUDIES_SEEDED_RUNS_H_
#define HPN_STUDIES_SEEDED_RUNS_H_

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string_view>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/internal/check.h"
#include "hpn/internal/enum_names.h"
#include "hpn/internal/json_fields.h"
#include "hpn/job_ranks.h"
#include "hpn/statistics.h"

namespace hpn::studies {

enum class SeedScope { kPipeline, kTraining, kCandidates, kDraws };
HPN_ENUM_NAMES(SeedScope, ParseSeedScope, "seed scope", {SeedScope::kPipeline, "pipeline"}, {SeedScope::kTraining, "training"}, {SeedScope::kCandidates, "candidates"}, {SeedScope::kDraws, "draws"})

// The version of the report layout written by this build (the key "format_version").
inline constexpr int kReportFormatVersion = 1;

// The seeded report of per-seed records (one per seed, same shape). Throws
// std::invalid_argument for no records or a count that differs from the seeds'.
nlohmann::json SeededReport(const std::vector<nlohmann::json>& per_seed, const std::vector<uint64_t>& seeds,
                            SeedScope scope);

// Adds "seeds", "num_seeds" and "std_over" to a report whose figures are means over
// `seeds` (SeededReport does this; a study that aggregates nested runs itself calls it).
void MarkSeeded(nlohmann::json& report, const std::vector<uint64_t>& seeds, SeedScope scope);

// run(seed) for every seed in order, each record stamped with its "seed", then SeededReport.
nlohmann::json RepeatOverSeeds(const std::vector<uint64_t>& seeds, SeedScope scope,
                               const std::function<nlohmann::json(uint64_t)>& run);

// The same, the seeded runs spread over `ranks` (StudyContext::ranks; null or one rank:
// as above): rank r runs the seeds at positions i with i % size == r, and every rank
// receives every record, in seed order, so the report is one process's, byte for byte.
// A sweep inside a run that is already spread runs whole on its rank.
nlohmann::json RepeatOverSeeds(const std::vector<uint64_t>& seeds, SeedScope scope, const JobRanks* ranks,
                               const std::function<nlohmann::json(uint64_t)>& run);

// A study's typed runs, one per seed in seed order (its report is their serialisation):
// any figure's per-seed values, mean and sample std, as the report's "per_seed", top level
// and "std" hold them (a run whose figure is NaN or null makes the mean NaN; one seed has
// no std; an empty std::optional<double> figure counts as NaN). A figure is a member
// pointer or a function of a run:
//
//   runs.Mean(&Run::mass_lift);   runs.Std([](const Run& r) { return r.result.win_rate; });
template <typename T>
struct SeededRuns {
  std::vector<uint64_t> seeds;
  std::vector<T> runs;
  nlohmann::json report;  // their serialisation (the study stamps it)

  template <typename Figure>
  std::vector<double> PerSeed(Figure figure) const {
    std::vector<double> values;
    values.reserve(runs.size());
    for (const T& run : runs) {
      const auto& value = std::invoke(figure, run);
      if constexpr (std::is_same_v<std::remove_cvref_t<decltype(value)>, std::optional<double>>) {
        values.push_back(value.value_or(std::numeric_limits<double>::quiet_NaN()));  // an undefined figure
      } else {
        values.push_back(static_cast<double>(value));
      }
    }
    return values;
  }
  template <typename Figure>
  MeanAndStd Summary(Figure figure) const {
    return SampleMeanAndStd(PerSeed(figure));
  }
  template <typename Figure>
  double Mean(Figure figure) const {
    return Summary(figure).mean;
  }
  template <typename Figure>
  double Std(Figure figure) const {
    return Summary(figure).std;
  }
};

// The typed form of RepeatOverSeeds: run(seed) returns a record with a field table
// (hpn/internal/json_fields.h), whose JSON is the seed's record in `report`. Spread over
// ranks, each rank runs its seeds and reads every other seed's run back from the record
// it received, so every rank holds the same runs in every member the table names (a member
// outside it, e.g. FingerprintResult::predicted, is held only where the run ran).
//
//   SeededRuns<HostBoundaryRun> s = RepeatOverSeeds<HostBoundaryRun>(seeds, scope, ranks, one_run);
template <hpn::internal::HasJsonFields T>
SeededRuns<T> RepeatOverSeeds(const std::vector<uint64_t>& seeds, SeedScope scope, const JobRanks* ranks,
                              const std::function<T(uint64_t)>& run) {
  std::vector<std::optional<T>> ran(seeds.size());
  SeededRuns<T> out;
  out.seeds = seeds;
  out.report = RepeatOverSeeds(seeds, scope, ranks, [&](uint64_t seed) {
    const size_t i = static_cast<size_t>(std::find(seeds.begin(), seeds.end(), seed) - seeds.begin());
    ran[i] = run(seed);
    return hpn::internal::FieldsToJson(*ran[i]);
  });
  for (size_t i = 0; i < seeds.size(); ++i) {
    out.runs.push_back(ran[i] ? std::move(*ran[i]) : hpn::internal::FieldsFromJson<T>(out.report["per_seed"][i]));
  }
  return out;
}

// Typed runs gathered by the caller (one per seed, in seed order), with their seeded
// report, as RepeatOverSeeds<T> would give them.
template <hpn::internal::HasJsonFields T>
SeededRuns<T> SeededRunsOf(std::vector<T> runs, const std::vector<uint64_t>& seeds, SeedScope scope) {
  hpn::internal::CheckSizeMatch("SeededRunsOf", "runs", runs.size(), "seeds", seeds.size());
  std::vector<nlohmann::json> per_seed;
  for (size_t i = 0; i < runs.size(); ++i) {
    per_seed.push_back(hpn::internal::FieldsToJson(runs[i]));
    per_seed.back()["seed"] = seeds[i];
  }
  nlohmann::json report = SeededReport(per_seed, seeds, scope);
  return {seeds, std::move(runs), std::move(report)};
}

// Adds "hpn_format" ("hpn.report.<kind>"), "format_version", "command" (the command or
// notebook that wrote it, e.g. "score"), "hpn_version" and "config" to a report.
void StampReport(nlohmann::json& report, std::string_view kind, std::string_view command, nlohmann::json config);

// Throws std::invalid_argument if `seeds` is empty or names a seed twice.
void CheckSeeds(const std::vector<uint64_t>& seeds);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_SEEDED_RUNS_H_
