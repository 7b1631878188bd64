// %% [markdown]
// # The ladder: every result in one table, on every world
//
// The summary of the studies, as the paper's selected-results table and status figure:
// one row per readout, the paper's figure and outcome beside hpn's on each arm7 world
// (distinct, subtle, droid-like), each cell coloured by its outcome (strong / partial /
// weak / opposite). Figures and outcomes come from the studies' own reports by the rules
// of hpn/studies/outcomes.h, the ones each notebook states. It reads the sibling reports
// `DIR/../<study>/report.json` (distinct) and `DIR/../<world>/<study>/report.json` (the
// others) that `make notebooks` writes (run it last); a study that has not run is listed
// as not run, not guessed.
//
// Run: `ladder [--seed S] [--quick] [--out DIR]`.

// %%
#include <fstream>
#include <map>
#include <optional>

#include "hpn/studies/outcomes.h"
#include "notebook.h"

namespace {

const std::vector<std::string> kWorlds = {"distinct", "subtle", "droid-like"};

// Where a study's report on a world lives, relative to the ladder's parent folder.
std::filesystem::path ReportDir(const std::string& world, const std::string& study) {
  return world == "distinct" ? std::filesystem::path(study) : std::filesystem::path(world) / study;
}

// A study's report on a world, if it has run there.
std::optional<nlohmann::json> ReadReport(const std::filesystem::path& root, const std::string& world,
                                         const std::string& study) {
  std::ifstream in(root / ReportDir(world, study) / "report.json");
  if (!in) return std::nullopt;
  return nlohmann::json::parse(in);
}

// A report written for another world or size than its folder says (a stale or misplaced
// run) is not read as this one's. Reports from before --world are the distinct world's.
bool Matches(const nlohmann::json& report, const std::string& world, bool quick) {
  return report.value("world_variant", std::string("distinct")) == world && report.value("quick", false) == quick;
}

}  // namespace

HPN_NOTEBOOK("ladder",
             "# The ladder\n\nEvery study's headline figure beside the paper's on each arm7 world, with the outcome "
             "its rule gives (hpn/studies/outcomes.h).") {
  nb.TakesNoWorld("every arm7 world's notebook reports");
  const std::filesystem::path root = nb.out().parent_path();
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> labels;
  std::vector<std::vector<hpn::notebook::Notebook::OutcomeCell>> cells;
  std::map<std::string, int> missing_by_world;
  for (const std::string& world : kWorlds) missing_by_world[world] = 0;
  for (const hpn::studies::LadderReadout& rung : hpn::studies::LadderReadouts()) {
    nlohmann::json record = {{"study", rung.study}, {"readout", rung.readout}, {"paper", rung.paper},
                             {"paper_outcome", rung.paper_outcome}, {"worlds", nlohmann::json::object()}};
    std::vector<std::string> row = {rung.study, rung.readout, rung.paper + (rung.paper_outcome.empty() ? "" : " (" + rung.paper_outcome + ")")};
    std::vector<hpn::notebook::Notebook::OutcomeCell> line = {{rung.paper, rung.paper_outcome}};
    for (const std::string& world : kWorlds) {
      // A study that draws no world reads the same on every world: shown once.
      const std::optional<nlohmann::json> report =
          rung.world_free && world != "distinct" ? std::nullopt : ReadReport(root, world, rung.study);
      if (report && !Matches(*report, world, nb.quick())) {
        ++missing_by_world[world];
        row.push_back("stale (another world or size)");
        line.push_back({"stale", ""});
        record["worlds"][world] = {{"outcome", "stale"}};
        continue;
      }
      if (!report) {
        const bool same = rung.world_free && world != "distinct";
        missing_by_world[world] += same ? 0 : 1;
        row.push_back(same ? "(world-free)" : "not run");
        line.push_back({same ? "(world-free)" : "not run", ""});
        record["worlds"][world] = {{"outcome", same ? "world-free" : "missing"}};
        continue;
      }
      const std::string figure = rung.figure(*report);
      const hpn::studies::Outcome outcome = rung.rule(*report);
      row.push_back("[" + figure + "](../" + ReportDir(world, rung.study).string() + "/report.md) (" + outcome.level + ")");
      line.push_back({figure, outcome.level});
      record["worlds"][world] = {{"figure", figure}, {"outcome", outcome.level}, {"reason", outcome.reason}};
    }
    // The default world's figure and outcome at the rung's top level, as before the worlds.
    record["figure"] = record["worlds"]["distinct"].value("figure", "not run");
    record["outcome"] = record["worlds"]["distinct"]["outcome"];
    nb.json()["rungs"].push_back(record);
    rows.push_back(row);
    labels.push_back(rung.study + ": " + rung.readout);
    cells.push_back(line);
  }
  nb.Table({"study", "readout", "paper", "arm7 distinct", "arm7 subtle", "arm7 droid-like"}, rows);
  nb.OutcomeGrid("ladder.svg", "The ladder: outcome per readout and world", labels,
                 {"paper", "arm7 distinct", "arm7 subtle", "arm7 droid-like"}, cells);
  const int missing = missing_by_world.at("distinct");
  nb.json()["missing"] = missing;
  nb.json()["missing_by_world"] = missing_by_world;
  nb.Markdown(missing ? std::to_string(missing) + " studies have no report on the distinct world yet: run `make notebooks`."
                      : "Weak and partial rows are results too; each study's report says why, and each cell's reason is "
                        "in report.json (`rungs[].worlds.<world>.reason`).");
}
