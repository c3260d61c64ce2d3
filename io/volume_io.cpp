#include "io/volume_io.h"

#include "io/vtk_volume_image.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkImageReader2.h>
#include <vtkInformation.h>
#include <vtkMetaImageReader.h>
#include <vtkMetaImageWriter.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkType.h>
#include <vtkXMLImageDataReader.h>
#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include "io/axis_aligned_grid.h"
#include "io/dicom_series.h"
#include "io/volume_header.h"

namespace fs = std::filesystem;

namespace corridor {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (name.size() > 7 && name.substr(name.size() - 7) == ".nii.gz") return ".nii.gz";
  auto dot = name.rfind('.');
  return dot == std::string::npos ? "" : name.substr(dot);
}

int64_t fileSize(const std::string& path) {
  std::error_code ec;
  auto size = fs::file_size(path, ec);
  return ec ? -1 : int64_t(size);
}

std::string readPrefix(const std::string& path, size_t maxBytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open (permission denied?)");
  std::string bytes(maxBytes, '\0');
  in.read(bytes.data(), std::streamsize(maxBytes));
  bytes.resize(size_t(in.gcount()));
  return bytes;
}

std::string gunzipPrefix(const std::string& path, size_t maxBytes) {
  gzFile gz = gzopen(path.c_str(), "rb");
  if (!gz) throw std::runtime_error(path + ": cannot open (permission denied?)");
  std::string bytes(maxBytes, '\0');
  int got = gzread(gz, bytes.data(), unsigned(maxBytes));
  gzclose(gz);
  if (got < 0) throw std::runtime_error(path + ": not a valid gzip file");
  bytes.resize(size_t(got));
  return bytes;
}

// gzip's trailer holds the uncompressed size modulo 2^32.
int64_t gzipStatedSize(const std::string& path) {
  int64_t size = fileSize(path);
  if (size < 18) return -1;
  std::ifstream in(path, std::ios::binary);
  in.seekg(size - 4);
  unsigned char b[4] = {0, 0, 0, 0};
  in.read(reinterpret_cast<char*>(b), 4);
  return int64_t(b[0]) | int64_t(b[1]) << 8 | int64_t(b[2]) << 16 | int64_t(b[3]) << 24;
}

// The file holding the voxel payload: `path` itself, or the detached data file beside it.
std::string payloadPath(const std::string& path, const VolumeHeader& h) {
  return h.dataFile.empty() ? path : (fs::path(path).parent_path() / fs::path(h.dataFile)).string();
}

// The voxel payload the header promises must be in the file before VTK allocates for it.
void checkPayload(const std::string& path, const VolumeHeader& h, bool payloadGzipped) {
  const std::string dataPath = payloadPath(path, h);
  const int64_t size = fileSize(dataPath);
  if (size < 0) throw std::runtime_error(path + ": data file " + dataPath + " is missing or unreadable");
  const int64_t need = h.payloadBytes();
  const std::string dims = std::to_string(h.dims[0]) + "x" + std::to_string(h.dims[1]) + "x" + std::to_string(h.dims[2]);
  if (payloadGzipped) {
    // The stated size counts the whole decompressed file (header included for .nii.gz).
    int64_t stated = gzipStatedSize(dataPath);
    int64_t expected = need + (h.dataFile.empty() && lowerExtension(path) == ".nii.gz" ? h.dataOffset : 0);
    if (stated >= 0 && expected < (int64_t(1) << 32) && stated < expected)
      throw std::runtime_error(path + ": truncated or size mismatch: header says " + dims + " " + h.scalarType + " (" +
                               std::to_string(expected) + " bytes decompressed), the gzip stream holds " +
                               std::to_string(stated));
    return;
  }
  if (h.compressed) {
    if (h.compressedBytes >= 0 && h.dataOffset >= 0 && size - h.dataOffset < h.compressedBytes)
      throw std::runtime_error(path + ": truncated: CompressedDataSize is " + std::to_string(h.compressedBytes) +
                               " bytes, the file holds " + std::to_string(std::max<int64_t>(0, size - h.dataOffset)));
    return;
  }
  const int64_t available = h.dataOffset < 0 ? size : size - h.dataOffset;
  if (available < need)
    throw std::runtime_error(path + ": truncated or size mismatch: header says " + dims + " " + h.scalarType + " = " +
                             std::to_string(need) + " bytes of voxels, the file holds " +
                             std::to_string(std::max<int64_t>(0, available)));
}

