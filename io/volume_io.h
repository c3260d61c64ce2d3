#pragma once
// Volume files in and out. VTK and GDCM appear only in io/'s .cpp files; callers see the renderer's
// plain Volume. One reader per format behind loadVolume (io/volume_readers.h).
#include <functional>
#include <string>
#include <vector>

#include "renderer/volume.h"

namespace corridor {

struct LoadReport {
  std::vector<std::string> notes;  // e.g. values clipped to int16, NaN replaced, slices resampled
  std::string format;              // "DICOM series", "MetaImage", "NRRD", "NIfTI", "VTK XML image"
  std::string seriesUid;           // DICOM only: the series loaded
  int seriesInDirectory = 0;       // DICOM only: how many image series the directory holds
};

// Called with 0..1 as loading proceeds, on the loading thread (a viewer loading on a worker
// thread must hand the value to its UI thread itself). May be empty.
using LoadProgress = std::function<void(double fraction)>;

struct LoadOptions {
  std::string seriesUid;  // DICOM directory: which series (empty: the one with most slices)
  LoadProgress progress;
};

// Reads a DICOM series directory (or one file of it), .mha/.mhd, .vti, .nrrd/.nhdr, .nii/.nii.gz
// (by extension) into HU int16 in the renderer's frame: world mm = origin + index * spacing, in the
// file's own patient frame (DICOM/MetaImage/NRRD: LPS as stored; NIfTI: the RAS of its sform, else
// qform). Axis flips and permutations in the file's orientation are applied; oblique grids are
// refused. Headers are checked (sizes against the file, a 2^30-voxel cap, pixel type, spacing)
// before any voxel buffer is allocated.
// Throws std::runtime_error with a one-line message naming the file and the problem.
Volume loadVolume(const std::string& path, LoadReport* report = nullptr, const LoadOptions& options = {});
inline Volume loadVolume(const std::string& path, LoadReport* report, LoadProgress progress) {
  LoadOptions options;
  options.progress = std::move(progress);
  return loadVolume(path, report, options);
}

// Writes a MetaImage (.mha) file: the int16 samples with spacing and origin (axis-aligned, LPS as
// the renderer's frame), zlib-compressed unless `compressed` is false.
void saveVolumeMha(const std::string& path, const Volume& volume, bool compressed = true);

}  // namespace corridor
