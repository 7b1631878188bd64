// hpn/models/pixels/pixel_network.h: the joint-primary pixel network of docs/method.md §7,
// z = Enc(o), j_hat = probe(z), j_hat' = j_hat + delta(z, a), in float32 with an analytic
// backward pass.
//
//   Enc    conv k5 s2 p2 (3 -> c1), conv k3 s2 p1 (c1 -> c2), conv k3 s2 p1 (c2 -> c3),
//          ReLU after each, flatten, linear -> latent
//   probe  latent -> probe_hidden -> joints (ReLU)
//   delta  [latent; action] -> delta_hidden -> joints (ReLU)
//
// (the network of the PyTorch peer bench/peers/pixel_model_torch.py). Frames enter as
// uint8 RGB (height x width x 3, top row first, as stored in datasets), scaled to
// [-0.5, 0.5]; joints and actions enter and leave in whatever units the caller
// normalised them to. Each part is its own parameter block, so a regime can freeze
// Enc and probe and adapt delta alone.
//
//   hpn::models::PixelNetwork net(spec, rng);
//   hpn::models::PixelNetworkWorkspace ws;
//   net.Forward(frames, actions, batch, &ws);    // ws.joints, ws.next_joints: joints x batch
//   net.Backward(d_joints, d_next_joints, &ws, &gradients);
#ifndef HPN_MODELS_PIXEL_NETWORK_H_
#define HPN_MODELS_PIXEL_NETWORK_H_

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/models/pixels/conv2d.h"
#include "hpn/models/networks/mlp.h"

namespace hpn::models {

// The network's parts, in the order of PixelNetwork::Gradients.
enum class PixelPart { kConv1, kConv2, kConv3, kFc, kProbe, kDelta };
inline constexpr int kNumPixelParts = 6;

struct PixelNetworkSpec {
  int image_size = 64;
  std::array<int, 3> channels = {32, 64, 64};
  int latent = 64;
  int probe_hidden = 64;
  int delta_hidden = 128;
  int joints = 7;
  int actions = 7;

  // Throws std::invalid_argument for a size below 1 or an image below 8 px.
  void Validate() const;
  nlohmann::json ToJson() const;
  // Forward multiply-adds x 2 per image (convolutions and linear layers).
  int64_t flops_per_image() const;
  // The parameter count of each part (PixelPart order), in int64: a loader compares them
  // with a file's arrays before it allocates anything from the spec.
  std::array<int64_t, kNumPixelParts> part_sizes() const;
};

template <typename Scalar>
struct BasicPixelNetworkWorkspace {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  std::array<Conv2dWorkspace<Scalar>, 3> conv;
  Matrix input;        // 3 x batch H W, the scaled frames
  MlpWorkspace<Scalar> fc, probe, delta;
  Matrix delta_input;  // [latent; action] x batch
  Matrix joints;       // probe(z): joints x batch
  Matrix next_joints;  // probe(z) + delta(z, a)
  // Backward scratch.
  Matrix d_latent, d_probe_input, d_delta_input, d_flat, d_conv[2];
  int batch = 0;

  const Matrix& latent() const { return fc.output(); }  // latent x batch
};

// float32 for training and inference (PixelNetwork); float64 for gradient checks.
template <typename Scalar>
class BasicPixelNetwork {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Workspace = BasicPixelNetworkWorkspace<Scalar>;
  using Gradients = std::array<Vector, kNumPixelParts>;

  BasicPixelNetwork() = default;
  BasicPixelNetwork(const PixelNetworkSpec& spec, std::mt19937_64& rng);

  const PixelNetworkSpec& spec() const { return spec_; }
  // The parameters of one part (mutable: the trainer steps them).
  Vector& parameters(PixelPart part);
  const Vector& parameters(PixelPart part) const;
  int64_t num_parameters() const;
  // Zeroed gradients of the right sizes.
  Gradients ZeroGradients() const;

  // frames: batch frames of image_size x image_size x 3 bytes, one after another;
  // actions: actions x batch. Fills ws.joints, ws.next_joints and ws.latent().
  // Throws std::invalid_argument for wrong sizes.
  void Forward(const uint8_t* frames, const Eigen::Ref<const Matrix>& actions, int batch,
               Workspace* ws) const;
  // Enc only: fills ws.latent().
  void Encode(const uint8_t* frames, int batch, Workspace* ws) const;
  // probe and delta on a latent batch (latent x batch) with actions: fills ws.joints and
  // ws.next_joints (an unrolled multistep prediction feeds its own joints back).
  void Heads(const Eigen::Ref<const Matrix>& latent, const Eigen::Ref<const Matrix>& actions,
             Workspace* ws) const;

  // For the batch of the last Forward with ws: adds dL/d parameters of every part to
  // *gradients, given dL/d joints and dL/d next_joints (joints x batch each). With
  // encoder_frozen, Enc's parts (convolutions and fc) get no gradient and their
  // backward pass is not run: a frozen encoder costs no convolution backward.
  void Backward(const Eigen::Ref<const Matrix>& d_joints, const Eigen::Ref<const Matrix>& d_next_joints,
                Workspace* ws, Gradients* gradients, bool encoder_frozen = false) const;
  // The two halves of Backward, for losses with a second pass of the heads (the
  // wrong-action hinge runs them again on shuffled actions): the heads' backward for
  // the last Heads call with `heads`, adding dL/d latent to *d_latent (latent x batch,
  // sized by the caller) when it is not null; then Enc's backward for the last Encode with `ws` given dL/d latent.
  void BackwardHeads(const Eigen::Ref<const Matrix>& d_joints,
                     const Eigen::Ref<const Matrix>& d_next_joints, Workspace* heads,
                     Gradients* gradients, Matrix* d_latent) const;
  void BackwardEncoder(const Eigen::Ref<const Matrix>& d_latent, Workspace* ws,
                       Gradients* gradients) const;

 private:
  PixelNetworkSpec spec_;
  std::array<Conv2d<Scalar>, 3> conv_;
  Mlp<Scalar> fc_, probe_, delta_;
};

using PixelNetworkWorkspace = BasicPixelNetworkWorkspace<float>;
using PixelNetwork = BasicPixelNetwork<float>;
extern template class BasicPixelNetwork<float>;
extern template class BasicPixelNetwork<double>;

}  // namespace hpn::models

#endif  // HPN_MODELS_PIXEL_NETWORK_H_
