// Bad input: one clear error naming the file and the problem, before anything large is allocated.
#include <gdcmAttribute.h>
#include <gdcmReader.h>
#include <gdcmWriter.h>
#include <grp.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>

#include "io/path_file.h"
#include "io/stderr_capture.h"
#include "io/transfer_function_file.h"
#include "io/volume_io.h"
#include "renderer/renderer.h"
#include "renderer/transfer_function.h"
#include "tests/io/io_test_support.h"
#include "tests/io/nifti_fixture.h"

namespace corridor {
namespace {

using testing::expectRefused;
using testing::TempDir;

std::string mha(const std::string& dims, const std::string& type = "MET_SHORT",
                const std::string& extra = "") {
  return "ObjectType = Image\nNDims = 3\nDimSize = " + dims + "\nElementType = " + type + "\n" + extra +
         "ElementDataFile = LOCAL\n";
}

TEST(BadInput, MissingEmptyAndUnsupported) {
  TempDir dir;
  expectRefused(dir.file("nothing.mha"), "no such file");
  testing::writeBytes(dir.file("empty.mha"), "");
  expectRefused(dir.file("empty.mha"), "empty file");
  testing::writeBytes(dir.file("x.png"), "PNG?");
  expectRefused(dir.file("x.png"), "unsupported volume format");
}

// A file the loader may not open. Root reads any file whatever its mode, so the load runs in a
// child process that first gives up root (to nobody); as another user it needs no such step. The
// child prints the loader's message and exits 2, like the command line.
TEST(BadInput, UnreadableFile) {
  TempDir dir;
  std::filesystem::permissions(dir.path(), std::filesystem::perms::owner_all |
                                               std::filesystem::perms::group_exec |
                                               std::filesystem::perms::others_exec);
  testing::writeBytes(dir.file("locked.mha"), mha("4 3 2") + std::string(48, '\0'));
  std::filesystem::permissions(dir.file("locked.mha"), std::filesystem::perms::none);
  GTEST_FLAG_SET(death_test_style, "fast");  // fork only: the child must not re-run the test binary as nobody
  EXPECT_EXIT(
      {
        if (::geteuid() == 0 &&
            (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0)) {
          std::fprintf(stderr, "could not give up root\n");
          std::_Exit(3);
        }
        try {
          loadVolume(dir.file("locked.mha"));
          std::fprintf(stderr, "loaded\n");
          std::_Exit(0);
        } catch (const std::runtime_error& e) {
          std::fprintf(stderr, "%s\n", e.what());
          std::_Exit(2);
        }
      },
      ::testing::ExitedWithCode(2), "locked\\.mha: cannot open \\(Permission denied\\)");
}

// Unreadable in ways that do not depend on permissions (so they hold as root too): a FIFO, which
// would block a reader for ever, a directory and a FIFO where the detached data file should be, a
// path through a file, and a data file whose read returns fewer bytes than stat() promised (sysfs).
TEST(BadInput, UnreadableWithoutPermissions) {
  TempDir dir;
  ASSERT_EQ(::mkfifo(dir.file("fifo.mha").c_str(), 0600), 0);
  expectRefused(dir.file("fifo.mha"), "not a regular file");
  const std::string detached = "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\n";
  std::filesystem::create_directory(dir.file("folder.raw"));
  testing::writeBytes(dir.file("folder.mhd"), detached + "ElementDataFile = folder.raw\n");
  expectRefused(dir.file("folder.mhd"), "is not a regular file");
  ASSERT_EQ(::mkfifo(dir.file("fifo.raw").c_str(), 0600), 0);
  testing::writeBytes(dir.file("fifo.mhd"), detached + "ElementDataFile = fifo.raw\n");
  expectRefused(dir.file("fifo.mhd"), "is not a regular file");
  testing::writeBytes(dir.file("plain.mha"), mha("4 3 2") + std::string(48, '\0'));
  expectRefused(dir.file("plain.mha") + "/inner.mha", "Not a directory");
  // stat() says 4096 bytes, read() gives a few: the payload read itself must notice the short file.
  const std::string sysfs = "/sys/devices/system/cpu/online";
  if (testing::fileSizeOf(sysfs) < 48 || testing::readBytes(sysfs).size() >= 48) {
    std::cout << "[ SKIPPED  ] the short-read case: " << sysfs << " is absent or reads 48 bytes or more\n";
    return;
  }
  testing::writeBytes(dir.file("sysfs.mhd"), detached + "ElementDataFile = " + sysfs + "\n");
  expectRefused(dir.file("sysfs.mhd"), "truncated voxel data");
}

TEST(BadInput, DirectoriesWithoutDicom) {
  TempDir dir;
  std::filesystem::create_directory(dir.file("empty"));
  expectRefused(dir.file("empty"), "empty directory");
  std::filesystem::create_directory(dir.file("text"));
  testing::writeBytes(dir.file("text/a.txt"), "hello");
  testing::writeBytes(dir.file("text/b.dcm"), std::string(200, 'x'));
  expectRefused(dir.file("text"), "no DICOM image files");
  // A fuzz finding: five bytes, an element tag and half a length, walked as a bare implicit-VR data
  // set; GDCM's scanner asserts (aborts) on the cut-off header, so the walk must skip the file.
  std::filesystem::create_directory(dir.file("cut"));
  testing::writeBytes(dir.file("cut/s0.dcm"), std::string("\x02\x00\x00\x00\x00", 5));
  expectRefused(dir.file("cut"), "no DICOM image files");
  // Another: a bare file meta element (0002,0205) of length 0 and nothing after it; GDCM reads a
  // bare group 0002 as implicit meta information and asserts when the file ends inside it. Big-endian
  // ACR-NEMA (group 0800 first) and a command group length (0000,0000) first are skipped as well.
  for (const std::string& bytes : {std::string("\x02\x00\x05\x02\x00\x00\x00\x00", 8),
                                   std::string("\x00\x08\x00\x16\x00\x00\x00\x04UI.1", 12),
                                   std::string("\x00\x00\x00\x00\x04\x00\x00\x00\x00\x00\x00\x00", 12)}) {
    std::filesystem::remove_all(dir.file("bare"));
    std::filesystem::create_directory(dir.file("bare"));
    testing::writeBytes(dir.file("bare/s0.dcm"), bytes);
    expectRefused(dir.file("bare"), "no DICOM image files");
  }
}

TEST(BadInput, TruncatedAndMismatchedPayload) {
  TempDir dir;
  testing::writeBytes(dir.file("short.mha"), mha("4 3 2") + std::string(10, '\0'));
  expectRefused(dir.file("short.mha"), "truncated");
  testing::writeBytes(
      dir.file("big.nrrd"),
      "NRRD0004\ntype: short\ndimension: 3\nsizes: 400 300 200\nencoding: raw\n\n" + std::string(100, '\0'));
  expectRefused(dir.file("big.nrrd"), "48000000 bytes of voxels");
  testing::NiftiFixture nii;
  testing::writeBytes(dir.file("cut.nii"), nii.header() + std::string(20, '\0'));
  expectRefused(dir.file("cut.nii"), "truncated");
  testing::writeBytes(dir.file("hdr.nii"), nii.header().substr(0, 200));
  expectRefused(dir.file("hdr.nii"), "header is truncated");
  // A gzip stream cut in half: its trailer no longer matches, or the decoder runs out.
  testing::writeGzip(dir.file("whole.nii.gz"), nii.header() + std::string(48, '\1'));
  std::string gz = testing::readBytes(dir.file("whole.nii.gz"));
  testing::writeBytes(dir.file("half.nii.gz"), gz.substr(0, gz.size() / 2));
  EXPECT_THROW(loadVolume(dir.file("half.nii.gz")), std::runtime_error);
  // Data file named by a detached header is missing.
  testing::writeBytes(dir.file("detached.mhd"),
                      "NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\nElementDataFile = gone.raw\n");
  expectRefused(dir.file("detached.mhd"), "missing");
}

TEST(BadInput, ZeroNegativeAndAbsurdDimensions) {
  TempDir dir;
  testing::writeBytes(dir.file("zero.mha"), mha("0 3 2"));
  expectRefused(dir.file("zero.mha"), "zero, negative");
  testing::writeBytes(dir.file("neg.mha"), mha("4 -3 2"));
  expectRefused(dir.file("neg.mha"), "zero, negative");
  testing::writeBytes(dir.file("huge.mha"), mha("100000 100000 100000"));
  expectRefused(dir.file("huge.mha"), "absurd");
  testing::writeBytes(dir.file("many.mha"), mha("16000 16000 16000"));
  expectRefused(dir.file("many.mha"), "exceeds the limit");
  testing::NiftiFixture nii;
  nii.dim[2] = -5;
  testing::writeBytes(dir.file("neg.nii"), nii.header());
  expectRefused(dir.file("neg.nii"), "zero, negative");
  testing::writeBytes(dir.file("huge.nrrd"),
                      "NRRD0004\ntype: short\ndimension: 3\nsizes: 9e30 3 2\nencoding: raw\n\n");
  expectRefused(dir.file("huge.nrrd"), "absurd");
}

TEST(BadInput, UnsupportedPixelTypes) {
  TempDir dir;
  testing::writeBytes(dir.file("rgb.mha"),
                      mha("4 3 2", "MET_UCHAR", "ElementNumberOfChannels = 3\n") + std::string(72, '\0'));
  expectRefused(dir.file("rgb.mha"), "unsupported pixel type");
  testing::writeBytes(
      dir.file("flat.mha"),
      "NDims = 2\nDimSize = 4 3\nElementType = MET_SHORT\nElementDataFile = LOCAL\n" + std::string(24, '\0'));
  expectRefused(dir.file("flat.mha"), "2-D image");
  testing::writeBytes(dir.file("thin.mha"), mha("4 3 1") + std::string(24, '\0'));
  expectRefused(dir.file("thin.mha"), "2-D image");
  testing::NiftiFixture nii;
  nii.datatype = 128;  // RGB24
  nii.bitpix = 24;
  testing::writeBytes(dir.file("rgb.nii"), nii.header() + std::string(72, '\0'));
  expectRefused(dir.file("rgb.nii"), "unsupported pixel type");
  testing::writeBytes(
      dir.file("rgb.nrrd"),
      "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 3 4 3 2\nencoding: raw\n\n" + std::string(72, '\0'));
  expectRefused(dir.file("rgb.nrrd"), "unsupported pixel type");
  testing::writeBytes(dir.file("odd.mha"), mha("4 3 2", "MET_STRING") + std::string(48, '\0'));
  expectRefused(dir.file("odd.mha"), "ElementType");
}

TEST(BadInput, NaNAndZeroSpacing) {
  TempDir dir;
  testing::writeBytes(dir.file("nan.mha"),
                      mha("4 3 2", "MET_SHORT", "ElementSpacing = nan 1 1\n") + std::string(48, '\0'));
  expectRefused(dir.file("nan.mha"), "ElementSpacing");
  testing::writeBytes(dir.file("zero.mha"),
                      mha("4 3 2", "MET_SHORT", "ElementSpacing = 1 0 1\n") + std::string(48, '\0'));
  expectRefused(dir.file("zero.mha"), "ElementSpacing");
  testing::NiftiFixture nii;
  nii.pixdim[3] = 0;
  testing::writeBytes(dir.file("zero.nii"), nii.header() + std::string(48, '\0'));
  expectRefused(dir.file("zero.nii"), "pixdim[3]");
  testing::writeBytes(dir.file("zero.nrrd"),
                      "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n"
                      "space directions: (1,0,0) (0,0,0) (0,0,1)\n\n" +
                          std::string(48, '\0'));
  expectRefused(dir.file("zero.nrrd"), "spacing along axis 1 is zero");
}

TEST(BadInput, TruncatedDicomSlice) {
  TempDir dir;
  for (int k = 0; k < 3; ++k) {
    testing::DicomSliceSpec spec;
    spec.columns = 64;
    spec.rows = 64;
    spec.position[2] = 2.0 * k;
    // Appended, not "s" + to_string(k): GCC 12 warns a false -Wrestrict on that operator+ (GCC bug 105329).
    std::string name = "s";
    name += std::to_string(k);
    name += ".dcm";
    testing::writeDicomSlice(dir.file(name), spec);
  }
  std::string bytes = testing::readBytes(dir.file("s1.dcm"));
  testing::writeBytes(dir.file("s1.dcm"), bytes.substr(0, bytes.size() - 3000));
  expectRefused(dir.path().string(), "s1.dcm");
}

TEST(BadInput, SingleSliceSeriesIsTwoDimensional) {
  TempDir dir;
  testing::writeDicomSlice(dir.file("only.dcm"), testing::DicomSliceSpec{});
  expectRefused(dir.path().string(), "2-D image");
}

TEST(BadInput, MalformedTransferFunctionAndPathFiles) {
  TempDir dir;
  testing::writeBytes(dir.file("bad.tf"), "-1000 0 0 0 0\n-600 banana 1 1 1\n");
  try {
    loadTransferFunction(dir.file("bad.tf"));
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("bad.tf"), std::string::npos) << e.what();
  }
  testing::writeBytes(dir.file("bad.txt"), "1 2 3\n4 5\n");
  try {
    loadPath(dir.file("bad.txt"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt: line 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadPath(dir.file("absent.txt")), std::runtime_error);
}

// Issue 13: hostile input. Each test is one class of the issue, refused with the file and the reason.

// Three GDCM-written slices 1 mm apart in `dir`, then `patch` applied to the data set of every slice.
template <class Patch>
void writePatchedSeries(const TempDir& dir, Patch&& patch) {
  for (int k = 0; k < 3; ++k) {
    testing::DicomSliceSpec spec;
    spec.position[2] = double(k);
    std::string name = "s";
    name += std::to_string(k);
    name += ".dcm";
    testing::writeDicomSlice(dir.file(name), spec);
    gdcm::Reader reader;
    reader.SetFileName(dir.file(name).c_str());
    ASSERT_TRUE(reader.Read());
    patch(reader.GetFile().GetDataSet());
    gdcm::Writer writer;
    writer.SetFile(reader.GetFile());
    writer.SetFileName(dir.file(name).c_str());
    ASSERT_TRUE(writer.Write());
  }
}

TEST(HostileInput, DicomPixelModuleIsCheckedBeforeGdcm) {
  struct Case {
    const char* reason;
    std::function<void(gdcm::DataSet&)> patch;
  };
  const std::vector<Case> cases = {
      {"BitsAllocated 1 is not supported",
       [](gdcm::DataSet& ds) {
         gdcm::Attribute<0x0028, 0x0100> a{1};
         ds.Replace(a.GetAsDataElement());
       }},
      {"BitsAllocated 12 is not supported",
       [](gdcm::DataSet& ds) {
         gdcm::Attribute<0x0028, 0x0100> a{12};
         ds.Replace(a.GetAsDataElement());
       }},
      {"BitsStored 24 does not fit BitsAllocated 16",
       [](gdcm::DataSet& ds) {
         gdcm::Attribute<0x0028, 0x0101> a{24};
         ds.Replace(a.GetAsDataElement());
       }},
      {"PixelRepresentation 7",
       [](gdcm::DataSet& ds) {
         gdcm::Attribute<0x0028, 0x0103> a{7};
         ds.Replace(a.GetAsDataElement());
       }},
      {"RescaleSlope 0 is zero",
       [](gdcm::DataSet& ds) {
         gdcm::Attribute<0x0028, 0x1053> a{0.0};
         ds.Replace(a.GetAsDataElement());
       }},
      {"is absurd (every voxel would leave the HU range",
       [](gdcm::DataSet& ds) {
         gdcm::Attribute<0x0028, 0x1053> a{1e300};
         ds.Replace(a.GetAsDataElement());
       }},
      {"PixelSpacing",
       [](gdcm::DataSet& ds) {
         gdcm::Attribute<0x0028, 0x0030> a;
         const double spacing[2] = {1e300, 1e300};
         a.SetValues(spacing, 2);
         ds.Replace(a.GetAsDataElement());
       }},
      {"must be unit vectors",
       [](gdcm::DataSet& ds) {
         gdcm::Attribute<0x0020, 0x0037> a;
         const double twice[6] = {2, 0, 0, 0, 2, 0};
         a.SetValues(twice, 6);
         ds.Replace(a.GetAsDataElement());
       }},
      {"not orthogonal",
       [](gdcm::DataSet& ds) {
         gdcm::Attribute<0x0020, 0x0037> a;
         const double skew[6] = {1, 0, 0, 0.6, 0.8, 0};
         a.SetValues(skew, 6);
         ds.Replace(a.GetAsDataElement());
       }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.reason);
    TempDir dir;
    writePatchedSeries(dir, c.patch);
    expectRefused(dir.path().string(), c.reason);
  }
  TempDir fine;  // the unpatched series loads: the refusals are about the one field
  writePatchedSeries(fine, [](gdcm::DataSet&) {});
  EXPECT_EQ(loadVolume(fine.path().string()).dims, glm::ivec3(8, 6, 3));
}

TEST(HostileInput, DicomPixelDataLengthPastEndOfFile) {
  TempDir dir;
  writePatchedSeries(dir, [](gdcm::DataSet&) {});
  // The pixel data element's 4-byte length: after the tag (implicit VR), or after the tag, "OW" and
  // 2 reserved bytes (explicit VR).
  std::string bytes = testing::readBytes(dir.file("s1.dcm"));
  const size_t at = bytes.rfind(std::string("\xE0\x7F\x10\x00", 4));
  ASSERT_NE(at, std::string::npos);
  const bool explicitVr = bytes.compare(at + 4, 2, "OW") == 0 || bytes.compare(at + 4, 2, "OB") == 0;
  const uint32_t claimed = 2100000000u;
  std::memcpy(bytes.data() + at + (explicitVr ? 8 : 4), &claimed, 4);
  testing::writeBytes(dir.file("s1.dcm"), bytes);
  expectRefused(dir.path().string(), "runs past the end of the file");
}

TEST(HostileInput, CompressedPayloadsAreCheckedBeforeInflating) {
  TempDir dir;
  // 1 KiB of stream cannot hold 4 GiB at deflate's 1032:1 at most.
  testing::writeBytes(dir.file("bomb.mha"),
                      mha("1024 1024 1024", "MET_INT", "CompressedData = True\nCompressedDataSize = 1024\n") +
                          std::string(1024, '\0'));
  expectRefused(dir.file("bomb.mha"), "deflate expands at most");
  // A stream of the right size that is not zlib: refused (MetaIO would print and return zeros).
  testing::writeBytes(dir.file("corrupt.mha"),
                      mha("4 3 2", "MET_SHORT", "CompressedData = True\nCompressedDataSize = 18\n") +
                          "x\x9cthis is not zlib");
  expectRefused(dir.file("corrupt.mha"), "corrupt compressed data");
  // A valid zlib stream holding fewer bytes than claimed.
  unsigned char packed[256];
  uLongf packedSize = sizeof packed;
  const std::string little(20, '\0');
  ASSERT_EQ(compress(packed, &packedSize, reinterpret_cast<const Bytef*>(little.data()), little.size()),
            Z_OK);
  testing::writeBytes(
      dir.file("short.mha"),
      mha("4 3 2", "MET_SHORT",
          "CompressedData = True\nCompressedDataSize = " + std::to_string(packedSize) + "\n") +
          std::string(reinterpret_cast<const char*>(packed), packedSize));
  expectRefused(dir.file("short.mha"), "compressed data holds 20 of the 48 bytes");
  // gzip NRRD claiming 1024^3 doubles (8 GiB) from a 4 KiB stream.
  testing::writeGzip(dir.file("payload.gz"), std::string(4096, '\0'));
  testing::writeBytes(dir.file("bomb.nrrd"),
                      "NRRD0004\ntype: double\ndimension: 3\nsizes: 1024 1024 1024\nencoding: gzip\n\n" +
                          testing::readBytes(dir.file("payload.gz")));
  expectRefused(dir.file("bomb.nrrd"), "cannot hold the 8589934592 bytes");
  // Small valid compressed files still load: the ratio bound counts the whole .nii.gz stream.
  testing::writeGzip(dir.file("small.nii.gz"), testing::NiftiFixture{}.header() + std::string(48, '\1'));
  EXPECT_EQ(loadVolume(dir.file("small.nii.gz")).dims, glm::ivec3(4, 3, 2));
}

TEST(HostileInput, NrrdByteSkipMinusOneNeedsTheWholePayloadAfterTheHeader) {
  TempDir dir;
  const std::string header =
      "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nencoding: raw\nbyte skip: -1\n\n";
  // 40 of 48 bytes: the file is longer than 48 bytes only because of the header.
  testing::writeBytes(dir.file("short.nrrd"), header + std::string(40, '\0'));
  expectRefused(dir.file("short.nrrd"), "the file holds 40");
  std::string payload;
  for (int16_t v = 0; v < 24; ++v) payload.append(reinterpret_cast<const char*>(&v), 2);
  testing::writeBytes(dir.file("ok.nrrd"), header + "junk" + payload);
  const Volume vol = loadVolume(dir.file("ok.nrrd"));
  EXPECT_EQ(vol.hu.front(), 0);
  EXPECT_EQ(vol.hu.back(), 23);
}

TEST(HostileInput, SilentlyWrongGeometryIsRefused) {
  TempDir dir;
  testing::writeBytes(
      dir.file("twice.mha"),
      mha("4 3 2", "MET_SHORT", "TransformMatrix = 2 0 0 0 1 0 0 0 1\n") + std::string(48, '\0'));
  expectRefused(dir.file("twice.mha"), "must be unit vectors");
  testing::writeBytes(dir.file("aniso.mha"),
                      mha("4 3 2", "MET_SHORT", "ElementSpacing = 1e-5 1e-5 10\n") + std::string(48, '\0'));
  expectRefused(dir.file("aniso.mha"), "spacing along axis 0 is absurd");
  // Within the spacing limits, but a ray across would take 200000 samples at the default step.
  testing::writeBytes(dir.file("thin.mha"),
                      mha("4 3 2", "MET_SHORT", "ElementSpacing = 1e-4 1e-4 10\n") + std::string(48, '\0'));
  expectRefused(dir.file("thin.mha"), "extreme anisotropy");
  const std::string vti =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "<ImageData WholeExtent=\"0 3 0 2 0 1\" Origin=\"0 0 0\" Spacing=\"nan 1 1\">\n<Piece Extent=\"0 3 0 2 "
      "0 1\">\n"
      "<PointData Scalars=\"s\"><DataArray type=\"Int16\" Name=\"s\" format=\"ascii\">"
      "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 "
      "0</DataArray></PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n";
  testing::writeBytes(dir.file("nan.vti"), vti);
  expectRefused(dir.file("nan.vti"), "Spacing value 'nan'");
  std::string fine = vti;
  fine.replace(fine.find("nan 1 1"), 7, "0.5 1 2");
  testing::writeBytes(dir.file("fine.vti"), fine);
  EXPECT_EQ(loadVolume(dir.file("fine.vti")).spacing, glm::dvec3(0.5, 1, 2));
}

TEST(HostileInput, RendererRefusesNonFiniteCameras) {
  // The last line of defence behind the command line's checks: a non-finite camera never reaches
  // the ray kernels (NaN passes every clamp and becomes an out-of-bounds voxel index there).
  auto volume = std::make_shared<Volume>();
  volume->dims = glm::ivec3(4, 4, 4);
  volume->hu.assign(64, -1000);
  Renderer renderer;
  renderer.setVolume(volume);
  RenderSettings settings;
  settings.width = settings.height = 8;
  Image image;
  FrameStats stats;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  std::vector<Camera> cameras(5, Camera::lookAt({-5, 1, 1}, {1, 1, 1}, {0, 0, 1}));
  cameras[0].position.x = nan;
  cameras[1].forward = glm::dvec3(-inf, 0, 0);  // what --camera 1e308,.. --look -1e308,.. gave
  cameras[2].up.z = inf;
  cameras[3].verticalFovDeg = nan;
  cameras[4].projection = Projection::Parallel;
  cameras[4].viewWidthMm = nan;
  for (const Camera& c : cameras)
    EXPECT_THROW(renderer.render(c, settings, image, stats), std::invalid_argument);
  EXPECT_NO_THROW(renderer.render(Camera::lookAt({-5, 1, 1}, {1, 1, 1}, {0, 0, 1}), settings, image, stats));
}

TEST(HostileInput, ThirdPartyStderrIsCapturedAndRestored) {
  std::string text, last;
  {
    StderrCapture capture;
    std::fprintf(stderr, "ERROR: In vtkSomething.cxx, line 1\n");
    std::cerr << "Uncompress failed\n";
    text = capture.text();
    last = capture.lastLine();
  }
  EXPECT_NE(text.find("vtkSomething"), std::string::npos) << text;
  EXPECT_EQ(last, "Uncompress failed");
  // stderr is back on its original descriptor: a new capture starts empty.
  StderrCapture again;
  EXPECT_EQ(again.text(), "");
}

TEST(HostileInput, TextInputsMustBeRegularFiles) {
  TempDir dir;
  ASSERT_EQ(::mkfifo(dir.file("fifo.tf").c_str(), 0600), 0);
  std::filesystem::create_directory(dir.file("folder.txt"));
  auto refusedWith = [](auto&& load, const std::string& name, const std::string& reason) {
    try {
      load();
      ADD_FAILURE() << name << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  };
  // Would block for ever on open() without a writer if it were opened as a file.
  refusedWith([&] { loadTransferFunction(dir.file("fifo.tf")); }, "fifo.tf", "not a regular file");
  refusedWith([&] { loadPath(dir.file("fifo.tf")); }, "fifo.tf", "not a regular file");
  refusedWith([&] { loadTransferFunction(dir.file("folder.txt")); }, "folder.txt", "is a directory");
  refusedWith([&] { loadPath(dir.file("folder.txt")); }, "folder.txt", "is a directory");
}

}  // namespace
}  // namespace corridor
