#include "io/vtk_reference_caster.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <chrono>
#include <cstdlib>

#include "io/vtk_volume_image.h"

namespace corridor {

VtkCasterTiming timeVtkFixedPointCaster(const Volume& vol, const TransferFunction& tf,
                                        const std::vector<Camera>& cameras, int width, int height,
                                        double stepMm, bool shading) {
  VtkCasterTiming out;
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    out.note = "no X display (Debian's VTK renders through GLX only): run under xvfb-run -a";
    return out;
  }
  if (cameras.empty()) return out;
  vtkSmartPointer<vtkImageData> image = toVtkImage(vol);

  vtkNew<vtkPiecewiseFunction> opacity;
  vtkNew<vtkColorTransferFunction> colour;
  for (const ControlPoint& p : tf.points()) {
    opacity->AddPoint(p.hu, p.opacity);
    colour->AddRGBPoint(p.hu, p.r, p.g, p.b);
  }
  vtkNew<vtkVolumeProperty> property;
  property->SetScalarOpacity(opacity);
  property->SetColor(colour);
  property->SetInterpolationTypeToLinear();
  property->SetScalarOpacityUnitDistance(1.0);  // corridor's opacity is per mm, too
  if (shading) {
    property->ShadeOn();
    property->SetAmbient(0.25);
    property->SetDiffuse(0.75);
    property->SetSpecular(0.3);
    property->SetSpecularPower(24);
  }
  vtkNew<vtkFixedPointVolumeRayCastMapper> mapper;
  mapper->SetInputData(image);
  mapper->SetAutoAdjustSampleDistances(0);
  mapper->SetSampleDistance(float(stepMm));
  mapper->SetImageSampleDistance(1.0);  // full resolution: one ray per pixel
  vtkNew<vtkVolume> actor;
  actor->SetMapper(mapper);
  actor->SetProperty(property);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(actor);
  renderer->SetBackground(0, 0, 0);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(width, height);
  window->AddRenderer(renderer);

  auto place = [&](const Camera& c) {
    vtkCamera* vc = renderer->GetActiveCamera();
    vc->SetPosition(c.position.x, c.position.y, c.position.z);
    glm::dvec3 focus = c.position + c.forward;
    vc->SetFocalPoint(focus.x, focus.y, focus.z);
    vc->SetViewUp(c.up.x, c.up.y, c.up.z);
    if (c.projection == Projection::Parallel) {
      vc->ParallelProjectionOn();
      vc->SetParallelScale(0.5 * c.viewWidthMm * double(height) / double(width));
    } else {
      vc->ParallelProjectionOff();
      vc->SetViewAngle(c.verticalFovDeg);
    }
    renderer->ResetCameraClippingRange();
    vc->SetClippingRange(0.1, 5000.0);
  };
  place(cameras.front());
  window->Render();  // warm-up: builds the mapper's internal tables
  for (const Camera& c : cameras) {
    place(c);
    auto t0 = std::chrono::steady_clock::now();
    window->Render();
    out.msPerFrame.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  out.available = true;
  return out;
}

}  // namespace corridor
