// Policy tab: a tiny checkpoint trained here (core's Trainer, NetSize::Tiny, one oracle
// demonstration of the shipped remove-obstacle scene) is loaded into the tab; its decision is
// Policy::act's on the same observation (what `inkctl infer --scene` prints) and its export is
// the picture `inkctl infer --png` writes; a clicked pixel gets its own place heatmaps; Step
// runs the policy's action in the Simulation tab's environment; bad files are reported.
#include <gtest/gtest.h>

#include <QElapsedTimer>
#include <QFile>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <cmath>
#include <filesystem>

#include "core/learning/demo_dataset.h"
#include "core/learning/heatmap_picture.h"
#include "core/learning/trainer.h"
#include "core/scene/scene_io.h"
#include "core/util/atomic_file.h"
#include "tests/widgets/widget_test_util.h"
#include "widgets/pick_view.h"
#include "widgets/place_view.h"
#include "widgets/policy_canvas.h"
#include "widgets/policy_episode.h"
#include "widgets/policy_tab.h"
#include "widgets/simulation_session.h"

namespace ink::widgets {
namespace {

/// Built once per binary: the scene, its first observation, the demo and the checkpoint.
struct Fixture {
  ink::Scene scene;
  ink::FusedHeightmap obs;  ///< Environment::reset(scene, 0): inkctl infer --scene's input
  std::string dir, demo, checkpoint;
  ink::Action oracle;  ///< the demonstrated action
  double first_attention = 0, last_attention = 0, seconds = 0;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture f;
    static QTemporaryDir tmp;  // one per test process (ctest runs them in parallel)
    f.dir = tmp.path().toStdString();
    std::filesystem::create_directories(f.dir + "/remove-obstacle");
    f.scene = ink::load_scene(test::scene_file("remove-obstacle.json"));
    ink::Environment env;
    f.obs = env.reset(f.scene, 0).heightmap;
    ink::DemoEpisode d;
    d.task = "remove-obstacle";
    d.reward = 1;
    d.threshold = 0.9;
    ink::DemoStep s;
    s.observation = f.obs;
    EXPECT_TRUE(env.oracle_action(&s.action));
    d.steps.push_back(s);
    f.oracle = s.action;
    f.demo = f.dir + "/remove-obstacle/" + ink::demo_file_name(0);
    ink::save_demo(f.demo, d);
    const ink::DemoDataset ds = ink::DemoDataset::load(f.dir + "/remove-obstacle");
    ink::TrainConfig tc;
    tc.policy.net = ink::NetSize::Tiny;
    tc.policy.crop = 16;
    tc.policy.downsample = 8;  // 40 x 30 pixels of 2 cm: seconds on a busy machine
    tc.policy.learning_rate = 1e-3;
    tc.policy.threads = 1;
    tc.policy.seed = 3;
    tc.iterations = 30;
    tc.checkpoint_every = 0;
    tc.augmentation.kind = ink::AugmentKind::None;
    tc.profile = "test";
    ink::Trainer t(tc, ds, f.dir + "/run");
    t.run();
    f.first_attention = t.losses().front().attention;
    f.last_attention = t.losses().back().attention;
    f.seconds = t.losses().back().seconds;
    f.checkpoint = ink::Trainer::checkpoint_file(f.dir + "/run");
    return f;
  }();
  return f;
}

QString q(const std::string& s) {
  return QString::fromStdString(s);
}

std::string bytes(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll().toStdString() : std::string();
}

/// A shown tab on the fixture's scene (its document source), without a simulation.
struct ShownTab {
  SceneDocument doc;
  PolicyTab tab{&doc, nullptr};
  ShownTab() {
    doc.reset(fixture().scene, QString());
    tab.resize(1400, 900);
    tab.show();
  }
};

/// Loads the fixture's checkpoint and waits for the decision on the document's scene.
bool loadAndInfer(PolicyTab& tab) {
  tab.loadCheckpoint(q(fixture().checkpoint));
  return test::wait_until([&] { return tab.decision() && !tab.busy(); }, 120000);
}

TEST(PolicyTab, ArgmaxIsPolicyActOnTheSceneAndTheExportIsInkctlsPicture) {
  const Fixture& f = fixture();
  ShownTab shown;
  PolicyTab& tab = shown.tab;
  ASSERT_TRUE(loadAndInfer(tab)) << tab.statusText().toStdString();
  EXPECT_TRUE(tab.configText().contains("task remove-obstacle")) << tab.configText().toStdString();
  EXPECT_TRUE(tab.configText().contains("net tiny"));
  EXPECT_TRUE(tab.configText().contains("downsample 8"));
  EXPECT_TRUE(tab.configText().contains("iteration 30 of 30"));
  ASSERT_NE(tab.observation(), nullptr);
  EXPECT_EQ(tab.observation()->height, f.obs.height);  // the simulation's first observation
  EXPECT_EQ(tab.observation()->rgb, f.obs.rgb);

  const ink::PolicyOutput want = ink::load_policy(f.checkpoint).act(f.obs);
  const ink::PolicyOutput& got = *tab.decision();
  EXPECT_EQ(got.pick_pixel.col, want.pick_pixel.col);
  EXPECT_EQ(got.pick_pixel.row, want.pick_pixel.row);
  EXPECT_EQ(got.place_pixel.col, want.place_pixel.col);
  EXPECT_EQ(got.place_pixel.row, want.place_pixel.row);
  EXPECT_EQ(got.place_bin, want.place_bin);
  EXPECT_EQ(got.action.pick.x, want.action.pick.x);
  EXPECT_EQ(got.action.place.yaw, want.action.place.yaw);
  // The checkpoint learned: its loss halved and it picks the demonstrated obstacle (59 x 110 mm,
  // 36 mm high: about 1.4 % of the workspace), not the table.
  const ink::FusedHeightmap& o = f.obs;
  const float under =
      o.at(int(got.action.pick.x / o.resolution), int(got.action.pick.y / o.resolution));
  std::printf(
      "attention loss %.3f -> %.3f in %.1f s; %.0f mm under the pick, %.0f mm from the "
      "demonstration's\n",
      f.first_attention, f.last_attention, f.seconds, under * 1000,
      1000 * std::hypot(got.action.pick.x - f.oracle.pick.x, got.action.pick.y - f.oracle.pick.y));
  EXPECT_LT(f.last_attention, 0.5 * f.first_attention);
  EXPECT_GT(under, 0.03);
  // What the tab shows is that decision: pick map, 8 rotations, the large view at its bin.
  EXPECT_EQ(tab.shown()->pick.p, want.pick.p);
  EXPECT_EQ(tab.rotation(), want.place_bin);
  EXPECT_FALSE(tab.pickView()->canvas()->picture().isNull());
  EXPECT_FALSE(tab.placeView()->canvas()->picture().isNull());
  for (int b = 0; b < 8; ++b)
    EXPECT_FALSE(tab.placeView()->rotationCanvas(b)->picture().isNull()) << b;
  // The readout at the argmax: rank 1, and its world position in mm.
  const QString r = tab.readout(want.pick_pixel.col, want.pick_pixel.row, -1);
  EXPECT_TRUE(r.contains("rank 1 of 1200")) << r.toStdString();
  EXPECT_TRUE(r.contains(QString("x %1 mm").arg(want.action.pick.x * 1000, 0, 'f', 1)))
      << r.toStdString();

  QTemporaryDir dir;
  ASSERT_TRUE(tab.exportPng(dir.filePath("tab.png")));
  ink::write_heatmaps_png(dir.filePath("inkctl.png").toStdString(), f.obs, want);
  const std::string a = bytes(dir.filePath("tab.png"));
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, bytes(dir.filePath("inkctl.png")));
}

