// hpn flow toy --source S --target T --method otcfm|icfm --iterations N --seed S --out R
#include <cstdio>

#include "flow_commands.h"
#include "flow_flags.h"
#include "hpn/report.h"
#include "hpn/studies/flow_studies.h"
#include "options.h"
#include "points_csv.h"
#include "progress_bars.h"

namespace hpn::cli {

int RunFlowToyCommand(const Args& args) {
  const std::string command = "flow toy";
  inference::FlowToyOptions toy;
  std::string source, target, seeds_text, out, samples_csv;
  po::options_description options("options");
  options.add_options()
      ("source", po::value(&source)->default_value("8gaussians"), "standard_normal or 8gaussians")
      ("target", po::value(&target)->default_value("moons"), "moons, 8gaussians or standard_normal")
      ("width", po::value(&toy.width)->default_value(toy.width), "width of the three hidden layers");
  FlowTrainingFlags().Add(options);
  options.add_options()
      ("samples", po::value(&toy.eval_samples)->default_value(toy.eval_samples), "particles sampled for W2")
      ("rtol", po::value(&toy.ode.rtol)->default_value(toy.ode.rtol), "CVODE relative tolerance")
      ("atol", po::value(&toy.ode.atol)->default_value(toy.ode.atol), "CVODE absolute tolerance")
      ("seeds", po::value(&seeds_text)->default_value("0,1,2"), "comma list of seeds: mean and std (--seed S: one)")
      ("out", po::value(&out)->required(), "report to write (JSON)")
      ("samples-csv", po::value(&samples_csv),
       "write the first seed's source, trajectory, generated and target points (CSV)")
      ("quiet,q", "no progress bar");
  po::variables_map values;
  if (!ParseOptions(command, "--source S --target T --method otcfm|icfm [options] --out R", args, options,
                    values)) {
    return 0;
  }
  const bool quiet = values.count("quiet") > 0;
  const std::vector<uint64_t> seeds = values.count("seed") ? std::vector<uint64_t>{values["seed"].as<uint64_t>()}
                                                           : ParseSeeds(command, seeds_text);
  toy.training = FlowTrainingFlags::Apply(command, values, toy.training);
  const std::string method = models::ToString(toy.training.method);
  try {
    toy.source = models::ParseToyDistribution(source);
    toy.target = models::ParseToyDistribution(target);
    toy.Validate();
  } catch (const std::exception& e) {
    throw UsageError{command, e.what()};
  }
  ProgressBars bars(!quiet);
  studies::FlowToyStudy study = studies::FlowToyOverSeeds(toy, seeds, bars.Context(command));
  if (values.count("samples-csv")) {
    const inference::FlowToyResult& result = *study.first;
    std::vector<std::pair<std::string, const Eigen::MatrixXd*>> rows = {{"source", &result.source_samples}};
    for (size_t k = 0; k < result.trajectory.size(); ++k) {
      rows.emplace_back("t=" + std::to_string(toy.trajectory_times[k]).substr(0, 4), &result.trajectory[k]);
    }
    rows.emplace_back("generated", &result.samples);
    rows.emplace_back("target", &result.target_samples);
    WritePointsCsv(samples_csv, "set,x,y", rows);
  }
  const nlohmann::json& report = study.report;
  WriteJsonReport(report, out);
  if (!quiet) {
    std::printf("%s %s -> %s: W2 %.4f (std %.4f), NFE %.0f, %.0f iterations/s; wrote %s\n", method.c_str(),
                source.c_str(), target.c_str(), report["w2"].get<double>(), report["std"]["w2"].get<double>(),
                report["nfe"].get<double>(), report["iterations_per_second"].get<double>(), out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
