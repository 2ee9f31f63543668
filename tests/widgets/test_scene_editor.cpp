// Scene editor: a scene built through the editor's actions (palette, properties, keys, mouse),
// undo all / redo all, save and reload compared with the expected scene; validation of an
// invalid edit; selection gestures; clipboard between two documents.
#include <gtest/gtest.h>

#include <QApplication>
#include <QClipboard>
#include <QFile>
#include <QLabel>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QToolButton>
#include <cmath>

#include "core/scene/scene_io.h"
#include "core/scene/scene_parameters.h"
#include "tests/widgets/widget_test_util.h"
#include "widgets/live_planner.h"
#include "widgets/number_field.h"
#include "widgets/properties_panel.h"
#include "widgets/scene_document.h"
#include "widgets/scene_editor.h"
#include "widgets/validation_panel.h"

namespace ink::widgets {
namespace {

QByteArray bytes(const QString& path) {
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::ReadOnly)) << path.toStdString();
  return f.readAll();
}

/// Editor + properties around one document, shown so that mouse and keys reach the view.
struct Rig {
  SceneDocument doc;
  SceneEditor editor{&doc, nullptr};
  PropertiesPanel props{&doc};
  explicit Rig(const ink::Scene& s) {
    doc.reset(s, QString());
    editor.resize(1000, 760);
    editor.show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&editor));
    editor.view()->fitWorkspace();
  }
  SceneView* view() { return editor.view(); }
  QWidget* port() { return editor.view()->viewport(); }
};

TEST(SceneEditor, BuildUndoAllRedoAllSaveReloadMatchesExpected) {
  ink::Scene start = ink::make_empty_scene(false);
  start.name = "editor-test";
  Rig rig(start);
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString startFile = dir.filePath("start.json");
  rig.doc.save(startFile);
  const std::string startText = rig.doc.text();

  // Cuboid: palette, then properties in mm, arrow keys, Q, a property.
  rig.editor.addObject(ink::ObjectKind::Cuboid);
  ASSERT_TRUE(rig.props.applyValue("x", 200));
  ASSERT_TRUE(rig.props.applyValue("y", 150));
  for (int i = 0; i < 3; ++i) QTest::keyClick(rig.view(), Qt::Key_Right);
  QTest::keyClick(rig.view(), Qt::Key_Up, Qt::ShiftModifier);
  QTest::keyClick(rig.view(), Qt::Key_Q);
  ASSERT_TRUE(rig.props.applyValue("size.z", 30));
  // Ramp: rotated by E with Shift (-1 degree).
  rig.editor.addObject(ink::ObjectKind::Ramp);
  ASSERT_TRUE(rig.props.applyValue("x", 500));
  ASSERT_TRUE(rig.props.applyValue("y", 310));  // not the (snapped) centre it was added at
  QTest::keyClick(rig.view(), Qt::Key_E, Qt::ShiftModifier);
  // Zone: properties, then a mouse drag of 50 mm to the right (snapped to 5 mm).
  rig.editor.addZone();
  ASSERT_TRUE(rig.props.applyValue("x", 600));
  ASSERT_TRUE(rig.props.applyValue("y", 450));
  ASSERT_TRUE(rig.props.applyValue("size.x", 40));
  const QPoint from = rig.view()->viewportPoint(0.600, 0.450);
  const QPoint to = rig.view()->viewportPoint(0.650, 0.450);
  QTest::mousePress(rig.port(), Qt::LeftButton, Qt::NoModifier, from);
  for (int k = 1; k <= 10; ++k) test::drag_move(rig.port(), from + (to - from) * k / 10);
  QTest::mouseRelease(rig.port(), Qt::LeftButton, Qt::NoModifier, to);

  // One command per edit; the drag's ten moves are one.
  EXPECT_EQ(rig.doc.undoStack()->count(), 18);

  // The expected scene, written out field by field.
  ink::Scene expected = start;
  ink::Object box;
  box.id = "box1";
  box.kind = ink::ObjectKind::Cuboid;
  box.pose.x = 0.2;
  for (int i = 0; i < 3; ++i) box.pose.x += 0.001;
  box.pose.y = 0.15 + 0.010;
  box.pose.yaw = 15.0 * M_PI / 180;
  box.size = {0.05, 0.05, 0.03};
  expected.objects.push_back(box);
  ink::Object ramp =
      ink::make_ramp("ramp1", {0.5, 0.31, -1.0 * M_PI / 180}, 0.06, 0.02, 0.04, 0.04);
  ramp.color = {120, 170, 110};
  expected.objects.push_back(ramp);
  ink::ForbiddenZone zone;
  zone.id = "zone1";
  zone.center = {0.6 + (std::round(0.65 / 0.005) * 0.005 - 0.6),
                 0.45 + (std::round(0.45 / 0.005) * 0.005 - 0.45), 0};
  zone.size = {0.04, 0.10};
  expected.zones.push_back(zone);
  const std::string expectedText = ink::serialize_scene(expected);
  EXPECT_EQ(rig.doc.text(), expectedText);
  EXPECT_NEAR(rig.doc.scene().zones[0].center.x, 0.65, 1e-12);
  EXPECT_TRUE(rig.doc.isModified());

  // Undo all: the scene and the saved file are exactly the start again.
  while (rig.doc.undoStack()->canUndo()) rig.doc.undoStack()->undo();
  EXPECT_EQ(rig.doc.text(), startText);
  EXPECT_FALSE(rig.doc.isModified());
  const QString undone = dir.filePath("undone.json");
  rig.doc.save(undone);
  EXPECT_EQ(bytes(undone), bytes(startFile));

  // Redo all, save, reload: the expected scene.
  while (rig.doc.undoStack()->canRedo()) rig.doc.undoStack()->redo();
  EXPECT_EQ(rig.doc.text(), expectedText);
  const QString final = dir.filePath("final.json");
  rig.doc.save(final);
  EXPECT_FALSE(rig.doc.isModified());
  SceneDocument reloaded;
  reloaded.load(final);
  EXPECT_EQ(reloaded.text(), expectedText);
  EXPECT_EQ(reloaded.path(), final);
}