TEST(PolicyTab, ClickingAPixelChangesThePlaceHeatmaps) {
  const Fixture& f = fixture();
  ShownTab shown;
  PolicyTab& tab = shown.tab;
  ASSERT_TRUE(loadAndInfer(tab));
  const ink::PolicyOutput before = *tab.shown();
  const QImage placeBefore = tab.placeView()->canvas()->picture();
  const int cols = before.pick.cols, rows = before.pick.rows;
  const int c = (before.pick_pixel.col + cols / 2) % cols,
            r = (before.pick_pixel.row + rows / 3) % rows;
  PolicyCanvas* canvas = tab.pickView()->canvas();
  QTest::mouseClick(canvas, Qt::LeftButton, Qt::NoModifier, canvas->widgetPoint(c, r));
  ASSERT_TRUE(test::wait_until(
      [&] {
        return tab.shown()->pick_pixel.col == c && tab.shown()->pick_pixel.row == r && !tab.busy();
      },
      60000));
  const ink::PolicyOutput& now = *tab.shown();
  EXPECT_EQ(now.pick.p, before.pick.p);  // the attention is unchanged
  EXPECT_EQ(tab.decision()->pick_pixel.col, before.pick_pixel.col);
  EXPECT_NE(tab.placeView()->canvas()->picture(), placeBefore);
  // The place maps are core's for that pick (the overfit toy's may be one-hot at the same
  // place whatever the pick, so they are compared with core's, not with the argmax pick's).
  const ink::PolicyOutput want = ink::load_policy(f.checkpoint).act(f.obs, {c, r});
  for (std::size_t b = 0; b < want.place.size(); ++b) EXPECT_EQ(now.place[b].p, want.place[b].p);
  EXPECT_EQ(now.place_bin, want.place_bin);
  EXPECT_EQ(now.place_pixel.col, want.place_pixel.col);
  // Two quick clicks: the newer supersedes the older, whose result is never shown.
  int shownPicks = 0;
  QObject::connect(&tab, &PolicyTab::inferred, [&] { ++shownPicks; });
  tab.choosePick(0, 0);
  tab.choosePick(c, (r + 1) % rows);
  ASSERT_TRUE(test::wait_until([&] { return !tab.busy(); }, 60000));
  EXPECT_EQ(shownPicks, 1);
  EXPECT_EQ(tab.shown()->pick_pixel.row, (r + 1) % rows);
  // Hovering reads the pixel under the mouse.
  test::hover(canvas, canvas->widgetPoint(c, r));
  EXPECT_TRUE(tab.readoutText().contains(QString("pixel (%1, %2)").arg(c).arg(r)))
      << tab.readoutText().toStdString();
  // Back to the argmax; the log scale changes the picture, not the decision.
  tab.useArgmaxPick();
  EXPECT_EQ(tab.shown()->place[0].p, before.place[0].p);
  const QImage sqrtPick = tab.pickView()->canvas()->picture();
  QElapsedTimer clock;
  clock.start();
  tab.setScale(ink::HeatScale::Log);  // redraws the 10 pictures on the GUI thread
  std::printf("scale change (pick, large place and 8 small pictures): %lld ms\n",
              static_cast<long long>(clock.elapsed()));
  EXPECT_NE(tab.pickView()->canvas()->picture(), sqrtPick);
  tab.setOpacity(0);  // the bare colormap
  const QImage bare = tab.pickView()->canvas()->picture();
  EXPECT_EQ(bare.pixelColor(0, bare.height() - 1).red(), f.obs.rgb[0]);
}

