#pragma once
// Private to io/: what every volume reader does with its file: the name's extension, its size, its
// first bytes (plain or gunzipped), and the last step from a scanner grid to a checked Volume.
// Every failure throws std::runtime_error with a message naming the file.
#include <cstdint>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "io/volume_header.h"
#include "renderer/volume.h"

namespace corridor {

// The lower-case extension of the file name (".mha", ".nii.gz"), "" when it has none.
std::string lowerExtension(const std::string& path);
// Bytes in the file, -1 when it cannot be stat'ed.
int64_t fileSize(const std::string& path);
// Up to `maxBytes` from the start of the file (fewer when it is shorter).
std::string readPrefix(const std::string& path, size_t maxBytes);
// Up to `maxBytes` of the gunzipped file.
std::string gunzipPrefix(const std::string& path, size_t maxBytes);

// The grid limits of io/volume_header.h checked on a parsed header, before any voxel is read.
void checkHeaderGeometry(const VolumeHeader& header);

// Samples in file order (index axis 0 fastest) with their index -> world axes and origin, brought
// into the renderer's frame (io/axis_aligned_grid.h) and validated.
Volume finishVolume(std::vector<int16_t> samples, const glm::ivec3& dims, const glm::dmat3& axes,
                    const glm::dvec3& origin, const std::string& path);

}  // namespace corridor
