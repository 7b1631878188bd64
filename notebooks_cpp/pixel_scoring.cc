// %% [markdown]
// # Pixel reverse scoring: the physics factor read through the pixel model
//
// docs/method.md §7. Reverse scoring as in docs/method.md §2, but l_phys comes from
// pixels: each candidate past (z, a) of an observed next state is rendered (cam0, under
// a c drawn from the corpus's ranges), the joint-primary pixel model predicts the next
// joints from that frame and a, and l_phys is a Gaussian around that prediction (its
// scale from the model's training residuals). Candidates, habits g and the feasible set
// come from the proprioceptive models of the same episodes, and the same trials are
// scored with the proprioceptive f beside it. The paper (DROID pixels) sees the correct
// habit prior raise the mass on the true past by +0.040 +/- 0.002 over physics only and
// beat a wrong operator's on 0.649 +/- 0.015 of trials. Every seed repeats the whole pipeline.
//
// Run: `pixel_scoring [--seed S] [--quick] [--out DIR]`.

// %%
#include <cmath>

#include "hpn/studies/pixel_studies.h"
#include "notebook.h"

HPN_NOTEBOOK("pixel_scoring",
             "# Pixel reverse scoring: the physics factor read through the pixel model\n\n"
             "Mass on the true past and habit win rates with l_phys from rendered frames, beside the proprioceptive f "
             "(docs/method.md §7); mean +/- std over whole-pipeline seeds.") {

  // %% [markdown]
  // ## 1. The study

  // %%
  hpn::studies::PixelStudyOptions options = nb.pixel_options();
  using hpn::studies::PixelScoringFigures, hpn::studies::PixelScoringRun;
  const auto study = nb.RecordPixelStudy(hpn::studies::RunPixelScoringStudy, options);
  using Physics = PixelScoringFigures PixelScoringRun::*;
  const auto figure = [&study](Physics physics, auto x) {
    return study.Summary([&](const PixelScoringRun& r) { return r.*physics.*x; });
  };

  // %% [markdown]
  // ## 2. Table, figure and what they say

  // %%
  std::vector<std::vector<std::string>> rows;
  for (const Physics physics : {&PixelScoringRun::pixel, &PixelScoringRun::proprio}) {
    const auto cell = [&](auto x) { return hpn::notebook::FormatMeanStd(figure(physics, x)); };
    rows.push_back({physics == &PixelScoringRun::pixel ? "pixels (pixel model through r)" : "proprioception (f)",
                    cell(&PixelScoringFigures::mass_physics_only), cell(&PixelScoringFigures::mass_correct_habit),
                    cell(&PixelScoringFigures::mass_lift), cell(&PixelScoringFigures::habit_specific_lift),
                    cell(&PixelScoringFigures::win_rate),
                    hpn::notebook::Format(figure(physics, &PixelScoringFigures::effective_chance).mean)});
  }
  rows.push_back({"paper (DROID pixels)", "", "", "+0.040 +/- 0.002", "", "0.649 +/- 0.015", ""});
  nb.Table({"l_phys from", "mass_gt physics only", "mass_gt correct habit", "mass_lift", "habit_specific_lift",
            "win_rate", "effective chance"},
           rows);
  const auto value = [](double x) { return std::isnan(x) ? 0.0 : x; };
  const hpn::MeanAndStd pixel_physics = figure(&PixelScoringRun::pixel, &PixelScoringFigures::mass_physics_only),
                        pixel_habit = figure(&PixelScoringRun::pixel, &PixelScoringFigures::mass_correct_habit),
                        f_physics = figure(&PixelScoringRun::proprio, &PixelScoringFigures::mass_physics_only),
                        f_habit = figure(&PixelScoringRun::proprio, &PixelScoringFigures::mass_correct_habit);
  nb.BarPlot("mass.svg", "Mass on the true past: physics only and with the correct habit, from pixels and from f",
             "mass_gt", {"pixel physics only", "pixel + habit", "f physics only", "f + habit"},
             {value(pixel_physics.mean), value(pixel_habit.mean), value(f_physics.mean), value(f_habit.mean)},
             {value(pixel_physics.std), value(pixel_habit.std), value(f_physics.std), value(f_habit.std)});
  const double pixel_sigma = study.Mean(&PixelScoringRun::pixel_noise_sigma);
  const double proprio_sigma = study.Mean(&PixelScoringRun::proprio_noise_sigma);
  const double sigma_ratio = pixel_sigma / proprio_sigma;
  nb.Markdown("The pixel model's residual scale (mean over joints, rad) against f's: " +
              hpn::notebook::Format(pixel_sigma) + " against " + hpn::notebook::Format(proprio_sigma) + " (" +
              hpn::notebook::Format(sigma_ratio) + " x)" +
              (sigma_ratio > 1.0 ? ": l_phys from pixels is flatter, so the habit factor carries more of the ranking."
                                 : ": l_phys from pixels is as sharp as f's or sharper."));
  const double lift = value(figure(&PixelScoringRun::pixel, &PixelScoringFigures::mass_lift).mean);
  const double win = value(figure(&PixelScoringRun::pixel, &PixelScoringFigures::win_rate).mean);
  const bool above_chance =
      value(pixel_physics.mean) > value(figure(&PixelScoringRun::pixel, &PixelScoringFigures::effective_chance).mean);
  nb.json()["outcome"] = {{"pixel_habit_lift_positive", lift > 0.0},
                          {"pixel_correct_habit_wins", win > 0.5},
                          {"pixel_physics_above_chance", above_chance}};
  nb.Markdown(std::string("**Outcome.** ") +
              (lift > 0.0 && win > 0.5
                   ? "With l_phys read through the pixel model, the correct habit prior raises the mass on the true "
                     "past and beats a wrong operator's prior, as in the paper: reverse scoring works from pixels. "
                   : "With l_phys read through the pixel model, the correct habit prior does not both raise the mass "
                     "and beat a wrong operator's prior here, unlike the paper. ") +
              (above_chance ? "Pixel physics alone puts more mass on the true past than chance."
                            : "Pixel physics alone puts no more mass on the true past than chance: the pixel model's "
                              "next-joint error is too large to rank pasts by itself."));
}
