#pragma once
// Private to io/: the renderer's Volume as a vtkImageData (a copy of the int16 samples), for VTK's
// reference ray caster.
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkShortArray.h>
#include <vtkSmartPointer.h>

#include <cstring>

#include "renderer/volume.h"

namespace corridor {

inline vtkSmartPointer<vtkImageData> toVtkImage(const Volume& volume) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(volume.dims.x, volume.dims.y, volume.dims.z);
  image->SetSpacing(volume.spacing.x, volume.spacing.y, volume.spacing.z);
  image->SetOrigin(volume.origin.x, volume.origin.y, volume.origin.z);
  auto scalars = vtkSmartPointer<vtkShortArray>::New();
  scalars->SetNumberOfTuples(vtkIdType(volume.voxelCount()));
  std::memcpy(scalars->GetPointer(0), volume.hu.data(), volume.voxelCount() * sizeof(int16_t));
  image->GetPointData()->SetScalars(scalars);
  return image;
}

}  // namespace corridor
