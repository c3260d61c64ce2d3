#pragma once
// A hand-built NIfTI-1 single-file header (348 bytes + 4 extension bytes), little endian unless
// `bigEndian`.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>

namespace corridor::testing {

struct NiftiFixture {
  int16_t dim[8] = {3, 4, 3, 2, 1, 1, 1, 1};
  int16_t datatype = 4, bitpix = 16;  // int16
  float pixdim[8] = {1, 1, 1, 1, 1, 1, 1, 1};
  float sclSlope = 1, sclInter = 0;
  int16_t qformCode = 0, sformCode = 0;
  float quatern[3] = {0, 0, 0}, qoffset[3] = {0, 0, 0};
  float srow[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};

  bool bigEndian = false;  // every field byte-swapped, as a big-endian machine writes it

  std::string header() const {
    std::string h(352, '\0');
    // `count` values of `size` bytes each from `v` to offset `at`, swapped for big endian.
    auto put = [&](size_t at, const void* v, size_t count, size_t size) {
      std::memcpy(h.data() + at, v, count * size);
      if (bigEndian)
        for (size_t i = 0; i < count; ++i)
          std::reverse(h.begin() + long(at + i * size), h.begin() + long(at + (i + 1) * size));
    };
    int32_t sizeofHdr = 348;
    float voxOffset = 352;
    put(0, &sizeofHdr, 1, 4);
    put(40, dim, 8, 2);
    put(70, &datatype, 1, 2);
    put(72, &bitpix, 1, 2);
    put(76, pixdim, 8, 4);
    put(108, &voxOffset, 1, 4);
    put(112, &sclSlope, 1, 4);
    put(116, &sclInter, 1, 4);
    put(252, &qformCode, 1, 2);
    put(254, &sformCode, 1, 2);
    put(256, quatern, 3, 4);
    put(268, qoffset, 3, 4);
    put(280, srow, 12, 4);
    std::memcpy(h.data() + 344, "n+1", 4);
    return h;
  }
};

}  // namespace corridor::testing
