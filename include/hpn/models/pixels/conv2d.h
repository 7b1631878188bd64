// hpn/models/pixels/conv2d.h: a 2-D convolution layer (stride, zero padding, optional ReLU) with
// an analytic backward pass, for the pixel models (docs/method.md §7).
//
// Activations are matrices of C rows and one column per pixel: pixels of an image in
// row-major order, images one after another (NHWC in memory). So flattening an image is
// free -- its C x H x W values are contiguous -- and a convolution is one GEMM per block
// of images over im2col columns (rows ordered kernel row, kernel column, channel):
//
//   output (C_out x N H_out W_out) = W (C_out x k k C_in) * columns + b
//
// Work is split into fixed blocks of images run in parallel (oneTBB); each block's
// weight gradient is summed in block order, so the result does not depend on the number
// of threads. Parameters: W (column-major), then b, in one vector (as Mlp's).
//
//   hpn::models::Conv2d<float> conv({.in_channels = 3, .out_channels = 32, .kernel = 5,
//                                    .stride = 2, .padding = 2, .in_height = 64,
//                                    .in_width = 64}, rng);
//   hpn::models::Conv2dWorkspace<float> ws;
//   conv.Forward(images, batch, &ws);          // images: 3 x (batch 64 64)
//   conv.Backward(d_output, batch, &ws, &gradient, &d_images);
#ifndef HPN_MODELS_CONV2D_H_
#define HPN_MODELS_CONV2D_H_

#include <random>
#include <vector>

#include <Eigen/Core>

namespace hpn::models {

struct Conv2dSpec {
  int in_channels = 1;
  int out_channels = 1;
  int kernel = 3;    // square kernels
  int stride = 1;
  int padding = 0;   // zeros on every side
  int in_height = 1;
  int in_width = 1;
  bool relu = true;  // ReLU after the affine map

  int out_height() const { return (in_height + 2 * padding - kernel) / stride + 1; }
  int out_width() const { return (in_width + 2 * padding - kernel) / stride + 1; }
  int patch_size() const { return kernel * kernel * in_channels; }  // im2col rows
  int num_parameters() const { return out_channels * patch_size() + out_channels; }
  int output_size() const { return out_channels * out_height() * out_width(); }  // per image
  // Throws std::invalid_argument for a size below 1, padding below 0 or >= kernel, or a
  // kernel larger than the padded input.
  void Validate() const;
};

template <typename Scalar>
struct Conv2dWorkspace {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  Matrix columns;         // patch_size x N H_out W_out (im2col of the last input)
  Matrix output;          // out_channels x N H_out W_out
  Matrix pre_gradient;    // scratch of the backward pass: dL/d (W columns + b)
  Matrix column_gradient; // and dL/d columns
  std::vector<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>> block_gradients;
};

template <typename Scalar>
class Conv2d {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  Conv2d() = default;
  explicit Conv2d(const Conv2dSpec& spec);  // zero parameters
  // PyTorch's default initialisation: weights and biases uniform in +- 1 / sqrt(k k C_in).
  Conv2d(const Conv2dSpec& spec, std::mt19937_64& rng);

  const Conv2dSpec& spec() const { return spec_; }
  int num_parameters() const { return static_cast<int>(parameters_.size()); }
  const Vector& parameters() const { return parameters_; }
  Vector& mutable_parameters() { return parameters_; }
  // Throws std::invalid_argument if the size differs from num_parameters().
  void set_parameters(const Vector& parameters);

  // input: in_channels x (batch in_height in_width). Leaves the output (and what the
  // backward pass needs) in *workspace. Throws std::invalid_argument for a wrong shape.
  void Forward(const Eigen::Ref<const Matrix>& input, int batch, Conv2dWorkspace<Scalar>* workspace) const;

  // For the batch last passed to Forward with this workspace, given dL/d output: adds
  // dL/d parameters to *gradient and, if input_gradient is not null, writes dL/d input
  // (in_channels x batch in_height in_width) into it.
  void Backward(const Eigen::Ref<const Matrix>& output_gradient, int batch, Conv2dWorkspace<Scalar>* workspace,
                Vector* gradient, Matrix* input_gradient = nullptr) const;

 private:
  Conv2dSpec spec_;
  Vector parameters_;
};

extern template class Conv2d<float>;
extern template class Conv2d<double>;

}  // namespace hpn::models

#endif  // HPN_MODELS_CONV2D_H_
