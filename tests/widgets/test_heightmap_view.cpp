// Heightmap tab: the hover readout at a known pixel gives the exact terrain height; the fused
// view of a simulated observation is within the documented error of the exact one
// (docs/app.md: non-border pixels within 3 mm, as docs/simulation.md measures for fusion).
#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QTest>
#include <cmath>

#include <QTemporaryDir>

#include "core/perception/rgbd_capture.h"
#include "core/scene/scene_io.h"
#include "core/sim/observer.h"
#include "tests/widgets/widget_test_util.h"
#include "widgets/heightmap_view.h"

namespace ink::widgets {
namespace {

struct Rig {
  SceneDocument doc;
  HeightmapView view{&doc, nullptr};
  Rig() {
    doc.reset(ink::load_scene(test::scene_file("real-world-all-in-one.json")), QString());
    view.resize(1100, 800);
    view.show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&view));
  }
};

TEST(HeightmapView, SourcesAndLayersAreNamedNotNumbered) {
  // inkstudio --heightmap SOURCE:LAYER maps by these names, whatever the enums' order.
  using HV = HeightmapView;
  const std::pair<const char*, HV::Layer> layers[] = {
      {"height", HV::Layer::Height}, {"colormap", HV::Layer::Colormap},
      {"labels", HV::Layer::Labels}, {"costa", HV::Layer::CostA},
      {"costb", HV::Layer::CostB},   {"difference", HV::Layer::Difference}};
  for (const auto& [name, want] : layers) {
    HV::Layer got = HV::Layer::Height;
    EXPECT_TRUE(HV::layerByName(name, &got)) << name;
    EXPECT_EQ(got, want) << name;
  }
  const std::pair<const char*, HV::Source> sources[] = {{"exact", HV::Source::Exact},
                                                        {"fused", HV::Source::Fused},
                                                        {"noisy", HV::Source::FusedNoisy}};
  for (const auto& [name, want] : sources) {
    HV::Source got = HV::Source::Capture;
    EXPECT_TRUE(HV::sourceByName(name, &got)) << name;
    EXPECT_EQ(got, want) << name;
  }
  HV::Layer l;
  HV::Source so;
  EXPECT_FALSE(HV::layerByName("cost", &l));
  EXPECT_FALSE(HV::sourceByName("capture", &so));
}

TEST(HeightmapView, HoverReadoutGivesTheExactTerrainHeight) {
  Rig rig;
  const ink::Scene& s = rig.doc.scene();
  const ink::Object& cuboid = s.objects[s.find_object("cuboid")];
  const ink::Terrain exact = ink::build_terrain(s);
  int col = 0, row = 0;
  ASSERT_TRUE(exact.to_pixel({cuboid.pose.x, cuboid.pose.y}, &col, &row));
  const double h = exact.height[exact.index(col, row)];
  EXPECT_NEAR(h, cuboid.size.z, 1e-6);  // the cuboid stands on the table
  for (double zoom : {1.0, 3.0}) {
    rig.view.canvas()->setZoom(zoom);
    test::hover(rig.view.canvas(), rig.view.canvas()->widgetPoint(col, row));
    const QString text = rig.view.readoutText();
    EXPECT_TRUE(text.contains(QString("col %1, row %2").arg(col).arg(row))) << text.toStdString();
    EXPECT_TRUE(text.contains(QString("height %1 mm").arg(h * 1000, 0, 'f', 2)))
        << text.toStdString();
    EXPECT_TRUE(text.contains("label obstacle")) << text.toStdString();
    const ink::Vec2 c = exact.center(col, row);
    EXPECT_TRUE(text.contains(QString("x %1 mm").arg(c.x * 1000, 0, 'f', 2))) << text.toStdString();
  }
  // A table pixel near the corner.
  test::hover(rig.view.canvas(), rig.view.canvas()->widgetPoint(100, 10));
  EXPECT_TRUE(rig.view.readoutText().contains("height 0.00 mm"))
      << rig.view.readoutText().toStdString();
  // Every layer renders without a fused source (difference says what it needs).
  for (int l = 0; l <= 5; ++l) rig.view.setLayer(static_cast<HeightmapView::Layer>(l));
}

