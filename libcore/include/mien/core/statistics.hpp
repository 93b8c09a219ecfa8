// Summary statistics shared by the landmark metrics and the warp evaluation.
// Thread-safety: pure functions.
#pragma once

#include <vector>

namespace mien {

// The sample standard deviation (n - 1 in the denominator); 0 for fewer than 2 values.
double sample_sd(const std::vector<double>& values);

// The middle value; for an even count the mean of the two middle ones; 0 for none.
double median(std::vector<double> values);

}  // namespace mien
