#include "io/scene/transfer_choice.h"

#include "io/transfer_function_file.h"

namespace corridor {

std::string choosePreset(const Volume& volume, const std::vector<glm::dvec3>& path, std::string* why) {
  constexpr double kNearFaceMm = 5.0;
  const double top = volume.worldMax().z;
  const bool airway =
      path.size() >= 2 && (top - path.front().z < kNearFaceMm || top - path.back().z < kNearFaceMm);
  if (why)
    *why = airway ? "bronchoscopy preset: the lumen leaves the top of the scan (an airway)"
                  : "colonoscopy preset: the lumen is closed inside the scan";
  return airway ? "bronchus" : "colon";
}

TransferChoice chooseTransferFunction(const std::string& tfPath, const std::string& preset,
                                      const Volume& volume, const std::vector<glm::dvec3>& path,
                                      const ScanStart& gas) {
  TransferChoice c;
  if (!tfPath.empty()) {
    c.tf = loadTransferFunction(tfPath);
    c.reason = "transfer function from " + tfPath;
    c.userChosen = true;
  } else if (!preset.empty()) {
    c.preset = preset;
    c.reason = preset + " preset (chosen by the user)";
    c.userChosen = true;
  } else if (path.size() >= 2) {
    c.preset = choosePreset(volume, path, &c.reason);
  } else if (gas.found) {
    const bool airway = gas.touchesTop;
    c.preset = airway ? "bronchus" : "colon";
    c.reason = airway ? "bronchoscopy preset: the largest gas region leaves the top of the scan (an airway)"
                      : "colonoscopy preset: the largest gas region is closed inside the scan";
  } else {
    c.preset = "colon";
    c.reason = "colonoscopy preset: no path and no gas region inside the scan to judge by";
  }
  if (!c.preset.empty()) c.tf = TransferFunction::presetNamed(c.preset);
  return c;
}

}  // namespace corridor
