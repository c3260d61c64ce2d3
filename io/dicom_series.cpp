#include "io/dicom_series.h"

#include <gdcmDirectory.h>
#include <gdcmImage.h>
#include <gdcmImageHelper.h>
#include <gdcmImageReader.h>
#include <gdcmPixelFormat.h>
#include <gdcmScanner.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>
#include <gdcmTransferSyntax.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/axis_aligned_grid.h"
#include "io/hu_conversion.h"
#include "io/memory_budget.h"
#include "io/stderr_capture.h"
#include "io/volume_header.h"
#include "io/volume_readers.h"

namespace corridor {
namespace {

const gdcm::Tag kSeriesUid(0x0020, 0x000e), kPosition(0x0020, 0x0032), kOrientation(0x0020, 0x0037),
    kRows(0x0028, 0x0010), kColumns(0x0028, 0x0011), kPixelSpacing(0x0028, 0x0030),
    kDescription(0x0008, 0x103e), kModality(0x0008, 0x0060), kFrames(0x0028, 0x0008),
    kSamplesPerPixel(0x0028, 0x0002), kBitsAllocated(0x0028, 0x0100), kBitsStored(0x0028, 0x0101),
    kPixelRepresentation(0x0028, 0x0103), kRescaleIntercept(0x0028, 0x1052), kRescaleSlope(0x0028, 0x1053),
    kPatientPosition(0x0018, 0x5100), kStudyUid(0x0020, 0x000d), kStudyDate(0x0008, 0x0020),
    kStudyDescription(0x0008, 0x1030), kSeriesNumber(0x0020, 0x0011);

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

std::string name(const std::string& file) {
  return std::filesystem::path(file).filename().string();
}

// BitsAllocated 8 or 16, BitsStored 1..BitsAllocated, PixelRepresentation 0 or 1, RescaleSlope
// finite, non-zero and at most 1e4 in size, RescaleIntercept finite and at most 1e6: checked on the
// scanned tags of a slice before GDCM reads its pixel data (GDCM asserts on BitsAllocated 1 or 12).
template <class Value>
void checkPixelModule(const std::string& f, const Value& value) {
  auto one = [&](const gdcm::Tag& tag, const char* what, bool required) -> std::optional<double> {
    const char* text = value(tag);
    auto v = decimals(text);
    if (v.empty()) {
      if (required) throw std::runtime_error(f + ": " + what + " is missing");
      if (text && !trimmed(text).empty())
        throw std::runtime_error(f + ": " + what + " '" + trimmed(text) + "' is not a number");
      return std::nullopt;
    }
    if (!std::isfinite(v[0])) throw std::runtime_error(f + ": " + what + " is not finite");
    return v[0];
  };
  const double allocated = *one(kBitsAllocated, "BitsAllocated", true);
  if (allocated != 8 && allocated != 16)
    throw std::runtime_error(f + ": BitsAllocated " + trimmed(value(kBitsAllocated)) +
                             " is not supported (8 or 16)");
  if (auto stored = one(kBitsStored, "BitsStored", false); stored && !(*stored >= 1 && *stored <= allocated))
    throw std::runtime_error(f + ": BitsStored " + trimmed(value(kBitsStored)) +
                             " does not fit BitsAllocated " + trimmed(value(kBitsAllocated)));
  if (auto rep = one(kPixelRepresentation, "PixelRepresentation", false); rep && *rep != 0 && *rep != 1)
    throw std::runtime_error(f + ": PixelRepresentation " + trimmed(value(kPixelRepresentation)) +
                             " is not 0 (unsigned) or 1 (signed)");
  if (auto slope = one(kRescaleSlope, "RescaleSlope", false);
      slope && (*slope == 0 || std::fabs(*slope) > 1e4))
    throw std::runtime_error(
        f + ": RescaleSlope " + trimmed(value(kRescaleSlope)) +
        (*slope == 0 ? " is zero" : " is absurd (every voxel would leave the HU range; |slope| <= 1e4)"));
  if (auto intercept = one(kRescaleIntercept, "RescaleIntercept", false);
      intercept && std::fabs(*intercept) > 1e6)
    throw std::runtime_error(f + ": RescaleIntercept " + trimmed(value(kRescaleIntercept)) +
                             " is absurd (|intercept| <= 1e6)");
}

// Largest slice file read: 16384 x 16384 x 2 bytes and room for the header.
constexpr int64_t kMaxSliceFileBytes = int64_t(600) << 20;

// Where a file's top-level (7FE0,0010) pixel data element is.
struct PixelDataExtent {
  bool found = false;
  bool undefinedLength = false;  // encapsulated (compressed) pixel data
  int64_t valueStart = 0, declaredBytes = 0, fileBytes = 0;
  int64_t availableBytes() const { return std::max<int64_t>(0, fileBytes - valueStart); }
};

// Walks every data element of a DICOM file (file meta group, then the data set in its transfer
// syntax, into sequences and items) before GDCM reads it: GDCM asserts (aborts the process) on some
// malformed meta groups and on unknown transfer syntaxes, and allocates whatever length an element
// declares, before noticing that the file is far shorter. Throws naming the file and the element.
class DicomWalk {
 public:
  DicomWalk(std::string file, const std::string& bytes) : file_(std::move(file)), b_(bytes) {}

