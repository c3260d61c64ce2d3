#include "io/dicom_series.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>

#include <gdcmDirectory.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmPixelFormat.h>
#include <gdcmScanner.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>
#include <glm/geometric.hpp>

#include "io/axis_aligned_grid.h"

namespace corridor {
namespace {

const gdcm::Tag kSeriesUid(0x0020, 0x000e), kPosition(0x0020, 0x0032), kOrientation(0x0020, 0x0037),
    kRows(0x0028, 0x0010), kColumns(0x0028, 0x0011), kPixelSpacing(0x0028, 0x0030),
    kDescription(0x0008, 0x103e), kModality(0x0008, 0x0060), kFrames(0x0028, 0x0008),
    kSamplesPerPixel(0x0028, 0x0002);

std::vector<double> decimals(const char* value) {
  std::vector<double> out;
  if (!value) return out;
  std::string s(value);
  std::replace(s.begin(), s.end(), '\\', ' ');
  std::istringstream in(s);
  double v;
  while (in >> v) out.push_back(v);
  return out;
}

std::string trimmed(const char* value) {
  if (!value) return {};
  std::string s(value);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  return s;
}

std::string name(const std::string& file) { return std::filesystem::path(file).filename().string(); }

struct Scan {
  gdcm::Scanner scanner;
  std::vector<DicomSeriesInfo> series;
};

void scanDirectory(const std::string& directory, Scan& scan) {
  // Problems are reported as exceptions naming the file; GDCM's own stderr chatter would only
  // repeat them in a longer form.
  gdcm::Trace::WarningOff();
  gdcm::Trace::ErrorOff();
  gdcm::Trace::DebugOff();
  std::error_code ec;
  if (!std::filesystem::is_directory(directory, ec)) throw std::runtime_error(directory + ": not a directory");
  std::vector<std::string> files;
  for (auto it = std::filesystem::directory_iterator(directory, ec); !ec && it != std::filesystem::directory_iterator();
       it.increment(ec))
    if (it->is_regular_file(ec)) files.push_back(it->path().string());
  if (ec) throw std::runtime_error(directory + ": cannot read directory (" + ec.message() + ")");
  if (files.empty()) throw std::runtime_error(directory + ": empty directory (no DICOM files)");
  std::sort(files.begin(), files.end());
  for (const gdcm::Tag& t : {kSeriesUid, kPosition, kOrientation, kRows, kColumns, kPixelSpacing, kDescription,
                             kModality, kFrames, kSamplesPerPixel})
    scan.scanner.AddTag(t);
  scan.scanner.Scan(files);
  std::map<std::string, size_t> byUid;
  for (const std::string& f : files) {
    if (!scan.scanner.IsKey(f.c_str())) continue;
    const char* rows = scan.scanner.GetValue(f.c_str(), kRows);
    if (!rows) continue;  // not an image (DICOMDIR, structured report, ...)
    std::string uid = trimmed(scan.scanner.GetValue(f.c_str(), kSeriesUid));
    auto [it, added] = byUid.emplace(uid, scan.series.size());
    if (added) {
      DicomSeriesInfo info;
      info.uid = uid;
      info.description = trimmed(scan.scanner.GetValue(f.c_str(), kDescription));
      info.modality = trimmed(scan.scanner.GetValue(f.c_str(), kModality));
      auto r = decimals(rows), c = decimals(scan.scanner.GetValue(f.c_str(), kColumns));
      info.rows = r.empty() ? 0 : int(r[0]);
      info.columns = c.empty() ? 0 : int(c[0]);
      scan.series.push_back(info);
    }
    scan.series[it->second].files.push_back(f);
  }
  if (scan.series.empty())
    throw std::runtime_error(directory + ": no DICOM image files among " + std::to_string(files.size()) + " files");
  std::stable_sort(scan.series.begin(), scan.series.end(),
                   [](const DicomSeriesInfo& a, const DicomSeriesInfo& b) { return a.files.size() > b.files.size(); });
}

// Bytes of uncompressed pixel data actually present after the (7FE0,0010) element header, found
// by its little-endian tag bytes (implicit or explicit VR); -1 when the tag is not found.
int64_t uncompressedPixelBytesInFile(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string tag("\xE0\x7F\x10\x00", 4);
  size_t at = bytes.find(tag, std::min<size_t>(bytes.size(), 132));
  if (at == std::string::npos || at + 8 > bytes.size()) return -1;
  const bool explicitVr = bytes.compare(at + 4, 2, "OW") == 0 || bytes.compare(at + 4, 2, "OB") == 0;
  const size_t valueStart = at + (explicitVr ? 12 : 8);
  if (valueStart > bytes.size()) return 0;
  return int64_t(bytes.size() - valueStart);
}

// Stored values of one decoded slice -> HU, rows*columns samples appended as float.
void appendHu(const std::string& file, const gdcm::Image& image, int rows, int columns, std::vector<float>& out) {
  const gdcm::PixelFormat& pf = image.GetPixelFormat();
  if (pf.GetSamplesPerPixel() != 1)
    throw std::runtime_error(file + ": unsupported pixel type (" + std::to_string(pf.GetSamplesPerPixel()) +
                             " samples per pixel, e.g. RGB; a greyscale CT is needed)");
  if (image.GetNumberOfDimensions() == 3 && image.GetDimension(2) > 1)
    throw std::runtime_error(file + ": multi-frame DICOM files are not supported (one slice per file)");
  if (int(image.GetDimension(0)) != columns || int(image.GetDimension(1)) != rows)
    throw std::runtime_error(file + ": slice size differs from the rest of the series");
  const size_t n = size_t(rows) * size_t(columns);
  // GDCM zero-fills a short uncompressed PixelData and only warns; a truncated slice must be
  // refused, so the file has to hold the element header and every pixel after where it starts.
  if (!image.GetTransferSyntax().IsEncapsulated()) {
    const size_t need = n * size_t(pf.GetPixelSize());
    const int64_t available = uncompressedPixelBytesInFile(file);
    if (available >= 0 && size_t(available) < need)
      throw std::runtime_error(file + ": truncated pixel data (" + std::to_string(available) + " of " +
                               std::to_string(need) + " bytes)");
  }
  std::vector<char> buffer(image.GetBufferLength());
  if (!image.GetBuffer(buffer.data())) throw std::runtime_error(file + ": cannot decode pixel data");
  const double slope = image.GetSlope() != 0 ? image.GetSlope() : 1.0, intercept = image.GetIntercept();
  auto convert = [&](auto sample) {
    using T = decltype(sample);
    if (buffer.size() < n * sizeof(T)) throw std::runtime_error(file + ": pixel data is shorter than the slice size");
    const size_t start = out.size();
    out.resize(start + n);
    for (size_t i = 0; i < n; ++i) {
      T v;
      std::memcpy(&v, buffer.data() + i * sizeof(T), sizeof(T));
      out[start + i] = float(double(v) * slope + intercept);
    }
  };
  switch (pf.GetScalarType()) {
    case gdcm::PixelFormat::UINT8: convert(uint8_t{}); break;
    case gdcm::PixelFormat::INT8: convert(int8_t{}); break;
    case gdcm::PixelFormat::UINT12:
    case gdcm::PixelFormat::UINT16: convert(uint16_t{}); break;
    case gdcm::PixelFormat::INT12:
    case gdcm::PixelFormat::INT16: convert(int16_t{}); break;
    case gdcm::PixelFormat::UINT32: convert(uint32_t{}); break;
    case gdcm::PixelFormat::INT32: convert(int32_t{}); break;
    case gdcm::PixelFormat::FLOAT32: convert(float{}); break;
    case gdcm::PixelFormat::FLOAT64: convert(double{}); break;
    default:
      throw std::runtime_error(file + ": unsupported pixel type (" + std::string(pf.GetScalarTypeAsString()) + ")");
  }
}

}  // namespace

std::vector<DicomSeriesInfo> listDicomSeries(const std::string& directory) {
  Scan scan;
  scanDirectory(directory, scan);
  return scan.series;
}

Volume loadDicomSeries(const std::string& directory, const std::string& seriesUid, LoadReport* report,
                       const LoadProgress& progress) {
  Scan scan;
  scanDirectory(directory, scan);
  if (progress) progress(0.05);
  const DicomSeriesInfo* chosen = &scan.series.front();
  if (!seriesUid.empty()) {
    auto it = std::find_if(scan.series.begin(), scan.series.end(),
                           [&](const DicomSeriesInfo& s) { return s.uid == seriesUid; });
    if (it == scan.series.end())
      throw std::runtime_error(directory + ": no series " + seriesUid + " (" + std::to_string(scan.series.size()) +
                               " series present; list them with --list-series)");
    chosen = &*it;
  }
  if (report) {
    report->format = "DICOM series";
    report->seriesUid = chosen->uid;
    report->seriesInDirectory = int(scan.series.size());
    if (scan.series.size() > 1 && seriesUid.empty())
      report->notes.push_back(std::to_string(scan.series.size()) + " series in the directory; loaded the largest, " +
                              chosen->uid + " (" + std::to_string(chosen->files.size()) +
                              " slices); choose another with --series UID");
  }
  const std::string where = directory + ": series " + chosen->uid;
  if (chosen->files.size() < 2)
    throw std::runtime_error(where + ": 2-D image (one slice; a 3-D CT volume is needed)");

  // Geometry of every slice, from its own header.
  struct Slice {
    std::string file;
    glm::dvec3 position;
    double along = 0;  // position projected on the slice normal, mm
  };
  std::vector<Slice> slices;
  std::vector<double> orientation, pixelSpacing;
  for (const std::string& f : chosen->files) {
    const gdcm::Scanner::TagToValue& tags = scan.scanner.GetMapping(f.c_str());
    auto value = [&](const gdcm::Tag& t) -> const char* {
      auto it = tags.find(t);
      return it == tags.end() ? nullptr : it->second;
    };
    auto frames = decimals(value(kFrames));
    if (!frames.empty() && frames[0] > 1)
      throw std::runtime_error(f + ": multi-frame DICOM files are not supported (one slice per file)");
    auto spp = decimals(value(kSamplesPerPixel));
    if (!spp.empty() && spp[0] != 1)
      throw std::runtime_error(f + ": unsupported pixel type (" + std::to_string(int(spp[0])) +
                               " samples per pixel, e.g. RGB; a greyscale CT is needed)");
    auto pos = decimals(value(kPosition)), ori = decimals(value(kOrientation)), ps = decimals(value(kPixelSpacing));
    auto rows = decimals(value(kRows)), cols = decimals(value(kColumns));
    if (pos.size() != 3) throw std::runtime_error(f + ": no valid ImagePositionPatient (slice positions are needed)");
    if (ori.size() != 6) throw std::runtime_error(f + ": no valid ImageOrientationPatient");
    if (ps.size() != 2 || !(ps[0] > 0 && ps[1] > 0) || !std::isfinite(ps[0]) || !std::isfinite(ps[1]))
      throw std::runtime_error(f + ": PixelSpacing is missing, zero or not finite");
    if (rows.empty() || cols.empty() || int(rows[0]) != chosen->rows || int(cols[0]) != chosen->columns)
      throw std::runtime_error(f + ": slice size differs from the rest of the series");
    for (double v : pos)
      if (!std::isfinite(v)) throw std::runtime_error(f + ": ImagePositionPatient is not finite");
    if (orientation.empty()) {
      orientation = ori;
      pixelSpacing = ps;
    } else {
      for (size_t i = 0; i < 6; ++i)
        if (!(std::fabs(ori[i] - orientation[i]) < 1e-4))
          throw std::runtime_error(where + ": slice orientation changes within the series (" + name(f) + ")");
      if (std::fabs(ps[0] - pixelSpacing[0]) > 1e-4 || std::fabs(ps[1] - pixelSpacing[1]) > 1e-4)
        throw std::runtime_error(where + ": PixelSpacing changes within the series (" + name(f) + ")");
    }
    slices.push_back({f, glm::dvec3(pos[0], pos[1], pos[2])});
  }
  if (chosen->rows < 2 || chosen->columns < 2 || chosen->rows > 16384 || chosen->columns > 16384)
    throw std::runtime_error(where + ": slice size " + std::to_string(chosen->columns) + "x" +
                             std::to_string(chosen->rows) + " is zero or absurd");
  const glm::dvec3 rowDir(orientation[0], orientation[1], orientation[2]);  // direction of increasing column
  const glm::dvec3 colDir(orientation[3], orientation[4], orientation[5]);  // direction of increasing row
  glm::dvec3 normal = glm::cross(rowDir, colDir);
  if (!(glm::length(normal) > 0.5))
    throw std::runtime_error(where + ": ImageOrientationPatient is degenerate");
  normal = glm::normalize(normal);
  for (Slice& s : slices) s.along = glm::dot(s.position, normal);
  std::sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.along < b.along; });

  std::vector<double> gaps;
  for (size_t i = 1; i < slices.size(); ++i) gaps.push_back(slices[i].along - slices[i - 1].along);
  std::vector<double> sortedGaps = gaps;
  std::sort(sortedGaps.begin(), sortedGaps.end());
  const double spacing = sortedGaps[sortedGaps.size() / 2];
  for (size_t i = 0; i < gaps.size(); ++i)
    if (gaps[i] < 1e-3 * std::max(spacing, 1e-3))
      throw std::runtime_error(where + ": two slices at the same position (" + name(slices[i].file) + ", " +
                               name(slices[i + 1].file) + "); several acquisitions in one series are not supported");
  if (!(spacing > 1e-3)) throw std::runtime_error(where + ": slice spacing is zero");
  bool even = true;
  for (size_t i = 0; i < gaps.size(); ++i) {
    if (gaps[i] > 4.0 * spacing + 1e-3) {
      std::ostringstream why;
      why << where << ": " << gaps[i] << " mm gap between " << name(slices[i].file) << " and "
          << name(slices[i + 1].file) << " (slices are " << spacing << " mm apart); refusing to interpolate over it";
      throw std::runtime_error(why.str());
    }
    if (std::fabs(gaps[i] - spacing) > 0.01 * spacing + 1e-3) even = false;
  }

  // Decode every slice (GDCM handles the transfer syntax), rescale to HU.
  const int rows = chosen->rows, columns = chosen->columns;
  const size_t perSlice = size_t(rows) * size_t(columns);
  std::vector<float> hu;
  hu.reserve(perSlice * slices.size());
  for (size_t s = 0; s < slices.size(); ++s) {
    gdcm::ImageReader reader;
    reader.SetFileName(slices[s].file.c_str());
    if (!reader.Read()) throw std::runtime_error(slices[s].file + ": cannot read DICOM image (truncated or corrupt)");
    appendHu(slices[s].file, reader.GetImage(), rows, columns, hu);
    if (progress) progress(0.05 + 0.9 * double(s + 1) / double(slices.size()));
  }

  // Onto an even grid along the normal: a copy when the spacing is even, else linear interpolation.
  int depth = int(slices.size());
  std::vector<float> even3d;
  if (!even) {
    const double extent = slices.back().along - slices.front().along;
    depth = int(std::lround(extent / spacing)) + 1;
    even3d.resize(perSlice * size_t(depth));
    size_t below = 0;
    for (int k = 0; k < depth; ++k) {
      double at = slices.front().along + k * spacing;
      while (below + 2 < slices.size() && slices[below + 1].along <= at) ++below;
      double t = std::clamp((at - slices[below].along) / (slices[below + 1].along - slices[below].along), 0.0, 1.0);
      const float* a = hu.data() + perSlice * below;
      const float* b = a + perSlice;
      float* out = even3d.data() + perSlice * size_t(k);
      for (size_t i = 0; i < perSlice; ++i) out[i] = float(a[i] + t * (b[i] - a[i]));
    }
    if (report) {
      std::ostringstream note;
      note << "uneven slice spacing (" << sortedGaps.front() << " to " << sortedGaps.back()
           << " mm; missing slices?): resampled linearly to " << depth << " slices " << spacing << " mm apart";
      report->notes.push_back(note.str());
    }
    hu.swap(even3d);
  }
  std::vector<int16_t> samples(hu.size());
  size_t clipped = 0;
  for (size_t i = 0; i < hu.size(); ++i) {
    double v = hu[i];
    if (!std::isfinite(v)) v = -1024;
    if (v < -32768 || v > 32767) ++clipped;
    samples[i] = int16_t(std::lround(std::clamp(v, -32768.0, 32767.0)));
  }
  if (clipped && report)
    report->notes.push_back(std::to_string(clipped) + " voxels outside the int16 range clipped to -32768..32767 HU");
  glm::dmat3 axes;
  axes[0] = rowDir * pixelSpacing[1];
  axes[1] = colDir * pixelSpacing[0];
  axes[2] = normal * spacing;
  try {
    Volume vol = volumeFromGrid(std::move(samples), glm::ivec3(columns, rows, depth), axes, slices.front().position);
    if (progress) progress(1.0);
    return vol;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
}

}  // namespace corridor
