#include "hpn/models/pixels/conv2d.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

namespace {

// Images per parallel block: fixed, so the block sums (and the bytes) do not depend on
// the number of threads.
constexpr int kBlockImages = 8;

int NumBlocks(int batch) { return (batch + kBlockImages - 1) / kBlockImages; }

}  // namespace

void Conv2dSpec::Validate() const {
  constexpr const char* kWho = "Conv2dSpec";
  for (const auto& [name, value] : {std::pair{"in_channels", in_channels}, std::pair{"out_channels", out_channels},
                                    std::pair{"kernel", kernel}, std::pair{"stride", stride},
                                    std::pair{"in_height", in_height}, std::pair{"in_width", in_width}}) {
    if (value < 1) internal::ThrowInvalidArgument(kWho, name, "is " + std::to_string(value) + ", but must be at least 1.");
  }
  if (padding < 0 || padding >= kernel) {
    internal::ThrowInvalidArgument(kWho, "padding", "is " + std::to_string(padding) + ", but must be in [0, kernel).");
  }
  if (in_height + 2 * padding < kernel || in_width + 2 * padding < kernel) {
    internal::ThrowInvalidArgument(kWho, "kernel", "is " + std::to_string(kernel) + ", larger than the padded input (" +
                                                       std::to_string(in_height + 2 * padding) + " x " +
                                                       std::to_string(in_width + 2 * padding) + ").");
  }
}

template <typename Scalar>
Conv2d<Scalar>::Conv2d(const Conv2dSpec& spec) : spec_(spec) {
  spec_.Validate();
  parameters_ = Vector::Zero(spec_.num_parameters());
}

template <typename Scalar>
Conv2d<Scalar>::Conv2d(const Conv2dSpec& spec, std::mt19937_64& rng) : Conv2d(spec) {
  const double bound = 1.0 / std::sqrt(static_cast<double>(spec_.patch_size()));
  for (int i = 0; i < parameters_.size(); ++i) parameters_[i] = static_cast<Scalar>(Uniform(rng, -bound, bound));
}

template <typename Scalar>
void Conv2d<Scalar>::set_parameters(const Vector& parameters) {
  if (parameters.size() != parameters_.size()) {
    internal::ThrowInvalidArgument("Conv2d::set_parameters", "parameters",
                                   "has " + std::to_string(parameters.size()) + " values, expected " +
                                       std::to_string(parameters_.size()) + ".");
  }
  parameters_ = parameters;
}

template <typename Scalar>
void Conv2d<Scalar>::Forward(const Eigen::Ref<const Matrix>& input, int batch, Conv2dWorkspace<Scalar>* ws) const {
  const Conv2dSpec& s = spec_;
  const int64_t in_pixels = int64_t{s.in_height} * s.in_width, out_pixels = int64_t{s.out_height()} * s.out_width();
  if (batch < 1 || input.rows() != s.in_channels || input.cols() != batch * in_pixels) {
    internal::ThrowInvalidArgument("Conv2d::Forward", "input",
                                   "is " + std::to_string(input.rows()) + " x " + std::to_string(input.cols()) +
                                       ", expected " + std::to_string(s.in_channels) + " x " +
                                       std::to_string(batch * in_pixels) + " (channels x batch pixels).");
  }
  const int k = s.patch_size(), c = s.in_channels;
  ws->columns.resize(k, batch * out_pixels);
  ws->output.resize(s.out_channels, batch * out_pixels);
  const Eigen::Map<const Matrix> weights(parameters_.data(), s.out_channels, k);
  const Eigen::Map<const Vector> bias(parameters_.data() + int64_t{s.out_channels} * k, s.out_channels);
  const bool contiguous = input.outerStride() == c;  // pixels one after another, as activations are
  tbb::parallel_for(0, NumBlocks(batch), [&](int block) {
    const int first = block * kBlockImages, last = std::min(batch, first + kBlockImages);
    for (int n = first; n < last; ++n) {
      for (int oy = 0; oy < s.out_height(); ++oy) {
        for (int ox = 0; ox < s.out_width(); ++ox) {
          Scalar* column = ws->columns.col(n * out_pixels + oy * s.out_width() + ox).data();
          const int ix0 = ox * s.stride - s.padding;
          const bool row_inside = contiguous && ix0 >= 0 && ix0 + s.kernel <= s.in_width;
          for (int ky = 0; ky < s.kernel; ++ky) {
            const int iy = oy * s.stride - s.padding + ky;
            if (iy < 0 || iy >= s.in_height) {
              std::fill(column, column + int64_t{s.kernel} * c, Scalar(0));
              column += int64_t{s.kernel} * c;
              continue;
            }
            const int64_t row = n * in_pixels + int64_t{iy} * s.in_width;
            if (row_inside) {
              // The kernel row's pixels are adjacent in memory (NHWC): one copy of k x C values.
              const Scalar* first_pixel = input.col(row + ix0).data();
              std::copy(first_pixel, first_pixel + int64_t{s.kernel} * c, column);
              column += int64_t{s.kernel} * c;
              continue;
            }
            for (int kx = 0; kx < s.kernel; ++kx, column += c) {
              const int ix = ix0 + kx;
              if (ix < 0 || ix >= s.in_width) {
                std::fill(column, column + c, Scalar(0));
              } else {
                const Scalar* pixel = input.col(row + ix).data();
                std::copy(pixel, pixel + c, column);
              }
            }
          }
        }
      }
    }
    const int64_t m0 = first * out_pixels, m = (last - first) * out_pixels;
    auto out = ws->output.middleCols(m0, m);
    out.noalias() = weights * ws->columns.middleCols(m0, m);
    if (s.relu) {
      out = (out.colwise() + bias).cwiseMax(Scalar(0));  // one pass for bias and ReLU
    } else {
      out.colwise() += bias;
    }
  });
}

