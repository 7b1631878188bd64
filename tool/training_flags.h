// The training flags shared by every command that trains a network (Adam, TrainOptions),
// and the progress line of one training run.
#ifndef HPN_TOOL_TRAINING_FLAGS_H_
#define HPN_TOOL_TRAINING_FLAGS_H_

#include <cmath>
#include <cstdio>
#include <functional>

#include "flags.h"
#include "hpn/models/networks/trainer.h"
#include "hpn/progress.h"

namespace hpn::cli {

// --epochs, --batch-size, --lr, --validation, --patience and --seed, bound to *options,
// and --quiet.
inline void AddTrainingFlags(Flags& flags, models::TrainOptions* options) {
  flags.Add("seed", &options->seed, "seed of every random choice")
      .Add("epochs", &options->epochs, "training epochs")
      .Add("batch-size", &options->batch_size, "minibatch size")
      .Add("lr", &options->learning_rate, "Adam learning rate (cosine decay)", "learning_rate")
      .Add("validation", &options->validation_fraction,
           "fraction of episodes held out for early stopping and the noise fit", "validation_fraction")
      .Add("patience", &options->patience, "epochs without validation improvement before stopping")
      .Switch("quiet,q", "no progress bar or summary");
}

// Draws the epoch progress of one training run.
inline std::function<void(const models::TrainProgress&)> EpochProgress(ProgressBar* bar) {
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

// --precision float32|float64 (the text bound to *text; PrecisionFlag reads it back) and
// --block-columns, for the regression fits.
inline void AddPrecisionFlag(Flags& flags, std::string* text, models::TrainOptions* options) {
  flags.Add("precision", text, "arithmetic of the fit: float32 or float64 (slower; for checks)")
      .Add("block-columns", &options->block_columns,
           "minibatch columns per parallel task (changes results by rounding only)");
}
inline hpn::Precision PrecisionFlag(const Flags& flags, const std::string& text) {
  return flags.CheckFlag("precision", [&] { return hpn::ParsePrecision(text); });
}

}  // namespace hpn::cli

#endif  // HPN_TOOL_TRAINING_FLAGS_H_
