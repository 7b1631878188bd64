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

#include "hpn/studies/habit_density_study.h"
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
  nb.Record(hpn::studies::RunHabitDensityStudy(options, nb.context()));
  const nlohmann::json& r = nb.json();

  // %% [markdown]
  // ## 2. At lambda = 1, and what each costs

  // %%
  const std::string one = hpn::studies::FormatScale(1.0);
  const double gaussian_rate =
      r["densities"].contains("gaussian") ? r["densities"]["gaussian"]["candidates_per_second"].get<double>() : 0.0;
  std::vector<std::vector<std::string>> rows;
  for (const auto& [name, d] : r["densities"].items()) {
    const nlohmann::json& s = d["std"];
    const nlohmann::json& at = d["lambda"][one];
    const nlohmann::json& at_std = s["lambda"][one];
    const double rate = d["candidates_per_second"].get<double>();
    rows.push_back({name, FormatMeanStd(d["held_out_log_likelihood"], s["held_out_log_likelihood"]),
                    FormatMeanStd(d["operator_id_top1"], s["operator_id_top1"]),
                    FormatMeanStd(at["mass_gt"], at_std["mass_gt"]), FormatMeanStd(at["mass_lift"], at_std["mass_lift"]),
                    FormatMeanStd(at["habit_specific_lift"], at_std["habit_specific_lift"]),
                    FormatMeanStd(at["win_rate"], at_std["win_rate"]),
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
  const std::vector<double> lambdas = r["lambdas"].get<std::vector<double>>();
  int density_index = 0;
  for (const auto& [name, d] : r["densities"].items()) {
    hpn::notebook::Series w{name, {}, {}, {}}, m{name, {}, {}, {}}, l{name + ": mass lift", {}, {}, {}},
        h{name + ": habit-specific lift", {}, {}, {}};
    for (double lambda : lambdas) {
      const std::string key = hpn::studies::FormatScale(lambda);
      const nlohmann::json& at = d["lambda"][key];
      const nlohmann::json& at_std = d["std"]["lambda"][key];
      const auto add = [&](hpn::notebook::Series& series, const char* figure) {
        if (!at[figure].is_number()) return;
        series.x.push_back(lambda);
        series.y.push_back(at[figure].get<double>());
        series.err.push_back(at_std[figure].is_number() ? at_std[figure].get<double>() : 0.0);
      };
      add(w, "win_rate"), add(m, "mass_gt"), add(l, "mass_lift"), add(h, "habit_specific_lift");
      const auto value = [&](const char* figure) { return at[figure].is_number() ? at[figure].get<double>() : 0.0; };
      csv.push_back({static_cast<double>(density_index), lambda, value("mass_gt"), value("mass_lift"),
                     value("habit_specific_lift"), value("win_rate")});
    }
    win.push_back(w), mass.push_back(m), lift.push_back(l), lift.push_back(h);
    ++density_index;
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
  const nlohmann::json& curves = r["mixture_curves"];
  const auto curve = [&](const std::string& knob, const char* figure, const std::string& label) {
    hpn::notebook::Series s{label, {}, {}, {}};
    for (const auto& [key, at] : curves[knob].items()) {
      if (!at[figure].is_number()) continue;
      s.x.push_back(std::stod(key));
      s.y.push_back(at[figure].get<double>());
      const nlohmann::json& e = curves["std"][knob][key][figure];
      s.err.push_back(e.is_number() ? e.get<double>() : 0.0);
    }
    // Keys sort as text ("10" before "2"): order the points by x.
    std::vector<size_t> order(s.x.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return s.x[a] < s.x[b]; });
    hpn::notebook::Series sorted{label, {}, {}, {}};
    for (size_t i : order) sorted.x.push_back(s.x[i]), sorted.y.push_back(s.y[i]), sorted.err.push_back(s.err[i]);
    return sorted;
  };
  std::vector<std::vector<std::string>> knob_rows;
  for (const char* knob : {"components", "min_sigma"}) {
    for (const auto& [key, at] : curves[knob].items()) {
      const nlohmann::json& s = curves["std"][knob][key];
      knob_rows.push_back({knob, key, FormatMeanStd(at["held_out_log_likelihood"], s["held_out_log_likelihood"]),
                           FormatMeanStd(at["win_rate"], s["win_rate"]), FormatMeanStd(at["mass_lift"], s["mass_lift"]),
                           FormatMeanStd(at["habit_specific_lift"], s["habit_specific_lift"])});
    }
  }
  nb.Table({"knob", "value", "held-out log p (nats/action)", "win rate", "mass lift", "habit-specific lift"}, knob_rows);
  nb.LinePlot("components.svg", "The mixture over its number of components C (lambda = 1)", "C", "win rate",
              {curve("components", "win_rate", "win rate")});
  nb.LinePlot("components_log_likelihood.svg", "Held-out log-likelihood over C", "C", "nats per action",
              {curve("components", "held_out_log_likelihood", "held-out log p")});
  nb.LinePlot("min_sigma.svg", "The mixture over its scale floor (lambda = 1)", "floor (std of the actions)",
              "win rate", {curve("min_sigma", "win_rate", "win rate")}, true);
  nb.LinePlot("min_sigma_log_likelihood.svg", "Held-out log-likelihood over the scale floor",
              "floor (std of the actions)", "nats per action",
              {curve("min_sigma", "held_out_log_likelihood", "held-out log p")}, true);

  // %% [markdown]
  // ## 5. What it says

  // %%
  // The density with the higher mean win rate at lambda = 1, and whether the gap exceeds
  // the two stds together (otherwise the seeds do not separate them).
  std::string best;
  double best_rate = -1.0, best_std = 0.0, second_rate = -1.0, second_std = 0.0;
  nlohmann::json best_lambda = nlohmann::json::object();
  for (const auto& [name, d] : r["densities"].items()) {
    const double rate = d["lambda"][one]["win_rate"].get<double>();
    const nlohmann::json& s = d["std"]["lambda"][one]["win_rate"];
    const double spread = s.is_number() ? s.get<double>() : 0.0;
    if (rate > best_rate) {
      second_rate = best_rate, second_std = best_std;
      best = name, best_rate = rate, best_std = spread;
    } else if (rate > second_rate) {
      second_rate = rate, second_std = spread;
    }
    double top = -1.0;
    for (double lambda : lambdas) {
      const nlohmann::json& at = d["lambda"][hpn::studies::FormatScale(lambda)]["win_rate"];
      if (at.is_number() && at.get<double>() > top) top = at.get<double>(), best_lambda[name] = lambda;
    }
  }
  const bool clear = second_rate >= 0.0 && best_rate - second_rate > best_std + second_std;
  nb.json()["outcome"] = {{"best_density", best}, {"clear", clear}, {"best_lambda", best_lambda}};
  std::string text = "At lambda = 1 the " + best + " habit has the higher win rate (" + Format(best_rate);
  if (second_rate >= 0.0) text += " against " + Format(second_rate);
  text += clear ? "), by more than the two stds together." : "), within the seeds' spread: the seeds do not separate them.";
  text += " The win rate peaks at lambda =";
  for (const auto& [name, l] : best_lambda.items()) text += " " + Format(l.get<double>()) + " (" + name + ")";
  text += ".";
  nb.Markdown("**Outcome.** " + text);
}
