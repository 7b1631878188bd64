// hpn/statistics.h: the summary statistics reports use -- mean and sample std, the
// median, and 95% intervals (percentile of a bootstrap, Clopper-Pearson for a proportion).
#ifndef HPN_STATISTICS_H_
#define HPN_STATISTICS_H_

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace hpn {

// The mean and the sample standard deviation (n - 1 in the denominator, two passes so a
// large mean does not cancel the spread); std is NaN for fewer than two values.
struct MeanAndStd {
  double mean = 0.0;
  double std = std::numeric_limits<double>::quiet_NaN();
  int64_t count = 0;
};
MeanAndStd SampleMeanAndStd(const std::vector<double>& values);

// Per row of `samples` (one sample per column): the mean and the population standard
// deviation (n in the denominator: the spread of these samples, as a normaliser or a
// data summary wants), in two passes. Throws std::invalid_argument for no columns.
struct RowMoments {
  Eigen::VectorXd mean;
  Eigen::VectorXd std;
};
RowMoments RowMeanAndPopulationStd(const Eigen::MatrixXd& samples);

// The median (the mean of the two middle values for an even count). Throws
// std::invalid_argument for no values.
double Median(std::vector<double> values);

// A closed interval [low, high].
struct Interval {
  double low = 0.0;
  double high = 0.0;
};

// The central `level` interval of a sample (e.g. bootstrap replicates): its
// (1 - level) / 2 and (1 + level) / 2 quantiles, linearly interpolated. Throws
// std::invalid_argument for no values or a level outside (0, 1).
Interval PercentileInterval(std::vector<double> values, double level);

// The exact (Clopper-Pearson) `level` interval of a proportion: `successes` of `trials`.
// Throws std::domain_error for trials < 1 or successes outside [0, trials], and
// std::invalid_argument for a level outside (0, 1).
Interval ClopperPearsonInterval(int64_t successes, int64_t trials, double level);

}  // namespace hpn

#endif  // HPN_STATISTICS_H_
