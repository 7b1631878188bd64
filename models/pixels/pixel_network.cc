#include "hpn/models/pixels/pixel_network.h"

#include <string>

#include "hpn/internal/check.h"

namespace hpn::models {

namespace {

std::array<Conv2dSpec, 3> ConvSpecs(const PixelNetworkSpec& s) {
  Conv2dSpec c1{.in_channels = 3, .out_channels = s.channels[0], .kernel = 5, .stride = 2, .padding = 2,
                .in_height = s.image_size, .in_width = s.image_size};
  Conv2dSpec c2{.in_channels = s.channels[0], .out_channels = s.channels[1], .kernel = 3, .stride = 2, .padding = 1,
                .in_height = c1.out_height(), .in_width = c1.out_width()};
  Conv2dSpec c3{.in_channels = s.channels[1], .out_channels = s.channels[2], .kernel = 3, .stride = 2, .padding = 1,
                .in_height = c2.out_height(), .in_width = c2.out_width()};
  return {c1, c2, c3};
}

MlpSpec FcSpec(const PixelNetworkSpec& s) {
  return {{ConvSpecs(s)[2].output_size(), s.latent}, Activation::kRelu};  // one affine layer
}
MlpSpec ProbeSpec(const PixelNetworkSpec& s) { return {{s.latent, s.probe_hidden, s.joints}, Activation::kRelu}; }
MlpSpec DeltaSpec(const PixelNetworkSpec& s) {
  return {{s.latent + s.actions, s.delta_hidden, s.joints}, Activation::kRelu};
}

int Index(PixelPart part) { return static_cast<int>(part); }

}  // namespace

void PixelNetworkSpec::Validate() const {
  constexpr const char* kWho = "PixelNetworkSpec";
  if (image_size < 8) hpn::internal::ThrowInvalidArgument(kWho, "image_size", "is " + std::to_string(image_size) + ", but must be at least 8.");
  for (const auto& [name, value] : {std::pair{"channels[0]", channels[0]}, std::pair{"channels[1]", channels[1]},
                                    std::pair{"channels[2]", channels[2]}, std::pair{"latent", latent},
                                    std::pair{"probe_hidden", probe_hidden}, std::pair{"delta_hidden", delta_hidden},
                                    std::pair{"joints", joints}, std::pair{"actions", actions}}) {
    if (value < 1) hpn::internal::ThrowInvalidArgument(kWho, name, "is " + std::to_string(value) + ", but must be at least 1.");
  }
}

nlohmann::json PixelNetworkSpec::ToJson() const {
  return {{"image_size", image_size}, {"channels", channels}, {"latent", latent}, {"probe_hidden", probe_hidden},
          {"delta_hidden", delta_hidden}, {"joints", joints}, {"actions", actions},
          {"encoder", "conv k5 s2 p2, conv k3 s2 p1, conv k3 s2 p1, ReLU, flatten, linear"}};
}

int64_t PixelNetworkSpec::flops_per_image() const {
  int64_t total = 0;
  for (const Conv2dSpec& c : ConvSpecs(*this)) total += int64_t{2} * c.patch_size() * c.output_size();
  for (const MlpSpec& m : {FcSpec(*this), ProbeSpec(*this), DeltaSpec(*this)}) {
    for (int l = 0; l < m.num_layers(); ++l) total += int64_t{2} * m.widths[l] * m.widths[l + 1];
  }
  return total;
}

std::array<int64_t, kNumPixelParts> PixelNetworkSpec::part_sizes() const {
  std::array<int64_t, kNumPixelParts> sizes{};
  int64_t side = image_size, in = 3;
  for (int i = 0; i < 3; ++i) {  // the convolutions of ConvSpecs, in int64
    const int64_t kernel = i == 0 ? 5 : 3, padding = i == 0 ? 2 : 1;
    sizes[i] = channels[i] * kernel * kernel * in + channels[i];
    side = (side + 2 * padding - kernel) / 2 + 1;
    in = channels[i];
  }
  const auto affine = [](int64_t from, int64_t to) { return (from + 1) * to; };
  sizes[3] = affine(in * side * side, latent);
  sizes[4] = affine(latent, probe_hidden) + affine(probe_hidden, joints);
  sizes[5] = affine(int64_t{latent} + actions, delta_hidden) + affine(delta_hidden, joints);
  return sizes;
}

template <typename Scalar>
BasicPixelNetwork<Scalar>::BasicPixelNetwork(const PixelNetworkSpec& spec, std::mt19937_64& rng) : spec_(spec) {
  spec_.Validate();
  const auto convs = ConvSpecs(spec_);
  for (int i = 0; i < 3; ++i) conv_[i] = Conv2d<Scalar>(convs[i], rng);
  fc_ = Mlp<Scalar>(FcSpec(spec_), rng);
  probe_ = Mlp<Scalar>(ProbeSpec(spec_), rng);
  delta_ = Mlp<Scalar>(DeltaSpec(spec_), rng);
}

template <typename Scalar>
typename BasicPixelNetwork<Scalar>::Vector& BasicPixelNetwork<Scalar>::parameters(PixelPart part) {
  switch (part) {
    case PixelPart::kConv1: return conv_[0].mutable_parameters();
    case PixelPart::kConv2: return conv_[1].mutable_parameters();
    case PixelPart::kConv3: return conv_[2].mutable_parameters();
    case PixelPart::kFc: return fc_.mutable_parameters();
    case PixelPart::kProbe: return probe_.mutable_parameters();
    case PixelPart::kDelta: break;
  }
  return delta_.mutable_parameters();
}

template <typename Scalar>
const typename BasicPixelNetwork<Scalar>::Vector& BasicPixelNetwork<Scalar>::parameters(PixelPart part) const {
  return const_cast<BasicPixelNetwork*>(this)->parameters(part);
}

template <typename Scalar>
int64_t BasicPixelNetwork<Scalar>::num_parameters() const {
  int64_t total = 0;
  for (int p = 0; p < kNumPixelParts; ++p) total += parameters(static_cast<PixelPart>(p)).size();
  return total;
}

template <typename Scalar>
typename BasicPixelNetwork<Scalar>::Gradients BasicPixelNetwork<Scalar>::ZeroGradients() const {
  Gradients g;
  for (int p = 0; p < kNumPixelParts; ++p) g[p] = Vector::Zero(parameters(static_cast<PixelPart>(p)).size());
  return g;
}

template <typename Scalar>
void BasicPixelNetwork<Scalar>::Encode(const uint8_t* frames, int batch, Workspace* ws) const {
  const int64_t pixels = int64_t{spec_.image_size} * spec_.image_size;
  if (batch < 1 || frames == nullptr) hpn::internal::ThrowInvalidArgument("PixelNetwork::Encode", "frames", "needs a batch of at least one frame.");
  // HWC bytes are already one column of 3 channels per pixel.
  const Eigen::Map<const Eigen::Matrix<uint8_t, 3, Eigen::Dynamic>> bytes(frames, 3, batch * pixels);
  ws->input = bytes.template cast<Scalar>().array() * Scalar(1.0 / 255.0) - Scalar(0.5);
  ws->batch = batch;
  conv_[0].Forward(ws->input, batch, &ws->conv[0]);
  conv_[1].Forward(ws->conv[0].output, batch, &ws->conv[1]);
  conv_[2].Forward(ws->conv[1].output, batch, &ws->conv[2]);
  // Flattening is a view: an image's H x W x C values (pixel-major, channels inner) are
  // contiguous. (PyTorch flattens C x H x W: weights do not carry over as they are.)
  const Eigen::Map<const Matrix> flat(ws->conv[2].output.data(), conv_[2].spec().output_size(), batch);
  fc_.ForwardBatch(flat, &ws->fc);
}

template <typename Scalar>
void BasicPixelNetwork<Scalar>::Heads(const Eigen::Ref<const Matrix>& latent, const Eigen::Ref<const Matrix>& actions,
                         Workspace* ws) const {
  if (latent.rows() != spec_.latent || actions.rows() != spec_.actions || actions.cols() != latent.cols()) {
    hpn::internal::ThrowInvalidArgument("PixelNetwork::Heads", "actions",
                                   "is " + std::to_string(actions.rows()) + " x " + std::to_string(actions.cols()) +
                                       ", expected " + std::to_string(spec_.actions) + " x " +
                                       std::to_string(latent.cols()) + " (one action per frame).");
  }
  probe_.ForwardBatch(latent, &ws->probe);
  ws->delta_input.resize(spec_.latent + spec_.actions, latent.cols());
  ws->delta_input.topRows(spec_.latent) = latent;
  ws->delta_input.bottomRows(spec_.actions) = actions;
  delta_.ForwardBatch(ws->delta_input, &ws->delta);
  ws->joints = ws->probe.output();
  ws->next_joints = ws->joints + ws->delta.output();
}

template <typename Scalar>
void BasicPixelNetwork<Scalar>::Forward(const uint8_t* frames, const Eigen::Ref<const Matrix>& actions, int batch,
                           Workspace* ws) const {
  Encode(frames, batch, ws);
  Heads(ws->fc.output(), actions, ws);
}

template <typename Scalar>
void BasicPixelNetwork<Scalar>::BackwardHeads(const Eigen::Ref<const Matrix>& d_joints,
                                 const Eigen::Ref<const Matrix>& d_next_joints, Workspace* heads,
                                 Gradients* g, Matrix* d_latent) const {
  // next = probe(z) + delta([z; a]): probe's output gradient is d_joints + d_next.
  const Matrix d_probe = d_joints + d_next_joints;
  const bool want = d_latent != nullptr;
  probe_.BackwardBatch(d_probe, &heads->probe, &(*g)[Index(PixelPart::kProbe)], want ? &heads->d_probe_input : nullptr);
  delta_.BackwardBatch(d_next_joints, &heads->delta, &(*g)[Index(PixelPart::kDelta)],
                       want ? &heads->d_delta_input : nullptr);
  if (!want) return;
  *d_latent += heads->d_probe_input + heads->d_delta_input.topRows(spec_.latent);
}

template <typename Scalar>
void BasicPixelNetwork<Scalar>::BackwardEncoder(const Eigen::Ref<const Matrix>& d_latent, Workspace* ws,
                                   Gradients* g) const {
  const int batch = ws->batch;
  fc_.BackwardBatch(d_latent, &ws->fc, &(*g)[Index(PixelPart::kFc)], &ws->d_flat);
  const Eigen::Map<const Matrix> d_conv3(ws->d_flat.data(), spec_.channels[2],
                                                  ws->d_flat.size() / spec_.channels[2]);
  conv_[2].Backward(d_conv3, batch, &ws->conv[2], &(*g)[Index(PixelPart::kConv3)], &ws->d_conv[1]);
  conv_[1].Backward(ws->d_conv[1], batch, &ws->conv[1], &(*g)[Index(PixelPart::kConv2)], &ws->d_conv[0]);
  conv_[0].Backward(ws->d_conv[0], batch, &ws->conv[0], &(*g)[Index(PixelPart::kConv1)], nullptr);  // frames need none
}

template <typename Scalar>
void BasicPixelNetwork<Scalar>::Backward(const Eigen::Ref<const Matrix>& d_joints,
                            const Eigen::Ref<const Matrix>& d_next_joints, Workspace* ws,
                            Gradients* g, bool encoder_frozen) const {
  if (encoder_frozen) {
    BackwardHeads(d_joints, d_next_joints, ws, g, nullptr);
    return;
  }
  ws->d_latent.setZero(spec_.latent, ws->batch);
  BackwardHeads(d_joints, d_next_joints, ws, g, &ws->d_latent);
  BackwardEncoder(ws->d_latent, ws, g);
}

template class BasicPixelNetwork<float>;
template class BasicPixelNetwork<double>;

}  // namespace hpn::models
