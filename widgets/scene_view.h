#pragma once
// Top view of the workspace (QGraphicsView) at true scale: millimetre grid and rulers, +y up,
// electrodes with polarity marks, objects by kind, zones, waste zone, ink, planned circuits and
// oracle moves. Mouse and keys edit the scene through the document's commands: click,
// Ctrl+click and rubber band select; drag moves (one merged command); the round handle and
// Q/E rotate (15 degrees, Shift 1 degree); arrow keys nudge 1 mm (Shift 10 mm).

#include <QGraphicsView>
#include <QPointer>
#include <QRubberBand>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "widgets/live_planner.h"
#include "widgets/scene_document.h"

namespace ink::widgets {

class SceneView : public QGraphicsView {
  Q_OBJECT
 public:
  /// A view of `doc` (not owned).
  explicit SceneView(SceneDocument* doc, QWidget* parent = nullptr);

  /// Draws the circuits of a planning outcome (A red, B blue); an unplanned one clears them.
  void setPlan(const PlanOutcome& outcome);
  /// The "cut here" labels of infeasible circuits now drawn ("B cut here by prism, ..."): each
  /// blocked circuit's electrodes are ringed, what cuts it outlined and the cut's narrowest
  /// place crossed, from the plan's diagnosis.
  QStringList blockedLabels() const;
  /// Snap moves to a 5 mm grid and handle rotations to 15 degrees.
  void setSnap(bool on) { snap_ = on; }
  bool snap() const { return snap_; }
  /// Draw the oracle's moves as arrows from the object to its place pose.
  void setShowOracle(bool on);
  bool showOracle() const { return showOracle_; }
  /// Fits the whole workspace into the view.
  void fitWorkspace();
  /// 1 mm of the scene is 1 mm on the screen (from the screen's physical DPI).
  void trueScale();
  /// Viewport coordinates (pixels) of a world point in meters.
  QPoint viewportPoint(double x, double y) const;
  /// World point (meters) under viewport pixel `p`.
  ink::Vec2 worldPoint(const QPoint& p) const;
  /// World point (meters) at the centre of the visible area.
  ink::Vec2 visibleCentre() const;
  /// Paths currently drawn (for tests): the circuit's polyline in meters, empty if none.
  const std::vector<ink::Vec3>& drawnPath(ink::CircuitId c) const {
    return paths_[static_cast<int>(c)];
  }

  /// Grid step of snapping, meters.
  static constexpr double kSnapStep = 0.005;
  /// Width of the rulers, pixels.
  static constexpr int kRuler = 22;

 signals:
  /// The mouse is over world point (x, y) meters.
  void cursorMoved(double x, double y);

 protected:
  void drawBackground(QPainter* painter, const QRectF& rect) override;
  void drawForeground(QPainter* painter, const QRectF& rect) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;
  void scrollContentsBy(int dx, int dy) override;
  void showEvent(QShowEvent* e) override;

 private:
  enum class Gesture { None, Move, Rotate, Band, Pan };
  void rebuild();
  /// Rebuilds the items of layer `key` with `build` when `sig` differs from last time.
  void layer(const std::string& key, const std::string& sig, const std::function<void()>& build);
  void scheduleRebuild();
  void addItemGraphics(const ItemRef& ref);
  void addPaths();
  void addOracle();
  void addBlocked();
  void addHandle();
  bool hitTest(const QPoint& p, ItemRef* ref, bool* handle) const;
  void nudge(double dx, double dy, bool repeat);
  void rotateBy(double dyaw, bool repeat);

  QPointer<SceneDocument> doc_;
  QGraphicsScene scene_;
  bool snap_ = true;
  bool showOracle_ = true;
  bool fitted_ = false;
  PlanOutcome plan_;
  std::vector<ink::Vec3> paths_[2];
  std::vector<std::vector<ink::Vec2>> ghosts_;  ///< object outlines after the oracle

  Gesture gesture_ = Gesture::None;
  QPoint pressView_;
  QPointF pressScene_;
  ink::Scene pressSceneSpec_;
  std::vector<ItemRef> dragItems_;
  ink::Vec2 anchor_;
  double anchorYaw_ = 0;
  int mergeKey_ = 0;
  int keyMergeKey_ = 0;
  QRubberBand* band_ = nullptr;
  bool rebuildQueued_ = false;
  struct Layer {
    std::string sig;
    QList<QGraphicsItem*> items;  ///< top-level items (children go with them)
  };
  std::map<std::string, Layer> layers_;
  std::set<std::string> seen_;
  QList<ItemRef> bandBase_;
};

}  // namespace ink::widgets
