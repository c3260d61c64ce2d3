#include "io/transfer_function_file.h"

#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "io/text_file.h"

namespace corridor {

TransferFunction parseTransferFunction(const std::string& text) {
  std::vector<ControlPoint> points;
  forEachContentLine(text, [&points](std::istringstream& fields, int lineNo) {
    ControlPoint p;
    std::string extra;
    if (!(fields >> p.hu >> p.opacity >> p.r >> p.g >> p.b))
      throw std::runtime_error("line " + std::to_string(lineNo) + ": expected 'HU opacity r g b'");
    if (fields >> extra)
      throw std::runtime_error("line " + std::to_string(lineNo) + ": unexpected text '" + extra + "'");
    try {
      TransferFunction check({p});
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("line " + std::to_string(lineNo) + ": " + e.what());
    }
    points.push_back(p);
    if (points.size() > 100000) throw std::runtime_error("more than 100000 control points");
  });
  if (points.empty()) throw std::runtime_error("no control points");
  return TransferFunction(std::move(points));
}

TransferFunction loadTransferFunction(const std::string& path) {
  return parseTextFile(path, "transfer function file",
                       [](const std::string& text) { return parseTransferFunction(text); });
}

std::string formatTransferFunction(const TransferFunction& tf) {
  std::ostringstream out;
  out << "# HU opacity r g b\n";
  for (const ControlPoint& p : tf.points())
    out << p.hu << ' ' << p.opacity << ' ' << p.r << ' ' << p.g << ' ' << p.b << '\n';
  return out.str();
}

}  // namespace corridor
