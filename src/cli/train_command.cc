// hpn train dynamics|habit --data D ... --seed S --out FILE
#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/models/model_io.h"
#include "hpn/models/model_training.h"
#include "hpn/progress.h"
#include "hpn/split.h"
#include "hpn/version.h"
#include "options.h"

namespace hpn::cli {

namespace {

// Draws the epoch progress of one training run.
std::function<void(const models::TrainProgress&)> ProgressOf(ProgressBar* bar) {
  return [bar](const models::TrainProgress& p) {
    char status[96];
    if (std::isfinite(p.validation_loss)) {
      std::snprintf(status, sizeof status, "loss %.3g  val %.3g", p.train_loss, p.validation_loss);
    } else {
      std::snprintf(status, sizeof status, "loss %.3g", p.train_loss);
    }
    bar->Update(p.epoch, status);
  };
}

nlohmann::json DatasetInfo(const std::string& path, const Dataset& d) {
  return {{"path", path},
          {"world", d.metadata.world},
          {"seed", d.metadata.seed},
          {"command_level", d.metadata.command_level},
          {"num_transitions", d.num_transitions()},
          {"num_episodes", static_cast<int64_t>(d.episodes.size())}};
}

int TrainDynamics(const Args& args) {
  std::string data_path, out, kind, hidden, activation;
  uint64_t seed = 0;
  int exclude = -1;
  models::DynamicsTraining training;
  TrainingFlags flags;
  po::options_description options("options");
  options.add_options()
      ("data", po::value(&data_path)->required(), "dataset (.h5 or .csv)")
      ("model", po::value(&kind)->default_value("residual"), "linear, mlp or residual")
      ("hidden", po::value(&hidden)->default_value("256,256"), "hidden widths")
      ("activation", po::value(&activation)->default_value("tanh"), "tanh, relu, silu or selu")
      ("hinge", po::value(&training.hinge_beta)->default_value(0.0),
       "wrong-action hinge strength beta (0 = off)")
      ("hinge-margin", po::value(&training.hinge_margin)->default_value(1.0),
       "hinge margin in standardised squared error")
      ("exclude-operator", po::value(&exclude), "train without this operator's episodes")
      ("seed", po::value(&seed)->default_value(0), "seed of every random choice")
      ("out", po::value(&out)->required(), "model file to write (JSON)")
      ("quiet,q", "no progress bar or summary");
  flags.Add(options, training.train);
  po::variables_map values;
  if (!ParseOptions("train dynamics", "--data D --model KIND --seed S --out F [options]", args,
                    options, values)) {
    return 0;
  }
  const bool quiet = values.count("quiet") > 0;
  models::DynamicsSpec spec;
  spec.kind = models::ParseDynamicsKind(kind);
  spec.hidden = ParseWidths("train dynamics", "hidden", hidden);
  spec.activation = models::ParseActivation(activation);
  training.train = flags.Apply(training.train);
  training.train.seed = seed;

  Dataset data = ReadDataset(data_path);
  if (values.count("exclude-operator")) {
    if (exclude < 0 || exclude >= data.metadata.num_operators()) {
      throw UsageError{"train dynamics", "--exclude-operator " + std::to_string(exclude) +
                                             " is not an operator of " + data_path};
    }
    data = Filter(data, [exclude](const Episode& e) { return e.operator_id != exclude; });
  }
  ProgressBar bar("train f", training.train.epochs, !quiet);
  training.train.progress = ProgressOf(&bar);
  const models::DynamicsFit fit = models::FitDynamicsModel(data, spec, training);
  bar.Finish();

  nlohmann::json record = {{"command", "train dynamics"},
                           {"hpn_version", HPN_VERSION_STRING},
                           {"seed", seed},
                           {"config", training.ToJson()},
                           {"dataset", DatasetInfo(data_path, data)},
                           {"excluded_operator", values.count("exclude-operator") ? exclude : -1},
                           {"summary", fit.summary.ToJson()},
                           {"validation_mse", fit.validation_mse}};
  models::SaveDynamicsModel(fit.model, record, out);
  if (!quiet) {
    std::printf("trained %s f on %lld transitions in %d epochs (%.1f s): validation MSE %.4g; "
                "wrote %s\n",
                models::ToString(spec.kind), static_cast<long long>(fit.num_train),
                fit.summary.epochs_run, fit.summary.seconds, fit.validation_mse, out.c_str());
  }
  return 0;
}

int TrainHabit(const Args& args) {
  std::string data_path, out, hidden, activation;
  uint64_t seed = 0;
  models::HabitTraining training;
  TrainingFlags flags;
  po::options_description options("options");
  options.add_options()
      ("data", po::value(&data_path)->required(), "dataset (.h5 or .csv)")
      ("pooled", "one network for all operators, with an operator embedding")
      ("hidden", po::value(&hidden)->default_value("64,64"), "hidden widths")
      ("activation", po::value(&activation)->default_value("tanh"), "tanh, relu or silu")
      ("seed", po::value(&seed)->default_value(0), "seed of every random choice")
      ("out", po::value(&out)->required(), "model file to write (JSON)")
      ("quiet,q", "no progress bar or summary");
  flags.Add(options, training.train);
  po::variables_map values;
  if (!ParseOptions("train habit", "--data D [--pooled] --seed S --out F [options]", args,
                    options, values)) {
    return 0;
  }
  const bool quiet = values.count("quiet") > 0;
  models::HabitSpec spec;
  spec.pooled = values.count("pooled") > 0;
  spec.hidden = ParseWidths("train habit", "hidden", hidden);
  spec.activation = models::ParseActivation(activation);
  training.train = flags.Apply(training.train);
  training.train.seed = seed;

  const Dataset data = ReadDataset(data_path);
  const int runs = spec.pooled ? 1 : data.metadata.num_operators();
  ProgressBar bar("train g", static_cast<int64_t>(runs) * training.train.epochs, !quiet);
  int finished_runs = 0;
  training.train.progress = [&](const models::TrainProgress& p) {
    char status[64];
    std::snprintf(status, sizeof status, "network %d/%d  loss %.3g", finished_runs + 1, runs,
                  p.train_loss);
    bar.Update(static_cast<int64_t>(finished_runs) * p.num_epochs + p.epoch, status);
    if (p.epoch == p.num_epochs) ++finished_runs;
  };
  const models::HabitFit fit = models::FitHabitModel(data, spec, training);
  bar.Finish();

  nlohmann::json summaries = nlohmann::json::array();
  for (const auto& s : fit.summaries) summaries.push_back(s.ToJson());
  const nlohmann::json record = {{"command", "train habit"},
                                 {"hpn_version", HPN_VERSION_STRING},
                                 {"seed", seed},
                                 {"config", training.ToJson()},
                                 {"dataset", DatasetInfo(data_path, data)},
                                 {"summaries", summaries}};
  models::SaveHabitModel(fit.model, record, out);
  if (!quiet) {
    std::printf("trained %s habit model%s for %d operators; wrote %s\n",
                spec.pooled ? "a pooled" : "a per-operator", spec.pooled ? "" : "s",
                data.metadata.num_operators(), out.c_str());
  }
  return 0;
}

}  // namespace

int RunTrain(const Args& args) {
  if (args.empty()) throw UsageError{"train", "say what to train: dynamics or habit"};
  if (args[0] == "--help" || args[0] == "-h") {
    std::cout << "usage: hpn train dynamics|habit [options]   (hpn train dynamics --help)\n";
    return 0;
  }
  const Args rest(args.begin() + 1, args.end());
  if (args[0] == "dynamics") return TrainDynamics(rest);
  if (args[0] == "habit") return TrainHabit(rest);
  throw UsageError{"train", "unknown model '" + args[0] + "' (dynamics or habit)"};
}

}  // namespace hpn::cli
