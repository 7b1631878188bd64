#include "hpn/statistics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <boost/math/distributions/binomial.hpp>

#include "hpn/internal/check.h"

namespace hpn {

MeanAndStd SampleMeanAndStd(const std::vector<double>& values) {
  MeanAndStd out;
  out.count = static_cast<int64_t>(values.size());
  if (values.empty()) return out;
  // Two passes: the mean first, then the squared deviations from it. The one-pass
  // sum-of-squares formula cancels catastrophically when the mean dwarfs the spread.
  double sum = 0.0;
  for (double v : values) sum += v;
  out.mean = sum / static_cast<double>(values.size());
  if (values.size() < 2) return out;
  double squares = 0.0;
  for (double v : values) squares += (v - out.mean) * (v - out.mean);
  out.std = std::sqrt(squares / static_cast<double>(values.size() - 1));
  return out;
}

RowMoments RowMeanAndPopulationStd(const Eigen::MatrixXd& samples) {
  if (samples.cols() == 0) hpn::internal::ThrowInvalidArgument("RowMeanAndPopulationStd", "samples", "has no columns.");
  RowMoments m;
  m.mean = samples.rowwise().mean();
  m.std = ((samples.colwise() - m.mean).array().square().rowwise().sum() / static_cast<double>(samples.cols()))
              .sqrt()
              .matrix();
  return m;
}

double Median(std::vector<double> values) {
  if (values.empty()) internal::ThrowInvalidArgument("Median", "values", "is empty.");
  const size_t half = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + half, values.end());
  const double upper = values[half];
  if (values.size() % 2 == 1) return upper;
  return 0.5 * (*std::max_element(values.begin(), values.begin() + half) + upper);
}

namespace {

void CheckLevel(const char* function, double level) {
  if (!(level > 0.0 && level < 1.0)) {
    internal::ThrowInvalidArgument(function, "level", "is " + std::to_string(level) + ", but must be in (0, 1).");
  }
}

// The q-quantile of sorted values, interpolating between neighbours.
double Quantile(const std::vector<double>& sorted, double q) {
  const double position = q * static_cast<double>(sorted.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (position - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

}  // namespace

Interval PercentileInterval(std::vector<double> values, double level) {
  if (values.empty()) internal::ThrowInvalidArgument("PercentileInterval", "values", "is empty.");
  CheckLevel("PercentileInterval", level);
  std::sort(values.begin(), values.end());
  return {Quantile(values, 0.5 * (1.0 - level)), Quantile(values, 0.5 * (1.0 + level))};
}

Interval ClopperPearsonInterval(int64_t successes, int64_t trials, double level) {
  constexpr const char* kFunction = "ClopperPearsonInterval";
  CheckLevel(kFunction, level);
  internal::CheckPositive(kFunction, "trials", trials);
  internal::CheckInRange(kFunction, "successes", successes, int64_t{0}, trials);
  using boost::math::binomial_distribution;
  const double alpha = 0.5 * (1.0 - level);
  const double n = static_cast<double>(trials), k = static_cast<double>(successes);
  return {binomial_distribution<>::find_lower_bound_on_p(n, k, alpha, binomial_distribution<>::clopper_pearson_exact_interval),
          binomial_distribution<>::find_upper_bound_on_p(n, k, alpha, binomial_distribution<>::clopper_pearson_exact_interval)};
}

}  // namespace hpn
