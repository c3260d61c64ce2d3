#pragma once
// A hand-built NIfTI-1 single-file header (348 bytes + 4 extension bytes), little endian.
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

  std::string header() const {
    std::string h(352, '\0');
    auto put = [&](size_t at, const void* v, size_t n) { std::memcpy(h.data() + at, v, n); };
    int32_t sizeofHdr = 348;
    float voxOffset = 352;
    put(0, &sizeofHdr, 4);
    put(40, dim, 16);
    put(70, &datatype, 2);
    put(72, &bitpix, 2);
    put(76, pixdim, 32);
    put(108, &voxOffset, 4);
    put(112, &sclSlope, 4);
    put(116, &sclInter, 4);
    put(252, &qformCode, 2);
    put(254, &sformCode, 2);
    put(256, quatern, 12);
    put(268, qoffset, 12);
    put(280, srow, 48);
    put(344, "n+1", 4);
    return h;
  }
};

}  // namespace corridor::testing
