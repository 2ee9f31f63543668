#pragma once
// The Scene tab: a palette (add cuboid / prism / ramp / zone / waste zone, snap, planner,
// "Plan after oracle", oracle arrows, fit), the top view and the summary strip of the live
// plan. Its slots are the editor actions the Edit and Scene menus call.

#include <QPointer>
#include <QWidget>

#include "widgets/live_planner.h"
#include "widgets/scene_document.h"
#include "widgets/scene_view.h"

class QLabel;
class QComboBox;
class QCheckBox;

namespace ink::widgets {

class SceneEditor : public QWidget {
  Q_OBJECT
 public:
  /// An editor of `doc` showing the plans of `planner` (neither owned).
  SceneEditor(SceneDocument* doc, LivePlanner* planner, QWidget* parent = nullptr);

  SceneView* view() const { return view_; }
  /// The summary strip text.
  QString summary() const;

 public slots:
  /// Adds an object of `kind` at the centre of the visible area and selects it.
  void addObject(ink::ObjectKind kind);
  /// Adds a rectangular forbidden zone.
  void addZone();
  /// Adds the waste zone (or selects the existing one).
  void addWaste();
  /// Deletes the selected objects, zones, strokes and waste zone (electrodes stay).
  void deleteSelection();
  /// Duplicates the selected objects and zones 20 mm to the right.
  void duplicateSelection();
  /// Copies the selected objects and zones to the clipboard as scene JSON.
  void copy();
  /// Copy, then delete.
  void cut();
  /// Pastes objects and zones from scene JSON on the clipboard (offset 20 mm).
  void paste();
  /// Selects every item.
  void selectAll();
  /// Ticks "Plan after oracle" (the planner then follows the paper's episode rule).
  void setPlanAfterOracle(bool on);
  bool planAfterOracle() const;

 signals:
  /// A short message for the status bar.
  void message(const QString& text);
  /// The mouse is over world point (x, y), meters (for the status bar).
  void cursorMoved(double x, double y);
  /// The "Plan after oracle" toggle changed (toolbar or setPlanAfterOracle()).
  void planAfterOracleChanged(bool on);

 private:
  void onPlanned(const PlanOutcome& o);
  /// Where a new item goes: the visible centre, on the snap grid when Snap is on.
  ink::Vec2 newItemCentre() const;
  QPointer<SceneDocument> doc_;
  QPointer<LivePlanner> planner_;
  SceneView* view_ = nullptr;
  QLabel* summary_ = nullptr;
  QLabel* busy_ = nullptr;
  QComboBox* plannerBox_ = nullptr;
  QCheckBox* afterOracle_ = nullptr;
};

}  // namespace ink::widgets
