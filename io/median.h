#pragma once
// The median of a list of numbers, the one rule every report and benchmark uses: the middle value, or
// the mean of the two middle values for an even count; 0 for an empty list.
#include <vector>

namespace corridor {

double median(std::vector<double> values);

}  // namespace corridor
