#include "renderer/volume.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace corridor {

void Volume::validate() const {
  if (dims.x < 1 || dims.y < 1 || dims.z < 1)
    throw std::invalid_argument("volume dimensions must be positive");
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(spacing[a]) && spacing[a] > 0.0))
      throw std::invalid_argument("volume spacing must be finite and positive");
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(origin[a])) throw std::invalid_argument("volume origin must be finite");
  if (hu.size() != voxelCount())
    throw std::invalid_argument("volume holds " + std::to_string(hu.size()) + " samples, dims need " +
                                std::to_string(voxelCount()));
}

}  // namespace corridor
