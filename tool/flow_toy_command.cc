// hpn flow toy --source S --target T --method otcfm|icfm --iterations N --seed S --out R
#include <cstdio>

#include "flow_commands.h"
#include "flow_flags.h"
#include "hpn/report.h"
#include "hpn/studies/flow_studies.h"
#include "model_flags.h"
#include "hpn/points_csv.h"
#include "hpn/studies/progress_bars.h"

namespace hpn::cli {

int RunFlowToyCommand(const Args& args) {
  studies::FlowToyOptions toy;
  std::string source = "8gaussians", target = "moons", out, samples_csv;
  FlowTrainingFlags training;
  SeedsFlags seeds_flags("0,1,2");
  Flags flags("flow toy", "--source S --target T --method otcfm|icfm [options] --out R");
  flags.Add("source", &source, "standard_normal or 8gaussians")
      .Add("target", &target, "moons, 8gaussians or standard_normal")
      .Add("width", &toy.width, "width of the three hidden layers");
  training.Add(flags);
  flags.Add("samples", &toy.eval_samples, "particles sampled for W2", "eval_samples")
      .Add("rtol", &toy.ode.rtol, "CVODE relative tolerance")
      .Add("atol", &toy.ode.atol, "CVODE absolute tolerance")
      .Required("out", &out, "report to write (JSON; - for standard output)")
      .Optional("samples-csv", &samples_csv, "write the first seed's source, trajectory, generated and target points (CSV)")
      .Switch("quiet,q", "no progress bar");
  seeds_flags.Add(flags);
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  const std::vector<uint64_t> seeds = seeds_flags.Seeds(flags);
  toy.training = training.Apply(flags, toy.training);
  const std::string method = models::ToString(toy.training.method);
  toy.source = flags.CheckFlag("source", [&] { return models::ParseToyDistribution(source); });
  toy.target = flags.CheckFlag("target", [&] { return models::ParseToyDistribution(target); });
  flags.Check([&] { toy.Validate(); });
  flags.CheckOutput("out", out);
  studies::ProgressBars bars(!quiet);
  studies::FlowToyStudy study = studies::FlowToyOverSeeds(toy, seeds, bars.Context("flow toy"));
  // Under hpn-mpi rank 0 runs the first seed; a rank left without a seed has no run to
  // write (and writes nothing).
  if (flags.Given("samples-csv") && study.first) {
    const studies::FlowToyResult& result = *study.first;
    std::vector<std::pair<std::string, const Eigen::MatrixXd*>> rows = {{"source", &result.source_samples}};
    for (size_t k = 0; k < result.trajectory.size(); ++k) {
      rows.emplace_back("t=" + std::to_string(toy.trajectory_times[k]).substr(0, 4), &result.trajectory[k]);
    }
    rows.emplace_back("generated", &result.samples);
    rows.emplace_back("target", &result.target_samples);
    WritePointsCsv(samples_csv, "set,x,y", rows);
  }
  WriteJsonReport(study.report, out);
  if (!quiet) {
    using studies::FlowToyFigures;
    const MeanAndStd w2 = study.Summary(&FlowToyFigures::w2);
    std::fprintf(Flags::SummaryStream(out), "%s %s -> %s: W2 %s (std %s), NFE %s, %s iterations/s; wrote %s\n",
                 method.c_str(), source.c_str(), target.c_str(), Figure(w2.mean, "%.4f").c_str(),
                 Figure(w2.std, "%.4f").c_str(), Figure(study.Mean(&FlowToyFigures::nfe), "%.0f").c_str(),
                 Figure(study.Mean(&FlowToyFigures::iterations_per_second), "%.0f").c_str(), out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
