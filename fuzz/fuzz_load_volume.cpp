// The whole loader (loadVolume: header checks, payload checks, our payload decoders, VTK's .vti and
// GDCM's DICOM readers, the HU conversion) on an in-memory file of each format. The first byte
// picks the format; the rest is the file. DICOM: the rest is split at "\n--slice--\n" into up to 4 slice
// files of one series directory. Whatever is accepted must be a valid volume within the loader's limits;
// everything else must be a std::runtime_error (no crash, abort, leak, UB or runaway allocation: libFuzzer's
// -rss_limit_mb).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "io/volume_header.h"
#include "io/volume_io.h"

namespace {

const std::filesystem::path& workDir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("corridor-fuzz-load-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

void write(const std::filesystem::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".mha", ".nrrd", ".nii", ".nii.gz", ".vti", ""};
  const std::string_view file(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string extension = kExtensions[data[0] % 6];
  std::filesystem::remove_all(workDir() / "series");
  std::string path;
  if (extension.empty()) {
    const std::filesystem::path series = workDir() / "series";
    std::filesystem::create_directories(series);
    size_t start = 0;
    for (int slice = 0; slice < 4 && start <= file.size(); ++slice) {
      const size_t cut = file.find("\n--slice--\n", start);
      write(series / ("s" + std::to_string(slice) + ".dcm"),
            file.substr(start, cut == std::string_view::npos ? std::string_view::npos : cut - start));
      if (cut == std::string_view::npos) break;
      start = cut + 11;
    }
    path = series.string();
  } else {
    path = (workDir() / ("volume" + extension)).string();
    write(path, file);
  }
  try {
    const corridor::Volume vol = corridor::loadVolume(path);
    vol.validate();
    const int64_t voxels = int64_t(vol.dims.x) * vol.dims.y * vol.dims.z;
    if (voxels > corridor::kMaxVoxels || int64_t(vol.hu.size()) != voxels) std::abort();
    for (int a = 0; a < 3; ++a)
      if (!(vol.spacing[a] >= corridor::kMinSpacingMm && vol.spacing[a] <= corridor::kMaxSpacingMm))
        std::abort();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