TEST(SceneEditor, MouseSelectsWithClickCtrlClickAndRubberBand) {
  Rig rig(ink::load_scene(test::scene_file("real-world-all-in-one.json")));
  const ink::Scene& s = rig.doc.scene();
  const int prism = s.find_object("prism"), cuboid = s.find_object("cuboid");
  ASSERT_GE(prism, 0);
  ASSERT_GE(cuboid, 0);
  auto at = [&](int i) {
    return rig.view()->viewportPoint(s.objects[i].pose.x, s.objects[i].pose.y);
  };
  QTest::mouseClick(rig.port(), Qt::LeftButton, Qt::NoModifier, at(prism));
  ASSERT_EQ(rig.doc.selection().size(), 1);
  EXPECT_EQ(rig.doc.selection().front(), (ItemRef{ItemKind::Object, prism}));
  QTest::mouseClick(rig.port(), Qt::LeftButton, Qt::ControlModifier, at(cuboid));
  EXPECT_EQ(rig.doc.selection().size(), 2);
  QTest::mouseClick(rig.port(), Qt::LeftButton, Qt::ControlModifier, at(prism));
  ASSERT_EQ(rig.doc.selection().size(), 1);
  EXPECT_EQ(rig.doc.selection().front(), (ItemRef{ItemKind::Object, cuboid}));
  // Rubber band from outside the table's corner over the whole workspace: everything.
  const QPoint a = rig.view()->viewportPoint(-0.02, 0.62),
               b = rig.view()->viewportPoint(0.82, -0.02);
  QTest::mousePress(rig.port(), Qt::LeftButton, Qt::NoModifier, a);
  test::drag_move(rig.port(), (a + b) / 2);
  test::drag_move(rig.port(), b);
  QTest::mouseRelease(rig.port(), Qt::LeftButton, Qt::NoModifier, b);
  EXPECT_EQ(static_cast<std::size_t>(rig.doc.selection().size()), all_items(s).size());
  // Electrode bars move too (arrow key, 10 mm with Shift).
  rig.doc.setSelection({{ItemKind::Electrode, 0}});
  const double y0 = s.electrodes.bars[0].center.y;
  QTest::keyClick(rig.view(), Qt::Key_Down, Qt::ShiftModifier);
  EXPECT_NEAR(rig.doc.scene().electrodes.bars[0].center.y, y0 - 0.010, 1e-12);
}

