// Heightmap tab: the hover readout at a known pixel gives the exact terrain height; the fused
// view of a simulated observation is within the documented error of the exact one
// (docs/app.md: non-border pixels within 3 mm, as docs/simulation.md measures for fusion).
#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QTest>
#include <cmath>

#include <QTemporaryDir>

#include "core/perception/rgbd_capture.h"
#include "core/planning/plan_image.h"
#include "core/scene/scene_io.h"
#include "core/sim/observer.h"
#include "tests/widgets/widget_test_util.h"
#include "widgets/heightmap_view.h"
#include "widgets/live_planner.h"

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

/// Every pixel of `img` (row 0 at the bottom of the grid) is `want(i)` for grid index i.
template <class F>
int mismatches(const QImage& img, int cols, int rows, F want) {
  int bad = 0;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const ink::Rgb8 w = want(r * cols + c);
      bad += img.pixel(c, rows - 1 - r) != qRgb(w[0], w[1], w[2]);
    }
  return bad;
}

TEST(HeightmapView, LabelsAndCostMapsAreColouredByCoresPalette) {
  // One picture vocabulary: the labels layer is `inkctl plan --png`'s picture without paths,
  // the cost map layers are core's circuit_cost_map() in cost_color().
  SceneDocument doc;
  doc.reset(ink::load_scene(test::scene_file("remove-obstacle.json")), QString());
  LivePlanner planner;
  planner.setDocument(&doc);
  ASSERT_TRUE(test::wait_until(
      [&] { return planner.latest().planned && planner.latest().revision == doc.revision(); }));
  HeightmapView view(&doc, &planner);
  view.resize(1100, 800);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  const ink::Terrain t = ink::build_terrain(doc.scene());
  const int W = t.cols(), H = t.rows();
  view.setLayer(HeightmapView::Layer::Labels);
  const ink::Image plan = ink::render_plan_image(doc.scene(), t, nullptr, 1);
  EXPECT_EQ(mismatches(view.canvas()->image(), W, H,
                       [&](int i) {
                         const int c = i % W, r = i / W;
                         const std::uint8_t* p = &plan.rgb[((H - 1 - r) * W + c) * 3];
                         return ink::Rgb8{p[0], p[1], p[2]};
                       }),
            0);
  for (ink::CircuitId id : {ink::CircuitId::A, ink::CircuitId::B}) {
    view.setLayer(id == ink::CircuitId::A ? HeightmapView::Layer::CostA
                                          : HeightmapView::Layer::CostB);
    const ink::CostMap map = ink::circuit_cost_map(doc.scene(), planner.latest().plan, id);
    EXPECT_EQ(
        mismatches(view.canvas()->image(), W, H, [&](int i) { return ink::cost_color(map, i); }), 0)
        << ink::to_string(id);
  }
}

TEST(HeightmapView, AfterTheOracleItShowsTheLayoutThePathsWerePlannedOn) {
  // "Plan after oracle": the paths lie on the layout after the oracle's moves, with A's ink
  // under B; the tab shows that layout and those cost maps, not the initial scene's.
  SceneDocument doc;
  doc.reset(ink::load_scene(test::scene_file("remove-obstacle.json")), QString());
  LivePlanner planner;
  HeightmapView view(&doc, &planner);
  view.resize(1100, 800);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  planner.setAfterOracle(true);
  planner.setDocument(&doc);
  ASSERT_TRUE(test::wait_until([&] {
    return planner.latest().planned && planner.latest().afterOracle &&
           planner.latest().revision == doc.revision();
  }));
  const PlanOutcome o = planner.latest();
  ASSERT_TRUE(o.plan.circuits[1].feasible) << o.plan.circuits[1].reason;
  const ink::Terrain after = ink::build_terrain(o.plannedOn[1]);
  const ink::Terrain before = ink::build_terrain(doc.scene());
  ASSERT_NE(after.height, before.height);  // the oracle moved the obstacle
  ASSERT_TRUE(test::wait_until([&] { return view.terrain().height == after.height; }));
  view.setLayer(HeightmapView::Layer::Height);
  EXPECT_TRUE(view.statusText().contains("after the oracle's moves"))
      << view.statusText().toStdString();
  // Cost map B is the one B was planned on: A's ink in it, B's path on free pixels only.
  view.setLayer(HeightmapView::Layer::CostB);
  const ink::CostMap b(o.plannedOn[1], after, ink::CircuitId::B);
  const int W = after.cols(), H = after.rows();
  EXPECT_EQ(mismatches(view.canvas()->image(), W, H, [&](int i) { return ink::cost_color(b, i); }),
            0);
  EXPECT_GT(o.plannedOn[1].strokes.size(), doc.scene().strokes.size());
  EXPECT_TRUE(view.statusText().contains("with A's ink")) << view.statusText().toStdString();
  const auto& path = o.plan.circuits[1].path;
  int blocked = 0;
  for (std::size_t k = 1; k + 1 < path.size(); ++k)
    blocked += !b.free(static_cast<int>(path[k].x / after.resolution()),
                       static_cast<int>(path[k].y / after.resolution()));
  EXPECT_EQ(blocked, 0);
  // Off again: the document's layout.
  planner.setAfterOracle(false);
  ASSERT_TRUE(test::wait_until([&] { return view.terrain().height == before.height; }));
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
