#include "io/volume_io.h"

#include <fcntl.h>
#include <unistd.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkImageReader2.h>
#include <vtkInformation.h>
#include <vtkMatrix3x3.h>
#include <vtkMetaImageReader.h>
#include <vtkMetaImageWriter.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkType.h>
#include <vtkXMLImageDataReader.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/geometric.hpp>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "io/axis_aligned_grid.h"
#include "io/dicom_series.h"
#include "io/memory_budget.h"
#include "io/stderr_capture.h"
#include "io/volume_header.h"
#include "io/vtk_volume_image.h"

namespace fs = std::filesystem;

namespace corridor {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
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

// Deflate (gzip, zlib) expands at most 1032:1; a stream claiming more is corrupt or hostile.
constexpr int64_t kMaxDeflateRatio = 1032;

void checkDeflateRatio(const std::string& path, int64_t streamBytes, int64_t claimed, const char* what) {
  if (streamBytes >= 0 && claimed > streamBytes * kMaxDeflateRatio)
    throw std::runtime_error(path + ": " + what + " of " + std::to_string(streamBytes) +
                             " bytes cannot hold the " + std::to_string(claimed) +
                             " bytes the header claims (deflate expands at most " +
                             std::to_string(kMaxDeflateRatio) + ":1): truncated or corrupt");
}

// Inflates the whole zlib/gzip stream of a compressed MetaImage into a small scratch buffer, so a
// corrupt or short stream is refused before VTK allocates (MetaIO would print "Uncompress failed"
// and return zeros).
void checkCompressedStream(const std::string& path, const std::string& dataPath, int64_t offset,
                           int64_t streamBytes, int64_t need) {
  std::ifstream in(dataPath, std::ios::binary);
  in.seekg(std::streamoff(offset));
  if (!in) throw std::runtime_error(path + ": compressed data offset lies beyond the end of the file");
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) throw std::runtime_error(path + ": cannot start zlib");
  std::vector<unsigned char> input(size_t(1) << 16), output(size_t(1) << 18);
  int64_t produced = 0, consumed = 0;
  int rc = Z_OK;
  while (rc != Z_STREAM_END && produced <= need) {
    if (z.avail_in == 0) {
      const int64_t left = streamBytes >= 0 ? streamBytes - consumed : int64_t(input.size());
      in.read(reinterpret_cast<char*>(input.data()),
              std::streamsize(std::min<int64_t>(left, int64_t(input.size()))));
      const std::streamsize got = in.gcount();
      if (got <= 0) break;
      consumed += got;
      z.next_in = input.data();
      z.avail_in = unsigned(got);
    }
    z.next_out = output.data();
    z.avail_out = unsigned(output.size());
    rc = inflate(&z, Z_NO_FLUSH);
    produced += int64_t(output.size() - z.avail_out);
    if (rc != Z_OK && rc != Z_STREAM_END) {
      const std::string why = z.msg ? z.msg : "error " + std::to_string(rc);
      inflateEnd(&z);
      throw std::runtime_error(path + ": corrupt compressed data (zlib: " + why + ")");
    }
  }
  inflateEnd(&z);
  if (produced < need)
    throw std::runtime_error(path + ": compressed data holds " + std::to_string(produced) + " of the " +
                             std::to_string(need) + " bytes the header claims (truncated or corrupt)");
}

