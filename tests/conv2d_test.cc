// The convolution layer: its forward against a direct convolution, its backward against
// finite differences (float64), float32 against float64, and thread-count independence.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <random>

#include "hpn/models/pixels/conv2d.h"

namespace hpn::models {
namespace {

Conv2dSpec SmallSpec(bool relu) {
  return {.in_channels = 2, .out_channels = 3, .kernel = 3, .stride = 2, .padding = 1, .in_height = 5, .in_width = 6,
          .relu = relu};
}

template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> RandomImages(const Conv2dSpec& s, int batch, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> x(s.in_channels, batch * s.in_height * s.in_width);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = static_cast<Scalar>(u(rng));
  return x;
}

// out[o, n, y, x] = b[o] + sum W[o, (ky, kx, c)] in[c, n, y s - p + ky, x s - p + kx], by loops.
double Direct(const Conv2d<double>& conv, const Eigen::MatrixXd& in, int n, int o, int y, int x) {
  const Conv2dSpec& s = conv.spec();
  const Eigen::VectorXd& p = conv.parameters();
  double sum = p[s.out_channels * s.patch_size() + o];
  for (int ky = 0; ky < s.kernel; ++ky) {
    for (int kx = 0; kx < s.kernel; ++kx) {
      const int iy = y * s.stride - s.padding + ky, ix = x * s.stride - s.padding + kx;
      if (iy < 0 || iy >= s.in_height || ix < 0 || ix >= s.in_width) continue;
      for (int c = 0; c < s.in_channels; ++c) {
        const int row = (ky * s.kernel + kx) * s.in_channels + c;
        sum += p[o + row * s.out_channels] * in(c, (n * s.in_height + iy) * s.in_width + ix);
      }
    }
  }
  return s.relu ? std::max(sum, 0.0) : sum;
}

TEST(Conv2d, ForwardIsTheDirectConvolution) {
  std::mt19937_64 rng(1);
  const Conv2dSpec s = SmallSpec(true);
  Conv2d<double> conv(s, rng);
  const int batch = 11;  // two parallel blocks, the second partial
  const Eigen::MatrixXd in = RandomImages<double>(s, batch, 2);
  Conv2dWorkspace<double> ws;
  conv.Forward(in, batch, &ws);
  ASSERT_EQ(s.out_height(), 3);
  ASSERT_EQ(s.out_width(), 3);
  for (int n = 0; n < batch; ++n) {
    for (int o = 0; o < s.out_channels; ++o) {
      for (int y = 0; y < s.out_height(); ++y) {
        for (int x = 0; x < s.out_width(); ++x) {
          EXPECT_NEAR(ws.output(o, (n * s.out_height() + y) * s.out_width() + x), Direct(conv, in, n, o, y, x), 1e-12);
        }
      }
    }
  }
}

// L = sum(R .* out): its gradient against central differences, for parameters and input.
void CheckGradients(bool relu) {
  std::mt19937_64 rng(3);
  const Conv2dSpec s = SmallSpec(relu);
  Conv2d<double> conv(s, rng);
  const int batch = 9;
  Eigen::MatrixXd in = RandomImages<double>(s, batch, 4);
  const Eigen::MatrixXd weights = RandomImages<double>({.in_channels = s.out_channels, .in_height = 1,
                                                        .in_width = batch * s.out_height() * s.out_width()},
                                                       1, 5);
  Conv2dWorkspace<double> ws;
  auto loss = [&](const Conv2d<double>& c, const Eigen::MatrixXd& x) {
    Conv2dWorkspace<double> w;
    c.Forward(x, batch, &w);
    return (w.output.array() * weights.array()).sum();
  };
  conv.Forward(in, batch, &ws);
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(conv.num_parameters());
  Eigen::MatrixXd input_gradient;
  conv.Backward(weights, batch, &ws, &gradient, &input_gradient);
  const double h = 1e-6;
  for (int i = 0; i < conv.num_parameters(); ++i) {
    Conv2d<double> plus = conv, minus = conv;
    plus.mutable_parameters()[i] += h;
    minus.mutable_parameters()[i] -= h;
    EXPECT_NEAR(gradient[i], (loss(plus, in) - loss(minus, in)) / (2 * h), 1e-6) << "parameter " << i;
  }
  for (int i = 0; i < in.size(); i += 7) {
    Eigen::MatrixXd plus = in, minus = in;
    plus.data()[i] += h;
    minus.data()[i] -= h;
    EXPECT_NEAR(input_gradient.data()[i], (loss(conv, plus) - loss(conv, minus)) / (2 * h), 1e-6) << "input " << i;
  }
}

TEST(Conv2d, GradientsMatchFiniteDifferences) { CheckGradients(false); }
TEST(Conv2d, GradientsMatchFiniteDifferencesThroughTheRelu) { CheckGradients(true); }

TEST(Conv2d, Float32AgreesWithFloat64) {
  std::mt19937_64 rng(6);
  const Conv2dSpec s = SmallSpec(true);
  Conv2d<double> wide(s, rng);
  Conv2d<float> narrow(s);
  narrow.set_parameters(wide.parameters().cast<float>());
  const Eigen::MatrixXd in = RandomImages<double>(s, 4, 7);
  Conv2dWorkspace<double> wd;
  Conv2dWorkspace<float> wf;
  wide.Forward(in, 4, &wd);
  narrow.Forward(in.cast<float>(), 4, &wf);
  EXPECT_LT((wf.output.cast<double>() - wd.output).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(Conv2d, SameBytesOnOneThreadAndOnTwo) {
  std::mt19937_64 rng(8);
  const Conv2dSpec s = {.in_channels = 3, .out_channels = 8, .kernel = 5, .stride = 2, .padding = 2, .in_height = 16,
                        .in_width = 16};
  Conv2d<float> conv(s, rng);
  const int batch = 32;
  const Eigen::MatrixXf in = RandomImages<float>(s, batch, 9);
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    Conv2dWorkspace<float> ws;
    conv.Forward(in, batch, &ws);
    Eigen::VectorXf gradient = Eigen::VectorXf::Zero(conv.num_parameters());
    Eigen::MatrixXf input_gradient;
    conv.Backward(ws.output, batch, &ws, &gradient, &input_gradient);
    return std::pair{gradient, input_gradient};
  };
  const auto [g1, i1] = run(1);
  const auto [g2, i2] = run(2);
  EXPECT_EQ(g1, g2);
  EXPECT_EQ(i1, i2);
}

TEST(Conv2d, RefusesBadShapes) {
  EXPECT_THROW(Conv2d<float>({.in_channels = 0}), std::invalid_argument);
  EXPECT_THROW(Conv2d<float>({.kernel = 3, .padding = 3, .in_height = 4, .in_width = 4}), std::invalid_argument);
  EXPECT_THROW(Conv2d<float>({.kernel = 7, .in_height = 4, .in_width = 4}), std::invalid_argument);
  Conv2d<float> conv(SmallSpec(true));
  Conv2dWorkspace<float> ws;
  EXPECT_THROW(conv.Forward(Eigen::MatrixXf::Zero(2, 29), 1, &ws), std::invalid_argument);
}

}  // namespace
}  // namespace hpn::models
