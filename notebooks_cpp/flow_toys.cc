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
  std::map<hpn::models::FlowMatchingMethod, hpn::studies::FlowToyStudy> methods;
  for (auto method : {hpn::models::FlowMatchingMethod::kIcfm, hpn::models::FlowMatchingMethod::kOtcfm}) {
    options.training.method = method;
    hpn::studies::FlowToyStudy study =
        hpn::studies::FlowToyOverSeeds(options, {nb.seed(), nb.seed() + 1, nb.seed() + 2}, nb.context());
    const std::string m = hpn::models::ToString(method);
    for (const char* key : {"w2", "nfe", "iterations_per_second"}) {
      nb.json()[key][m] = study.report[key];
      nb.json()["std"][key][m] = study.report["std"][key];
    }
    nb.json()["config"] = study.report["config"];
    methods.emplace(method, std::move(study));
  }

  // %% [markdown]
  // ## 2. Table and figures

  // %%
  using hpn::models::FlowMatchingMethod;
  using hpn::studies::FlowToyFigures;
  const hpn::studies::FlowToyStudy& ot_study = methods.at(FlowMatchingMethod::kOtcfm);
  const hpn::studies::FlowToyStudy& i_study = methods.at(FlowMatchingMethod::kIcfm);
  std::vector<std::vector<std::string>> rows;
  for (const auto& [method, study] : methods) {
    const hpn::MeanAndStd w2 = study.Summary(&FlowToyFigures::w2), nfe = study.Summary(&FlowToyFigures::nfe);
    rows.push_back({hpn::models::ToString(method), hpn::notebook::FormatMeanStd(w2.mean, w2.std),
                    hpn::notebook::FormatMeanStd(nfe.mean, nfe.std),
                    hpn::notebook::Format(study.Mean(&FlowToyFigures::iterations_per_second), 4)});
  }
  nb.Table({"method", "W2", "NFE", "iterations/s"}, rows);
  const hpn::studies::FlowToyResult& ot = *ot_study.first;
  const hpn::studies::FlowToyResult& independent = *i_study.first;
  nb.ScatterPlot("samples.svg", "Generated samples (seed " + std::to_string(nb.seed()) + ") against the target", "x", "y",
                 {{"target", ot.target_samples}, {"icfm", independent.samples}, {"otcfm", ot.samples}});
  std::vector<hpn::notebook::PointSet> path = {{"t = 0 (source)", ot.source_samples}};
  for (size_t k = 0; k < ot.trajectory.size(); ++k) {
    path.push_back({"t = " + hpn::notebook::Format(options.trajectory_times[k], 2), ot.trajectory[k]});
  }
  path.push_back({"t = 1 (generated)", ot.samples});
  nb.ScatterPlot("trajectories.svg", "OT-CFM: particles along the flow", "x", "y", path);

  const double w2_ot = ot_study.Mean(&FlowToyFigures::w2), w2_i = i_study.Mean(&FlowToyFigures::w2);
  const double nfe_ot = ot_study.Mean(&FlowToyFigures::nfe), nfe_i = i_study.Mean(&FlowToyFigures::nfe);
  const hpn::studies::FlowToysFigures figures = hpn::studies::ReadFlowToys(i_study, ot_study);
  const bool holds = figures.otcfm_w2_at_most_icfm && figures.otcfm_fewer_nfe;
  nb.json()["outcome"] = hpn::internal::FieldsToJson(figures);
  const hpn::studies::Outcome outcome = hpn::studies::FlowToysOutcome(figures);
  nb.json()["outcome"]["level"] = outcome.level;
  nb.Markdown("**Outcome (" + outcome.level + ").** " +
              (holds ? "OT-CFM reaches a W2 of " + hpn::notebook::Format(w2_ot) + " against I-CFM's " +
                           hpn::notebook::Format(w2_i) + " with " + hpn::notebook::Format(nfe_ot) + " evaluations against " +
                           hpn::notebook::Format(nfe_i) + ", as the reference reports."
                     : "OT-CFM does not beat I-CFM on both W2 and NFE here: W2 " + hpn::notebook::Format(w2_ot) +
                           " vs " + hpn::notebook::Format(w2_i) + ", NFE " + hpn::notebook::Format(nfe_ot) + " vs " +
                           hpn::notebook::Format(nfe_i) + "."));
}
