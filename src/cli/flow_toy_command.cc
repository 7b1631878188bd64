// hpn flow toy --source S --target T --method otcfm|icfm --iterations N --seed S --out R
#include <cstdio>

#include "flow_commands.h"
#include "hpn/inference/flow_toy_experiment.h"
#include "hpn/progress.h"
#include "hpn/report.h"
#include "flow_flags.h"
#include "options.h"
#include "points_csv.h"
#include "scoring.h"
#include "seeded_report.h"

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
  std::vector<nlohmann::json> per_seed;
  for (size_t s = 0; s < seeds.size(); ++s) {
    ProgressBar bar("flow toy " + method + " seed " + std::to_string(seeds[s]), toy.training.iterations, !quiet);
    toy.training.seed = seeds[s];
    toy.training.progress = [&bar](int it, int, double loss) { bar.Update(it, "loss " + std::to_string(loss)); };
    const inference::FlowToyResult result = inference::RunFlowToy(toy);
    bar.Finish();
    nlohmann::json run = result.ToJson();
    run["seed"] = seeds[s];
    per_seed.push_back(run);
    if (s == 0 && values.count("samples-csv")) {
      std::vector<std::pair<std::string, const Eigen::MatrixXd*>> rows = {{"source", &result.source_samples}};
      for (size_t k = 0; k < result.trajectory.size(); ++k) {
        rows.emplace_back("t=" + std::to_string(toy.trajectory_times[k]).substr(0, 4), &result.trajectory[k]);
      }
      rows.emplace_back("generated", &result.samples);
      rows.emplace_back("target", &result.target_samples);
      WritePointsCsv(samples_csv, "set,x,y", rows);
    }
    if (!quiet) {
      std::fprintf(stderr, "seed %llu: W2 %.4f, NFE %ld, %.0f iterations/s\n",
                   static_cast<unsigned long long>(seeds[s]), result.w2, result.sampling.rhs_evaluations,
                   result.training.iterations_per_second);
    }
  }
  nlohmann::json report = SeededReport(per_seed, seeds, "flow toy");
  toy.training.progress = nullptr;
  report["config"] = toy.ToJson();
  report["config"]["training"].erase("seed");
  WriteJsonReport(report, out);
  if (!quiet) {
    std::printf("%s %s -> %s: W2 %.4f (std %.4f), NFE %.0f, %.0f iterations/s; wrote %s\n", method.c_str(),
                source.c_str(), target.c_str(), report["w2"].get<double>(), report["std"]["w2"].get<double>(),
                report["nfe"].get<double>(), report["iterations_per_second"].get<double>(), out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
