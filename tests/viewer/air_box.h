#pragma once
// A 40x20x20 mm box of air (-1000 HU) inside 2 mm soft-tissue walls (40 HU), classified with the
// colonoscopy preset, for the lumen guard tests; voxelsPerMm sets the resolution, so the same box in
// mm tests that clearances are world millimetres, not voxels.
#include <memory>

#include "renderer/renderer.h"

namespace corridor {

struct AirBox {
  std::shared_ptr<Volume> volume = std::make_shared<Volume>();
  std::shared_ptr<const CellGrid> cells;
  explicit AirBox(int voxelsPerMm = 1) {
    const int n = voxelsPerMm;
    volume->dims = {44 * n, 24 * n, 24 * n};
    volume->spacing = glm::dvec3(1.0 / n);
    volume->hu.assign(volume->voxelCount(), 40);
    for (int z = 2 * n; z < 22 * n; ++z)
      for (int y = 2 * n; y < 22 * n; ++y)
        for (int x = 2 * n; x < 42 * n; ++x) volume->hu[volume->index(x, y, z)] = -1000;
    Renderer r;
    r.setVolume(volume);
    r.setTransferFunction(TransferFunction::colonoscopyPreset());
    r.prepare();
    cells = std::make_shared<CellGrid>(r.cells());
  }
};

}  // namespace corridor