TEST(SceneEditor, RotateHandleTurnsTheItemSnappedTo15Degrees) {
  Rig rig(ink::load_scene(test::scene_file("real-world-all-in-one.json")));
  const int i = rig.doc.scene().find_object("cuboid");
  rig.doc.setSelection({{ItemKind::Object, i}});
  QTest::qWait(10);  // the view draws the handle
  const ink::Scene& s = rig.doc.scene();
  const ink::Vec2 c = item_position(s, {ItemKind::Object, i});
  double extent = 0;
  for (const auto& p : item_outline(s, {ItemKind::Object, i}))
    extent = std::max(extent, std::hypot(p.x - c.x, p.y - c.y));
  const double yaw0 = s.objects[i].pose.yaw, r = extent + 0.012;
  // The handle sits on the item's local +y axis; drag it a quarter turn counter-clockwise.
  auto at = [&](double a) {
    return rig.view()->viewportPoint(c.x + r * std::cos(a), c.y + r * std::sin(a));
  };
  const double a0 = yaw0 + M_PI / 2;
  const int commands = rig.doc.undoStack()->count();
  QTest::mousePress(rig.port(), Qt::LeftButton, Qt::NoModifier, at(a0));
  for (int k = 1; k <= 9; ++k) test::drag_move(rig.port(), at(a0 + M_PI / 2 * k / 9));
  QTest::mouseRelease(rig.port(), Qt::LeftButton, Qt::NoModifier, at(a0 + M_PI / 2));
  EXPECT_EQ(rig.doc.undoStack()->count(), commands + 1);
  const double yaw1 = rig.doc.scene().objects[i].pose.yaw;
  const double step = M_PI / 12;
  EXPECT_NEAR(std::remainder(yaw1, step), 0, 1e-9);  // on the 15 degree grid
  EXPECT_LT(std::abs(std::remainder(yaw1 - yaw0 - M_PI / 2, 2 * M_PI)),
            step / 2 + 0.02);  // a quarter turn
}

TEST(SceneEditor, AnOracleStepsWarningSelectsTheObjectItMoves) {
  // The oracle takes a 31 mm box first, a fingertip's width from a 46 mm one: a warning at
  // task.oracle[0].object; activating it selects the box the step moves.
  ink::Scene s = ink::make_empty_scene(false);
  ink::Object low;
  low.kind = ink::ObjectKind::Cuboid;
  low.size = {0.05, 0.13, 0.031};
  low.pose = {0.40, 0.30, 0.0};
  ink::Object tall = low;
  low.id = "low";
  tall.id = "tall";
  tall.pose.x = 0.472;
  tall.size.z = 0.046;
  s.objects = {tall, low};
  s.task.oracle = {{"low", {0.16, 0.535, 0}}, {"tall", {0.32, 0.535, 0}}};
  SceneDocument doc;
  doc.reset(s, QString());
  ValidationPanel validation(&doc);
  int row = -1;
  const QStringList lines = validation.lines();
  for (int i = 0; i < lines.size(); ++i)
    if (lines[i].contains("task.oracle[0].object")) row = i;
  ASSERT_GE(row, 0) << lines.join("\n").toStdString();
  EXPECT_TRUE(lines[row].startsWith("warning")) << lines[row].toStdString();
  EXPECT_TRUE(lines[row].contains("lands on \"tall\"")) << lines[row].toStdString();
  validation.activate(row);
  ASSERT_EQ(doc.selection().size(), 1);
  EXPECT_EQ(doc.selection().front(), (ItemRef{ItemKind::Object, 1}));
}