  // Returns false when the file has no "DICM" marker and does not parse as implicit VR little
  // endian either (not DICOM: the caller skips it). Throws for a "DICM" file that is malformed.
  bool run(PixelDataExtent& pixels) {
    pixels.fileBytes = int64_t(b_.size());
    const bool marked = b_.size() >= 132 && b_.compare(128, 4, "DICM") == 0;
    size_t at = 0;
    if (marked) {
      at = walkMeta();
    } else if (!guessBareEncoding()) {
      return false;
    }
    try {
      walkDataSet(at, b_.size(), false, 0, &pixels);
    } catch (const std::runtime_error&) {
      if (marked) throw;
      return false;
    }
    return true;
  }

 private:
  [[noreturn]] void bad(const std::string& why) const {
    throw std::runtime_error(file_ + ": malformed DICOM file (" + why + ")");
  }
  unsigned u16(size_t at) const {
    const unsigned lo = static_cast<unsigned char>(b_[at]), hi = static_cast<unsigned char>(b_[at + 1]);
    return bigEndian_ ? (lo << 8 | hi) : (hi << 8 | lo);
  }
  uint32_t u32(size_t at) const {
    const uint32_t a = u16(at), c = u16(at + 2);
    return bigEndian_ ? (a << 16 | c) : (c << 16 | a);
  }
  static std::string tagName(unsigned group, unsigned element) {
    char text[16];
    std::snprintf(text, sizeof text, "(%04X,%04X)", group, element);
    return text;
  }
  // The value representations of PS3.5; GDCM falls back to implicit VR on any other pair of
  // capitals in an explicit-VR stream and then asserts (a fuzz finding: "UA" in the meta group).
  static bool knownVr(const std::string& vr) {
    static const std::set<std::string> kKnown = {
        "AE", "AS", "AT", "CS", "DA", "DS", "DT", "FD", "FL", "IS", "LO", "LT", "OB", "OD", "OF", "OL", "OV",
        "OW", "PN", "SH", "SL", "SQ", "SS", "ST", "SV", "TM", "UC", "UI", "UL", "UN", "UR", "US", "UT", "UV"};
    return kKnown.count(vr) != 0;
  }
  static bool longVr(const std::string& vr) {
    static const std::set<std::string> kLong = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ",
                                                "SV", "UC", "UN", "UR", "UT", "UV"};
    return kLong.count(vr) != 0;
  }

  // A bare data set (no preamble, no "DICM"): the encoding GDCM's FileMetaInformation::ReadCompat
  // guesses from the first element, explicit VR little endian when its bytes 4-5 spell a VR and
  // implicit otherwise. False for the first elements GDCM reads with asserts instead of checks (a
  // fuzz finding: a bare group 0002 that ends with the file) or as big endian, which is not supported.
  bool guessBareEncoding() {
    if (b_.size() < 8) return false;  // not even one element header
    const unsigned group = u16(0), element = u16(2);
    if (group == 0x0002) return false;                       // file meta information without its preamble
    if (group == 0x0800) return false;                       // big-endian ACR-NEMA
    if (group == 0x0000 && element == 0x0000) return false;  // a command group length first
    explicit_ = knownVr(b_.substr(4, 2));
    const bool guessedBigEndian = group != 0x0008 && element != 0x0010 && (group > 0xFF || element > 0xFF);
    return !(explicit_ && guessedBigEndian);
  }

  // Group 0002, explicit VR little endian; sets the data set's encoding from its transfer syntax.
  size_t walkMeta() {
    size_t at = 132;
    std::string uid;
    bool sawUid = false;
    while (at + 8 <= b_.size() && u16(at) == 0x0002) {
      const unsigned element = u16(at + 2);
      const std::string vr = b_.substr(at + 4, 2);
      if (!knownVr(vr)) bad("meta element " + tagName(2, element) + " has no valid explicit VR");
      if (vr == "SQ") bad("a sequence in the file meta group");
      size_t length = 0, value = 0;
      if (longVr(vr)) {
        if (at + 12 > b_.size()) bad("the file ends in its file meta information");
        length = u32(at + 8);
        value = at + 12;
      } else {
        length = u16(at + 6);
        value = at + 8;
      }
      if (value + length > b_.size())
        bad("meta element " + tagName(2, element) + " runs past the end of the file");
      if (element == 0x0010) {
        uid = b_.substr(value, length);
        while (!uid.empty() && (uid.back() == '\0' || uid.back() == ' ')) uid.pop_back();
        sawUid = true;
      }
      at = value + length;
    }
    // GDCM asserts when the file ends inside (or right after) the group instead of failing.
    if (at + 8 > b_.size()) bad("the file ends in its file meta information");
    if (!sawUid) bad("no TransferSyntaxUID");
    const gdcm::TransferSyntax::TSType ts = gdcm::TransferSyntax::GetTSType(uid.c_str());
    if (ts == gdcm::TransferSyntax::TS_END)
      throw std::runtime_error(file_ + ": unknown DICOM transfer syntax '" + uid.substr(0, 64) + "'");
    const gdcm::TransferSyntax syntax(ts);
    explicit_ = syntax.IsExplicit();
    bigEndian_ = syntax.GetSwapCode() == gdcm::SwapCode::BigEndian;
    deflated_ = ts == gdcm::TransferSyntax::DeflatedExplicitVRLittleEndian;
    return at;
  }

