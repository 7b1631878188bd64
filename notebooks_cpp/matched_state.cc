// %% [markdown]
// # State-matched neighbourhoods: is there operator information left at matched states?
//
// docs/method.md §3. Transitions are matched when they come from different episodes, share
// the task and the waypoint (so the same command u) and their states lie within a radius
// of each other. At matched (z, u) the SCM a = g(h, z, u) leaves only the habit h and the
// noise: S, the action spread between operators, against H, the spread within an operator,
// and a 1-nearest-neighbour classifier in action among the matched neighbours against the
// share of the transition's own operator among them. S / H sits above 1 even between
// identical operators (the neighbourhoods, not the habits), so it is read against a null,
// the operators permuted across each task's episodes: what counts is its excess over the
// null. The paper finds S >~ H: operator information survives matching.
//
// Run: `matched_state [--seed S] [--quick] [--out DIR]`.

// %%
#include <cmath>
#include <optional>
#include <type_traits>

#include "hpn/studies/matched_state_study.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

HPN_NOTEBOOK("matched_state",
             "# State-matched neighbourhoods\n\nThe action spread between operators (S) against within an operator "
             "(H) at matched states, and an operator classifier restricted to them (docs/method.md §3); mean +/- std "
             "over pipeline seeds S, S+1, S+2.") {
  using hpn::notebook::Format;
  using hpn::notebook::FormatMeanStd;

  // %% [markdown]
  // ## 1. Every transition against its matched neighbours, over pipeline seeds

  // %%
  const hpn::studies::MatchedStateOptions options;
  using hpn::studies::MatchedFigures, hpn::studies::MatchedStateRun;
  const hpn::studies::SeededRuns<MatchedStateRun> study = hpn::studies::MatchedStatesOverWorlds(
      nb.world_options(), options, {nb.seed(), nb.seed() + 1, nb.seed() + 2}, nb.context());
  nb.Record(study.report);
  const auto cell = [&](const auto& figure) { return FormatMeanStd(study.Summary(figure)); };

  // %% [markdown]
  // ## 2. At the headline radius, and over radii

  // %%
  const auto of = [](std::optional<double> MatchedFigures::*x) { return [x](const MatchedStateRun& r) { return r.*x; }; };
  nb.Table({"readout (radius " + Format(options.radius) + " rad)", "hpn", "paper"},
           {{"S, between operators (rad/s)^2", cell(of(&MatchedFigures::s)), "-"},
            {"H, within an operator (rad/s)^2", cell(of(&MatchedFigures::h)), "-"},
            {"S / H", cell(of(&MatchedFigures::s_over_h)), "S >~ H"},
            {"S / H, null (operators permuted within tasks)",
             cell([](const MatchedStateRun& r) { return r.null.s_over_h; }), "-"},
            {"S / H over its null", cell([](const MatchedStateRun& r) { return r.excess_s_over_h; }), "-"},
            {"1-NN operator accuracy at matched states", cell(of(&MatchedFigures::accuracy)), "-"},
            {"1-NN accuracy - own operator's share",
             cell([](const MatchedStateRun& r) { return r.excess_accuracy; }), "-"},
            {"own operator's share of the neighbours", cell(of(&MatchedFigures::neighbour_share)), "-"},
            {"majority share of the neighbours", cell(of(&MatchedFigures::majority_share)), "-"},
            {"matched fraction of transitions", cell([](const MatchedStateRun& r) { return r.matched_fraction; }),
             "-"}});
  hpn::notebook::Series ratio{"S / H", {}, {}, {}}, accuracy{"1-NN accuracy", {}, {}, {}},
      share{"own operator's share", {}, {}, {}};
  std::vector<std::vector<double>> csv;
  for (size_t i = 0; i < options.radii.size(); ++i) {
    const auto at = [i](std::optional<double> MatchedFigures::*x) {
      return [i, x](const MatchedStateRun& r) { return r.curve[i].*x; };
    };
    const hpn::MeanAndStd s_over_h = study.Summary(at(&MatchedFigures::s_over_h));
    if (std::isnan(s_over_h.mean)) continue;  // nothing matched at this radius on some seed
    const hpn::MeanAndStd a = study.Summary(at(&MatchedFigures::accuracy)), n = study.Summary(at(&MatchedFigures::neighbour_share));
    const double radius = options.radii[i];
    ratio.x.push_back(radius), ratio.y.push_back(s_over_h.mean), ratio.err.push_back(s_over_h.std);
    accuracy.x.push_back(radius), accuracy.y.push_back(a.mean), accuracy.err.push_back(a.std);
    share.x.push_back(radius), share.y.push_back(n.mean), share.err.push_back(n.std);
    csv.push_back({radius, study.Summary([i](const MatchedStateRun& r) { return r.curve[i].matched_fraction; }).mean,
                   study.Summary(at(&MatchedFigures::s)).mean, study.Summary(at(&MatchedFigures::h)).mean, s_over_h.mean, a.mean,
                   n.mean, study.Summary(at(&MatchedFigures::majority_share)).mean});
  }
  nb.Csv("radii.csv", {"radius", "matched_fraction", "s", "h", "s_over_h", "accuracy", "neighbour_share", "majority_share"},
         csv);
  nb.LinePlot("s_over_h.svg", "S / H at matched states over the matching radius (mean +/- std; null at the headline "
              "radius: " + Format(study.Summary([](const MatchedStateRun& r) { return r.null.s_over_h; }).mean) + ")",
              "radius (rad)", "S / H", {ratio}, true);
  nb.LinePlot("accuracy.svg", "Operator from the action at matched states, against its baseline", "radius (rad)",
              "accuracy", {accuracy, share}, true);

  // %% [markdown]
  // ## 3. What it says

  // %%
  const hpn::studies::Outcome outcome = hpn::studies::MatchedStateOutcome(hpn::studies::ReadMatchedStates(study));
  nb.json()["outcome"] = {{"level", outcome.level}};
  nb.Markdown("**Outcome (" + outcome.level + ").** " + outcome.reason);
}
