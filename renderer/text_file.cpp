#include "renderer/text_file.h"

#include <fstream>

namespace corridor {

std::string readTextFile(const std::string& path, const std::string& what, size_t maxBytes) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open " + what);
  std::string text;
  char buffer[4096];
  while (file.read(buffer, sizeof buffer) || file.gcount() > 0) {
    text.append(buffer, size_t(file.gcount()));
    if (text.size() > maxBytes)
      throw std::runtime_error(path + ": " + what + " over " + std::to_string(maxBytes >> 20) + " MiB");
  }
  return text;
}

}  // namespace corridor
