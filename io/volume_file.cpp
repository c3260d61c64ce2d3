#include "io/volume_file.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <stdexcept>

#include "io/axis_aligned_grid.h"

namespace fs = std::filesystem;

namespace corridor {

std::string lowerExtension(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (name.size() > 7 && name.substr(name.size() - 7) == ".nii.gz") return ".nii.gz";
  auto dot = name.rfind('.');
  return dot == std::string::npos ? "" : name.substr(dot);
}

int64_t fileSize(const std::string& path) {
  std::error_code ec;
  auto size = fs::file_size(path, ec);
  return ec ? -1 : int64_t(size);
}

std::string readPrefix(const std::string& path, size_t maxBytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open (" + std::strerror(errno) + ")");
  std::string bytes(maxBytes, '\0');
  in.read(bytes.data(), std::streamsize(maxBytes));
  if (in.bad()) throw std::runtime_error(path + ": cannot read (" + std::strerror(errno) + ")");
  bytes.resize(size_t(in.gcount()));
  return bytes;
}

std::string gunzipPrefix(const std::string& path, size_t maxBytes) {
  gzFile gz = gzopen(path.c_str(), "rb");
  if (!gz) throw std::runtime_error(path + ": cannot open (" + std::strerror(errno) + ")");
  std::string bytes(maxBytes, '\0');
  int got = gzread(gz, bytes.data(), unsigned(maxBytes));
  gzclose(gz);
  if (got < 0) throw std::runtime_error(path + ": not a valid gzip file");
  bytes.resize(size_t(got));
  return bytes;
}

void checkHeaderGeometry(const VolumeHeader& h) {
  const glm::ivec3 dims(int(h.dims[0]), int(h.dims[1]), int(h.dims[2]));
  checkVolumeGeometry(dims,
                      glm::dvec3(glm::length(h.axes[0]), glm::length(h.axes[1]), glm::length(h.axes[2])),
                      glm::dvec3(0.0));
}

Volume finishVolume(std::vector<int16_t> samples, const glm::ivec3& dims, const glm::dmat3& axes,
                    const glm::dvec3& origin, const std::string& path) {
  try {
    Volume vol = volumeFromGrid(std::move(samples), dims, axes, origin);
    vol.validate();
    return vol;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace corridor
