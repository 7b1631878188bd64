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
  nb.Record(hpn::studies::MatchedStatesOverWorlds(nb.world_options(), options,
                                                  {nb.seed(), nb.seed() + 1, nb.seed() + 2}, nb.context()));
  const nlohmann::json& r = nb.json();
  const nlohmann::json& s = r["std"];

  // %% [markdown]
  // ## 2. At the headline radius, and over radii

  // %%
  nb.Table({"readout (radius " + Format(options.radius) + " rad)", "hpn", "paper"},
           {{"S, between operators (rad/s)^2", FormatMeanStd(r["s"], s["s"]), "-"},
            {"H, within an operator (rad/s)^2", FormatMeanStd(r["h"], s["h"]), "-"},
            {"S / H", FormatMeanStd(r["s_over_h"], s["s_over_h"]), "S >~ H"},
            {"S / H, null (operators permuted within tasks)", FormatMeanStd(r["null"]["s_over_h"], s["null"]["s_over_h"]), "-"},
            {"S / H over its null", FormatMeanStd(r["excess_s_over_h"], s["excess_s_over_h"]), "-"},
            {"1-NN operator accuracy at matched states", FormatMeanStd(r["accuracy"], s["accuracy"]), "-"},
            {"1-NN accuracy - own operator's share", FormatMeanStd(r["excess_accuracy"], s["excess_accuracy"]), "-"},
            {"own operator's share of the neighbours", FormatMeanStd(r["neighbour_share"], s["neighbour_share"]), "-"},
            {"majority share of the neighbours", FormatMeanStd(r["majority_share"], s["majority_share"]), "-"},
            {"matched fraction of transitions", FormatMeanStd(r["matched_fraction"], s["matched_fraction"]), "-"}});
  hpn::notebook::Series ratio{"S / H", {}, {}, {}}, accuracy{"1-NN accuracy", {}, {}, {}},
      share{"own operator's share", {}, {}, {}};
  std::vector<std::vector<double>> csv;
  for (size_t i = 0; i < r["curve"].size(); ++i) {
    const nlohmann::json& c = r["curve"][i];
    const nlohmann::json& cs = s["curve"][i];
    if (c["s_over_h"].is_null()) continue;  // nothing matched at this radius
    const double radius = c["radius"].get<double>();
    ratio.x.push_back(radius), ratio.y.push_back(c["s_over_h"].get<double>()), ratio.err.push_back(cs["s_over_h"].get<double>());
    accuracy.x.push_back(radius), accuracy.y.push_back(c["accuracy"].get<double>()),
        accuracy.err.push_back(cs["accuracy"].get<double>());
    share.x.push_back(radius), share.y.push_back(c["neighbour_share"].get<double>()),
        share.err.push_back(cs["neighbour_share"].get<double>());
    csv.push_back({radius, c["matched_fraction"].get<double>(), c["s"].get<double>(), c["h"].get<double>(),
                   c["s_over_h"].get<double>(), c["accuracy"].get<double>(), c["neighbour_share"].get<double>(),
                   c["majority_share"].get<double>()});
  }
  nb.Csv("radii.csv", {"radius", "matched_fraction", "s", "h", "s_over_h", "accuracy", "neighbour_share", "majority_share"},
         csv);
  nb.LinePlot("s_over_h.svg", "S / H at matched states over the matching radius (mean +/- std; null at the headline "
              "radius: " + Format(r["null"]["s_over_h"].get<double>()) + ")", "radius (rad)", "S / H", {ratio}, true);
  nb.LinePlot("accuracy.svg", "Operator from the action at matched states, against its baseline", "radius (rad)",
              "accuracy", {accuracy, share}, true);

  // %% [markdown]
  // ## 3. What it says

  // %%
  const hpn::studies::Outcome outcome = hpn::studies::MatchedStateOutcome(r);
  nb.json()["outcome"] = {{"level", outcome.level}};
  nb.Markdown("**Outcome (" + outcome.level + ").** " + outcome.reason);
}