  // Elements from `at` to `end`; in an item of undefined length, up to its delimiter.
  size_t walkDataSet(size_t at, size_t end, bool inItem, int depth, PixelDataExtent* pixels) {
    if (deflated_) return end;  // the data set is deflated: GDCM inflates it, nothing to walk here
    if (depth > 16) bad("sequences nested more than 16 deep");
    while (at + 8 <= end) {
      const unsigned group = u16(at), element = u16(at + 2);
      if (group == 0xFFFE) {
        if (inItem && element == 0xE00D) return at + 8;
        bad("unexpected item tag " + tagName(group, element));
      }
      size_t length = 0, value = 0;
      bool sequence = false;
      if (explicit_) {
        const std::string vr = b_.substr(at + 4, 2);
        if (!knownVr(vr)) bad("element " + tagName(group, element) + " has no valid VR");
        sequence = vr == "SQ" || vr == "UN";
        if (longVr(vr)) {
          if (at + 12 > end) bad("element " + tagName(group, element) + " is cut off");
          length = u32(at + 8);
          value = at + 12;
        } else {
          length = u16(at + 6);
          value = at + 8;
        }
      } else {
        length = u32(at + 4);
        value = at + 8;
        sequence = true;  // an undefined length in implicit VR is a sequence
      }
      const bool undefined = length == 0xFFFFFFFFu;
      // The Modality LUT's values must be decimal strings: GDCM's scanner reports one that is not as
      // absent, and its image reader then takes some other number for it (a fuzz finding).
      if (pixels && depth == 0 && group == 0x0028 && (element == 0x1052 || element == 0x1053) && !undefined &&
          value + length <= end) {
        for (size_t i = value; i < value + length; ++i) {
          const char ch = b_[i];
          const bool padding = ch == '\0' && i + 1 == value + length;
          if (!padding && (ch == '\0' || !std::strchr("0123456789+-.eE \\", ch)))
            bad((element == 0x1052 ? "RescaleIntercept" : "RescaleSlope") +
                std::string(" is not a decimal string"));
        }
      }
      if (pixels && depth == 0 && group == 0x7FE0 && element == 0x0010) {
        pixels->found = true;
        pixels->undefinedLength = undefined;
        pixels->valueStart = int64_t(value);
        pixels->declaredBytes = undefined ? 0 : int64_t(length);
      }
      if (undefined) {
        if (!sequence && !(group == 0x7FE0 && element == 0x0010))
          bad("element " + tagName(group, element) + " has an undefined length");
        at = walkItems(value, end, depth);
        continue;
      }
      if (value + length > end)
        bad((group == 0x7FE0 && element == 0x0010 ? "pixel data " : "element ") + tagName(group, element) +
            " length " + std::to_string(length) + " runs past the end of the file (" +
            std::to_string(end - value) + " bytes left)");
      at = value + length;
    }
    if (inItem) bad("an item has no delimiter");
    // Fewer than 8 bytes left: an element header cut off (GDCM asserts on it; a fuzz finding).
    if (at != end) bad("the file ends inside an element header (" + std::to_string(end - at) + " bytes)");
    return end;
  }

  // Items of a sequence (or fragments of encapsulated pixel data) up to the sequence delimiter.
  size_t walkItems(size_t at, size_t end, int depth) {
    while (at + 8 <= end) {
      const unsigned group = u16(at), element = u16(at + 2);
      const uint32_t length = u32(at + 4);
      if (group != 0xFFFE) bad("a sequence holds " + tagName(group, element) + " instead of an item");
      if (element == 0xE0DD) return at + 8;
      if (element != 0xE000) bad("unexpected item tag " + tagName(group, element));
      if (length == 0xFFFFFFFFu) {
        at = walkDataSet(at + 8, end, true, depth + 1, nullptr);
      } else {
        if (at + 8 + length > end)
          bad("an item of " + std::to_string(length) + " bytes runs past the end of the file");
        at += 8 + length;
      }
    }
    bad("a sequence has no delimiter");
  }

