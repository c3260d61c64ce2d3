#pragma once
// Private to io/: the voxel payload of the formats whose header io/ parses itself (MetaImage, NRRD,
// NIfTI-1): checked against the file before anything is allocated, then decoded by io/ (raw bytes
// or a zlib/gzip stream) straight into the HU buffer: one read, one conversion (io/hu_conversion.h),
// none at all for int16 data in host byte order with slope 1 and intercept 0.
#include <cstdint>
#include <string>
#include <vector>

#include "io/volume_header.h"
#include "io/volume_io.h"
#include "io/volume_readers.h"

namespace corridor {

// Where and how a header's payload is stored.
struct PayloadSource {
  enum class Encoding { Raw, Deflate };  // Deflate: a zlib or gzip stream (told apart by its magic)
  std::string dataPath;                  // the file holding the payload
  Encoding encoding = Encoding::Raw;
  int64_t offset = 0;        // Raw: byte offset of the payload, -1: it ends the file. Deflate: of the stream.
  int64_t streamBytes = -1;  // Deflate: bytes of the stream, -1: to the end of the file
  int64_t skipDecoded = 0;   // Deflate: decoded bytes before the payload (.nii.gz: the header)
};

// The payload of `header` read from `path`: in `path` itself or the detached data file beside it;
// `wholeFileGzip` for .nii.gz (the whole file is one gzip stream, the payload at vox_offset in it).
PayloadSource payloadSource(const std::string& path, const VolumeHeader& header, bool wholeFileGzip);

// The payload the header promises must be in the file, and the buffers to decode it must fit the
// memory budget (io/memory_budget.h): a regular data file, long enough when raw; a compressed stream
// no smaller than deflate's 1032:1 allows (a short one is refused as it is inflated).
void checkPayload(const std::string& path, const VolumeHeader& header, const PayloadSource& source);

// The payload as HU int16 in file order, `stored * slope + intercept`, with notes for clipped and
// non-finite values. `progress` (may be empty) goes from `progressFrom` to `progressTo` as bytes
// arrive. Throws std::runtime_error naming `path` on a short, corrupt or unreadable payload.
std::vector<int16_t> readHuPayload(const std::string& path, const VolumeHeader& header,
                                   const PayloadSource& source, double slope, double intercept,
                                   LoadReport* report, const LoadProgress& progress, double progressFrom,
                                   double progressTo);

// Everything after a header is parsed: the claimed bytes, the grid limits, checkPayload, the HU
// payload, the volume in the renderer's frame (io/volume_file.h), progress to 1.
Volume loadParsedVolume(const std::string& path, const VolumeHeader& header, const PayloadSource& source,
                        double slope, double intercept, ReaderContext& context);

}  // namespace corridor
