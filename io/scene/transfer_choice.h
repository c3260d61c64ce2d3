#pragma once
// Which transfer function a scene gets, and why: the one rule `render`, `bench`, `flythrough`,
// `report`, `coverage` and the viewer all apply.
#include <string>
#include <vector>

#include "io/scene/scan_start.h"
#include "renderer/transfer_function.h"
#include "renderer/volume.h"

namespace corridor {

struct TransferChoice {
  TransferFunction tf;
  std::string preset;       // "colon" | "bronchus"; empty when the function comes from a file
  std::string reason;       // one line for the panel and the command line: why this function
  bool userChosen = false;  // --tf or --preset: what is learnt later (a centerline) does not change it
};

// The airway rule on a path: a lumen whose path ends within 5 mm of the superior face of the scan
// (largest world z; +z is superior in both DICOM LPS and NIfTI RAS) is the trachea leaving the chest
// toward the neck, so "bronchus"; a colon is closed inside the abdomen, so everything else, a path of
// fewer than 2 points included, is "colon". `why` gets one line.
std::string choosePreset(const Volume& volume, const std::vector<glm::dvec3>& path,
                         std::string* why = nullptr);

// The rule: a transfer-function file (tfPath) first, then the user's preset; with neither, the airway
// rule on what is known of the lumen: the path when it has 2 or more points, else the largest gas
// region (`gas`, from findScanStart: an airway reaches the top face), else "colon". Throws
// std::runtime_error when tfPath cannot be read.
TransferChoice chooseTransferFunction(const std::string& tfPath, const std::string& preset,
                                      const Volume& volume, const std::vector<glm::dvec3>& path,
                                      const ScanStart& gas);

}  // namespace corridor
