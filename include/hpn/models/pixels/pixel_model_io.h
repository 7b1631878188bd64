// hpn/models/pixels/pixel_model_io.h: save and load joint-primary pixel models (PixelModel) as
// JSON model files, beside hpn/models/model_io.h's:
//
//   {"hpn_model": "pixel", "format_version": 1,
//    "spec": {image_size, channels, latent, probe_hidden, delta_hidden, joints, actions},
//    "parts": {"conv1": [...], "conv2", "conv3", "fc", "probe", "delta"},
//    "joint_mean", "joint_scale", "action_mean", "action_scale",     // standardisation
//    "motion_threshold", "num_train_samples", "train_loss",
//    "pixel_training": {...PixelTraining...}, "training": {...what the caller records...}}
//
// Each part's values are the float32 parameters as PixelNetwork holds them: a
// convolution's W (C_out x k k C_in, column-major; a patch's rows are ordered kernel row,
// kernel column, channel) then b; a linear part's layers W_l (n_l x n_{l-1},
// column-major) then b_l, layer by layer (hpn/models/pixels/conv2d.h, mlp.h). Frames enter as
// RGB height x width x 3, scaled to [-0.5, 0.5]. Written as the doubles the floats
// convert to, so a loaded model predicts bit for bit what the saved one did. Saving is
// atomic. Loading throws hpn::DatasetError naming the file and field for a missing,
// truncated or foreign file, a newer format version, a spec out of range, a part of the
// wrong length, and values no training writes (as model_io.h says: |w| <= 1e6, scales in
// [1e-12, 1e12]).
//
//   hpn::models::SavePixelModel(model, {{"data", "pixels.h5"}}, "pixel_model.json");
//   hpn::models::PixelModel loaded = hpn::models::LoadPixelModel("pixel_model.json");
#ifndef HPN_MODELS_PIXEL_MODEL_IO_H_
#define HPN_MODELS_PIXEL_MODEL_IO_H_

#include <filesystem>

#include <nlohmann/json.hpp>

#include "hpn/models/pixels/pixel_model.h"

namespace hpn::models {

void SavePixelModel(const PixelModel& model, const nlohmann::json& training, const std::filesystem::path& path);
PixelModel LoadPixelModel(const std::filesystem::path& path);

}  // namespace hpn::models

#endif  // HPN_MODELS_PIXEL_MODEL_IO_H_
