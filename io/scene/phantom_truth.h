#pragma once
// The tagged-fluid phantom's truth as JSON (NAME.truth.json beside the volume): fluid volume, pools,
// polyps, the true lumen's segments along the centerline and the landmarks, all in world mm and
// centerline indices (the centerline file written with the phantom, rectum first).
#include <string>

#include "io/scene/phantom_colon.h"

namespace corridor {

// The truth document, pretty-printed.
std::string phantomTruthJson(const ColonPhantom& phantom);

// NAME.truth.json beside a volume file: its path without the volume extension (.nii.gz, .mha, .mhd,
// .nrrd, .nhdr, .nii, .vti) plus ".truth.json", as `corridor phantom colon --tagged-fluid` writes it.
std::string truthPathBeside(const std::string& volumePath);

// Writes phantomTruthJson to `path`; throws std::runtime_error("<path>: cannot write ...") on failure.
void savePhantomTruth(const std::string& path, const ColonPhantom& phantom);

}  // namespace corridor
