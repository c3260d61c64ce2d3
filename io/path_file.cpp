#include "io/path_file.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "io/durable_file.h"
#include "io/text_file.h"

namespace corridor {

std::vector<glm::dvec3> parsePath(const std::string& text) {
  std::vector<glm::dvec3> points;
  forEachContentLine(text, [&points](std::istringstream& fields, int lineNo) {
    glm::dvec3 p;
    std::string extra;
    if (!(fields >> p.x >> p.y >> p.z))
      throw std::runtime_error("line " + std::to_string(lineNo) + ": expected 'x y z' in mm");
    if (fields >> extra)
      throw std::runtime_error("line " + std::to_string(lineNo) + ": unexpected text '" + extra + "'");
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw std::runtime_error("line " + std::to_string(lineNo) + ": coordinate is not finite");
    points.push_back(p);
    if (points.size() > 10'000'000) throw std::runtime_error("more than 10 million waypoints");
  });
  if (points.empty()) throw std::runtime_error("no waypoints");
  // A camera flying the path needs a direction: one point, or one point repeated, gives none.
  const bool distinct =
      std::any_of(points.begin(), points.end(), [&](const glm::dvec3& p) { return p != points[0]; });
  if (!distinct)
    throw std::runtime_error("needs at least 2 distinct waypoints (has " + std::to_string(points.size()) +
                             (points.size() == 1 ? " waypoint)" : " copies of one waypoint)"));
  return points;
}

std::vector<glm::dvec3> loadPath(const std::string& path) {
  return parseTextFile(path, "path file", [](const std::string& text) { return parsePath(text); });
}

void savePath(const std::string& path, const std::vector<glm::dvec3>& points) {
  std::ostringstream file;
  file << "# waypoints x y z in world mm\n" << std::setprecision(9);
  for (const glm::dvec3& p : points) file << p.x << ' ' << p.y << ' ' << p.z << '\n';
  writeFileDurably(path, file.str());
}

}  // namespace corridor