  std::string file_;
  const std::string& b_;
  bool explicit_ = true, bigEndian_ = false, deflated_ = false;
};

// Reads and walks one file of a series directory; false when it is not DICOM.
bool walkDicomFile(const std::string& file, PixelDataExtent& pixels) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw std::runtime_error(file + ": cannot read file size");
  std::ifstream in(file, std::ios::binary);
  if (int64_t(size) > kMaxSliceFileBytes) {
    char marker[4] = {0, 0, 0, 0};
    in.seekg(128);
    in.read(marker, 4);
    if (std::string(marker, 4) != "DICM") return false;  // a large file that is not DICOM: skipped
    throw std::runtime_error(file + ": " + std::to_string(size >> 20) + " MiB is too large for one slice");
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return DicomWalk(file, bytes).run(pixels);
}

struct Scan {
  gdcm::Scanner scanner;
  std::vector<DicomSeriesInfo> series;
  std::map<std::string, PixelDataExtent> pixels;  // per file, from its walk
};

// GDCM's process-wide settings, made once, before the first GDCM call of each public entry below.
void configureGdcm() {
  static std::once_flag configured;
  std::call_once(configured, [] {
    // Problems are reported as exceptions naming the file; GDCM's own stderr chatter would only
    // repeat them in a longer form.
    gdcm::Trace::WarningOff();
    gdcm::Trace::ErrorOff();
    gdcm::Trace::DebugOff();
    // GDCM reads the Modality LUT (RescaleIntercept, RescaleSlope) by the SOP class: for MR Image
    // Storage it asserts (aborts) when a slice has an intercept but no slope (a fuzz finding). Forced,
    // it reads both from the data set for every class, a missing slope staying 1.
    gdcm::ImageHelper::SetForceRescaleInterceptSlope(true);
  });
}

void scanDirectory(const std::string& directory, Scan& scan) {
  std::error_code ec;
  if (!std::filesystem::is_directory(directory, ec))
    throw std::runtime_error(directory + ": not a directory");
  std::vector<std::string> files;
  for (auto it = std::filesystem::directory_iterator(directory, ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec)) files.push_back(it->path().string());
  if (ec) throw std::runtime_error(directory + ": cannot read directory (" + ec.message() + ")");
  if (files.empty()) throw std::runtime_error(directory + ": empty directory (no DICOM files)");
  // Only files that walk as DICOM reach GDCM (its scanner would abort or allocate on the others).
  std::vector<std::string> walked;
  for (const std::string& f : files) {
    PixelDataExtent pixels;
    if (walkDicomFile(f, pixels)) {
      walked.push_back(f);
      scan.pixels[f] = pixels;
    }
  }
  if (walked.empty())
    throw std::runtime_error(directory + ": no DICOM image files among " + std::to_string(files.size()) +
                             " files");
  files.swap(walked);
  std::sort(files.begin(), files.end());
  for (const gdcm::Tag& t : {kSeriesUid,
                             kPosition,
                             kOrientation,
                             kRows,
                             kColumns,
                             kPixelSpacing,
                             kDescription,
                             kModality,
                             kFrames,
                             kSamplesPerPixel,
                             kBitsAllocated,
                             kBitsStored,
                             kPixelRepresentation,
                             kRescaleIntercept,
                             kRescaleSlope,
                             kPatientPosition,
                             kStudyUid,
                             kStudyDate,
                             kStudyDescription,
                             kSeriesNumber})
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
      info.patientPosition = trimmed(scan.scanner.GetValue(f.c_str(), kPatientPosition));
      info.studyUid = trimmed(scan.scanner.GetValue(f.c_str(), kStudyUid));
      info.studyDate = trimmed(scan.scanner.GetValue(f.c_str(), kStudyDate));
      info.studyDescription = trimmed(scan.scanner.GetValue(f.c_str(), kStudyDescription));
      info.seriesNumber = trimmed(scan.scanner.GetValue(f.c_str(), kSeriesNumber));
      auto r = decimals(rows), c = decimals(scan.scanner.GetValue(f.c_str(), kColumns));
      info.rows = r.empty() ? 0 : int(r[0]);
      info.columns = c.empty() ? 0 : int(c[0]);
      scan.series.push_back(info);
    }
    scan.series[it->second].files.push_back(f);
  }
  if (scan.series.empty())
    throw std::runtime_error(directory + ": no DICOM image files among " + std::to_string(files.size()) +
                             " files");
  std::stable_sort(
      scan.series.begin(), scan.series.end(),
      [](const DicomSeriesInfo& a, const DicomSeriesInfo& b) { return a.files.size() > b.files.size(); });
}

// The pixel data a slice must hold, checked on the file before GDCM reads it: GDCM allocates a
// declared length that runs past the end of the file, and zero-fills a short one.
void checkPixelDataLength(const std::string& file, const PixelDataExtent& e, int64_t needBytes) {
  if (!e.found || e.undefinedLength) return;  // no pixel data element found / compressed: GDCM decodes
  if (e.declaredBytes > e.availableBytes())
    throw std::runtime_error(file + ": pixel data length " + std::to_string(e.declaredBytes) +
                             " runs past the end of the file (" + std::to_string(e.availableBytes()) +
                             " bytes follow the element header)");
  if (std::min(e.declaredBytes, e.availableBytes()) < needBytes)
    throw std::runtime_error(file + ": truncated pixel data (" +
                             std::to_string(std::min(e.declaredBytes, e.availableBytes())) + " of " +
                             std::to_string(needBytes) + " bytes)");
}

// One decoded slice: its stored samples (rows*columns of `type`, host order) and its rescale.
struct DecodedSlice {
  std::vector<char> buffer;
  SampleType type = SampleType::Int16;
  double slope = 1.0, intercept = 0.0;
};

SampleType sampleTypeOf(const std::string& file, const gdcm::PixelFormat& pf) {
  switch (pf.GetScalarType()) {
    case gdcm::PixelFormat::UINT8:
      return SampleType::UInt8;
    case gdcm::PixelFormat::INT8:
      return SampleType::Int8;
    case gdcm::PixelFormat::UINT12:
    case gdcm::PixelFormat::UINT16:
      return SampleType::UInt16;
    case gdcm::PixelFormat::INT12:
    case gdcm::PixelFormat::INT16:
      return SampleType::Int16;
    case gdcm::PixelFormat::UINT32:
      return SampleType::UInt32;
    case gdcm::PixelFormat::INT32:
      return SampleType::Int32;
    case gdcm::PixelFormat::FLOAT32:
      return SampleType::Float32;
    case gdcm::PixelFormat::FLOAT64:
      return SampleType::Float64;
    default:
      throw std::runtime_error(file + ": unsupported pixel type (" + std::string(pf.GetScalarTypeAsString()) +
                               ")");
  }
}

