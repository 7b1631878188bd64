// hpn intervene | multistep --data D --dynamics F --out R: the physics-facing readouts of
// PROTOCOL §3 that probe a trained f (InterventionsOverSeeds, MultistepOverSeeds).
#include <cstdio>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/models/model_io.h"
#include "hpn/report.h"
#include "hpn/studies/readout_studies.h"
#include "options.h"

namespace hpn::cli {

int RunIntervene(const Args& args) {
  std::string data_path, dynamics_path, seeds_text, out, items_csv;
  inference::InterventionOptions interventions;
  po::options_description options("options");
  options.add_options()
      ("data", po::value(&data_path)->required(), "evaluation dataset E (.h5 or .csv)")
      ("dynamics", po::value(&dynamics_path)->required(), "dynamics model f (hpn train dynamics)")
      ("mix", po::value(&interventions.mix_alternatives)->default_value(interventions.mix_alternatives),
       "alternative actions per item for mix")
      ("seeds", po::value(&seeds_text)->default_value("0,1,2"), "comma list of seeds: mean and std")
      ("items-csv", po::value(&items_csv), "also write the first seed's per-item errors (CSV)")
      ("out", po::value(&out)->required(), "report to write (JSON)")
      ("quiet,q", "no summary line");
  po::variables_map values;
  if (!ParseOptions("intervene", "--data D --dynamics F [options] --out R", args, options, values)) return 0;
  const std::vector<uint64_t> seeds = ParseSeeds("intervene", seeds_text);
  const TransitionTable data = ReadDataset(data_path).Flatten();
  const models::DynamicsModel f = models::LoadDynamicsModel(dynamics_path);
  studies::InterventionsStudy study = studies::InterventionsOverSeeds(f, data, interventions, seeds, {"intervene", nullptr});
  nlohmann::json& report = study.report;
  report["config"]["data"] = data_path;
  report["config"]["dynamics"] = dynamics_path;
  WriteJsonReport(report, out);
  if (values.count("items-csv")) study.first->WriteItemsCsv(items_csv);
  if (!values.count("quiet")) {
    const nlohmann::json& r = report["ratios"];
    std::printf("MSE_true %.3e; ratios: shuffle %.1fx, mix %.1fx, swap_user %.1fx, zero %.1fx; wrote %s\n",
                report["mse_true"].get<double>(), r["shuffle"].get<double>(), r["mix"].get<double>(),
                r["swap_user"].get<double>(), r["zero"].get<double>(), out.c_str());
  }
  return 0;
}

int RunMultistep(const Args& args) {
  std::string data_path, dynamics_path, horizons_text, seeds_text, out;
  inference::MultistepOptions multistep;
  po::options_description options("options");
  options.add_options()
      ("data", po::value(&data_path)->required(), "evaluation dataset (.h5 or .csv)")
      ("dynamics", po::value(&dynamics_path)->required(), "dynamics model f (hpn train dynamics)")
      ("horizons", po::value(&horizons_text)->default_value("1,5,10"), "comma list of horizons H")
      ("windows", po::value(&multistep.max_windows)->default_value(multistep.max_windows), "windows per horizon")
      ("seeds", po::value(&seeds_text)->default_value("0,1,2"), "comma list of seeds: mean and std")
      ("out", po::value(&out)->required(), "report to write (JSON)")
      ("quiet,q", "no summary line");
  po::variables_map values;
  if (!ParseOptions("multistep", "--data D --dynamics F [options] --out R", args, options, values)) return 0;
  multistep.horizons = ParseWidths("multistep", "horizons", horizons_text);
  const std::vector<uint64_t> seeds = ParseSeeds("multistep", seeds_text);
  const Dataset data = ReadDataset(data_path);
  const models::DynamicsModel f = models::LoadDynamicsModel(dynamics_path);
  nlohmann::json report = studies::MultistepOverSeeds(f, data, multistep, seeds, {"multistep", nullptr});
  report["config"]["data"] = data_path;
  report["config"]["dynamics"] = dynamics_path;
  WriteJsonReport(report, out);
  if (!values.count("quiet")) {
    std::printf("multistep ratios (shuffled / true action sequences):");
    for (int h : multistep.horizons) std::printf(" H=%d %.1fx", h, report["ratios"][std::to_string(h)].get<double>());
    std::printf("; wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