TEST(SceneEditor, InvalidEditIsListedWithItsPathAndNeverPlanned) {
  SceneDocument doc;
  doc.reset(ink::load_scene(test::scene_file("real-world-all-in-one.json")), QString());
  ValidationPanel validation(&doc);
  PropertiesPanel props(&doc);
  LivePlanner planner;
  QSignalSpy started(&planner, &LivePlanner::started);
  planner.setDocument(&doc);
  ASSERT_TRUE(test::wait_until([&] { return planner.latest().planned; }));
  EXPECT_TRUE(doc.isValid());
  const int before = started.count();
  EXPECT_GE(before, 1);

  doc.setSelection({{ItemKind::Object, 0}});
  ASSERT_TRUE(props.applyValue("x", 900));  // beyond the 800 mm table
  EXPECT_FALSE(doc.isValid());
  int row = -1;
  const QStringList lines = validation.lines();
  for (int i = 0; i < lines.size(); ++i)
    if (lines[i].contains("objects[0]")) row = i;
  ASSERT_GE(row, 0) << lines.join("\n").toStdString();
  EXPECT_FALSE(doc.issuesOf({ItemKind::Object, 0}).empty());  // the view outlines it in red
  ASSERT_TRUE(test::wait_until([&] { return !planner.latest().planned; }));
  EXPECT_TRUE(planner.latest().error.contains("invalid"));
  QTest::qWait(300);
  EXPECT_EQ(started.count(), before);  // no planning job for the invalid scene

  doc.setSelection({});
  validation.activate(row);
  ASSERT_EQ(doc.selection().size(), 1);
  EXPECT_EQ(doc.selection().front(), (ItemRef{ItemKind::Object, 0}));

  doc.undoStack()->undo();
  EXPECT_TRUE(doc.isValid());
  ASSERT_TRUE(test::wait_until([&] { return planner.latest().planned; }));
  EXPECT_GT(started.count(), before);
}

TEST(SceneEditor, CopyPasteBetweenScenesDuplicateDelete) {
  Rig a(ink::load_scene(test::scene_file("real-world-all-in-one.json")));
  Rig b(ink::make_empty_scene(false));
  const int cuboid = a.doc.scene().find_object("cuboid");
  a.doc.setSelection({{ItemKind::Object, cuboid}});
  a.editor.copy();
  b.editor.paste();
  ASSERT_EQ(b.doc.scene().objects.size(), 1u);
  const ink::Object& src = a.doc.scene().objects[cuboid];
  const ink::Object& dst = b.doc.scene().objects[0];
  EXPECT_EQ(dst.id, src.id);
  EXPECT_EQ(dst.size.z, src.size.z);
  EXPECT_NEAR(dst.pose.x, src.pose.x + 0.02, 1e-12);
  EXPECT_NEAR(dst.pose.y, src.pose.y - 0.02, 1e-12);
  // Pasting again gives a fresh id.
  b.editor.paste();
  ASSERT_EQ(b.doc.scene().objects.size(), 2u);
  EXPECT_NE(b.doc.scene().objects[1].id, src.id);
  // Text that is no scene is refused with a message, the scene unchanged.
  QSignalSpy msg(&b.editor, &SceneEditor::message);
  QApplication::clipboard()->setText("{\"not\": \"a scene\"");
  b.editor.paste();
  EXPECT_EQ(b.doc.scene().objects.size(), 2u);
  EXPECT_EQ(msg.count(), 1);
  // Duplicate and delete.
  b.doc.setSelection({{ItemKind::Object, 0}});
  b.editor.duplicateSelection();
  EXPECT_EQ(b.doc.scene().objects.size(), 3u);
  b.editor.selectAll();
  b.editor.deleteSelection();
  EXPECT_TRUE(b.doc.scene().objects.empty());
  EXPECT_EQ(b.doc.scene().electrodes.bars.size(), 4u);  // bars are never deleted
}

