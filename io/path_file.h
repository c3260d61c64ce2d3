#pragma once
// Path files: one waypoint "x y z" in world mm per line; '#' starts a comment.
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace corridor {

// Throws std::runtime_error naming the line on malformed input (non-numeric, NaN, wrong field count),
// and when the path has fewer than 2 distinct waypoints (no direction to fly or look along).
std::vector<glm::dvec3> parsePath(const std::string& text);
std::vector<glm::dvec3> loadPath(const std::string& path);
void savePath(const std::string& path, const std::vector<glm::dvec3>& points);

}  // namespace corridor
