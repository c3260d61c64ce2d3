#pragma once
// Per-voxel gradient directions for shading: central differences in world mm, normalised and stored
// as int8 x 3 (1.5x the int16 volume's bytes). Built once per volume, and only when a frame shades.
#include <cstdint>
#include <vector>

#include "renderer/volume.h"

namespace corridor {

class GradientVolume {
 public:
  void build(const Volume& volume, int threads);
  bool empty() const { return dirs_.empty(); }
  const int8_t* data() const { return dirs_.data(); }  // x, y, z per voxel, volume order
  double lastBuildMs() const { return lastMs_; }

 private:
  std::vector<int8_t> dirs_;
  double lastMs_ = 0;
};

}  // namespace corridor
