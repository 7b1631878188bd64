// %% [markdown]
// # Flow toys: OT-CFM against I-CFM
//
// docs/method.md §5 (a), the 2-D toy of the public OT-CFM reference: 8 Gaussians -> two moons,
// a 3 x 64 SELU velocity field, batch 256, sigma 0.1, 20k Adam iterations (600 with
// --quick). Each method's field is sampled by CVODE (Adams, rtol = atol = 1e-4) from 2000
// source draws; W2 (exact OT) against 2000 fresh target draws and the number of field
// evaluations (NFE) are reported over seeds 0, 1, 2. OT-CFM should reach I-CFM's W2 or
// better with fewer evaluations: its minibatch OT pairing straightens the paths.
//
// Run: `flow_toys [--seed S] [--quick] [--out DIR]`.

// %%
#include <map>

#include "hpn/studies/flow_studies.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

HPN_NOTEBOOK("flow_toys",
             "# Flow toys: OT-CFM against I-CFM\n\n"
             "8 Gaussians -> two moons (docs/method.md §5 (a)); W2 between 2000 generated and 2000 target samples "
             "(exact OT) and the NFE of CVODE at rtol = atol = 1e-4; mean +/- std over seeds 0, 1, 2 "
             "(offset by --seed).") {
  nb.TakesNoWorld("2-D toy distributions");

  // %% [markdown]
  // ## 1. Train and sample both methods over three seeds

  // %%
  hpn::studies::FlowToyOptions options;
  options.training.iterations = nb.quick() ? 600 : 20000;
  options.eval_samples = nb.quick() ? 400 : 2000;
  nlohmann::json methods;
  std::map<std::string, hpn::studies::FlowToyResult> first;
  for (auto method : {hpn::models::FlowMatchingMethod::kIcfm, hpn::models::FlowMatchingMethod::kOtcfm}) {
    options.training.method = method;
    hpn::studies::FlowToyStudy study =
        hpn::studies::FlowToyOverSeeds(options, {nb.seed(), nb.seed() + 1, nb.seed() + 2}, nb.context());
    methods[hpn::models::ToString(method)] = {{"mean", study.report}, {"std", study.report["std"]}};
    first.emplace(hpn::models::ToString(method), std::move(*study.first));
    nb.json()["config"] = study.report["config"];
  }
  for (const char* key : {"w2", "nfe", "iterations_per_second"}) {
    for (const char* m : {"icfm", "otcfm"}) {
      nb.json()[key][m] = methods[m]["mean"][key];
      nb.json()["std"][key][m] = methods[m]["std"][key];
    }
  }

  // %% [markdown]
  // ## 2. Table and figures

  // %%
  std::vector<std::vector<std::string>> rows;
  for (const char* m : {"icfm", "otcfm"}) {
    const nlohmann::json& mean = methods[m]["mean"];
    const nlohmann::json& std = methods[m]["std"];
    rows.push_back({m, hpn::notebook::FormatMeanStd(mean["w2"].get<double>(), std["w2"].get<double>()),
                    hpn::notebook::FormatMeanStd(mean["nfe"].get<double>(), std["nfe"].get<double>()),
                    hpn::notebook::Format(mean["iterations_per_second"].get<double>(), 4)});
  }
  nb.Table({"method", "W2", "NFE", "iterations/s"}, rows);
  const auto& ot = first.at("otcfm");
  const auto& independent = first.at("icfm");
  nb.ScatterPlot("samples.svg", "Generated samples (seed " + std::to_string(nb.seed()) + ") against the target", "x", "y",
                 {{"target", ot.target_samples}, {"icfm", independent.samples}, {"otcfm", ot.samples}});
  std::vector<hpn::notebook::PointSet> path = {{"t = 0 (source)", ot.source_samples}};
  for (size_t k = 0; k < ot.trajectory.size(); ++k) {
    path.push_back({"t = " + hpn::notebook::Format(options.trajectory_times[k], 2), ot.trajectory[k]});
  }
  path.push_back({"t = 1 (generated)", ot.samples});
  nb.ScatterPlot("trajectories.svg", "OT-CFM: particles along the flow", "x", "y", path);

  const double w2_ot = nb.json()["w2"]["otcfm"].get<double>(), w2_i = nb.json()["w2"]["icfm"].get<double>();
  const double nfe_ot = nb.json()["nfe"]["otcfm"].get<double>(), nfe_i = nb.json()["nfe"]["icfm"].get<double>();
  const bool holds = w2_ot <= w2_i && nfe_ot < nfe_i;
  nb.json()["outcome"] = {{"otcfm_w2_at_most_icfm", w2_ot <= w2_i}, {"otcfm_fewer_nfe", nfe_ot < nfe_i}};
  const hpn::studies::Outcome outcome = hpn::studies::FlowToysOutcome(nb.json());
  nb.json()["outcome"]["level"] = outcome.level;
  nb.Markdown("**Outcome (" + outcome.level + ").** " +
              (holds ? "OT-CFM reaches a W2 of " + hpn::notebook::Format(w2_ot) + " against I-CFM's " +
                           hpn::notebook::Format(w2_i) + " with " + hpn::notebook::Format(nfe_ot) + " evaluations against " +
                           hpn::notebook::Format(nfe_i) + ", as the reference reports."
                     : "OT-CFM does not beat I-CFM on both W2 and NFE here: W2 " + hpn::notebook::Format(w2_ot) +
                           " vs " + hpn::notebook::Format(w2_i) + ", NFE " + hpn::notebook::Format(nfe_ot) + " vs " +
                           hpn::notebook::Format(nfe_i) + "."));
}