// Collects VTK's error text so the user sees one line from us instead of VTK's multi-line dump.
struct VtkErrors {
  std::string last;
  vtkNew<vtkCallbackCommand> command;
  VtkErrors() {
    command->SetClientData(this);
    command->SetCallback([](vtkObject*, unsigned long, void* self, void* data) {
      if (data) static_cast<VtkErrors*>(self)->last = static_cast<const char*>(data);
    });
  }
  void watch(vtkObject* o) {
    o->AddObserver(vtkCommand::ErrorEvent, command);
    o->AddObserver(vtkCommand::WarningEvent, command);
  }
  std::string brief() const {
    std::string s = last;
    auto nl = s.find_last_not_of("\n ");
    if (nl != std::string::npos) s.resize(nl + 1);
    auto cut = s.rfind('\n');
    if (cut != std::string::npos) s = s.substr(cut + 1);
    return s.empty() ? "" : " (" + s.substr(0, 160) + ")";
  }
};

template <typename T>
void convertSamples(const T* in, size_t n, double slope, double intercept, std::vector<int16_t>& out,
                    size_t& clippedLow, size_t& clippedHigh, size_t& nonFinite) {
  for (size_t i = 0; i < n; ++i) {
    double v = double(in[i]) * slope + intercept;
    if (!std::isfinite(v)) {
      ++nonFinite;
      v = -1024;
    } else if (v < -32768) {
      ++clippedLow;
      v = -32768;
    } else if (v > 32767) {
      ++clippedHigh;
      v = 32767;
    }
    out[i] = int16_t(std::lround(v));
  }
}

void addConversionNotes(LoadReport* report, size_t low, size_t high, size_t nonFinite) {
  if (!report) return;
  if (low) report->notes.push_back(std::to_string(low) + " voxels below -32768 HU clipped to -32768");
  if (high) report->notes.push_back(std::to_string(high) + " voxels above 32767 HU clipped to 32767");
  if (nonFinite) report->notes.push_back(std::to_string(nonFinite) + " NaN/infinite voxels set to -1024 HU (air)");
}

// A VTK image's scalars (non-null) in VTK's index order -> HU int16, with notes on what was changed.
std::vector<int16_t> huSamples(vtkDataArray* scalars, const std::string& path, double slope, double intercept,
                               LoadReport* report) {
  if (scalars->GetNumberOfComponents() != 1)
    throw std::runtime_error(path + ": unsupported pixel type (" + std::to_string(scalars->GetNumberOfComponents()) +
                             " components, e.g. RGB; a scalar CT volume is needed)");
  const size_t n = size_t(scalars->GetNumberOfTuples());
  std::vector<int16_t> out(n);
  size_t low = 0, high = 0, nonFinite = 0;
  void* data = scalars->GetVoidPointer(0);
  switch (scalars->GetDataType()) {
#define CORRIDOR_CONVERT(VTK_T, C_T) \
  case VTK_T: convertSamples(static_cast<const C_T*>(data), n, slope, intercept, out, low, high, nonFinite); break;
    CORRIDOR_CONVERT(VTK_CHAR, char)
    CORRIDOR_CONVERT(VTK_SIGNED_CHAR, signed char)
    CORRIDOR_CONVERT(VTK_UNSIGNED_CHAR, unsigned char)
    CORRIDOR_CONVERT(VTK_SHORT, short)
    CORRIDOR_CONVERT(VTK_UNSIGNED_SHORT, unsigned short)
    CORRIDOR_CONVERT(VTK_INT, int)
    CORRIDOR_CONVERT(VTK_UNSIGNED_INT, unsigned int)
    CORRIDOR_CONVERT(VTK_LONG, long)
    CORRIDOR_CONVERT(VTK_UNSIGNED_LONG, unsigned long)
    CORRIDOR_CONVERT(VTK_LONG_LONG, long long)
    CORRIDOR_CONVERT(VTK_UNSIGNED_LONG_LONG, unsigned long long)
    CORRIDOR_CONVERT(VTK_FLOAT, float)
    CORRIDOR_CONVERT(VTK_DOUBLE, double)
#undef CORRIDOR_CONVERT
    default:
      throw std::runtime_error(path + ": unsupported scalar type " + std::string(scalars->GetDataTypeAsString()));
  }
  addConversionNotes(report, low, high, nonFinite);
  return out;
}

