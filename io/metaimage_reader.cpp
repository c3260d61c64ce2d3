// MetaImage (.mha with the payload after the header, .mhd with a detached data file).
#include "io/volume_file.h"
#include "io/volume_header.h"
#include "io/volume_readers.h"
#include "io/voxel_payload.h"

namespace corridor {

bool looksLikeMetaImage(const std::string& head) {
  for (const char* key : {"ObjectType", "NDims", "DimSize"})
    if (head.rfind(key, 0) == 0) return true;
  return false;
}

Volume readMetaImage(const std::string& path, ReaderContext& context) {
  context.report.format = "MetaImage";
  const VolumeHeader header = parseMetaImageHeader(readPrefix(path, kMaxHeaderBytes));
  return loadParsedVolume(path, header, payloadSource(path, header, false), 1.0, 0.0, context);
}

}  // namespace corridor