// The voxel payload the header promises must be in the file before VTK allocates for it.
void checkPayload(const std::string& path, const VolumeHeader& h, bool payloadGzipped) {
  const std::string dataPath = payloadPath(path, h);
  std::error_code ec;
  if (fs::exists(dataPath, ec) && !fs::is_regular_file(dataPath, ec))  // a FIFO would block the reader
    throw std::runtime_error(path + ": data file " + dataPath + " is not a regular file");
  const int64_t size = fileSize(dataPath);
  if (size < 0) throw std::runtime_error(path + ": data file " + dataPath + " is missing or unreadable");
  const int64_t need = h.payloadBytes();
  const std::string dims =
      std::to_string(h.dims[0]) + "x" + std::to_string(h.dims[1]) + "x" + std::to_string(h.dims[2]);
  // The payload is read whole (by VTK or here) and converted to int16: both must fit in memory.
  checkMemoryBudget(path, need + 2 * h.voxelCount());
  if (payloadGzipped) {
    // .nii.gz: the whole file is the stream (vox_offset counts decompressed bytes); NRRD: after the header.
    const bool wholeFile = lowerExtension(path) == ".nii.gz" || h.dataOffset <= 0;
    checkDeflateRatio(path, wholeFile ? size : size - h.dataOffset, need, "a gzip stream");
    // The stated size counts the whole decompressed file (header included for .nii.gz).
    int64_t stated = gzipStatedSize(dataPath);
    int64_t expected = need + (h.dataFile.empty() && lowerExtension(path) == ".nii.gz" ? h.dataOffset : 0);
    if (stated >= 0 && expected < (int64_t(1) << 32) && stated < expected)
      throw std::runtime_error(path + ": truncated or size mismatch: header says " + dims + " " +
                               h.scalarType + " (" + std::to_string(expected) +
                               " bytes decompressed), the gzip stream holds " + std::to_string(stated));
    return;
  }
  if (h.compressed) {
    if (h.dataOffset > size)
      throw std::runtime_error(path + ": compressed data offset lies beyond the end of the file");
    if (h.compressedBytes >= 0 && h.dataOffset >= 0 && size - h.dataOffset < h.compressedBytes)
      throw std::runtime_error(path + ": truncated: CompressedDataSize is " +
                               std::to_string(h.compressedBytes) + " bytes, the file holds " +
                               std::to_string(std::max<int64_t>(0, size - h.dataOffset)));
    const int64_t stream =
        h.compressedBytes >= 0 ? h.compressedBytes : size - std::max<int64_t>(h.dataOffset, 0);
    checkDeflateRatio(path, stream, need, "a compressed stream");
    if (h.dataOffset >= 0) checkCompressedStream(path, dataPath, h.dataOffset, h.compressedBytes, need);
    return;
  }
  // Payload at the end of the file ("byte skip: -1", "HeaderSize = -1"): it still follows the header.
  const int64_t available =
      h.dataOffset < 0 ? size - (h.dataFile.empty() ? h.headerBytes : 0) : size - h.dataOffset;
  if (available < need)
    throw std::runtime_error(path + ": truncated or size mismatch: header says " + dims + " " + h.scalarType +
                             " = " + std::to_string(need) + " bytes of voxels, the file holds " +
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
void convertSamples(const T* in, size_t n, double slope, double intercept, int16_t* out, size_t& clippedLow,
                    size_t& clippedHigh, size_t& nonFinite) {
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
  if (nonFinite)
    report->notes.push_back(std::to_string(nonFinite) + " NaN/infinite voxels set to -1024 HU (air)");
}

// A VTK image's scalars (non-null) in VTK's index order -> HU int16, with notes on what was changed.
std::vector<int16_t> huSamples(vtkDataArray* scalars, const std::string& path, double slope, double intercept,
                               LoadReport* report) {
  if (scalars->GetNumberOfComponents() != 1)
    throw std::runtime_error(path + ": unsupported pixel type (" +
                             std::to_string(scalars->GetNumberOfComponents()) +
                             " components, e.g. RGB; a scalar CT volume is needed)");
  const size_t n = size_t(scalars->GetNumberOfTuples());
  std::vector<int16_t> out(n);
  size_t low = 0, high = 0, nonFinite = 0;
  void* data = scalars->GetVoidPointer(0);
  switch (scalars->GetDataType()) {
#define CORRIDOR_CONVERT(VTK_T, C_T)                                                                      \
  case VTK_T:                                                                                             \
    convertSamples(static_cast<const C_T*>(data), n, slope, intercept, out.data(), low, high, nonFinite); \
    break;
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
      throw std::runtime_error(path + ": unsupported scalar type " +
                               std::string(scalars->GetDataTypeAsString()));
  }
  addConversionNotes(report, low, high, nonFinite);
  return out;
}

Volume finish(std::vector<int16_t> samples, const glm::ivec3& dims, const glm::dmat3& axes,
              const glm::dvec3& origin, const std::string& path) {
  try {
    Volume vol = volumeFromGrid(std::move(samples), dims, axes, origin);
    vol.validate();
    return vol;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

// The payload, raw or gunzipped, through `chunk` (`chunkBytes`, a multiple of the sample size):
// consume(n) is called after each fill of n bytes. Throws when the file holds fewer than `bytes`.
// Streaming keeps the peak memory at the int16 volume itself whatever the file's sample type.
void readNrrdPayload(const std::string& path, const VolumeHeader& h, size_t bytes, char* chunk,
                     size_t chunkBytes, const std::function<void(size_t)>& consume) {
  const std::string dataPath = payloadPath(path, h);
  size_t got = 0;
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
    while (got < bytes) {
      const size_t want = std::min(bytes - got, chunkBytes);
      size_t filled = 0;
      while (filled < want) {
        const int n = gzread(gz, chunk + filled, unsigned(want - filled));
        if (n <= 0) break;
        filled += size_t(n);
      }
      if (filled < want) {
        int code = Z_OK;
        const char* why = gzerror(gz, &code);
        const std::string reason =
            code != Z_OK && code != Z_STREAM_END && why && *why ? std::string(why) : "";
        gzclose(gz);
        throw std::runtime_error(path + ": " + (reason.empty() ? "truncated" : "corrupt (" + reason + ")") +
                                 " gzip data (" + std::to_string(got + filled) + " of " +
                                 std::to_string(bytes) + " bytes)");
      }
      consume(filled);
      got += filled;
    }
    gzclose(gz);
    return;
  }
  std::ifstream in(dataPath, std::ios::binary);
  const int64_t size = fileSize(dataPath);
  in.seekg(h.dataOffset < 0 ? std::streamoff(size - int64_t(bytes)) : std::streamoff(h.dataOffset));
  while (got < bytes && in) {
    const size_t want = std::min(bytes - got, chunkBytes);
    in.read(chunk, std::streamsize(want));
    if (size_t(in.gcount()) != want) break;
    consume(want);
    got += want;
  }
  if (got < bytes) throw std::runtime_error(path + ": truncated voxel data");
}

std::vector<int16_t> nrrdSamples(const std::string& path, const VolumeHeader& h, LoadReport* report) {
  const size_t n = size_t(h.voxelCount());
  std::vector<int16_t> out(n);
  size_t low = 0, high = 0, nonFinite = 0;
  auto convert = [&](auto sample) {
    using T = decltype(sample);
    std::vector<T> typed(size_t(1) << 18);
    char* bytes = reinterpret_cast<char*>(typed.data());
    size_t done = 0;
    readNrrdPayload(path, h, n * sizeof(T), bytes, typed.size() * sizeof(T), [&](size_t filled) {
      const size_t count = filled / sizeof(T);
      if (h.bigEndian && sizeof(T) > 1)
        for (size_t i = 0; i < count; ++i) std::reverse(bytes + i * sizeof(T), bytes + (i + 1) * sizeof(T));
      convertSamples(typed.data(), count, 1.0, 0.0, out.data() + done, low, high, nonFinite);
      done += count;
    });
  };
  const std::string& t = h.scalarType;
  if (t == "int8")
    convert(int8_t{});
  else if (t == "uint8")
    convert(uint8_t{});
  else if (t == "int16")
    convert(int16_t{});
  else if (t == "uint16")
    convert(uint16_t{});
  else if (t == "int32")
    convert(int32_t{});
  else if (t == "uint32")
    convert(uint32_t{});
  else if (t == "float32")
    convert(float{});
  else if (t == "float64")
    convert(double{});
  else
    throw std::runtime_error(path + ": unsupported NRRD type " + t);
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

// The numbers of a VTK XML image's Spacing or Origin attribute as written: VTK's parser leaves
// its default (1 1 1, 0 0 0) in place when they are not numbers, so "nan" would load silently.
void checkVtiAttribute(const std::string& path, const std::string& head, const std::string& name,
                       bool positive) {
  const size_t element = head.find("<ImageData");
  if (element == std::string::npos) return;  // VTK reports the missing element itself
  const size_t close = head.find('>', element);
  const std::string tag =
      head.substr(element, close == std::string::npos ? std::string::npos : close - element);
  const size_t at = tag.find(" " + name + "=\"");
  if (at == std::string::npos) return;
  const size_t start = at + name.size() + 3, end = tag.find('"', start);
  std::istringstream values(tag.substr(start, end == std::string::npos ? std::string::npos : end - start));
  std::string field;
  int count = 0;
  while (values >> field) {
    char* stop = nullptr;
    const double v = std::strtod(field.c_str(), &stop);
    if (stop == field.c_str() || *stop != '\0' || !std::isfinite(v) || (positive && !(v > 0)))
      throw std::runtime_error(path + ": " + name + " value '" + field + "' is not a " +
                               (positive ? "positive " : "") + "finite number");
    ++count;
  }
  if (count != 3) throw std::runtime_error(path + ": " + name + " needs 3 values");
}

// The grid limits checked on the header, before any voxel is read.
void checkHeaderGeometry(const VolumeHeader& h) {
  const glm::ivec3 dims(int(h.dims[0]), int(h.dims[1]), int(h.dims[2]));
  checkVolumeGeometry(dims,
                      glm::dvec3(glm::length(h.axes[0]), glm::length(h.axes[1]), glm::length(h.axes[2])),
                      glm::dvec3(0.0));
}

// Text a third-party reader wrote to stderr that says it failed.
bool reportsFailure(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return text.find("error") != std::string::npos || text.find("fail") != std::string::npos;
}

Volume loadVolumeFile(const std::string& path, LoadReport* report, const LoadOptions& options,
                      int64_t& claimedBytes) {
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
      header = parseMetaImageHeader(readPrefix(path, kMaxHeaderBytes));
      claimedBytes = header.payloadBytes() + 2 * header.voxelCount();
      checkHeaderGeometry(header);
      checkPayload(path, header, false);
      auto r = vtkSmartPointer<vtkMetaImageReader>::New();
      r->SetFileName(path.c_str());
      reader = r;
    } else if (ext == ".nrrd" || ext == ".nhdr") {
      report->format = "NRRD";
      header = parseNrrdHeader(readPrefix(path, kMaxHeaderBytes));
      claimedBytes = 2 * header.voxelCount();
      checkHeaderGeometry(header);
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
      claimedBytes = header.payloadBytes() + 2 * header.voxelCount();
      checkHeaderGeometry(header);
      checkPayload(path, header, ext == ".nii.gz");
      slope = header.rescaleSlope;
      intercept = header.rescaleIntercept;
      auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
      r->SetFileName(path.c_str());
      reader = r;
    } else if (ext == ".vti") {
      report->format = "VTK XML image";
      haveHeader = false;
      const std::string head = readPrefix(path, kMaxHeaderBytes);
      checkVtiAttribute(path, head, "Spacing", true);
      checkVtiAttribute(path, head, "Origin", false);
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
  // VTK's output window and MetaIO print to stderr: captured, and summarised in our message.
  std::string thirdParty;
  {
    StderrCapture capture;
    reader->UpdateInformation();
    thirdParty = capture.lastLine();
  }
  if (reader->GetErrorCode() != 0 || !errors.last.empty() || reportsFailure(thirdParty))
    throw std::runtime_error(
        path + ": cannot read header" +
        (errors.last.empty() && !thirdParty.empty() ? " (" + thirdParty + ")" : errors.brief()));
  vtkInformation* info = reader->GetOutputInformation(0);
  int extent[6] = {0, -1, 0, -1, 0, -1};
  if (info && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  int64_t vtkDims[3];
  double vtkVoxels = 1;
  for (size_t a = 0; a < 3; ++a) {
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
      if (vtkDims[a] > kMaxVoxelsPerAxis)
        throw std::runtime_error(path + ": absurd dimensions in WholeExtent");
      if (vtkDims[a] < 2) throw std::runtime_error(path + ": 2-D image (a 3-D CT volume is needed)");
    }
    if (vtkVoxels > double(kMaxVoxels))
      throw std::runtime_error(path + ": volume exceeds the 2^30-voxel limit");
    // Up to 8 bytes a sample as read, 2 as int16; compressed VTK XML data expands at most ~8000:1.
    claimedBytes = int64_t(vtkVoxels) * 10;
    checkMemoryBudget(path, claimedBytes);
    if (vtkVoxels > 8192.0 * double(fileSize(path)))
      throw std::runtime_error(path + ": WholeExtent claims " + std::to_string(int64_t(vtkVoxels)) +
                               " voxels, more than a file of " + std::to_string(fileSize(path)) +
                               " bytes can hold (truncated or corrupt)");
  }
  if (progress) progress(0.1);
  {
    StderrCapture capture;
    reader->Update();
    thirdParty = capture.lastLine();
  }
  if (reader->GetErrorCode() != 0 || !errors.last.empty() || reportsFailure(thirdParty))
    throw std::runtime_error(
        path + ": reader failed (truncated or corrupt data?)" +
        (errors.last.empty() && !thirdParty.empty() ? " (" + thirdParty + ")" : errors.brief()));
  if (!thirdParty.empty()) report->notes.push_back("the reader warned: " + thirdParty);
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
    const double* direction = image->GetDirectionMatrix()->GetData();  // row-major index -> world
    for (int a = 0; a < 3; ++a) {
      if (!(std::isfinite(sp[a]) && sp[a] != 0))
        throw std::runtime_error(path + ": spacing is zero or not finite");
      const glm::dvec3 column(direction[a], direction[3 + a], direction[6 + a]);
      if (!(std::fabs(glm::length(column) - 1.0) <= kDirectionTolerance))
        throw std::runtime_error(path + ": Direction is not made of unit vectors");
      axes[a] = column / glm::length(column) * sp[a];
    }
    origin = glm::dvec3(org[0], org[1], org[2]);
  }
  Volume vol = finish(std::move(samples), d, axes, origin, path);
  if (progress) progress(1.0);
  return vol;
}

}  // namespace

Volume loadVolume(const std::string& path, LoadReport* report, const LoadOptions& options) {
  int64_t claimedBytes = 0;
  try {
    return loadVolumeFile(path, report, options, claimedBytes);
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(tooLargeForMemory(path, claimedBytes));
  }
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