TEST(SceneEditor, SceneWideFieldsHaveCoresLabelsUnitsAndRanges) {
  // The Properties dock's scene fields come from core's declaration (scene_parameters.h):
  // the range the dock accepts is the one validation checks (in mm for lengths).
  const ink::Scene s = ink::make_empty_scene(false);
  const std::vector<PropertyField> f = fields_of(s, nullptr);
  for (const ink::SceneParameter& p : ink::scene_parameters()) {
    auto it =
        std::find_if(f.begin(), f.end(), [&](const PropertyField& x) { return x.key == p.key; });
    ASSERT_NE(it, f.end()) << p.key;
    const double k = p.unit == ink::ParameterUnit::Length ? 1000 : 1;
    EXPECT_EQ(it->label, QString(p.label));
    EXPECT_DOUBLE_EQ(it->min, p.min * k) << p.key;
    EXPECT_DOUBLE_EQ(it->max, p.max * k) << p.key;
    EXPECT_EQ(it->minExclusive, !p.min_inclusive) << p.key;
    EXPECT_DOUBLE_EQ(it->get(s, {}), p.get(s)) << p.key;
  }
  // The field refuses what validation would refuse: 0 mm ink width, 2,000,000 ohm/sq.
  NumberField nf;
  auto width =
      std::find_if(f.begin(), f.end(), [](const PropertyField& x) { return x.key == "ink.width"; });
  nf.setRange(width->min, width->max, width->minExclusive);
  double v = 0;
  QString why;
  EXPECT_FALSE(nf.parse("0", &v, &why));
  EXPECT_TRUE(why.contains("must be above")) << why.toStdString();
  EXPECT_TRUE(nf.parse("4", &v, &why));
}

TEST(SceneEditor, ItemFieldsHaveCoresLabelsUnitsAndRanges) {
  // Each item's fields come from core's declaration of its kind (scene_parameters.h): label,
  // unit and range as validation checks them (mm and degrees here), read through core's getter.
  ink::Scene s = ink::load_scene(test::scene_file("real-world-all-in-one.json"));
  ink::InkStroke stroke;
  stroke.points = {{0.3, 0.5, 0}, {0.4, 0.5, 0}};
  s.strokes = {stroke};
  ASSERT_TRUE(s.waste.has_value());
  int compared = 0;
  auto same = [&](const ItemRef& ref, const auto& params, const auto& item) {
    const std::vector<PropertyField> f = fields_of(s, &ref);
    for (const auto& p : params) {
      auto it = std::find_if(f.begin(), f.end(),
                             [&](const PropertyField& x) { return x.key == QString(p.key); });
      ASSERT_NE(it, f.end()) << p.key;
      const double k = p.unit == ink::ParameterUnit::Length  ? 1000
                       : p.unit == ink::ParameterUnit::Angle ? 180 / M_PI
                                                             : 1;
      EXPECT_EQ(it->label, QString(p.label)) << p.key;
      EXPECT_DOUBLE_EQ(it->min, p.min * k) << p.key;
      EXPECT_DOUBLE_EQ(it->max, p.max * k) << p.key;
      EXPECT_EQ(it->minExclusive, !p.min_inclusive) << p.key;
      EXPECT_DOUBLE_EQ(it->get(s, ref), p.get(item)) << p.key;
      ++compared;
    }
  };
  for (int i = 0; i < int(s.objects.size()); ++i)
    same({ItemKind::Object, i}, ink::object_parameters(s.objects[i].kind), s.objects[i]);
  same({ItemKind::Zone, 0}, ink::rect_zone_parameters(), s.zones[0]);
  same({ItemKind::Electrode, 1}, ink::electrode_parameters(), s.electrodes.bars[1]);
  same({ItemKind::Waste, 0}, ink::waste_parameters(), *s.waste);
  same({ItemKind::Stroke, 0}, ink::stroke_parameters(), s.strokes[0]);
  EXPECT_EQ(compared, 7 + 7 + 8 + 5 + 6 + 4 + 1);
}

