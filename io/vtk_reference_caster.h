#pragma once
// VTK's own CPU ray caster (vtkFixedPointVolumeRayCastMapper, which also skips empty blocks) timed on
// the renderer's views, for scale in benchmarks. Debian's VTK renders through GLX only, so this
// needs an X display (run under xvfb-run); without one it reports unavailable.
#include <string>
#include <vector>

#include "renderer/camera.h"
#include "renderer/transfer_function.h"
#include "renderer/volume.h"

namespace corridor {

struct VtkCasterTiming {
  bool available = false;
  std::string note;  // why unavailable
  std::vector<double> msPerFrame;
};

// Renders each camera once at full image resolution with the given sample distance (mm), trilinear
// interpolation and headlight shading like corridor's, after one untimed warm-up frame.
VtkCasterTiming timeVtkFixedPointCaster(const Volume& volume, const TransferFunction& tf,
                                        const std::vector<Camera>& cameras, int width, int height,
                                        double stepMm, bool shading);

}  // namespace corridor
