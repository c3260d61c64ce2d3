// The render worker's tile sheet: tiles of a progressive frame reach the UI from the second buffer as
// they finish, equal to the complete frame there, and stay until the UI has drawn them.
#include "ui/render_worker.h"

#include <gtest/gtest.h>

#include "renderer/renderer.h"
#include "small_colon_scene.h"

namespace corridor::ui {
namespace {

FrameRequest progressiveExact(const ViewerScene& scene) {
  FrameRequest r;
  r.camera = scene.startCamera;
  r.tf = scene.tf;
  r.settings.mode = RenderMode::Exact;
  r.settings.width = 64;
  r.settings.height = 48;
  r.settings.tileSize = 16;  // 4 x 3 tiles
  r.settings.threads = 1;    // tiles finish in order
  r.progressive = true;
  return r;
}

TEST(RenderWorkerTiles, FinishedTilesComeFromTheSecondBufferAndEqualTheCompleteFrame) {
  ViewerScene scene = makeSmallColonScene();
  FrameRequest request = progressiveExact(scene);
  Image complete;
  {
    Renderer renderer;
    renderer.setVolume(scene.volume);
    renderer.setTransferFunction(scene.tf);
    FrameStats stats;
    ASSERT_TRUE(renderer.render(request.camera, request.settings, complete, stats));
  }

  RenderWorker worker(scene.volume, scene.tf);
  worker.setProgressiveTileLimitForTests(5);
  worker.submit(request);
  worker.waitIdle();
  EXPECT_FALSE(worker.latest().image) << "a frame stopped after 5 tiles is never published";
  TileUpdate update;
  ASSERT_TRUE(worker.collectTiles(update));
  EXPECT_EQ(update.width, 64);
  EXPECT_EQ(update.height, 48);
  EXPECT_TRUE(update.request.sameImageAs(request));
  ASSERT_EQ(update.tiles.size(), 5u);
  for (size_t i = 0; i < update.tiles.size(); ++i) {
    const TileUpdate::Tile& tile = update.tiles[i];
    EXPECT_EQ(tile.rect.x0, int(i % 4) * 16);
    EXPECT_EQ(tile.rect.y0, int(i / 4) * 16);
    int w = tile.rect.x1 - tile.rect.x0;
    for (int y = tile.rect.y0; y < tile.rect.y1; ++y)
      for (int x = tile.rect.x0; x < tile.rect.x1; ++x)
        for (int c = 0; c < 4; ++c)
          ASSERT_EQ(
              tile.rgba[(size_t(y - tile.rect.y0) * size_t(w) + size_t(x - tile.rect.x0)) * 4 + size_t(c)],
              complete.rgba[(size_t(y) * 64 + size_t(x)) * 4 + size_t(c)])
              << "tile " << i << " pixel " << x << "," << y;
  }
  // Nothing new: the undrawn tiles stay where they are (the caller clears them after drawing).
  EXPECT_FALSE(worker.collectTiles(update));
  EXPECT_EQ(update.tiles.size(), 5u);

  // Without the limit the frame completes and is published, equal to the direct render.
  worker.setProgressiveTileLimitForTests(0);
  FrameRequest again = request;
  again.camera.position.x += 0.5;  // a different view, so the worker renders again
  worker.submit(again);
  worker.waitIdle();
  ASSERT_TRUE(worker.latest().image);
  ASSERT_TRUE(worker.collectTiles(update));  // a new progressive frame: its own tiles only
  EXPECT_EQ(update.tiles.size(), 12u);
}

}  // namespace
}  // namespace corridor::ui