TEST(SceneEditor, PropertiesOfSeveralItemsEditTheirCommonFieldsAsOneCommand) {
  SceneDocument doc;
  doc.reset(ink::load_scene(test::scene_file("real-world-all-in-one.json")), QString());
  PropertiesPanel props(&doc);
  const int cuboid = doc.scene().find_object("cuboid"), ramp = doc.scene().find_object("ramp");
  doc.setSelection({{ItemKind::Object, cuboid}, {ItemKind::Object, ramp}});
  QStringList keys = props.shownKeys();
  EXPECT_TRUE(keys.contains("size.z"));
  EXPECT_TRUE(keys.contains("yaw"));
  EXPECT_FALSE(keys.contains("size.x"));       // a ramp's length follows from deck and slopes
  EXPECT_FALSE(keys.contains("deck_length"));  // the cuboid has none
  const int commands = doc.undoStack()->count();
  ASSERT_TRUE(props.applyValue("size.z", 40));  // mm
  EXPECT_EQ(doc.undoStack()->count(), commands + 1);
  EXPECT_DOUBLE_EQ(doc.scene().objects[cuboid].size.z, 0.04);
  EXPECT_DOUBLE_EQ(doc.scene().objects[ramp].size.z, 0.04);
  ASSERT_TRUE(props.applyValue("yaw", 90));  // degrees shown, radians stored
  EXPECT_DOUBLE_EQ(doc.scene().objects[ramp].pose.yaw, M_PI / 2);
  // An object and an electrode bar share only the pose.
  doc.setSelection({{ItemKind::Object, cuboid}, {ItemKind::Electrode, 0}});
  keys = props.shownKeys();
  EXPECT_EQ(keys, QStringList({"x", "y", "yaw"}));
  EXPECT_FALSE(props.applyValue("size.z", 10));
  EXPECT_TRUE(props.descriptionText().isEmpty());  // only with nothing selected
  // Nothing selected: the scene's parameters, under its description.
  doc.setSelection({});
  EXPECT_EQ(props.descriptionText().toStdString(), doc.scene().description);
  EXPECT_FALSE(props.descriptionText().isEmpty());
  ASSERT_TRUE(props.applyValue("ink.width", 3));
  EXPECT_DOUBLE_EQ(doc.scene().ink.width, 0.003);
}

TEST(SceneEditor, NewItemsLandOnTheSnapGridAndTheCursorIsReported) {
  Rig rig(ink::make_empty_scene(false));
  rig.view()->centerOn(rig.view()->mapToScene(rig.port()->rect().center()) + QPointF(1.37, 2.71));
  auto on_grid = [](double v) {
    const double k = v / SceneView::kSnapStep;
    return std::abs(k - std::round(k)) < 1e-9;
  };
  rig.view()->setSnap(true);
  rig.editor.addObject(ink::ObjectKind::Cuboid);
  const auto& o = rig.doc.scene().objects.back();
  EXPECT_TRUE(on_grid(o.pose.x) && on_grid(o.pose.y)) << o.pose.x << ", " << o.pose.y;
  rig.editor.addZone();
  // The Add palette is in the Tab order.
  int palette = 0;
  for (auto* b : rig.editor.findChildren<QToolButton*>())
    if (b->text() == "Cuboid" || b->text() == "Prism" || b->text() == "Ramp") {
      ++palette;
      EXPECT_TRUE(b->focusPolicy() & Qt::TabFocus) << b->text().toStdString();
    }
  EXPECT_EQ(palette, 3);
  // The mouse over the view reports its world point.
  std::vector<std::pair<double, double>> seen;
  QObject::connect(&rig.editor, &SceneEditor::cursorMoved,
                   [&](double x, double y) { seen.emplace_back(x, y); });
  const QPoint at = rig.view()->viewportPoint(0.3, 0.2);
  QTest::mouseMove(rig.port(), at);
  ASSERT_TRUE(test::wait_until([&] { return !seen.empty(); }, 2000));
  EXPECT_NEAR(seen.back().first, 0.3, 0.003);
  EXPECT_NEAR(seen.back().second, 0.2, 0.003);
}

