#pragma once
// Path files: one waypoint "x y z" in world mm per line; '#' starts a comment.
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace corridor {

// Throws std::runtime_error naming the line on malformed input (non-numeric, NaN, wrong field count).
std::vector<glm::dvec3> parsePath(const std::string& text);
std::vector<glm::dvec3> loadPath(const std::string& path);
void savePath(const std::string& path, const std::vector<glm::dvec3>& points);

}  // namespace corridor
