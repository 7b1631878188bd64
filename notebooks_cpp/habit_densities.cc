// %% [markdown]
// # Habit densities: does a multimodal habit rank pasts better, and at which weight?
//
// docs/method.md §2. Within one operator, actions are multimodal: arm7's habits pause
// (a ~ 0) beside their motion, overshoot and tremble. The Gaussian habit factor gives each
// operator one mode; the mixture habit (C components) can put mass on several. Per
// pipeline seed (world, split, f and every habit model drawn and trained per seed), each
// density's per-operator and pooled habits are trained on the same episodes and read on
// the same test set: the held-out log-likelihood of the actions, operator identification,
// and reverse scoring over the prior weight lambda in L = l_phys + lambda l_hab (lambda = 0
// is physics alone: every prior ties, win rate 1/2), on the same trials and candidates
// for every lambda. The scorer's throughput per density is timed on this machine. The
// flow habit (a conditional flow per operator, its exact log-density by CVODES) is the
// third density; the mixture's two knobs, C and its scale floor, are shown as curves.
//
// Run: `habit_densities [--seed S] [--quick] [--preset droid-like] [--habit-preset subtle] [--out DIR]`
// (pipeline seeds S, S+1, S+2; S, S+1 under --quick).

// %%
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "hpn/studies/habit_density_study.h"
#include "hpn/studies/outcomes.h"
#include "hpn/studies/reverse_scoring_study.h"
#include "notebook.h"