TEST(SceneEditor, ValidationNamesItemsByIdAndShowsTheUnitsTheAppShows) {
  const ink::Scene s = ink::load_scene(test::scene_file("real-world-all-in-one.json"));
  const int prism = s.find_object("prism");
  ASSERT_GE(prism, 0);
  const QString f = QString("objects[%1]").arg(prism);
  EXPECT_EQ(ValidationPanel::describe(s, f + ".size[2]", "must be > 0 (got -0.004)"),
            "prism \"prism\" (" + f + ").size[2]: must be > 0 mm (got -4 mm)");
  EXPECT_EQ(ValidationPanel::describe(s, f + ".pose.yaw", "must be at most 3.14159 (got 4)"),
            "prism \"prism\" (" + f + ").pose.yaw: must be at most 180 deg (got 229.183 deg)");
  // Plain numbers stay as they are; fields outside items keep their path.
  EXPECT_EQ(ValidationPanel::describe(s, "reward.mu", "must be >= 0 (got -1)"),
            "reward.mu: must be >= 0 (got -1)");
  EXPECT_EQ(ValidationPanel::describe(s, "ink.width", "must be > 0 (got 0)"),
            "ink.width: must be > 0 mm (got 0 mm)");
  EXPECT_EQ(
      ValidationPanel::describe(s, f + ".pose", "object footprint extends outside the workspace"),
      "prism \"prism\" (" + f + ").pose: object footprint extends outside the workspace");
  // The units come from core's declaration of each item's numbers (a ramp's deck length, a
  // zone's yaw), by name for the undeclared ones (the workspace's resolution).
  const int ramp = s.find_object("ramp");
  ASSERT_GE(ramp, 0);
  const QString g = QString("objects[%1]").arg(ramp);
  EXPECT_EQ(ValidationPanel::describe(s, g + ".deck_length", "must be > 0 (got -0.01)"),
            "ramp \"ramp\" (" + g + ").deck_length: must be > 0 mm (got -10 mm)");
  EXPECT_TRUE(
      ValidationPanel::describe(s, "forbidden_zones[0].yaw", "must be at most 6.28319 (got 90)")
          .endsWith("yaw: must be at most 360 deg (got 5156.62 deg)"));
  EXPECT_EQ(ValidationPanel::describe(s, "workspace.resolution", "must be > 0 (got -0.001)"),
            "workspace.resolution: must be > 0 mm (got -1 mm)");
}

TEST(SceneEditor, AnInfeasibleCircuitIsMarkedWhereItIsCut) {
  SceneDocument doc;
  doc.reset(ink::load_scene(test::scene_file("real-world-all-in-one.json")), QString());
  LivePlanner planner;
  SceneEditor editor(&doc, &planner);
  editor.resize(1000, 760);
  editor.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&editor));
  planner.setDocument(&doc);
  ASSERT_TRUE(test::wait_until([&] { return planner.latest().planned; }, 30000));
  ASSERT_FALSE(planner.latest().plan.circuits[1].feasible);  // B is cut off in this scene
  ASSERT_TRUE(planner.latest().diagnosis[1].has_cut);
  ASSERT_TRUE(test::wait_until([&] { return !editor.view()->blockedLabels().isEmpty(); }, 5000));
  const QString label = editor.view()->blockedLabels().join("\n");
  EXPECT_TRUE(label.startsWith("B cut here by ")) << label.toStdString();
  for (const auto& b : planner.latest().diagnosis[1].blocked_by)
    EXPECT_TRUE(label.contains(QString::fromStdString(b.text()))) << b.text();
  EXPECT_FALSE(label.contains("A cut"));  // A is drawn
}

TEST(SceneEditor, ADarkPaletteKeepsTheLightStripsTextDark) {
  const QPalette before = QApplication::palette();
  QPalette dark;
  dark.setColor(QPalette::Window, QColor(40, 40, 44));
  dark.setColor(QPalette::WindowText, QColor(235, 235, 235));
  dark.setColor(QPalette::Base, QColor(30, 30, 34));
  dark.setColor(QPalette::Text, QColor(235, 235, 235));
  QApplication::setPalette(dark);
  {
    Rig rig(ink::load_scene(test::scene_file("real-world-all-in-one.json")));
    int checked = 0;
    for (auto* l : rig.editor.findChildren<QLabel*>()) {
      if (!l->parentWidget() || !l->parentWidget()->styleSheet().contains("#f4f4f0")) continue;
      l->ensurePolished();
      EXPECT_LT(l->palette().color(QPalette::WindowText).lightness(), 100);
      ++checked;
    }
    EXPECT_GE(checked, 2);
  }
  QApplication::setPalette(before);
}

