#include "io/scene/phantom_truth.h"

#include <algorithm>
#include <fstream>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace corridor {
namespace {

using nlohmann::json;

json point(const glm::dvec3& p) {
  return json::array({p.x, p.y, p.z});
}

json spanJson(const PathSpan& s, const std::vector<glm::dvec3>& centerline) {
  return {{"from_mm", s.fromMm},
          {"to_mm", s.toMm},
          {"first_index", s.firstIndex},
          {"last_index", s.lastIndex},
          {"first_point", point(centerline.at(s.firstIndex))},
          {"last_point", point(centerline.at(s.lastIndex))}};
}

}  // namespace

std::string truthPathBeside(const std::string& volumePath) {
  std::string stem = volumePath;
  for (const std::string ext : {".nii.gz", ".mha", ".mhd", ".nrrd", ".nhdr", ".nii", ".vti"})
    if (stem.size() > ext.size() && stem.compare(stem.size() - ext.size(), std::string::npos, ext) == 0) {
      stem.resize(stem.size() - ext.size());
      break;
    }
  return stem + ".truth.json";
}

std::string phantomTruthJson(const ColonPhantom& ph) {
  json j;
  // Arc length along this scan's published centerline (prone: of the moved centerline).
  std::vector<double> arc(ph.centerline.size(), 0.0);
  for (size_t i = 1; i < arc.size(); ++i)
    arc[i] = arc[i - 1] + glm::length(ph.centerline[i] - ph.centerline[i - 1]);
  j["position"] = positionName(ph.position);
  if (ph.position == PatientPosition::Prone)
    j["deformation"] =
        "proneDeformation (io/scene/phantom_colon.h) of the supine colon: spread 4 % across, flattened 15 % "
        "antero-posteriorly and 3 mm anterior, the transverse colon 10 mm caudal and 8 mm anterior (classic "
        "box mm, mapped into the CT abdomen); the same seed and dims give the supine scan of this colon";
  j["dims"] = json::array({ph.volume.dims.x, ph.volume.dims.y, ph.volume.dims.z});
  j["spacing_mm"] = point(ph.volume.spacing);
  j["tagged_fluid"] = ph.taggedFluid;
  j["gravity"] = point(ph.gravity);
  j["fluid_ml"] = ph.fluidMl;
  json pools = json::array();
  for (const FluidPool& p : ph.pools)
    pools.push_back({{"span", spanJson(p.span, ph.centerline)},
                     {"lowest_index", p.lowestIndex},
                     {"level_mm", p.levelMm},
                     {"fluid_hu", p.fluidHu},
                     {"ml", p.ml}});
  j["pools"] = pools;
  json polyps = json::array();
  for (const Polyp& p : ph.polyps)
    polyps.push_back({{"id", polyps.size()},
                      {"centre", point(p.centre)},
                      {"diameter_mm", p.diameterMm},
                      {"submerged", p.submerged},
                      {"centerline_index", p.centerlineIndex},
                      {"arc_mm", arc.at(std::min(p.centerlineIndex, arc.size() - 1))}});
  j["polyps"] = polyps;
  json segments = json::array();
  for (const PathSpan& s : ph.lumenSegments) segments.push_back(spanJson(s, ph.centerline));
  j["lumen_segments"] = segments;
  j["collapsed"] = ph.collapsed ? spanJson(*ph.collapsed, ph.centerline) : json(nullptr);
  if (ph.gasPocket)
    j["gas_pocket"] = {{"a", point(ph.gasPocket->a)},
                       {"b", point(ph.gasPocket->b)},
                       {"radius_mm", ph.gasPocket->radiusMm},
                       {"ml", ph.gasPocket->volumeMl()}};
  const auto landmark = [&](size_t i) {
    return json{{"index", i}, {"point", point(ph.centerline.at(i))}, {"arc_mm", arc.at(i)}};
  };
  j["landmarks"] = {{"rectum", landmark(ph.landmarks.rectum)},
                    {"splenic_flexure", landmark(ph.landmarks.splenicFlexure)},
                    {"hepatic_flexure", landmark(ph.landmarks.hepaticFlexure)},
                    {"caecum", landmark(ph.landmarks.caecum)}};
  j["centerline_spacing_mm"] = 2.0;
  return j.dump(2) + "\n";
}

void savePhantomTruth(const std::string& path, const ColonPhantom& phantom) {
  const std::string text = phantomTruthJson(phantom);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot write the phantom's truth file");
  out << text;
  out.flush();
  if (!out) throw std::runtime_error(path + ": cannot write the phantom's truth file (write failed)");
}

}  // namespace corridor
