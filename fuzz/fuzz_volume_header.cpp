// The MetaImage, NRRD and NIfTI header parsers on arbitrary bytes. Whatever they accept must obey
// the limits loadVolume relies on before it allocates.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "io/volume_header.h"

namespace {

void checkAccepted(const corridor::VolumeHeader& h) {
  for (int64_t d : h.dims)
    if (d < 2 || d > corridor::kMaxVoxelsPerAxis) std::abort();
  if (h.voxelCount() > corridor::kMaxVoxels || h.bytesPerSample < 1 || h.bytesPerSample > 8 ||
      h.components != 1)
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  using Parser = corridor::VolumeHeader (*)(std::string_view);
  for (Parser parse :
       {&corridor::parseMetaImageHeader, &corridor::parseNrrdHeader, &corridor::parseNiftiHeader}) {
    try {
      checkAccepted(parse(bytes));
    } catch (const std::runtime_error&) {
    }
  }
  return 0;
}