Volume finish(std::vector<int16_t> samples, const glm::ivec3& dims, const glm::dmat3& axes, const glm::dvec3& origin,
              const std::string& path) {
  try {
    Volume vol = volumeFromGrid(std::move(samples), dims, axes, origin);
    vol.validate();
    return vol;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

// Exactly `bytes` bytes of the payload into `dst`, raw or gunzipped.
void readNrrdPayload(const std::string& path, const VolumeHeader& h, char* dst, size_t bytes) {
  const std::string dataPath = payloadPath(path, h);
  if (h.compressed) {
    int fd = ::open(dataPath.c_str(), O_RDONLY);
    if (fd < 0) throw std::runtime_error(path + ": cannot open data file " + dataPath);
    if (h.dataOffset > 0 && ::lseek(fd, off_t(h.dataOffset), SEEK_SET) < 0) {
      ::close(fd);
      throw std::runtime_error(path + ": data offset lies beyond the end of the file");
    }
    gzFile gz = gzdopen(fd, "rb");
    if (!gz) {
      ::close(fd);
      throw std::runtime_error(path + ": cannot read gzip data");
    }
    size_t got = 0;
    while (got < bytes) {
      const unsigned chunk = unsigned(std::min<size_t>(bytes - got, size_t(1) << 30));
      int n = gzread(gz, dst + got, chunk);
      if (n <= 0) break;
      got += size_t(n);
    }
    gzclose(gz);
    if (got < bytes)
      throw std::runtime_error(path + ": truncated gzip data (" + std::to_string(got) + " of " + std::to_string(bytes) +
                               " bytes)");
  } else {
    std::ifstream in(dataPath, std::ios::binary);
    const int64_t size = fileSize(dataPath);
    in.seekg(h.dataOffset < 0 ? std::streamoff(size - int64_t(bytes)) : std::streamoff(h.dataOffset));
    in.read(dst, std::streamsize(bytes));
    if (size_t(in.gcount()) != bytes) throw std::runtime_error(path + ": truncated voxel data");
  }
}

std::vector<int16_t> nrrdSamples(const std::string& path, const VolumeHeader& h, LoadReport* report) {
  const size_t n = size_t(h.voxelCount());
  std::vector<int16_t> out(n);
  size_t low = 0, high = 0, nonFinite = 0;
  // Read straight into samples of the file's type: one payload-sized buffer, no extra copy of it.
  auto convert = [&](auto sample) {
    using T = decltype(sample);
    std::vector<T> typed(n);
    char* bytes = reinterpret_cast<char*>(typed.data());
    readNrrdPayload(path, h, bytes, n * sizeof(T));
    if (h.bigEndian && sizeof(T) > 1)
      for (size_t i = 0; i < n; ++i) std::reverse(bytes + i * sizeof(T), bytes + (i + 1) * sizeof(T));
    convertSamples(typed.data(), n, 1.0, 0.0, out, low, high, nonFinite);
  };
  const std::string& t = h.scalarType;
  if (t == "int8") convert(int8_t{});
  else if (t == "uint8") convert(uint8_t{});
  else if (t == "int16") convert(int16_t{});
  else if (t == "uint16") convert(uint16_t{});
  else if (t == "int32") convert(int32_t{});
  else if (t == "uint32") convert(uint32_t{});
  else if (t == "float32") convert(float{});
  else if (t == "float64") convert(double{});
  else throw std::runtime_error(path + ": unsupported NRRD type " + t);
  addConversionNotes(report, low, high, nonFinite);
  return out;
}

bool looksLikeDicomFile(const std::string& path) {
  std::string head = readPrefix(path, 132);
  return head.size() == 132 && head.compare(128, 4, "DICM") == 0;
}

Volume loadDicomFileSeries(const std::string& path, const LoadOptions& options, LoadReport* report) {
  const std::string dir = fs::path(path).parent_path().empty() ? "." : fs::path(path).parent_path().string();
  std::string uid = options.seriesUid;
  if (uid.empty()) {
    std::error_code ec;
    for (const DicomSeriesInfo& s : listDicomSeries(dir))
      for (const std::string& f : s.files)
        if (fs::equivalent(f, path, ec)) uid = s.uid;
    if (uid.empty()) throw std::runtime_error(path + ": not a DICOM image file");
  }
  return loadDicomSeries(dir, uid, report, options.progress);
}

}  // namespace

Volume loadVolume(const std::string& path, LoadReport* report, const LoadOptions& options) {
  std::error_code ec;
  if (path.empty()) throw std::runtime_error("no volume path given");
  if (!fs::exists(path, ec)) throw std::runtime_error(path + ": no such file or directory");
  LoadReport localReport;
  if (!report) report = &localReport;
  if (fs::is_directory(path, ec)) return loadDicomSeries(path, options.seriesUid, report, options.progress);
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error(path + ": not a regular file or directory");
  if (fileSize(path) == 0) throw std::runtime_error(path + ": empty file");
  readPrefix(path, 1);  // fails with a clear message when unreadable
  const std::string ext = lowerExtension(path);
  const LoadProgress& progress = options.progress;
  if (progress) progress(0.0);

  VolumeHeader header;
  bool haveHeader = true;
  double slope = 1.0, intercept = 0.0;
  vtkSmartPointer<vtkImageReader2> imageReader;
  vtkSmartPointer<vtkAlgorithm> reader;
  try {
    if (ext == ".mha" || ext == ".mhd") {
      report->format = "MetaImage";
      header = parseMetaImageHeader(readPrefix(path, 65536));
      checkPayload(path, header, false);
      auto r = vtkSmartPointer<vtkMetaImageReader>::New();
      r->SetFileName(path.c_str());
      reader = r;
    } else if (ext == ".nrrd" || ext == ".nhdr") {
      report->format = "NRRD";
      header = parseNrrdHeader(readPrefix(path, 65536));
      checkPayload(path, header, header.compressed);
      // VTK 9.1's vtkNrrdReader drops the last sample along every axis (sizes 4 3 2 come out
      // 3x2x1), so NRRD payloads (raw or gzip) are decoded here.
      const glm::ivec3 d(int(header.dims[0]), int(header.dims[1]), int(header.dims[2]));
      std::vector<int16_t> samples = nrrdSamples(path, header, report);
      if (progress) progress(0.9);
      Volume vol = finish(std::move(samples), d, header.axes, header.origin, path);
      if (progress) progress(1.0);
      return vol;
    } else if (ext == ".nii" || ext == ".nii.gz") {
      report->format = "NIfTI";
      header = parseNiftiHeader(ext == ".nii" ? readPrefix(path, 348) : gunzipPrefix(path, 348));
      checkPayload(path, header, ext == ".nii.gz");
      slope = header.rescaleSlope;
      intercept = header.rescaleIntercept;
      auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
      r->SetFileName(path.c_str());
      reader = r;
    } else if (ext == ".vti") {
      report->format = "VTK XML image";
      haveHeader = false;
      auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
      r->SetFileName(path.c_str());
      reader = r;
    } else if (ext == ".dcm" || ext == ".ima" || looksLikeDicomFile(path)) {
      return loadDicomFileSeries(path, options, report);
    } else {
      throw std::runtime_error("unsupported volume format '" + ext +
                               "' (a DICOM directory, .mha .mhd .nrrd .nhdr .nii .nii.gz or .vti is needed)");
    }
  } catch (const std::runtime_error& e) {
    std::string what = e.what();
    if (what.rfind(path, 0) == 0) throw;
    throw std::runtime_error(path + ": " + what);
  }

  VtkErrors errors;
  errors.watch(reader);
  // Extent and type from VTK's own information pass must agree with our header before data is read.
  reader->UpdateInformation();
  if (reader->GetErrorCode() != 0 || !errors.last.empty())
    throw std::runtime_error(path + ": cannot read header" + errors.brief());
  vtkInformation* info = reader->GetOutputInformation(0);
  int extent[6] = {0, -1, 0, -1, 0, -1};
  if (info && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  int64_t vtkDims[3];
  double vtkVoxels = 1;
  for (int a = 0; a < 3; ++a) {
    vtkDims[a] = int64_t(extent[2 * a + 1]) - extent[2 * a] + 1;
    vtkVoxels *= double(std::max<int64_t>(vtkDims[a], 0));
  }
  if (haveHeader) {
    for (int a = 0; a < 3; ++a)
      if (vtkDims[a] != header.dims[size_t(a)])
        throw std::runtime_error(path + ": header could not be read consistently (VTK sees " +
                                 std::to_string(vtkDims[0]) + "x" + std::to_string(vtkDims[1]) + "x" +
                                 std::to_string(vtkDims[2]) + ")" + errors.brief());
  } else {
    for (int a = 0; a < 3; ++a) {
      if (vtkDims[a] < 1) throw std::runtime_error(path + ": zero or negative dimensions in WholeExtent");
      if (vtkDims[a] > kMaxVoxelsPerAxis) throw std::runtime_error(path + ": absurd dimensions in WholeExtent");
      if (vtkDims[a] < 2) throw std::runtime_error(path + ": 2-D image (a 3-D CT volume is needed)");
    }
    if (vtkVoxels > double(kMaxVoxels)) throw std::runtime_error(path + ": volume exceeds the 2^30-voxel limit");
  }
  if (progress) progress(0.1);
  reader->Update();
  if (reader->GetErrorCode() != 0 || !errors.last.empty())
    throw std::runtime_error(path + ": reader failed (truncated or corrupt data?)" + errors.brief());
  vtkImageData* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (!image) throw std::runtime_error(path + ": reader produced no image");
  int dims[3];
  image->GetDimensions(dims);
  const glm::ivec3 d(dims[0], dims[1], dims[2]);
  vtkDataArray* scalars = image->GetPointData() ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars || size_t(scalars->GetNumberOfTuples()) != size_t(d.x) * size_t(d.y) * size_t(d.z))
    throw std::runtime_error(path + ": sample count does not match dimensions");
  if (progress) progress(0.7);
  std::vector<int16_t> samples = huSamples(scalars, path, slope, intercept, report);

  glm::dmat3 axes(1.0);
  glm::dvec3 origin(0.0);
  if (haveHeader) {
    if (d.x != header.dims[0] || d.y != header.dims[1] || d.z != header.dims[2])
      throw std::runtime_error(path + ": decoded image size differs from the header");
    axes = header.axes;
    origin = header.origin;
    // VTK's NIfTI reader reverses the slice order when qfac is -1; undo it so samples are in file order.
    if (auto* nifti = vtkNIFTIImageReader::SafeDownCast(reader); nifti && nifti->GetQFac() < 0) {
      const size_t slice = size_t(d.x) * size_t(d.y);
      for (int k = 0; k < d.z / 2; ++k)
        std::swap_ranges(samples.begin() + std::ptrdiff_t(slice * size_t(k)),
                         samples.begin() + std::ptrdiff_t(slice * size_t(k + 1)),
                         samples.begin() + std::ptrdiff_t(slice * size_t(d.z - 1 - k)));
    }
  } else {
    double sp[3], org[3];
    image->GetSpacing(sp);
    image->GetOrigin(org);
    for (int a = 0; a < 3; ++a) {
      if (!(std::isfinite(sp[a]) && sp[a] != 0))
        throw std::runtime_error(path + ": spacing is zero or not finite");
      axes[a] = glm::dvec3(0.0);
      axes[a][a] = sp[a];
    }
    origin = glm::dvec3(org[0], org[1], org[2]);
  }
  Volume vol = finish(std::move(samples), d, axes, origin, path);
  if (progress) progress(1.0);
  return vol;
}

void saveVolumeMha(const std::string& path, const Volume& volume) {
  volume.validate();
  vtkSmartPointer<vtkImageData> image = toVtkImage(volume);
  vtkNew<vtkMetaImageWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetCompression(true);
  writer->SetInputData(image);
  writer->Write();
  if (writer->GetErrorCode() != 0) throw std::runtime_error(path + ": cannot write MetaImage file");
}

}  // namespace corridor
