// hpn train dynamics|habit --data D ... --seed S --out FILE
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "hpn/models/model_io.h"
#include "hpn/models/model_training.h"
#include "hpn/progress.h"
#include "hpn/split.h"
#include "model_flags.h"
#include "training_flags.h"

namespace hpn::cli {

namespace {

int TrainDynamics(const Args& args) {
  std::string data_path, out, kind = "residual", hidden = "256,256", activation = "tanh";
  int exclude = -1;
  models::DynamicsTraining training;
  Flags flags("train dynamics", "--data D --model KIND --seed S --out F [options]");
  flags.Required("data", &data_path, "dataset (.h5 or .csv)")
      .Add("model", &kind, "linear, mlp or residual", "dynamics model")
      .Add("hidden", &hidden, "hidden widths")
      .Add("activation", &activation, "tanh, relu, silu or selu")
      .Add("hinge", &training.hinge_beta, "wrong-action hinge strength beta (0 = off)", "hinge_beta")
      .Add("hinge-margin", &training.hinge_margin, "hinge margin in standardised squared error")
      .Optional("exclude-operator", &exclude, "train without this operator's episodes")
      .Required("out", &out, "model file to write (JSON)");
  AddTrainingFlags(flags, &training.train);
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  models::DynamicsSpec spec;
  spec.hidden = ParseWidths(flags, "hidden", hidden);
  flags.Check([&] {
    spec.kind = models::ParseDynamicsKind(kind);
    spec.activation = models::ParseActivation(activation);
    training.train.Validate();
    hpn::internal::CheckNonNegative("train dynamics", "hinge_beta", training.hinge_beta);
  });
  flags.CheckOutput("out", out);

  Dataset data = ReadDatasetFlag(flags, "data", data_path);
  if (flags.Given("exclude-operator")) {
    if (exclude < 0 || exclude >= data.metadata.num_operators()) {
      flags.Fail("--exclude-operator " + std::to_string(exclude) + " is not an operator of --data (it has " +
                 std::to_string(data.metadata.num_operators()) + ")");
    }
    data = Filter(data, [exclude](const Episode& e) { return e.operator_id != exclude; });
  }
  ProgressBar bar("train f", training.train.epochs, !quiet);
  training.train.progress = EpochProgress(&bar);
  const models::DynamicsFit fit = models::FitDynamicsModel(data, spec, training);
  bar.Finish();
  training.train.progress = nullptr;

  nlohmann::json record = ModelRecord("train dynamics", training.train.seed, training.ToJson(), data_path, data);
  record["excluded_operator"] = flags.Given("exclude-operator") ? exclude : -1;
  record["summary"] = fit.summary.ToJson();
  record["validation_mse"] = fit.validation_mse;
  models::SaveDynamicsModel(fit.model, record, out);
  if (!quiet) {
    std::fprintf(Flags::SummaryStream(out), "trained %s f on %lld transitions in %d epochs (%.1f s): validation MSE %.4g; wrote %s\n",
                models::ToString(spec.kind), static_cast<long long>(fit.num_train), fit.summary.epochs_run,
                fit.summary.seconds, fit.validation_mse, out.c_str());
  }
  return 0;
}

int TrainHabit(const Args& args) {
  std::string data_path, out, hidden = "64,64", activation = "tanh";
  models::HabitTraining training;
  Flags flags("train habit", "--data D [--pooled] --seed S --out F [options]");
  flags.Required("data", &data_path, "dataset (.h5 or .csv)")
      .Switch("pooled", "one network for all operators, with an operator embedding")
      .Add("hidden", &hidden, "hidden widths")
      .Add("activation", &activation, "tanh, relu, silu or selu")
      .Required("out", &out, "model file to write (JSON)");
  AddTrainingFlags(flags, &training.train);
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  models::HabitSpec spec;
  spec.pooled = flags.Given("pooled");
  spec.hidden = ParseWidths(flags, "hidden", hidden);
  flags.Check([&] {
    spec.activation = models::ParseActivation(activation);
    training.train.Validate();
  });
  flags.CheckOutput("out", out);

  const Dataset data = ReadDatasetFlag(flags, "data", data_path);
  const int runs = spec.pooled ? 1 : data.metadata.num_operators();
  ProgressBar bar("train g", static_cast<int64_t>(runs) * training.train.epochs, !quiet);
  int finished_runs = 0;
  training.train.progress = [&](const models::TrainProgress& p) {
    char status[64];
    std::snprintf(status, sizeof status, "network %d/%d  loss %.3g", finished_runs + 1, runs, p.train_loss);
    bar.Update(static_cast<int64_t>(finished_runs) * p.num_epochs + p.epoch, status);
    if (p.epoch == p.num_epochs) ++finished_runs;
  };
  const models::HabitFit fit = models::FitHabitModel(data, spec, training);
  bar.Finish();
  training.train.progress = nullptr;

  nlohmann::json summaries = nlohmann::json::array();
  for (const auto& s : fit.summaries) summaries.push_back(s.ToJson());
  nlohmann::json record = ModelRecord("train habit", training.train.seed, training.ToJson(), data_path, data);
  record["summaries"] = summaries;
  models::SaveHabitModel(fit.model, record, out);
  if (!quiet) {
    std::fprintf(Flags::SummaryStream(out), "trained %s habit model%s for %d operators; wrote %s\n", spec.pooled ? "a pooled" : "a per-operator",
                spec.pooled ? "" : "s", data.metadata.num_operators(), out.c_str());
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
