#pragma once
// Headers of the volume formats read through VTK (MetaImage, NRRD, NIfTI-1), parsed here first so
// that sizes, pixel types and geometry are checked before any reader allocates a voxel buffer.
// Pure functions on bytes: no file access, no VTK (they are fuzzed directly).
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace corridor {

// Refusal limits: larger headers are treated as corrupt rather than allocated.
inline constexpr int64_t kMaxVoxelsPerAxis = 16384;
inline constexpr int64_t kMaxVoxels = int64_t(1) << 30;  // 2 GiB as int16

struct VolumeHeader {
  std::array<int64_t, 3> dims{0, 0, 0};  // voxels along the file's index axes i, j, k
  int bytesPerSample = 0;                // of one component
  int components = 1;                    // checked == 1 by the parsers
  std::string scalarType;                // e.g. "int16", "float32", for messages
  // Index -> world mm: world = origin + axes * (i, j, k). Column a is the world step of index axis a
  // (direction times spacing), in the format's own patient frame (DICOM/MetaImage/NRRD usually
  // LPS, NIfTI RAS).
  glm::dmat3 axes{1.0};
  glm::dvec3 origin{0.0};
  bool compressed = false;   // gzip/zlib payload: decompressed size cannot be checked from the file size
  int64_t dataOffset = -1;   // byte offset of the payload in dataFile; -1: payload ends the file
  std::string dataFile;      // empty: the payload follows the header in the same file
  int64_t compressedBytes = -1;  // MetaImage CompressedDataSize, -1 when absent
  bool bigEndian = false;    // NRRD 'endian: big' (the only format whose payload io/ decodes itself)
  double rescaleSlope = 1.0, rescaleIntercept = 0.0;  // HU = stored * slope + intercept (NIfTI scl_*)

  int64_t voxelCount() const { return dims[0] * dims[1] * dims[2]; }
  int64_t payloadBytes() const { return voxelCount() * bytesPerSample * components; }
};

// Each throws std::runtime_error with a short reason (no file name; callers prefix it) when the
// header is malformed, 2-D, multi-component (RGB), has a zero, negative or absurd size (see the
// limits above), an unknown scalar type, or non-finite / non-positive spacing.
VolumeHeader parseMetaImageHeader(std::string_view text);
VolumeHeader parseNrrdHeader(std::string_view text);
// `bytes` is at least the first 348 bytes of a NIfTI-1 file (either byte order).
VolumeHeader parseNiftiHeader(std::string_view bytes);

}  // namespace corridor