// Decodes one slice into `slice` (its buffer reused from slice to slice).
void decodeSlice(const std::string& file, const gdcm::Image& image, int rows, int columns,
                 DecodedSlice& slice) {
  const gdcm::PixelFormat& pf = image.GetPixelFormat();
  if (pf.GetSamplesPerPixel() != 1)
    throw std::runtime_error(file + ": unsupported pixel type (" + std::to_string(pf.GetSamplesPerPixel()) +
                             " samples per pixel, e.g. RGB; a greyscale CT is needed)");
  if (image.GetNumberOfDimensions() == 3 && image.GetDimension(2) > 1)
    throw std::runtime_error(file + ": multi-frame DICOM files are not supported (one slice per file)");
  if (int(image.GetDimension(0)) != columns || int(image.GetDimension(1)) != rows)
    throw std::runtime_error(file + ": slice size differs from the rest of the series");
  const size_t n = size_t(rows) * size_t(columns);
  if (image.GetBufferLength() > n * 8)
    throw std::runtime_error(file + ": pixel data is larger than the slice size");
  slice.buffer.resize(image.GetBufferLength());
  bool decoded = false;
  std::string decoderSaid;
  {
    StderrCapture capture;  // OpenJPEG and GDCM's codecs print to stderr
    decoded = image.GetBuffer(slice.buffer.data());
    decoderSaid = capture.lastLine();
  }
  if (!decoded)
    throw std::runtime_error(file + ": cannot decode pixel data" +
                             (decoderSaid.empty() ? "" : " (" + decoderSaid + ")"));
  slice.type = sampleTypeOf(file, pf);
  if (slice.buffer.size() < n * bytesPerSample(slice.type))
    throw std::runtime_error(file + ": pixel data is shorter than the slice size");
  slice.slope = image.GetSlope() != 0 ? image.GetSlope() : 1.0;
  slice.intercept = image.GetIntercept();
}

// A decoded slice's HU as float, for resampling between slices (uneven spacing).
void appendFloatHu(const DecodedSlice& slice, size_t n, std::vector<float>& out) {
  const size_t start = out.size();
  out.resize(start + n);
  auto convert = [&](auto sample) {
    using T = decltype(sample);
    for (size_t i = 0; i < n; ++i) {
      T v;
      std::memcpy(&v, slice.buffer.data() + i * sizeof(T), sizeof(T));
      out[start + i] = float(double(v) * slice.slope + slice.intercept);
    }
  };
  switch (slice.type) {
    case SampleType::UInt8:
      return convert(uint8_t{});
    case SampleType::Int8:
      return convert(int8_t{});
    case SampleType::UInt16:
      return convert(uint16_t{});
    case SampleType::Int16:
      return convert(int16_t{});
    case SampleType::UInt32:
      return convert(uint32_t{});
    case SampleType::Int32:
      return convert(int32_t{});
    case SampleType::Float32:
      return convert(float{});
    case SampleType::Float64:
      return convert(double{});
    case SampleType::Int64:
    case SampleType::UInt64:
      break;
  }
  throw std::logic_error("appendFloatHu: a type sampleTypeOf does not give");
}

// loadDicomSeries's steps, in the order it runs them: choose the series, read every slice's header,
// sort the slices and check the geometry, check the sizes, read the pixels, convert onto an even grid.

// The series `seriesUid` names, or the largest when it is empty.
const DicomSeriesInfo& chooseSeries(const Scan& scan, const std::string& directory,
                                    const std::string& seriesUid) {
  if (seriesUid.empty()) return scan.series.front();
  auto it = std::find_if(scan.series.begin(), scan.series.end(),
                         [&](const DicomSeriesInfo& s) { return s.uid == seriesUid; });
  if (it == scan.series.end())
    throw std::runtime_error(directory + ": no series " + seriesUid + " (" +
                             std::to_string(scan.series.size()) +
                             " series present; list them with --list-series)");
  return *it;
}

// What the load report says of the series, its patient frame and the other series beside it.
void describeSeries(LoadReport& report, const Scan& scan, const DicomSeriesInfo& chosen, bool chosenByUid) {
  report.format = "DICOM series";
  report.seriesUid = chosen.uid;
  report.seriesInDirectory = int(scan.series.size());
  report.patientFrame = PatientFrame::LPS;  // DICOM patient coordinates
  report.frameAssumed = false;
  report.frameSource = "DICOM patient coordinates (LPS)";
  report.patientPosition = chosen.patientPosition.empty() ? "unknown" : chosen.patientPosition;
  report.modality = chosen.modality;
  report.studyUid = chosen.studyUid;
  report.studyDate = chosen.studyDate;
  report.studyDescription = chosen.studyDescription;
  report.seriesNumber = chosen.seriesNumber;
  report.seriesDescription = chosen.description;
  if (scan.series.size() > 1 && !chosenByUid)
    report.notes.push_back(
        std::to_string(scan.series.size()) + " series in the directory; loaded the largest, " + chosen.uid +
        " (" + std::to_string(chosen.files.size()) + " slices); choose another with --series UID");
}

