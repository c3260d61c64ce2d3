#pragma once
// Volume files in and out. The only place VTK appears; callers see the renderer's plain Volume.
#include <functional>
#include <string>
#include <vector>

#include "renderer/volume.h"

namespace corridor {

struct LoadReport {
  std::vector<std::string> notes;  // e.g. values clipped to int16, NaN replaced
};

// Reads .mha/.mhd, .vti, .nrrd/.nhdr, .nii/.nii.gz (by extension) into HU int16.
// Throws std::runtime_error with a one-line message naming the file and the problem.
Volume loadVolume(const std::string& path, LoadReport* report = nullptr);

// Writes a MetaImage (.mha) file.
void saveVolumeMha(const std::string& path, const Volume& volume);

}  // namespace corridor
