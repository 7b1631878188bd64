// hpn intervene | multistep --data D --dynamics F --out R: the physics-facing readouts of
// docs/method.md §3 that probe a trained f (InterventionsOverSeeds, MultistepOverSeeds).
#include <cstdio>
#include <optional>

#include "commands.h"
#include "flags.h"
#include "hpn/report.h"
#include "hpn/studies/readout_studies.h"
#include "model_flags.h"

namespace hpn::cli {

namespace {

// --data, --dynamics, --seeds, --out and --quiet, which both readouts take.
struct ReadoutFlags {
  std::string data_path, dynamics_path, seeds_text = "0,1,2", out;

  void Add(Flags& flags) {
    flags.Required("data", &data_path, "evaluation dataset (.h5 or .csv)")
        .Required("dynamics", &dynamics_path, "dynamics model f (hpn train dynamics)")
        .Add("seeds", &seeds_text, "comma list of distinct seeds: mean and std")
        .Required("out", &out, "report to write (JSON; - for standard output)")
        .Switch("quiet,q", "no summary line");
  }
  // The data's transitions, read `chunk_bytes` at a time, and f, checked against each other.
  std::pair<TransitionTable, models::DynamicsModel> LoadTransitions(const Flags& flags, int64_t chunk_bytes) const {
    flags.CheckOutput("out", out);
    const std::unique_ptr<EpisodeStream> stream = OpenStreamFlag(flags, "data", data_path);
    models::DynamicsModel f = LoadDynamicsFlag(flags, "dynamics", dynamics_path);
    CheckFits(flags, f, "dynamics", stream->metadata(), "data");
    return {ReadTransitionTable(*stream, chunk_bytes), std::move(f)};
  }
  // The data and f, checked against each other.
  std::pair<Dataset, models::DynamicsModel> Load(const Flags& flags) const {
    flags.CheckOutput("out", out);
    Dataset data = ReadDatasetFlag(flags, "data", data_path);
    models::DynamicsModel f = LoadDynamicsFlag(flags, "dynamics", dynamics_path);
    CheckFits(flags, f, "dynamics", data.metadata, "data");
    return {std::move(data), std::move(f)};
  }
};

}  // namespace

int RunIntervene(const Args& args) {
  ReadoutFlags readout;
  std::string items_csv, max_memory = "256M";
  inference::InterventionOptions interventions;
  inference::PredictiveSpreadOptions spread;
  Flags flags("intervene", "--data D --dynamics F [options] --out R");
  readout.Add(flags);
  flags.Add("mix", &interventions.mix_alternatives, "alternative actions per item for mix", "alternatives")
      .Optional("items-csv", &items_csv, "also write the first seed's per-item errors (CSV)")
      .Switch("spread", "also the predictive spread of f (habit mixture, true action + noise, idle)")
      .Add("spread-dims", &spread.dims, "--spread: leading state dimensions pooled (0: all)", "dims")
      .Add("spread-states", &spread.states, "--spread: fixed states", "states")
      .Add("spread-draws", &spread.draws, "--spread: actions per state and condition", "draws")
      .Add("spread-noise", &spread.noise_scale, "--spread: true-action noise as a fraction of the action std",
           "noise_scale");
  AddMaxMemoryFlag(flags, &max_memory);
  if (!flags.Parse(args)) return 0;
  const std::vector<uint64_t> seeds = ParseSeeds(flags, "seeds", readout.seeds_text);
  flags.Check([&] {
    hpn::internal::CheckPositive("intervene", "alternatives", interventions.mix_alternatives);
    spread.Validate();
  });
  const auto [data, f] = readout.LoadTransitions(flags, MaxMemoryFlag(flags, max_memory));
  studies::InterventionsStudy study =
      studies::InterventionsOverSeeds(f, data, interventions, seeds, {"intervene", nullptr, &CurrentRanks()});
  nlohmann::json& report = study.report;
  report["config"]["data"] = readout.data_path;
  report["config"]["dynamics"] = readout.dynamics_path;
  std::optional<studies::SeededRuns<inference::PredictiveSpread>> spread_runs;
  if (flags.Given("spread")) {
    if (spread.dims > f.state_dim()) {
      flags.Fail("--spread-dims is " + std::to_string(spread.dims) + ", but the state has " +
                 std::to_string(f.state_dim()) + " dimensions");
    }
    spread_runs = studies::PredictiveSpreadOverSeeds(f, data, spread, seeds);
    report["predictive_spread"] = spread_runs->report;
  }
  report["transition_bytes"] = data.Bytes();  // what memory holds besides one chunk
  WriteJsonReport(report, readout.out);
  if (flags.Given("items-csv") && study.first) study.first->WriteItemsCsv(items_csv);  // none on a rank without seeds
  if (!flags.Given("quiet")) {
    using inference::InterventionFigures;
    const auto ratio = [&study](double InterventionFigures::ByIntervention::*x) {
      return study.Mean([x](const InterventionFigures& r) { return r.ratios.*x; });
    };
    using By = InterventionFigures::ByIntervention;
    std::fprintf(Flags::SummaryStream(readout.out),
                 "MSE_true %.3e; ratios: shuffle %.1fx, mix %.1fx, swap_user %.1fx, zero %.1fx; wrote %s\n",
                 study.Mean(&InterventionFigures::mse_true), ratio(&By::shuffle), ratio(&By::mix), ratio(&By::swap_user),
                 ratio(&By::zero), readout.out.c_str());
    if (spread_runs) {
      using inference::PredictiveSpread;
      std::fprintf(Flags::SummaryStream(readout.out), "predictive spread: habit mixture %.3g, true action %.3g, idle %.3g\n",
                   spread_runs->Mean(&PredictiveSpread::habit_mixture), spread_runs->Mean(&PredictiveSpread::true_action),
                   spread_runs->Mean(&PredictiveSpread::idle));
    }
  }
  return 0;
}

int RunMultistep(const Args& args) {
  ReadoutFlags readout;
  std::string horizons_text = "1,5,10";
  inference::MultistepOptions multistep;
  Flags flags("multistep", "--data D --dynamics F [options] --out R");
  readout.Add(flags);
  flags.Add("horizons", &horizons_text, "comma list of horizons H")
      .Add("windows", &multistep.max_windows, "windows per horizon", "max_windows");
  if (!flags.Parse(args)) return 0;
  multistep.horizons = ParseWidths(flags, "horizons", horizons_text);
  const std::vector<uint64_t> seeds = ParseSeeds(flags, "seeds", readout.seeds_text);
  flags.Check([&] { hpn::internal::CheckPositive("multistep", "max_windows", multistep.max_windows); });
  const auto [data, f] = readout.Load(flags);
  studies::SeededRuns<inference::MultistepFigures> study = flags.Check([&] {
    return studies::MultistepOverSeeds(f, data, multistep, seeds, {"multistep", nullptr, &CurrentRanks()});
  });
  study.report["config"]["data"] = readout.data_path;
  study.report["config"]["dynamics"] = readout.dynamics_path;
  WriteJsonReport(study.report, readout.out);
  if (!flags.Given("quiet")) {
    std::FILE* summary = Flags::SummaryStream(readout.out);
    std::fprintf(summary, "multistep ratios (shuffled / true action sequences):");
    for (int h : multistep.horizons) {
      const std::string key = std::to_string(h);
      std::fprintf(summary, " H=%d %.1fx", h,
                   study.Mean([&](const inference::MultistepFigures& r) { return r.ratios.at(key); }));
    }
    std::fprintf(summary, "; wrote %s\n", readout.out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