TEST(HeightmapView, TheLineAboveTheImageFollowsTheLayer) {
  Rig rig;
  rig.view.setLayer(HeightmapView::Layer::CostA);
  EXPECT_TRUE(rig.view.statusText().startsWith("cost map A"))
      << rig.view.statusText().toStdString();
  rig.view.setLayer(HeightmapView::Layer::CostB);
  EXPECT_TRUE(rig.view.statusText().startsWith("cost map B"));
  // Back to the height: the cost map's legend does not stay.
  rig.view.setLayer(HeightmapView::Layer::Height);
  EXPECT_FALSE(rig.view.statusText().contains("cost map")) << rig.view.statusText().toStdString();
  rig.view.setLayer(HeightmapView::Layer::Difference);
  EXPECT_TRUE(rig.view.statusText().contains("choose a fused observation"));
  rig.view.setLayer(HeightmapView::Layer::Labels);
  EXPECT_FALSE(rig.view.statusText().contains("choose a fused observation"));
}

TEST(HeightmapView, FusedObservationIsWithinTheDocumentedErrorOfTheExactTerrain) {
  Rig rig;
  QSignalSpy ready(&rig.view, &HeightmapView::observationReady);
  rig.view.setSource(HeightmapView::Source::Fused);
  ASSERT_TRUE(test::wait_until([&] { return ready.count() > 0; }, 120000));
  const ink::FusedHeightmap* f = rig.view.fused();
  ASSERT_NE(f, nullptr);
  const ink::Terrain& t = rig.view.terrain();
  ASSERT_EQ(f->cols, t.cols());
  ASSERT_EQ(f->rows, t.rows());
  int inner = 0, within = 0;
  double worst = 0;
  for (int r = 2; r < t.rows() - 2; ++r)
    for (int c = 2; c < t.cols() - 2; ++c) {
      const float h = t.height[t.index(c, r)];
      bool border = false;  // within 2 px of a height step of the exact terrain
      for (int dr = -2; dr <= 2 && !border; ++dr)
        for (int dc = -2; dc <= 2 && !border; ++dc)
          border = std::abs(t.height[t.index(c + dc, r + dr)] - h) > 0.001f;
      if (border) continue;
      ++inner;
      const double e = std::abs(f->at(c, r) - h);
      worst = std::max(worst, e);
      within += e <= 0.003;
    }
  ASSERT_GT(inner, t.size() / 2);
  EXPECT_GE(double(within) / inner, 0.999) << "worst " << worst * 1000 << " mm";
  // The readout shows the fused height beside the exact one.
  rig.view.setLayer(HeightmapView::Layer::Difference);
  test::hover(rig.view.canvas(), rig.view.canvas()->widgetPoint(160, 120));
  EXPECT_TRUE(rig.view.readoutText().contains("fused")) << rig.view.readoutText().toStdString();
}

TEST(HeightmapView, CaptureFolderLoadsThroughCoreAndFusesLikeTheObservation) {
  Rig rig;
  const ink::Observer observer;
  const ink::Observation obs = observer.observe(rig.doc.scene(), 0);
  QTemporaryDir dir;
  ink::save_capture(dir.path().toStdString(), ink::RgbdCapture{observer.cameras(), obs.images});
  ASSERT_TRUE(rig.view.loadCapture(dir.path()));
  const ink::FusedHeightmap* f = rig.view.fused();
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(f->height.size(), obs.heightmap.height.size());
  int big = 0;
  for (std::size_t i = 0; i < f->height.size(); ++i)
    big += std::abs(f->height[i] - obs.heightmap.height[i]) > 0.001f;
  // As core's Capture.SaveLoadRoundTripFusesTheSame: 0.1 mm depth quantisation moves points by
  // < 0.1 mm; rarely a point changes pixel (at edges).
  EXPECT_LT(big, static_cast<int>(f->height.size() / 100));
  // A folder that is no capture is refused with a message and changes nothing shown.
  QTemporaryDir empty;
  EXPECT_FALSE(rig.view.loadCapture(empty.path()));
  EXPECT_EQ(rig.view.fused(), f);
}

}  // namespace
}  // namespace ink::widgets