// One slice file and where it lies.
struct Slice {
  std::string file;
  glm::dvec3 position;
  double along = 0;  // position projected on the slice normal, mm
};

// Every slice's geometry from its own header, in the series' file order, with the orientation and
// pixel spacing they all share.
struct SliceHeaders {
  std::vector<Slice> slices;
  std::vector<double> orientation;   // ImageOrientationPatient: row direction, then column direction
  std::vector<double> pixelSpacing;  // PixelSpacing: between rows, then between columns (mm)
};

SliceHeaders readSliceHeaders(const Scan& scan, const DicomSeriesInfo& chosen, const std::string& where) {
  SliceHeaders headers;
  for (const std::string& f : chosen.files) {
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
    auto pos = decimals(value(kPosition)), ori = decimals(value(kOrientation)),
         ps = decimals(value(kPixelSpacing));
    auto rows = decimals(value(kRows)), cols = decimals(value(kColumns));
    if (pos.size() != 3)
      throw std::runtime_error(f + ": no valid ImagePositionPatient (slice positions are needed)");
    if (ori.size() != 6) throw std::runtime_error(f + ": no valid ImageOrientationPatient");
    if (ps.size() != 2 || !(ps[0] > 0 && ps[1] > 0) || !std::isfinite(ps[0]) || !std::isfinite(ps[1]))
      throw std::runtime_error(f + ": PixelSpacing is missing, zero or not finite");
    if (rows.empty() || cols.empty() || int(rows[0]) != chosen.rows || int(cols[0]) != chosen.columns)
      throw std::runtime_error(f + ": slice size differs from the rest of the series");
    for (double v : pos)
      if (!std::isfinite(v) || std::fabs(v) > kMaxOriginMm)
        throw std::runtime_error(f + ": ImagePositionPatient is not finite or absurd");
    for (double v : ori)
      if (!std::isfinite(v)) throw std::runtime_error(f + ": ImageOrientationPatient is not finite");
    if (ps[0] < kMinSpacingMm || ps[0] > kMaxSpacingMm || ps[1] < kMinSpacingMm || ps[1] > kMaxSpacingMm) {
      std::ostringstream why;
      why << f << ": PixelSpacing " << ps[0] << "\\" << ps[1] << " mm is absurd (" << kMinSpacingMm << " to "
          << kMaxSpacingMm << " mm is accepted)";
      throw std::runtime_error(why.str());
    }
    checkPixelModule(f, value);
    if (headers.orientation.empty()) {
      headers.orientation = ori;
      headers.pixelSpacing = ps;
    } else {
      for (size_t i = 0; i < 6; ++i)
        if (!(std::fabs(ori[i] - headers.orientation[i]) < 1e-4))
          throw std::runtime_error(where + ": slice orientation changes within the series (" + name(f) + ")");
      if (std::fabs(ps[0] - headers.pixelSpacing[0]) > 1e-4 ||
          std::fabs(ps[1] - headers.pixelSpacing[1]) > 1e-4)
        throw std::runtime_error(where + ": PixelSpacing changes within the series (" + name(f) + ")");
    }
    headers.slices.push_back({f, glm::dvec3(pos[0], pos[1], pos[2])});
  }
  return headers;
}

// The series' grid: slices sorted along the normal, the voxel axes and the slice spacing.
struct SeriesGeometry {
  std::vector<Slice> slices;  // sorted by `along`
  int rows = 0, columns = 0;
  glm::dvec3 rowDir{}, colDir{}, normal{};  // unit: increasing column, increasing row, slice normal
  std::vector<double> pixelSpacing;         // between rows, then between columns (mm)
  double spacing = 0;                       // median gap between slices (mm)
  double smallestGap = 0, largestGap = 0;   // mm
  bool even = true;                         // every gap within 1 % (+ 1 um) of the median
  size_t perSlice() const { return size_t(rows) * size_t(columns); }
};

