// %% [markdown]
// # The ladder: every result in one table
//
// The summary of the studies, as the paper's selected-results table: one row per
// readout with hpn's figure, the paper's reference point and an outcome (strong /
// partial / weak) taken from the study's own report. It reads the sibling reports
// `DIR/../<study>/report.json` that `make notebooks` writes (run it last); a study that
// has not run is listed as missing, not guessed.
//
// Run: `ladder [--seed S] [--quick] [--out DIR]`.

// %%
#include <fstream>
#include <functional>

#include "hpn/studies/outcomes.h"
#include "notebook.h"

namespace {

struct Rung {
  std::string study, readout, paper;
  std::function<std::pair<std::string, std::string>(const nlohmann::json&)> read;  // (figure, outcome)
};

std::string Level(bool strong, bool partial) { return strong ? "strong" : partial ? "partial" : "weak"; }

}  // namespace

HPN_NOTEBOOK("ladder",
             "# The ladder\n\nEvery study's headline figure beside the paper's, with the outcome its report gives.") {
  using hpn::notebook::Format;
  const std::vector<Rung> rungs = {
      {"interventions", "shuffle ratio of f", "~10-1352x",
       [](const nlohmann::json& r) {
         const double v = r["ratios"]["shuffle"].get<double>();
         return std::pair{Format(v) + "x", Level(v > 10, v > 1)};
       }},
      {"interventions", "swap_user / shuffle", "~1",
       [](const nlohmann::json& r) {
         const double v = r["outcome"]["swap_user_over_shuffle"].get<double>();
         return std::pair{Format(v, 2), Level(v > 0.67 && v < 1.5, v > 0.2 && v < 5)};
       }},
      {"multistep", "ratio at H = 1 / 5 / 10", "1.9 / 7.3 / 13.7",
       [](const nlohmann::json& r) {
         return std::pair{Format(r["ratios"]["1"].get<double>()) + " / " + Format(r["ratios"]["5"].get<double>()) + " / " +
                              Format(r["ratios"]["10"].get<double>()),
                          Level(r["outcome"]["grows_with_horizon"].get<bool>(), r["ratios"]["10"].get<double>() > 1)};
       }},
      {"louo", "pooled others / self; single other / self", "0.38x; ~3.9x",
       [](const nlohmann::json& r) {
         const double o = r["ratios"]["pooled_others"].get<double>(), s = r["ratios"]["single_other"].get<double>();
         return std::pair{Format(o, 2) + "x; " + Format(s, 2) + "x", Level(o < 1 && s > 1, o < 1)};
       }},
      {"cross_task", "habit: win rate held out; MSE ratio (without / with the task)", "~0.57; ~1.0x",
       [](const nlohmann::json& r) {
         return std::pair{Format(r["win_rate_held_out"].get<double>(), 3) + "; " + Format(r["habit_mse_ratio"].get<double>(), 2) + "x",
                          hpn::studies::CrossTaskHabitOutcome(r).level};
       }},
      {"cross_task", "physics: f's MSE ratio; gt_feasible held out", "- (SCM: f shared)",
       [](const nlohmann::json& r) {
         return std::pair{Format(r["physics_mse_ratio"].get<double>(), 3) + "x; " + Format(r["gt_feasible_held_out"].get<double>(), 3),
                          hpn::studies::CrossTaskPhysicsOutcome(r).level};
       }},
      {"matched_state", "S / H; 1-NN accuracy vs own share", "S >~ H",
       [](const nlohmann::json& r) {
         return std::pair{Format(r["s_over_h"].get<double>(), 3) + "; " + Format(r["accuracy"].get<double>(), 3) + " vs " +
                              Format(r["neighbour_share"].get<double>(), 3),
                          hpn::studies::MatchedStateOutcome(r).level};
       }},
      {"fingerprint", "accuracy vs majority; scramble", "0.52 vs 0.25; 0.21",
       [](const nlohmann::json& r) {
         const double a = r["accuracy"].get<double>(), m = r["majority"].get<double>(), s = r["scramble"].get<double>();
         return std::pair{Format(a) + " vs " + Format(m) + "; " + Format(s), Level(a > m && s < m, a > m)};
       }},
      // Like for like: the win rate and the habit-specific lift, not the mass lift (which
      // the candidates' radius sets; see the reverse_scoring notebook's sweep).
      {"reverse_scoring", "win rate; habit-specific lift (s = 1)", "0.649 +/- 0.015; -",
       [](const nlohmann::json& r) {
         const nlohmann::json& main = r["sweep"]["1"];
         return std::pair{Format(main["win_rate"].get<double>(), 3) + "; " +
                              Format(main["habit_specific_lift"].get<double>(), 2),
                          r["outcome"]["level"].get<std::string>()};
       }},
      {"low_shot_adaptation", "scratch / freeze at the lowest N", "freeze <= scratch",
       [](const nlohmann::json& r) {
         const double g = r["outcome"]["freeze_gain_at_lowest_n"].get<double>();
         return std::pair{Format(g, 3) + "x", Level(g > 1.5, g >= 1)};
       }},
      {"corrupted_adaptation", "finetune / freeze clean-physics MSE (smallest)", "~150x",
       [](const nlohmann::json& r) {
         const double v = r["outcome"]["smallest_ratio"].get<double>();
         return std::pair{Format(v, 3) + "x", Level(v > 10, v > 1)};
       }},
      {"command_interface", "coarse u: freeze + g over f* with true actions", "worse with a coarser u",
       [](const nlohmann::json& r) {
         const double v = r["outcome"]["coarse_over_physics"].get<double>();
         return std::pair{Format(v, 3) + "x", Level(r["outcome"]["coarser_is_worse"].get<bool>() && v > 3,
                                                    r["outcome"]["coarser_is_worse"].get<bool>())};
       }},
      {"hinge_sweep", "moderate keeps ratio and gain; over-hard loses gain, keeps ratio", "yes; yes, yes",
       [](const nlohmann::json& r) {
         const bool a = r["outcome"]["moderate_keeps_ratio_and_gain"].get<bool>(),
                    b = r["outcome"]["over_hard_loses_gain"].get<bool>(), c = r["outcome"]["over_hard_keeps_ratio"].get<bool>();
         const auto yes = [](bool x) { return std::string(x ? "yes" : "no"); };
         return std::pair{yes(a) + "; " + yes(b) + ", " + yes(c), Level(a && b && c, a + b + c >= 2)};
       }},
      {"flow_toys", "W2 and NFE, OT-CFM vs I-CFM", "OT-CFM lower W2, fewer NFE",
       [](const nlohmann::json& r) {
         const bool w = r["outcome"]["otcfm_w2_at_most_icfm"].get<bool>(), n = r["outcome"]["otcfm_fewer_nfe"].get<bool>();
         return std::pair{Format(r["w2"]["otcfm"].get<double>()) + " vs " + Format(r["w2"]["icfm"].get<double>()) + "; " +
                              Format(r["nfe"]["otcfm"].get<double>()) + " vs " + Format(r["nfe"]["icfm"].get<double>()),
                          Level(w && n, w || n)};
       }},
      {"flow_physics", "CFM loss ratio, shuffled / true actions", "~60x",
       [](const nlohmann::json& r) {
         const double v = r["ratios"]["cfm_shuffle"].get<double>();
         return std::pair{Format(v) + "x", Level(v > 10, v > 1)};
       }},
      {"flow_physics", "freeze + g better than scratch (next state; log-density)", "freeze better at low N",
       [](const nlohmann::json& r) {
         const int m = r["outcome"]["freeze_better_next_state_at"].get<int>(),
                   d = r["outcome"]["freeze_better_log_density_at"].get<int>(), n = r["outcome"]["budgets"].get<int>();
         return std::pair{std::to_string(m) + "/" + std::to_string(n) + "; " + std::to_string(d) + "/" + std::to_string(n),
                          Level(m == n && d == n, m == n || d == n)};
       }},
  };
  std::vector<std::vector<std::string>> rows;
  int missing = 0;
  for (const Rung& rung : rungs) {
    const std::filesystem::path path = nb.out().parent_path() / rung.study / "report.json";
    std::ifstream in(path);
    if (!in) {
      ++missing;
      rows.push_back({rung.study, rung.readout, "not run", rung.paper, "missing"});
      nb.json()["rungs"].push_back({{"study", rung.study}, {"readout", rung.readout}, {"outcome", "missing"}});
      continue;
    }
    const auto [figure, outcome] = rung.read(nlohmann::json::parse(in));
    rows.push_back({"[" + rung.study + "](../" + rung.study + "/report.md)", rung.readout, figure, rung.paper, outcome});
    nb.json()["rungs"].push_back(
        {{"study", rung.study}, {"readout", rung.readout}, {"figure", figure}, {"paper", rung.paper}, {"outcome", outcome}});
  }
  nb.Table({"study", "readout", "hpn", "paper", "outcome"}, rows);
  nb.json()["missing"] = missing;
  nb.Markdown(missing ? std::to_string(missing) + " studies have no report yet: run `make notebooks`."
                      : "Weak and partial rows are results too; each study's report says why.");
}