TEST(PolicyTab, StepRunsThePolicyInTheSimulationAndUpdatesObservationAndWorld) {
  const Fixture& f = fixture();
  SceneDocument doc;
  doc.reset(f.scene, QString());
  SimulationSession sim(&doc);
  PolicyTab tab(&doc, &sim);
  std::vector<ink::Scene> worlds;
  QObject::connect(&sim, &SimulationSession::worldUpdated,
                   [&](const ink::Scene& w, const ink::StepInfo&) { worlds.push_back(w); });
  tab.loadCheckpoint(q(f.checkpoint));
  ASSERT_TRUE(test::wait_until([&] { return tab.hasPolicy() && !tab.busy(); }, 60000));
  tab.step();
  ASSERT_TRUE(test::wait_until(
      [&] {
        return sim.stepsTaken() == 1 && !sim.busy() && !tab.busy() && tab.decision() &&
               tab.observation() == sim.latestObservation().get();
      },
      180000))
      << tab.statusText().toStdString();
  ASSERT_EQ(worlds.size(), 2u);  // after the reset and after the step: the 3D view's input
  EXPECT_NE(ink::serialize_scene(worlds[1]), ink::serialize_scene(worlds[0]));
  // The executed action is the policy's decision on the reset observation (= the scene's).
  const ink::PolicyOutput first = ink::load_policy(f.checkpoint).act(f.obs);
  ASSERT_EQ(tab.episode()->actions().size(), 1u);
  EXPECT_EQ(tab.episode()->actions()[0].pick.x, first.action.pick.x);
  EXPECT_EQ(tab.episode()->actions()[0].place.yaw, first.action.place.yaw);
  EXPECT_EQ(sim.stepStatus(0).isEmpty(), false);
  // The observation shown now is the one after the step.
  EXPECT_NE(tab.observation()->rgb, f.obs.rgb);
  // remove-obstacle has one step: the episode is done and its reward shown.
  ASSERT_TRUE(tab.episode()->finalReward().has_value());
  EXPECT_EQ(*tab.episode()->finalReward(), sim.reward());
  // Use as plan hands exactly the executed action to the Plan dock.
  std::vector<std::vector<ink::Action>> plans;
  QObject::connect(&tab, &PolicyTab::planRequested,
                   [&](const std::vector<ink::Action>& a, const QString&) { plans.push_back(a); });
  tab.useAsPlan();
  ASSERT_EQ(plans.size(), 1u);
  const auto& actions = plans[0];
  ASSERT_EQ(actions.size(), 1u);
  EXPECT_EQ(actions[0].pick.y, first.action.pick.y);
}