// Checks the slice size and the orientation, sorts the slices along the normal and checks their
// gaps: duplicates and gaps over 4x the median spacing are refused.
SeriesGeometry sortAndCheckGeometry(SliceHeaders headers, const DicomSeriesInfo& chosen,
                                    const std::string& where) {
  SeriesGeometry g;
  g.rows = chosen.rows;
  g.columns = chosen.columns;
  if (g.rows < 2 || g.columns < 2 || g.rows > 16384 || g.columns > 16384)
    throw std::runtime_error(where + ": slice size " + std::to_string(g.columns) + "x" +
                             std::to_string(g.rows) + " is zero or absurd");
  const std::vector<double>& orientation = headers.orientation;
  g.rowDir = glm::dvec3(orientation[0], orientation[1], orientation[2]);
  g.colDir = glm::dvec3(orientation[3], orientation[4], orientation[5]);
  // Direction cosines are unit vectors (rounding within the tolerance is normalised away); longer
  // ones are refused rather than allowed to scale the voxel size, as are non-orthogonal ones.
  for (glm::dvec3* dir : {&g.rowDir, &g.colDir}) {
    const double len = glm::length(*dir);
    if (!(std::fabs(len - 1.0) <= kDirectionTolerance)) {
      std::ostringstream why;
      why << where << ": ImageOrientationPatient vector of length " << len
          << " (direction cosines must be unit vectors; the size goes in PixelSpacing)";
      throw std::runtime_error(why.str());
    }
    *dir /= len;
  }
  if (!(std::fabs(glm::dot(g.rowDir, g.colDir)) <= kDirectionTolerance))
    throw std::runtime_error(where +
                             ": ImageOrientationPatient row and column directions are not orthogonal");
  g.normal = glm::cross(g.rowDir, g.colDir);
  if (!(glm::length(g.normal) > 0.5))
    throw std::runtime_error(where + ": ImageOrientationPatient is degenerate");
  g.normal = glm::normalize(g.normal);
  g.pixelSpacing = std::move(headers.pixelSpacing);
  // gdcm::IPPSorter sorts the same way (position along the row x column normal) but is not used: it
  // re-reads every file through its own scanner, fails without naming the file on duplicates or a
  // changing orientation (with no tolerance by default), and reports no spacing (0) for an uneven
  // series, which is resampled here at the median spacing; only this one sort would be left to it.
  g.slices = std::move(headers.slices);
  std::vector<Slice>& slices = g.slices;
  for (Slice& s : slices) s.along = glm::dot(s.position, g.normal);
  std::sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.along < b.along; });

  std::vector<double> gaps;
  for (size_t i = 1; i < slices.size(); ++i) gaps.push_back(slices[i].along - slices[i - 1].along);
  std::vector<double> sortedGaps = gaps;
  std::sort(sortedGaps.begin(), sortedGaps.end());
  const double spacing = sortedGaps[sortedGaps.size() / 2];
  for (size_t i = 0; i < gaps.size(); ++i)
    if (gaps[i] < 1e-3 * std::max(spacing, 1e-3))
      throw std::runtime_error(where + ": two slices at the same position (" + name(slices[i].file) + ", " +
                               name(slices[i + 1].file) +
                               "); several acquisitions in one series are not supported");
  if (!(spacing > 1e-3)) throw std::runtime_error(where + ": slice spacing is zero");
  for (size_t i = 0; i < gaps.size(); ++i) {
    if (gaps[i] > 4.0 * spacing + 1e-3) {
      std::ostringstream why;
      why << where << ": " << gaps[i] << " mm gap between " << name(slices[i].file) << " and "
          << name(slices[i + 1].file) << " (slices are " << spacing
          << " mm apart); refusing to interpolate over it";
      throw std::runtime_error(why.str());
    }
    if (std::fabs(gaps[i] - spacing) > 0.01 * spacing + 1e-3) g.even = false;
  }
  g.spacing = spacing;
  g.smallestGap = sortedGaps.front();
  g.largestGap = sortedGaps.back();
  return g;
}

// Sizes before anything is reserved: the grid (resampling adds at most 4 slices per gap), the memory
// it takes (float HU, float resampled, int16 volume), and each slice file's pixel data.
void checkSeriesSize(const Scan& scan, const SeriesGeometry& g, const std::string& where) {
  const std::vector<Slice>& slices = g.slices;
  const double extentSlices = (slices.back().along - slices.front().along) / g.spacing + 1.0;
  const double voxels = double(g.perSlice()) * std::max(double(slices.size()), extentSlices);
  if (voxels > double(kMaxVoxels))
    throw std::runtime_error(where + ": " + std::to_string(int64_t(voxels)) +
                             " voxels exceed the limit of 2^30");
  checkVolumeGeometry(glm::ivec3(g.columns, g.rows, int(std::max(double(slices.size()), extentSlices))),
                      glm::dvec3(g.pixelSpacing[1], g.pixelSpacing[0], g.spacing), slices.front().position);
  checkMemoryBudget(where, int64_t(voxels) * (g.even ? 6 : 10));
  for (const Slice& slice : slices) {
    const double bitsAllocated = decimals(scan.scanner.GetValue(slice.file.c_str(), kBitsAllocated))[0];
    const auto extent = scan.pixels.find(slice.file);  // every series file was walked
    checkPixelDataLength(slice.file, extent == scan.pixels.end() ? PixelDataExtent{} : extent->second,
                         int64_t(g.perSlice()) * int64_t(bitsAllocated / 8));
  }
}

// The series' voxels in slice order: int16 HU when the spacing is even (the one HU conversion of
// io/hu_conversion.h, straight into the volume), float HU otherwise, to be resampled between slices.
struct SeriesPixels {
  std::vector<int16_t> samples;  // even spacing
  std::vector<float> hu;         // uneven spacing
  HuConversionCounts counts;     // of the int16 conversion
};

// Decodes every slice (GDCM handles the transfer syntax) and rescales it to HU; progress runs from
// 0.05 to 0.95.
SeriesPixels readSlicePixels(const SeriesGeometry& g, const LoadProgress& progress) {
  const size_t perSlice = g.perSlice();
  const std::vector<Slice>& slices = g.slices;
  SeriesPixels pixels;
  if (g.even)
    pixels.samples.resize(perSlice * slices.size());
  else
    pixels.hu.reserve(perSlice * slices.size());
  DecodedSlice decoded;
  for (size_t s = 0; s < slices.size(); ++s) {
    gdcm::ImageReader reader;
    reader.SetFileName(slices[s].file.c_str());
    bool read = false;
    std::string readerSaid;
    {
      StderrCapture capture;
      read = reader.Read();
      readerSaid = capture.lastLine();
    }
    if (!read)
      throw std::runtime_error(slices[s].file + ": cannot read DICOM image (truncated or corrupt)" +
                               (readerSaid.empty() ? "" : " (" + readerSaid + ")"));
    decodeSlice(slices[s].file, reader.GetImage(), g.rows, g.columns, decoded);
    if (g.even) {
      const HuConversionCounts c = convertToHu(decoded.buffer.data(), decoded.type, perSlice, decoded.slope,
                                               decoded.intercept, pixels.samples.data() + perSlice * s);
      pixels.counts.clippedLow += c.clippedLow;
      pixels.counts.clippedHigh += c.clippedHigh;
      pixels.counts.nonFinite += c.nonFinite;
    } else {
      appendFloatHu(decoded, perSlice, pixels.hu);
    }
    if (progress) progress(0.05 + 0.9 * double(s + 1) / double(slices.size()));
  }
  return pixels;
}

