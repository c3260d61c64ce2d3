#pragma once
// Private to io/: one reader per volume file format, chosen by loadVolume's dispatch table
// (io/volume_io.cpp) by extension, else by the file's first bytes. Each reader checks its header,
// reads its payload and converts it to HU (io/hu_conversion.h) and throws std::runtime_error with a
// one-line message naming the file. The entry checks (exists, regular, not empty, readable) are
// done before a reader runs.
#include <cstdint>
#include <string>

#include "io/volume_io.h"

namespace corridor {

struct ReaderContext {
  const LoadOptions& options;
  LoadReport& report;
  // Bytes the header claims a load needs (payload and volume), for the message when an allocation
  // fails anyway; readers set it as soon as they know it.
  int64_t& claimedBytes;
};

// MetaImage .mha/.mhd (io/metaimage_reader.cpp): io/ reads the payload itself, raw or zlib.
Volume readMetaImage(const std::string& path, ReaderContext& context);
bool looksLikeMetaImage(const std::string& head);
// NRRD .nrrd/.nhdr (io/nrrd_reader.cpp): raw or gzip, either byte order.
Volume readNrrd(const std::string& path, ReaderContext& context);
bool looksLikeNrrd(const std::string& head);
// NIfTI-1 .nii/.nii.gz (io/nifti_reader.cpp): geometry from the header's sform, else qform.
Volume readNifti(const std::string& path, ReaderContext& context);
bool looksLikeNifti(const std::string& head);
// VTK XML image data .vti (io/vtk_xml_image_reader.cpp), through VTK's reader.
Volume readVtkXmlImage(const std::string& path, ReaderContext& context);
bool looksLikeVtkXmlImage(const std::string& head);
// One file of a DICOM series (io/dicom_series.cpp): the series it belongs to, from its directory.
Volume readDicomFileSeries(const std::string& path, ReaderContext& context);
bool looksLikeDicomFile(const std::string& head);

}  // namespace corridor