TEST(SceneEditor, ATypedValueIsStoredAsTypedOrNotAtAll) {
  SceneDocument doc;
  doc.reset(ink::load_scene(test::scene_file("real-world-all-in-one.json")), QString());
  PropertiesPanel props(&doc);
  const int cuboid = doc.scene().find_object("cuboid");
  doc.setSelection({{ItemKind::Object, cuboid}});
  auto* size_x = props.findChild<NumberField*>("size.x");
  auto* x = props.findChild<NumberField*>("x");
  ASSERT_NE(size_x, nullptr);
  ASSERT_NE(x, nullptr);
  const ink::Scene before = doc.scene();
  const int commands = doc.undoStack()->count();
  auto type = [](NumberField* f, const QString& text) {
    f->setFocus();
    f->selectAll();
    QTest::keyClicks(f, text);
    QTest::keyClick(f, Qt::Key_Return);
  };
  // "-5" in size x: the minus is kept, the entry refused with its reason, nothing stored.
  type(size_x, "-5");
  EXPECT_EQ(size_x->text(), "-5");
  EXPECT_TRUE(size_x->problem().contains("-5 mm must be above 0.00 mm"))
      << size_x->problem().toStdString();
  EXPECT_TRUE(props.problemText().contains("size x: -5 mm must be above 0.00 mm"))
      << props.problemText().toStdString();
  EXPECT_DOUBLE_EQ(doc.scene().objects[cuboid].size.x, before.objects[cuboid].size.x);
  EXPECT_EQ(doc.undoStack()->count(), commands);
  // "-5000" in x is not turned into -50 or -100: refused as typed.
  type(x, "-5000");
  EXPECT_EQ(x->text(), "-5000");
  EXPECT_TRUE(x->problem().contains("-5000 mm is below the minimum 0.00 mm"))
      << x->problem().toStdString();
  EXPECT_DOUBLE_EQ(doc.scene().objects[cuboid].pose.x, before.objects[cuboid].pose.x);
  // Not a number.
  type(x, "12,5");
  EXPECT_TRUE(x->problem().contains("not a number")) << x->problem().toStdString();
  EXPECT_EQ(doc.undoStack()->count(), commands);
  // A valid entry (with or without the unit) is stored exactly and clears the mark.
  type(x, "312.5 mm");
  EXPECT_TRUE(x->problem().isEmpty());
  EXPECT_DOUBLE_EQ(doc.scene().objects[cuboid].pose.x, 0.3125);
  type(size_x, "40");
  EXPECT_DOUBLE_EQ(doc.scene().objects[cuboid].size.x, 0.04);
  EXPECT_TRUE(props.problemText().isEmpty());
  EXPECT_EQ(doc.undoStack()->count(), commands + 2);
  // Up steps by 1 mm from the stored value.
  x->setFocus();
  QTest::keyClick(x, Qt::Key_Up);
  EXPECT_DOUBLE_EQ(doc.scene().objects[cuboid].pose.x, 0.3135);
}

TEST(SceneEdit, FieldPathsNameTheirItems) {
  ItemRef r;
  ASSERT_TRUE(item_for_field("objects[12].size.x", &r));
  EXPECT_EQ(r, (ItemRef{ItemKind::Object, 12}));
  ASSERT_TRUE(item_for_field("electrodes.bars[3]", &r));
  EXPECT_EQ(r, (ItemRef{ItemKind::Electrode, 3}));
  ASSERT_TRUE(item_for_field("forbidden_zones[0].points[2]", &r));
  EXPECT_EQ(r, (ItemRef{ItemKind::Zone, 0}));
  ASSERT_TRUE(item_for_field("waste_zone.min", &r));
  EXPECT_EQ(r.kind, ItemKind::Waste);
  EXPECT_FALSE(item_for_field("objects[", &r));
  EXPECT_FALSE(item_for_field("objects[x]", &r));
  EXPECT_FALSE(item_for_field("reward.mu", &r));
  EXPECT_EQ(field_of_item({ItemKind::Zone, 2}), "forbidden_zones[2]");
}

TEST(SceneEdit, DeletingAnObjectDropsItsOracleMoves) {
  const ink::Scene s = ink::load_scene(test::scene_file("real-world-all-in-one.json"));
  ASSERT_FALSE(s.task.oracle.empty());
  const int i = s.find_object(s.task.oracle.front().object);
  const ink::Scene d = delete_items(s, {{ItemKind::Object, i}});
  EXPECT_EQ(d.objects.size(), s.objects.size() - 1);
  for (const auto& a : d.task.oracle) EXPECT_NE(a.object, s.task.oracle.front().object);
  for (const auto& is : ink::validate_scene(d))
    EXPECT_NE(is.field.rfind("task", 0), 0u) << is.field;
}

}  // namespace
}  // namespace ink::widgets
