#include "io/png_image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <stdexcept>

namespace corridor {

void writePng(const std::string& path, int width, int height, const uint8_t* rgba) {
  if (!stbi_write_png(path.c_str(), width, height, 4, rgba, width * 4))
    throw std::runtime_error(path + ": cannot write PNG");
}

Rgba8Image readPng(const std::string& path) {
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 4);
  if (!data)
    throw std::runtime_error(path + ": cannot read PNG (" + std::string(stbi_failure_reason()) + ")");
  Rgba8Image img{w, h, std::vector<uint8_t>(data, data + size_t(w) * size_t(h) * 4)};
  stbi_image_free(data);
  return img;
}

}  // namespace corridor