// Onto an even grid along the normal: the int16 samples as read when the spacing is even, else the
// float HU interpolated linearly at the median spacing (with a note) and converted. Returns the
// number of slices of the grid.
int convertToEvenGrid(const SeriesGeometry& g, SeriesPixels& pixels, LoadReport* report) {
  const std::vector<Slice>& slices = g.slices;
  if (g.even) return int(slices.size());
  const size_t perSlice = g.perSlice();
  const double extent = slices.back().along - slices.front().along;
  const int depth = int(std::lround(extent / g.spacing)) + 1;
  std::vector<float> even3d(perSlice * size_t(depth));
  size_t below = 0;
  for (int k = 0; k < depth; ++k) {
    double at = slices.front().along + k * g.spacing;
    while (below + 2 < slices.size() && slices[below + 1].along <= at) ++below;
    double t =
        std::clamp((at - slices[below].along) / (slices[below + 1].along - slices[below].along), 0.0, 1.0);
    const float* a = pixels.hu.data() + perSlice * below;
    const float* b = a + perSlice;
    float* out = even3d.data() + perSlice * size_t(k);
    for (size_t i = 0; i < perSlice; ++i) out[i] = float(a[i] + t * (b[i] - a[i]));
  }
  if (report) {
    std::ostringstream note;
    note << "uneven slice spacing (" << g.smallestGap << " to " << g.largestGap
         << " mm; missing slices?): resampled linearly to " << depth << " slices " << g.spacing
         << " mm apart";
    report->notes.push_back(note.str());
  }
  pixels.hu.swap(even3d);
  pixels.samples.resize(pixels.hu.size());
  pixels.counts =
      convertToHu(pixels.hu.data(), SampleType::Float32, pixels.hu.size(), 1.0, 0.0, pixels.samples.data());
  return depth;
}

}  // namespace

std::vector<DicomSeriesInfo> listDicomSeries(const std::string& directory) {
  configureGdcm();
  Scan scan;
  scanDirectory(directory, scan);
  return scan.series;
}

Volume loadDicomSeries(const std::string& directory, const std::string& seriesUid, LoadReport* report,
                       const LoadProgress& progress) {
  configureGdcm();
  Scan scan;
  scanDirectory(directory, scan);
  if (progress) progress(0.05);
  const DicomSeriesInfo& chosen = chooseSeries(scan, directory, seriesUid);
  if (report) describeSeries(*report, scan, chosen, !seriesUid.empty());
  const std::string where = directory + ": series " + chosen.uid;
  if (chosen.files.size() < 2)
    throw std::runtime_error(where + ": 2-D image (one slice; a 3-D CT volume is needed)");
  const SeriesGeometry g = sortAndCheckGeometry(readSliceHeaders(scan, chosen, where), chosen, where);
  checkSeriesSize(scan, g, where);
  SeriesPixels pixels = readSlicePixels(g, progress);
  const int depth = convertToEvenGrid(g, pixels, report);
  addHuConversionNotes(report, pixels.counts);
  glm::dmat3 axes;
  axes[0] = g.rowDir * g.pixelSpacing[1];
  axes[1] = g.colDir * g.pixelSpacing[0];
  axes[2] = g.normal * g.spacing;
  if (report)
    for (int a = 0; a < 3; ++a) report->storedAxes[size_t(a)] = patientDirection(PatientFrame::LPS, axes[a]);
  try {
    Volume vol = volumeFromGrid(std::move(pixels.samples), glm::ivec3(g.columns, g.rows, depth), axes,
                                g.slices.front().position);
    if (progress) progress(1.0);
    return vol;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
}

bool looksLikeDicomFile(const std::string& head) {
  return head.size() >= 132 && head.compare(128, 4, "DICM") == 0;
}

Volume readDicomFileSeries(const std::string& path, ReaderContext& context) {
  namespace fs = std::filesystem;
  const std::string dir = fs::path(path).parent_path().empty() ? "." : fs::path(path).parent_path().string();
  std::string uid = context.options.seriesUid;
  if (uid.empty()) {
    std::error_code ec;
    for (const DicomSeriesInfo& s : listDicomSeries(dir))
      for (const std::string& f : s.files)
        if (fs::equivalent(f, path, ec)) uid = s.uid;
    if (uid.empty()) throw std::runtime_error(path + ": not a DICOM image file");
  }
  return loadDicomSeries(dir, uid, &context.report, context.options.progress);
}

}  // namespace corridor
