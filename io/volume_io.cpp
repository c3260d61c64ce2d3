#include "io/volume_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkImageReader2.h>
#include <vtkMetaImageReader.h>
#include <vtkMetaImageWriter.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkPointData.h>
#include <vtkShortArray.h>
#include <vtkSmartPointer.h>
#include <vtkXMLImageDataReader.h>

namespace corridor {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (name.size() > 7 && name.substr(name.size() - 7) == ".nii.gz") return ".nii.gz";
  auto dot = name.rfind('.');
  return dot == std::string::npos ? "" : name.substr(dot);
}

Volume fromImageData(vtkImageData* image, const std::string& path, LoadReport* report) {
  if (!image) throw std::runtime_error(path + ": reader produced no image");
  int dims[3];
  image->GetDimensions(dims);
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1) throw std::runtime_error(path + ": image has no voxels");
  vtkDataArray* scalars = image->GetPointData() ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars) throw std::runtime_error(path + ": image has no scalar data");
  if (scalars->GetNumberOfComponents() != 1)
    throw std::runtime_error(path + ": unsupported pixel type (" + std::to_string(scalars->GetNumberOfComponents()) +
                             " components; a scalar CT volume is needed)");
  Volume vol;
  vol.dims = glm::ivec3(dims[0], dims[1], dims[2]);
  double sp[3], org[3];
  image->GetSpacing(sp);
  image->GetOrigin(org);
  vol.spacing = glm::dvec3(std::fabs(sp[0]), std::fabs(sp[1]), std::fabs(sp[2]));
  vol.origin = glm::dvec3(org[0], org[1], org[2]);
  const vtkIdType n = scalars->GetNumberOfTuples();
  if (size_t(n) != vol.voxelCount()) throw std::runtime_error(path + ": sample count does not match dimensions");
  vol.hu.resize(size_t(n));
  size_t clipped = 0, nonFinite = 0;
  for (vtkIdType i = 0; i < n; ++i) {
    double v = scalars->GetComponent(i, 0);
    if (!std::isfinite(v)) {
      ++nonFinite;
      v = -1024;
    }
    if (v < -32768 || v > 32767) ++clipped;
    vol.hu[size_t(i)] = int16_t(std::lround(std::clamp(v, -32768.0, 32767.0)));
  }
  if (report) {
    if (clipped) report->notes.push_back(std::to_string(clipped) + " voxels clipped to the int16 HU range");
    if (nonFinite) report->notes.push_back(std::to_string(nonFinite) + " NaN/infinite voxels set to -1024 HU");
  }
  try {
    vol.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return vol;
}

}  // namespace

Volume loadVolume(const std::string& path, LoadReport* report) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(path + ": no such file or directory");
  const std::string ext = lowerExtension(path);
  vtkSmartPointer<vtkAlgorithm> reader;
  if (ext == ".mha" || ext == ".mhd") {
    auto r = vtkSmartPointer<vtkMetaImageReader>::New();
    if (!r->CanReadFile(path.c_str())) throw std::runtime_error(path + ": not a readable MetaImage file");
    r->SetFileName(path.c_str());
    reader = r;
  } else if (ext == ".vti") {
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    if (!r->CanReadFile(path.c_str())) throw std::runtime_error(path + ": not a readable VTK XML image");
    r->SetFileName(path.c_str());
    reader = r;
  } else if (ext == ".nrrd" || ext == ".nhdr") {
    auto r = vtkSmartPointer<vtkNrrdReader>::New();
    if (!r->CanReadFile(path.c_str())) throw std::runtime_error(path + ": not a readable NRRD file");
    r->SetFileName(path.c_str());
    reader = r;
  } else if (ext == ".nii" || ext == ".nii.gz") {
    auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
    if (!r->CanReadFile(path.c_str())) throw std::runtime_error(path + ": not a readable NIfTI file");
    r->SetFileName(path.c_str());
    reader = r;
  } else {
    throw std::runtime_error(path + ": unsupported volume format '" + ext + "'");
  }
  reader->Update();
  if (reader->GetErrorCode() != 0) throw std::runtime_error(path + ": reader failed");
  return fromImageData(vtkImageData::SafeDownCast(reader->GetOutputDataObject(0)), path, report);
}

void saveVolumeMha(const std::string& path, const Volume& volume) {
  volume.validate();
  vtkNew<vtkImageData> image;
  image->SetDimensions(volume.dims.x, volume.dims.y, volume.dims.z);
  image->SetSpacing(volume.spacing.x, volume.spacing.y, volume.spacing.z);
  image->SetOrigin(volume.origin.x, volume.origin.y, volume.origin.z);
  vtkNew<vtkShortArray> scalars;
  scalars->SetNumberOfTuples(vtkIdType(volume.voxelCount()));
  std::memcpy(scalars->GetPointer(0), volume.hu.data(), volume.voxelCount() * sizeof(int16_t));
  image->GetPointData()->SetScalars(scalars);
  vtkNew<vtkMetaImageWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetCompression(true);
  writer->SetInputData(image);
  writer->Write();
  if (writer->GetErrorCode() != 0) throw std::runtime_error(path + ": cannot write MetaImage file");
}

}  // namespace corridor
