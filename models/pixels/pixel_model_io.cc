#include "hpn/models/pixels/pixel_model_io.h"

#include <array>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>

#include "hpn/argument_error.h"
#include "hpn/error.h"
#include "hpn/internal/json_field.h"
#include "hpn/models/model_io.h"
#include "hpn/report.h"
#include "model_file.h"

namespace hpn::models {

using hpn::internal::GetJsonField;
using namespace model_file;  // NOLINT(build/namespaces): the checks every model file shares

namespace {

constexpr const char* kPartNames[kNumPixelParts] = {"conv1", "conv2", "conv3", "fc", "probe", "delta"};

// Beyond these a spec is not a pixel network anyone trains on a CPU; they keep every
// parameter count inside int64 and a convolution's per-image activations (channels x
// (side / 2)^2 at most 4096 x 512^2) inside the int the layers count them in.
constexpr int64_t kMaxImageSize = 1024;
constexpr int64_t kMaxChannels = 4096;
constexpr int64_t kMaxWidth = 65536;

Eigen::VectorXd AsDouble(const Eigen::VectorXf& v) { return v.cast<double>(); }

PixelNetworkSpec SpecFromJson(const Json& j, const std::string& source) {
  PixelNetworkSpec spec;
  spec.image_size = static_cast<int>(GetInteger(j, "image_size", 8, kMaxImageSize, source, "spec"));
  const std::vector<int> channels = GetWidths(j, "channels", 3, source, "spec");
  if (channels.size() != 3) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, "spec.channels"},
                       "has " + std::to_string(channels.size()) + " widths; the encoder has three convolutions");
  }
  for (int i = 0; i < 3; ++i) {
    if (channels[i] > kMaxChannels) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source, ElementName("spec.channels", i)},
                         std::to_string(channels[i]) + " is beyond " + std::to_string(kMaxChannels));
    }
    spec.channels[i] = channels[i];
  }
  spec.latent = static_cast<int>(GetInteger(j, "latent", 1, kMaxWidth, source, "spec"));
  spec.probe_hidden = static_cast<int>(GetInteger(j, "probe_hidden", 1, kMaxWidth, source, "spec"));
  spec.delta_hidden = static_cast<int>(GetInteger(j, "delta_hidden", 1, kMaxWidth, source, "spec"));
  spec.joints = static_cast<int>(GetInteger(j, "joints", 1, kMaxWidth, source, "spec"));
  spec.actions = static_cast<int>(GetInteger(j, "actions", 1, kMaxWidth, source, "spec"));
  return spec;
}

double GetNumber(const Json& j, const std::string& key, const std::string& source, const std::string& prefix = "") {
  const double value = GetJsonField<double>(j, key, source, prefix);
  CheckFinite(value, source, FieldName(prefix, key));
  return value;
}

// The PixelTraining the model was trained with (adaptation starts from it).
PixelTraining TrainingFromJson(const Json& j, const PixelNetworkSpec& spec, const std::string& source) {
  const std::string p = "pixel_training";
  PixelTraining t;
  t.network = spec;
  t.epochs = static_cast<int>(GetInteger(j, "epochs", 1, 100000, source, p));
  t.batch_size = static_cast<int>(GetInteger(j, "batch_size", 2, 65536, source, p));
  t.learning_rate = GetNumber(j, "learning_rate", source, p);
  t.hinge_weight = GetNumber(j, "hinge_weight", source, p);
  t.hinge_margin = GetNumber(j, "hinge_margin", source, p);
  t.motion_quantile = GetNumber(j, "motion_quantile", source, p);
  t.appearance_weight = GetNumber(j, "appearance_weight", source, p);
  // Seeds span all of uint64 (DeriveSeed's are above 2^63 half the time).
  const Json seed = GetJsonField<Json>(j, "seed", source, p);
  if (!seed.is_number_integer() || (!seed.is_number_unsigned() && seed.get<int64_t>() < 0)) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, FieldName(p, "seed")}, "is not an integer in [0, 2^64)");
  }
  t.seed = seed.get<uint64_t>();
  try {
    t.Validate();
  } catch (const ArgumentError& e) {  // a range the trainer refuses
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, FieldName(p, e.argument())}, e.detail());
  }
  return t;
}

}  // namespace

