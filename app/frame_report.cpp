#include "app/frame_report.h"

namespace corridor::app {

nlohmann::json statsToJson(const FrameStats& s) {
  return {{"ms", s.ms},
          {"classify_ms", s.classifyMs},
          {"rays_cast", s.raysCast},
          {"rays_hit_volume", s.raysHitVolume},
          {"rays_traversing_space", s.raysTraversedSpace},
          {"rays_traversing_space_pct", 100.0 * s.spaceTraversalShare()},
          {"rays_hinted", s.raysHinted},
          {"rays_integrated_basic", s.raysIntegratedBasic},
          {"hint_build_ms", s.hintBuildMs},
          {"cells_projected", s.cellsProjected},
          {"footprint_pixels", s.footprintPixels},
          {"mean_footprint_px", s.meanFootprintPx()},
          {"footprint_templates", s.footprintTemplates},
          {"samples", s.samples},
          {"samples_per_ray", s.samplesPerRay()},
          {"shaded_samples", s.shadedSamples},
          {"colour_lookups", s.colourLookups},
          {"gradient_build_ms", s.gradientBuildMs},
          {"sample_bricks_ms", s.sampleBricksMs},
          {"gradient_bricks_built", s.gradientBricksBuilt},
          {"cell_checks", s.cellChecks},
          {"brick_leaps", s.brickLeaps},
          {"enlargement_factor", s.enlargementFactor},
          {"stages",
           {{"classification", s.ranClassification},
            {"gradient_build", s.ranGradientBuild},
            {"gradients", s.ranGradients},
            {"corridor", s.ranCorridor},
            {"footprint_template", s.footprintTemplates > 0}}}};
}

}  // namespace corridor::app