TEST(PolicyTab, BadFilesAreReportedWithTheirNameAndNothingIsLost) {
  const Fixture& f = fixture();
  SceneDocument doc;
  doc.reset(f.scene, QString());
  PolicyTab tab(&doc, nullptr);
  QSignalSpy loaded(&tab, &PolicyTab::checkpointLoaded);
  QTemporaryDir dir;
  const QString bad = dir.filePath("bad.inkckpt");
  ink::write_file_atomic(bad.toStdString(), "garbage");
  for (const QString& p : {bad, dir.filePath("missing.inkckpt")}) {
    const int n = loaded.count();
    tab.loadCheckpoint(p);
    ASSERT_TRUE(test::wait_until([&] { return loaded.count() > n && !tab.busy(); }));
    EXPECT_FALSE(loaded.last().at(0).toBool());
    EXPECT_TRUE(tab.statusText().contains(p)) << tab.statusText().toStdString();
    EXPECT_FALSE(tab.statusText().contains('\n'));
    EXPECT_FALSE(tab.hasPolicy());
  }
  tab.loadCheckpoint(q(f.checkpoint));
  ASSERT_TRUE(test::wait_until([&] { return tab.hasPolicy() && !tab.busy(); }, 60000));
  tab.loadCheckpoint(bad);
  ASSERT_TRUE(test::wait_until([&] { return !loaded.last().at(0).toBool() && !tab.busy(); }));
  EXPECT_TRUE(tab.hasPolicy());  // the loaded policy stays
  EXPECT_EQ(tab.checkpointPath(), q(f.checkpoint));
  // An observation file: the demonstration's first step; a truncated one is refused by name.
  tab.loadObservationFile(q(f.demo));
  ASSERT_TRUE(
      test::wait_until([&] { return tab.observation() && tab.decision() && !tab.busy(); }, 60000));
  EXPECT_EQ(tab.source(), PolicyTab::Source::File);
  EXPECT_EQ(tab.observation()->height, f.obs.height);
  const QString cut = dir.filePath(q(ink::demo_file_name(2)));
  ink::write_file_atomic(cut.toStdString(), bytes(q(f.demo)).substr(0, 40));
  tab.loadObservationFile(cut);
  ASSERT_TRUE(test::wait_until([&] { return !tab.busy(); }));
  EXPECT_TRUE(tab.statusText().contains(cut)) << tab.statusText().toStdString();
  EXPECT_EQ(tab.observation()->height, f.obs.height);  // the shown observation is kept
}

}  // namespace
}  // namespace ink::widgets
