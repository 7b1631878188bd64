// hpn louo | fingerprint: the readouts of PROTOCOL §3 that compare operators
// (LouoOverSeeds, FingerprintOverSeeds).
#include <cstdio>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/models/model_io.h"
#include "hpn/report.h"
#include "hpn/studies/readout_studies.h"
#include "options.h"
#include "progress_bars.h"

namespace hpn::cli {

int RunLouo(const Args& args) {
  std::string data_path, hidden, operators_text, seeds_text, out;
  models::LouoOptions louo;
  po::options_description options("options");
  options.add_options()
      ("data", po::value(&data_path)->required(), "dataset (.h5 or .csv)")
      ("hidden", po::value(&hidden)->default_value("64,64"), "hidden widths of every f (residual MLP)")
      ("epochs", po::value(&louo.training.train.epochs)->default_value(louo.training.train.epochs), "training epochs")
      ("operators", po::value(&operators_text)->default_value(""), "comma list of operators (default: all)")
      ("seeds", po::value(&seeds_text)->default_value("0"), "comma list of seeds: mean and std")
      ("out", po::value(&out)->required(), "report to write (JSON)")
      ("quiet,q", "no progress bar or summary");
  po::variables_map values;
  if (!ParseOptions("louo", "--data D [options] --out R", args, options, values)) return 0;
  const bool quiet = values.count("quiet") > 0;
  louo.spec.hidden = ParseWidths("louo", "hidden", hidden);
  louo.operators = ParseIntList("louo", "operators", operators_text, 0);
  const std::vector<uint64_t> seeds = ParseSeeds("louo", seeds_text);
  const Dataset data = ReadDataset(data_path);
  ProgressBars bars(!quiet);
  nlohmann::json report = studies::LouoOverSeeds(data, louo, seeds, bars.Context("louo"));
  report["config"]["data"] = data_path;
  WriteJsonReport(report, out);
  if (!quiet) {
    std::printf("louo: MSE / MSE_self: pooled others %.2fx, single other %.2fx; wrote %s\n",
                report["ratios"]["pooled_others"].get<double>(), report["ratios"]["single_other"].get<double>(),
                out.c_str());
  }
  return 0;
}

int RunFingerprint(const Args& args) {
  std::string data_path, habits_path, seeds_text, out;
  po::options_description options("options");
  options.add_options()
      ("data", po::value(&data_path)->required(), "episodes to classify (.h5 or .csv)")
      ("habits", po::value(&habits_path)->required(), "pooled habit model pi (hpn train habit --pooled)")
      ("seeds", po::value(&seeds_text)->default_value("0,1,2"), "comma list of seeds (the scramble control)")
      ("out", po::value(&out)->required(), "report to write (JSON)")
      ("quiet,q", "no summary line");
  po::variables_map values;
  if (!ParseOptions("fingerprint", "--data D --habits POOLED [options] --out R", args, options, values)) return 0;
  const std::vector<uint64_t> seeds = ParseSeeds("fingerprint", seeds_text);
  const Dataset data = ReadDataset(data_path);
  const models::HabitModel pooled = models::LoadHabitModel(habits_path);
  if (!pooled.pooled()) throw UsageError{"fingerprint", "--habits must be a pooled habit model (hpn train habit --pooled)"};
  nlohmann::json report = studies::FingerprintOverSeeds(pooled, data, seeds, {"fingerprint", nullptr});
  report["config"]["data"] = data_path;
  report["config"]["habits"] = habits_path;
  WriteJsonReport(report, out);
  if (!values.count("quiet")) {
    std::printf("fingerprint accuracy %.3f vs majority %.3f; scramble %.3f; wrote %s\n",
                report["accuracy"].get<double>(), report["majority"].get<double>(), report["scramble"].get<double>(),
                out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