void SavePixelModel(const PixelModel& model, const Json& training, const std::filesystem::path& path) {
  Json parts;
  for (int p = 0; p < kNumPixelParts; ++p) {
    parts[kPartNames[p]] = ToVector(AsDouble(model.network.parameters(static_cast<PixelPart>(p))));
  }
  Json spec = model.network.spec().ToJson();
  spec.erase("encoder");  // prose
  const Json j = {{"hpn_model", "pixel"},
                  {"format_version", kModelFormatVersion},
                  {"spec", spec},
                  {"parts", parts},
                  {"joint_mean", ToVector(AsDouble(model.joint_mean))},
                  {"joint_scale", ToVector(AsDouble(model.joint_scale))},
                  {"action_mean", ToVector(AsDouble(model.action_mean))},
                  {"action_scale", ToVector(AsDouble(model.action_scale))},
                  {"motion_threshold", model.motion_threshold},
                  {"num_train_samples", model.num_train_samples},
                  {"train_loss", model.train_loss},
                  {"pixel_training", model.training.ToJson()},
                  {"training", training}};
  WriteJsonReport(j, path);
}

PixelModel LoadPixelModel(const std::filesystem::path& path) {
  const std::string source = path.string();
  const Json j = ReadModelFile(path, "pixel");
  const Json spec_json = GetJsonField<Json>(j, "spec", source);
  const PixelNetworkSpec spec = SpecFromJson(spec_json, source);
  const Json parts = GetJsonField<Json>(j, "parts", source);
  // Every part's length against the spec before the network allocates anything.
  const std::array<int64_t, kNumPixelParts> sizes = spec.part_sizes();
  std::array<Eigen::VectorXd, kNumPixelParts> values;
  for (int p = 0; p < kNumPixelParts; ++p) {
    const int64_t size = sizes[p] > std::numeric_limits<int>::max() ? -1 : sizes[p];
    values[p] = GetVector(parts, kPartNames[p], size, source, "parts");
    CheckMagnitudes(values[p], kMaxWeight, "trained weights are O(1), and larger ones overflow float32", source,
                    FieldName("parts", kPartNames[p]));
  }
  PixelModel model;
  model.training = TrainingFromJson(GetJsonField<Json>(j, "pixel_training", source), spec, source);
  std::mt19937_64 unused(0);
  model.network = PixelNetwork(spec, unused);
  for (int p = 0; p < kNumPixelParts; ++p) {
    Eigen::VectorXf& part = model.network.parameters(static_cast<PixelPart>(p));
    if (part.size() != values[p].size()) {  // part_sizes disagrees with the network: hpn's bug, not the file's
      throw std::logic_error("LoadPixelModel: part " + std::string(kPartNames[p]) + " has " + std::to_string(part.size()) +
                             " parameters, part_sizes says " + std::to_string(values[p].size()));
    }
    part = values[p].cast<float>();
  }
  for (const auto& [key, dim, target] :
       {std::tuple{"joint_mean", spec.joints, &model.joint_mean}, std::tuple{"joint_scale", spec.joints, &model.joint_scale},
        std::tuple{"action_mean", spec.actions, &model.action_mean},
        std::tuple{"action_scale", spec.actions, &model.action_scale}}) {
    const Eigen::VectorXd v = GetVector(j, key, dim, source, "");
    if (std::string(key).ends_with("scale")) {
      CheckScales(v, source, key);
    } else {
      CheckMagnitudes(v, kMaxMean, "a mean of the training data in its own units", source, key);
    }
    *target = v.cast<float>();
  }
  model.motion_threshold = GetNumber(j, "motion_threshold", source);
  model.num_train_samples = GetInteger(j, "num_train_samples", 0, std::numeric_limits<int64_t>::max(), source);
  for (const double loss : GetJsonField<std::vector<double>>(j, "train_loss", source)) model.train_loss.push_back(loss);
  return model;
}

}  // namespace hpn::models
