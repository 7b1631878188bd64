// %% [markdown]
// # Reverse scoring: which past led to the observed state?
//
// PROTOCOL §2. For a test transition (z*, a*) -> z', M = 32 candidate pasts (the truth in
// a hidden slot; the others from the `dataset`, `shuffled` and `feasible` generators) are
// scored by l_phys alone, or by l_phys + l_hab under the correct operator's prior, a wrong
// operator's, or the pooled prior. Reported: the posterior mass on the true past, the
// lift of the correct habit over physics alone, the pairwise win rate of the correct
// prior over each wrong one (the K x K win matrix), top-1, and whether the truth is
// physics-feasible. Paper (DROID): mass physics 0.056, correct 0.099, wrong 0.061.
// The study is `hpn demo`'s (RunReverseScoringStudy).
//
// Run: `reverse_scoring [--seed S] [--quick] [--out DIR]`.

// %%
#include <cmath>

#include "hpn/studies/reverse_scoring_study.h"
#include "notebook.h"

HPN_NOTEBOOK("reverse_scoring",
             "# Reverse scoring\n\nPosterior mass on the true past among M = 32 candidates under each prior "
             "(PROTOCOL §2); mean +/- std over scoring seeds 0, 1, 2.") {

  // %% [markdown]
  // ## 1. World, physics f, habit models (per operator and pooled), scoring over three seeds

  // %%
  hpn::studies::ReverseScoringStudyOptions options;
  options.world = nb.world_options();
  options.world_seed = nb.seed();
  options.scoring.num_trials = nb.quick() ? 200 : 1000;
  const hpn::studies::ReverseScoringStudy study = hpn::studies::RunReverseScoringStudy(options, nb.context());
  nb.Record(study.report);

  // %% [markdown]
  // ## 2. Table, figures and what they say

  // %%
  const nlohmann::json& mass = nb.json()["mass_gt"];
  const nlohmann::json& mass_std = nb.json()["std"]["mass_gt"];
  const std::vector<std::string> priors = {"physics_only", "correct_habit", "wrong_habit", "pooled_habit"};
  const std::vector<std::string> paper = {"0.056", "0.099", "0.061", "-"};
  std::vector<std::vector<std::string>> rows;
  std::vector<double> means, stds;
  for (size_t i = 0; i < priors.size(); ++i) {
    means.push_back(mass[priors[i]].get<double>());
    stds.push_back(mass_std[priors[i]].get<double>());
    rows.push_back({priors[i], hpn::notebook::FormatMeanStd(means.back(), stds.back()),
                    hpn::notebook::Format(nb.json()["top1"][priors[i]].get<double>()), paper[i]});
  }
  nb.Table({"prior", "mass on the true past", "top1", "paper mass"}, rows);
  nb.Markdown("Lift (correct - physics) " +
              hpn::notebook::FormatMeanStd(nb.json()["mass_lift"].get<double>(), nb.json()["std"]["mass_lift"].get<double>()) +
              "; win rate " + hpn::notebook::Format(nb.json()["win_rate"].get<double>()) + "; true past feasible " +
              hpn::notebook::Format(nb.json()["gt_feasible"].get<double>()) + "; top1 chance " +
              hpn::notebook::Format(nb.json()["top1"]["chance"].get<double>()) + ".");
  nb.BarPlot("mass.svg", "Posterior mass on the true past per prior (mean +/- std over seeds)", "mass",
             {"physics only", "correct habit", "wrong habit", "pooled habit"}, means, stds);
  // The win matrix averaged over the seeds (the report's mean; null cells: no trial).
  const nlohmann::json& matrix = nb.json()["win_matrix"];
  Eigen::MatrixXd win_matrix(matrix.size(), matrix.size());
  for (size_t r = 0; r < matrix.size(); ++r) {
    for (size_t c = 0; c < matrix[r].size(); ++c) {
      win_matrix(r, c) = matrix[r][c].is_number() ? matrix[r][c].get<double>() : std::nan("");
    }
  }
  nb.HeatMap("win_matrix.svg", "Win rate of the true operator's prior (row) over prior k (column)", "prior k",
             "true operator", win_matrix);
  const double lift = nb.json()["mass_lift"].get<double>(), win = nb.json()["win_rate"].get<double>();
  const std::string level = lift > 0.1 && win > 0.7 ? "strong" : lift > 0.0 && win > 0.5 ? "partial" : "weak";
  nb.json()["outcome"] = {{"level", level}, {"correct_above_physics", means[1] > means[0]},
                          {"correct_above_wrong", means[1] > means[2]}};
  nb.Markdown("**Outcome (" + level + ").** The correct operator's habit moves mass onto the true past (lift " +
              hpn::notebook::Format(lift, 2) + ") and its prior beats a wrong operator's in " +
              hpn::notebook::Format(100 * win, 2) + "% of pairs" +
              (win > 0.7 ? "; the paper's DROID lift is +0.04: arm7's habits are far easier to tell apart than DROID's."
                         : "; the operators' priors are barely told apart here (a wrong prior keeps mass " +
                               hpn::notebook::Format(means[2], 2) + "), so the lift is mostly habit shared by all operators."));
}
