#pragma once
// Order statistics of measured samples (benchmarks, dataset statistics): one definition for
// every figure mqa reports. Percentile interpolates linearly between the two nearest ranks
// (numpy's default), so Median of an even count is the mean of the middle two.

#include <utility>
#include <vector>

namespace mqa::stats {

// q in [0, 1] (clamped); 0 for no samples. Takes a copy: sorts it.
double Percentile(std::vector<double> samples, double q);
inline double Median(std::vector<double> samples) { return Percentile(std::move(samples), 0.5); }

}  // namespace mqa::stats