HPN_NOTEBOOK("habit_densities",
             "# Habit densities\n\nThe Gaussian, mixture and flow habit factors against each other: held-out "
             "log-likelihood, operator identification and reverse scoring over the prior weight lambda, mean +/- std "
             "over pipeline seeds (docs/method.md §2).") {
  using hpn::notebook::Format;
  using hpn::notebook::FormatMeanStd;

  // %% [markdown]
  // ## 1. Each density trained and scored on every pipeline world

  // %%
  hpn::studies::HabitDensityStudyOptions options;
  options.world = nb.world_options();
  options.scoring.num_trials = nb.quick() ? 150 : 1000;
  options.seeds = nb.quick() ? std::vector<uint64_t>{nb.seed(), nb.seed() + 1}
                             : std::vector<uint64_t>{nb.seed(), nb.seed() + 1, nb.seed() + 2};
  const hpn::studies::HabitDensityStudy study = hpn::studies::RunHabitDensityStudy(options, nb.context());
  nb.Record(study.report);
  using hpn::studies::HabitReadout;
  using hpn::studies::LambdaFigures;
  using hpn::studies::MixturePoint;
  using Figure = double LambdaFigures::*;
  // A figure at lambda l, its mean and std over the pipeline seeds.
  const auto at = [](const hpn::studies::SeededRuns<HabitReadout>& runs, double l, Figure figure) {
    return runs.Summary([=](const HabitReadout& r) { return r.at(l).*figure; });
  };

  // %% [markdown]
  // ## 2. At lambda = 1, and what each costs

  // %%
  const auto rate_of = [](const hpn::studies::SeededRuns<HabitReadout>& runs) {
    return runs.Mean(&HabitReadout::candidates_per_second);
  };
  const auto gaussian = std::find(study.densities.begin(), study.densities.end(), hpn::models::HabitDensity::kGaussian);
  const double gaussian_rate = gaussian != study.densities.end() ? rate_of(study.of(*gaussian)) : 0.0;
  std::vector<std::vector<std::string>> rows;
  for (size_t d = 0; d < study.densities.size(); ++d) {
    const hpn::studies::SeededRuns<HabitReadout>& runs = study.by_density[d];
    const double rate = rate_of(runs);
    rows.push_back({hpn::models::ToString(study.densities[d]),
                    FormatMeanStd(runs.Summary(&HabitReadout::held_out_log_likelihood)),
                    FormatMeanStd(runs.Summary(&HabitReadout::operator_id_top1)),
                    FormatMeanStd(at(runs, 1.0, &LambdaFigures::mass_gt)),
                    FormatMeanStd(at(runs, 1.0, &LambdaFigures::mass_lift)),
                    FormatMeanStd(at(runs, 1.0, &LambdaFigures::habit_specific_lift)),
                    FormatMeanStd(at(runs, 1.0, &LambdaFigures::win_rate)),
                    Format(rate) + (gaussian_rate > 0.0 ? " (" + Format(rate / gaussian_rate) + "x gaussian)" : "")});
  }
  nb.Table({"density", "held-out log p(a | z, u, k) (nats/action)", "operator id top1", "mass_gt (correct, lambda 1)",
            "mass lift", "habit-specific lift", "win rate", "candidates / s"},
           rows);

  // %% [markdown]
  // ## 3. Over the prior weight

  // %%
  std::vector<hpn::notebook::Series> win, mass, lift, specific;
  std::vector<std::vector<double>> csv;
  const std::vector<double>& lambdas = options.lambdas;
  for (size_t d = 0; d < study.densities.size(); ++d) {
    const std::string name = hpn::models::ToString(study.densities[d]);
    const hpn::studies::SeededRuns<HabitReadout>& runs = study.by_density[d];
    hpn::notebook::Series w{name, {}, {}, {}}, m{name, {}, {}, {}}, l{name + ": mass lift", {}, {}, {}},
        h{name + ": habit-specific lift", {}, {}, {}};
    for (double lambda : lambdas) {
      const auto add = [&](hpn::notebook::Series& series, Figure figure) {
        const hpn::MeanAndStd f = at(runs, lambda, figure);
        if (std::isnan(f.mean)) return;
        series.x.push_back(lambda);
        series.y.push_back(f.mean);
        series.err.push_back(hpn::notebook::ErrorBar(f));
      };
      add(w, &LambdaFigures::win_rate), add(m, &LambdaFigures::mass_gt), add(l, &LambdaFigures::mass_lift),
          add(h, &LambdaFigures::habit_specific_lift);
      const auto value = [&](Figure figure) {
        const double v = at(runs, lambda, figure).mean;
        return std::isnan(v) ? 0.0 : v;
      };
      csv.push_back({static_cast<double>(d), lambda, value(&LambdaFigures::mass_gt), value(&LambdaFigures::mass_lift),
                     value(&LambdaFigures::habit_specific_lift), value(&LambdaFigures::win_rate)});
    }
    win.push_back(w), mass.push_back(m), lift.push_back(l), lift.push_back(h);
  }
  nb.Csv("lambda_curves.csv", {"density_index", "lambda", "mass_gt", "mass_lift", "habit_specific_lift", "win_rate"},
         csv);
  nb.Markdown("`density_index` follows the table's order.");
  nb.LinePlot("win_rate.svg", "Win rate of the correct operator's prior over lambda (mean +/- std)", "lambda",
              "win rate", win);
  nb.LinePlot("mass_gt.svg", "Mass on the true past under the correct habit over lambda", "lambda", "mass_gt", mass);
  nb.LinePlot("lifts.svg", "Mass lift and habit-specific lift over lambda", "lambda", "lift", lift);

  // %% [markdown]
  // ## 4. The mixture's knobs
  //
  // Its number of components C and its scale floor (in standard deviations of the actions)
  // each varied from the headline mixture, at lambda = 1.

  // %%
  using Knob = std::map<std::string, MixturePoint> hpn::studies::MixtureCurves::*;
  // A knob's points in the order of its values (C as its decimal, the floor by FormatScale).
  struct KnobValues {
    const char* name;
    Knob knob;
    std::vector<std::pair<double, std::string>> points;
  };
  std::vector<KnobValues> knobs = {{"components", &hpn::studies::MixtureCurves::components, {}},
                                   {"min_sigma", &hpn::studies::MixtureCurves::min_sigma, {}}};
  for (int c : options.mixture_components) knobs[0].points.push_back({c, std::to_string(c)});
  for (double m : options.mixture_min_sigmas) knobs[1].points.push_back({m, hpn::studies::FormatScale(m)});
  for (KnobValues& k : knobs) std::sort(k.points.begin(), k.points.end());
  const auto point = [&](const KnobValues& k, const std::string& key, double MixturePoint::*figure) {
    return study.mixture_curves->Summary(
        [&](const hpn::studies::MixtureCurves& c) { return (c.*k.knob).at(key).*figure; });
  };
  const auto curve = [&](const KnobValues& k, double MixturePoint::*figure, const std::string& label) {
    hpn::notebook::Series s{label, {}, {}, {}};
    for (const auto& [x, key] : k.points) {
      const hpn::MeanAndStd f = point(k, key, figure);
      if (std::isnan(f.mean)) continue;
      s.x.push_back(x);
      s.y.push_back(f.mean);
      s.err.push_back(hpn::notebook::ErrorBar(f));
    }
    return s;
  };
  std::vector<std::vector<std::string>> knob_rows;
  for (const KnobValues& k : knobs) {
    for (const auto& [x, key] : k.points) {
      knob_rows.push_back({k.name, key, FormatMeanStd(point(k, key, &MixturePoint::held_out_log_likelihood)),
                           FormatMeanStd(point(k, key, &MixturePoint::win_rate)),
                           FormatMeanStd(point(k, key, &MixturePoint::mass_lift)),
                           FormatMeanStd(point(k, key, &MixturePoint::habit_specific_lift))});
    }
  }
  nb.Table({"knob", "value", "held-out log p (nats/action)", "win rate", "mass lift", "habit-specific lift"}, knob_rows);
  nb.LinePlot("components.svg", "The mixture over its number of components C (lambda = 1)", "C", "win rate",
              {curve(knobs[0], &MixturePoint::win_rate, "win rate")});
  nb.LinePlot("components_log_likelihood.svg", "Held-out log-likelihood over C", "C", "nats per action",
              {curve(knobs[0], &MixturePoint::held_out_log_likelihood, "held-out log p")});
  nb.LinePlot("min_sigma.svg", "The mixture over its scale floor (lambda = 1)", "floor (std of the actions)",
              "win rate", {curve(knobs[1], &MixturePoint::win_rate, "win rate")}, true);
  nb.LinePlot("min_sigma_log_likelihood.svg", "Held-out log-likelihood over the scale floor",
              "floor (std of the actions)", "nats per action",
              {curve(knobs[1], &MixturePoint::held_out_log_likelihood, "held-out log p")}, true);

  // %% [markdown]
  // ## 5. What it says

  // %%
  const hpn::studies::HabitDensityFigures figures = hpn::studies::ReadHabitDensities(study, lambdas);
  const std::string& best = figures.best_density;
  const double best_rate = figures.best_rate, second_rate = figures.second_rate;
  const bool clear = figures.clear;
  nb.json()["outcome"] = {{"best_density", best}, {"clear", clear}, {"best_lambda", figures.best_lambda}};
  std::string text = "At lambda = 1 the " + best + " habit has the higher win rate (" + Format(best_rate);
  if (second_rate >= 0.0) text += " against " + Format(second_rate);
  text += clear ? "), by more than the two stds together." : "), within the seeds' spread: the seeds do not separate them.";
  text += " The win rate peaks at lambda =";
  for (const auto& [name, l] : figures.best_lambda) text += " " + Format(l) + " (" + name + ")";
  text += ".";
  nb.Markdown("**Outcome.** " + text);
}
