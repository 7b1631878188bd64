// hpn demo: the main job on the embedded arm7 world.
//
// Until the model and scoring stages land, the main job generates the default arm7
// corpus, writes it and its summary report, and prints the summary.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/models/arm7_world.h"
#include "hpn/report.h"
#include "hpn/version.h"
#include "options.h"

namespace hpn::cli {

int RunDemo(const Args& args) {
  std::string out_dir;
  uint64_t seed = 0;
  po::options_description options("options");
  options.add_options()
      ("seed", po::value(&seed)->default_value(0), "seed of every random choice")
      ("out-dir", po::value(&out_dir)->default_value("hpn_demo"),
       "folder for arm7.h5 and report.json")
      ("quiet,q", "print only the summary");
  po::variables_map values;
  if (!ParseOptions("demo", "[--seed S] [--out-dir DIR]", args, options, values)) return 0;
  const bool quiet = values.count("quiet") > 0;

  std::filesystem::create_directories(out_dir);
  const std::filesystem::path data_path = std::filesystem::path(out_dir) / "arm7.h5";
  const std::filesystem::path report_path = std::filesystem::path(out_dir) / "report.json";

  const models::Arm7Options world_options;
  if (!quiet) std::printf("[1/2] generating the arm7 world (seed %llu)\n",
                          static_cast<unsigned long long>(seed));
  const auto start = std::chrono::steady_clock::now();
  const Dataset dataset = models::GenerateArm7(world_options, seed);
  WriteDataset(dataset, data_path);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!quiet) {
    std::printf("      %lld transitions in %.2f s\n", static_cast<long long>(dataset.num_transitions()),
                seconds);
    std::printf("[2/2] summarising %s\n\n", data_path.c_str());
  }
  const nlohmann::json summary = SummarizeDataset(dataset);
  std::cout << FormatDatasetSummary(summary);

  const nlohmann::json report = {
      {"command", "demo"},
      {"hpn_version", HPN_VERSION_STRING},
      {"seed", seed},
      {"config", nlohmann::json::parse(dataset.metadata.world_config_json)},
      {"dataset", data_path.string()},
      {"summary", summary},
  };
  WriteJsonReport(report, report_path);
  std::printf("\nwrote %s and %s\n", data_path.c_str(), report_path.c_str());
  return 0;
}

}  // namespace hpn::cli