template <typename Scalar>
void Conv2d<Scalar>::Backward(const Eigen::Ref<const Matrix>& output_gradient, int batch, Conv2dWorkspace<Scalar>* ws,
                              Vector* gradient, Matrix* input_gradient) const {
  const Conv2dSpec& s = spec_;
  const int64_t in_pixels = int64_t{s.in_height} * s.in_width, out_pixels = int64_t{s.out_height()} * s.out_width();
  if (output_gradient.rows() != s.out_channels || output_gradient.cols() != batch * out_pixels ||
      ws->output.cols() != batch * out_pixels || gradient->size() != parameters_.size()) {
    internal::ThrowInvalidArgument("Conv2d::Backward", "output_gradient",
                                   "is " + std::to_string(output_gradient.rows()) + " x " +
                                       std::to_string(output_gradient.cols()) + ", expected " +
                                       std::to_string(s.out_channels) + " x " + std::to_string(batch * out_pixels) +
                                       " (the last Forward's output), with a gradient of " +
                                       std::to_string(parameters_.size()) + " values.");
  }
  const int k = s.patch_size(), c = s.in_channels, blocks = NumBlocks(batch);
  const Eigen::Map<const Matrix> weights(parameters_.data(), s.out_channels, k);
  if (s.relu) {
    ws->pre_gradient = (ws->output.array() > Scalar(0)).select(output_gradient.array(), Scalar(0)).matrix();
  } else {
    ws->pre_gradient = output_gradient;
  }
  if (input_gradient != nullptr) {
    ws->column_gradient.resize(k, batch * out_pixels);
    input_gradient->setZero(c, batch * in_pixels);
  }
  ws->block_gradients.resize(blocks);
  tbb::parallel_for(0, blocks, [&](int block) {
    const int first = block * kBlockImages, last = std::min(batch, first + kBlockImages);
    const int64_t m0 = first * out_pixels, m = (last - first) * out_pixels;
    const auto d_pre = ws->pre_gradient.middleCols(m0, m);
    Vector& g = ws->block_gradients[block];
    g.resize(parameters_.size());
    Eigen::Map<Matrix>(g.data(), s.out_channels, k).noalias() = d_pre * ws->columns.middleCols(m0, m).transpose();
    g.tail(s.out_channels) = d_pre.rowwise().sum();
    if (input_gradient == nullptr) return;
    auto d_columns = ws->column_gradient.middleCols(m0, m);
    d_columns.noalias() = weights.transpose() * d_pre;
    // col2im: each patch entry goes back to the pixel it was copied from.
    for (int n = first; n < last; ++n) {
      for (int oy = 0; oy < s.out_height(); ++oy) {
        for (int ox = 0; ox < s.out_width(); ++ox) {
          const Scalar* column = ws->column_gradient.col(n * out_pixels + oy * s.out_width() + ox).data();
          const int ix0 = ox * s.stride - s.padding;
          const bool row_inside = ix0 >= 0 && ix0 + s.kernel <= s.in_width;
          for (int ky = 0; ky < s.kernel; ++ky) {
            const int iy = oy * s.stride - s.padding + ky;
            const int64_t row = n * in_pixels + int64_t{iy} * s.in_width;
            if (iy >= 0 && iy < s.in_height && row_inside) {
              // Adjacent pixels (the gradient is a plain matrix): one run of k x C sums, in the same order.
              Scalar* first_pixel = input_gradient->col(row + ix0).data();
              for (int64_t i = 0; i < int64_t{s.kernel} * c; ++i) first_pixel[i] += column[i];
              column += int64_t{s.kernel} * c;
              continue;
            }
            for (int kx = 0; kx < s.kernel; ++kx, column += c) {
              const int ix = ix0 + kx;
              if (iy < 0 || iy >= s.in_height || ix < 0 || ix >= s.in_width) continue;
              Scalar* pixel = input_gradient->col(row + ix).data();
              for (int ch = 0; ch < c; ++ch) pixel[ch] += column[ch];
            }
          }
        }
      }
    }
  });
  for (const Vector& g : ws->block_gradients) *gradient += g;  // in block order
}

template class Conv2d<float>;
template class Conv2d<double>;

}  // namespace hpn::models
