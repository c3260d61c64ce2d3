// Rendered images of the small synthetic colon against checked-in baselines (metric and threshold
// in tests/support/baseline_compare.h). Catches any change to what the renderer draws, including
// changes that keep exact == basic.
#include <gtest/gtest.h>

#include "baseline_compare.h"
#include "io/scene/phantom_colon.h"
#include "test_scenes.h"

namespace corridor::test {
namespace {

class RenderBaseline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ColonPhantomOptions o;
    o.dims = {125, 75, 100};
    phantom_ = new ColonPhantom(makeColonPhantom(o));
  }
  static void TearDownTestSuite() { delete phantom_; }
  void check(const Camera& cam, RenderMode mode, const std::string& name) {
    Renderer r;
    r.setVolume(std::make_shared<Volume>(phantom_->volume));
    r.setTransferFunction(TransferFunction::colonoscopyPreset());
    Image img = renderWith(r, cam, mode, 128, 112);
    // Default tolerance: no pixel may differ by more than 2/255 (the renderer is deterministic).
    EXPECT_MATCHES_BASELINE(img, std::string(CORRIDOR_RENDER_BASELINES) + "/" + name + ".png");
  }
  static ColonPhantom* phantom_;
};
ColonPhantom* RenderBaseline::phantom_ = nullptr;

TEST_F(RenderBaseline, ExactPerspectiveInTheSigmoid) {
  const auto& p = phantom_->centerline;
  check(perspectiveLookAt(p[30], p[36]), RenderMode::Exact, "exact_perspective_sigmoid");
}

TEST_F(RenderBaseline, PreviewPerspectiveInTheSigmoid) {
  const auto& p = phantom_->centerline;
  check(perspectiveLookAt(p[30], p[36]), RenderMode::Preview, "preview_perspective_sigmoid");
}

TEST_F(RenderBaseline, ExactParallelOutsideTheBody) {
  check(parallelLookAt({87.5, -200, 100}, {87.5, 52, 100}, 200), RenderMode::Exact, "exact_parallel_outside");
}

}  // namespace
}  // namespace corridor::test
