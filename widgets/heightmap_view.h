#pragma once
// The Heightmap tab: what the robot sees, on the 320 x 240 grid at true pixel size (wheel
// zooms, drag pans, +y up). Sources: the exact terrain of the scene (core's build_terrain),
// the fused heightmap of a simulated observation with or without depth noise (core's
// Observer, on a worker thread), or a capture folder (core's load_capture + HeightmapFusion).
// Layers: height with a colour bar in mm, colormap, labels, cost map of circuit A or B, and the
// difference fused - exact; the planned paths on top; a hover readout; the camera images below.

#include <QImage>
#include <QPointer>
#include <QTimer>
#include <QWidget>
#include <memory>
#include <optional>

#include "core/perception/heightmap_fusion.h"
#include "core/perception/rgbd_image.h"
#include "core/terrain/terrain.h"
#include "widgets/job_runner.h"
#include "widgets/live_planner.h"
#include "widgets/scene_document.h"

class QComboBox;
class QCheckBox;
class QLabel;
class QHBoxLayout;

namespace ink::widgets {

/// The image area: draws a grid image with zoom and pan, reports the pixel under the mouse.
class HeightmapCanvas : public QWidget {
  Q_OBJECT
 public:
  explicit HeightmapCanvas(QWidget* parent = nullptr);
  /// Image of the grid with row 0 at the bottom (already flipped), and the colour bar.
  void setImage(const QImage& image, const QString& barTitle, double barMin, double barMax,
                const QImage& bar);
  /// Paths to draw in grid pixel coordinates (col + 0.5, row + 0.5).
  void setPaths(const std::vector<QPolygonF>& paths);
  /// Widget point at the centre of grid pixel (col, row).
  QPoint widgetPoint(int col, int row) const;
  /// Zoom factor (1 = one screen pixel per grid pixel).
  double zoom() const { return zoom_; }
  void setZoom(double z);
  /// The grid image shown (row 0 at the bottom).
  const QImage& image() const { return image_; }

 signals:
  /// The mouse is over grid pixel (col, row); col < 0 when it left the grid.
  void hovered(int col, int row);

 protected:
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void leaveEvent(QEvent*) override;

 private:
  QPointF origin() const;
  QImage image_, bar_;
  QString barTitle_;
  double barMin_ = 0, barMax_ = 1;
  std::vector<QPolygonF> paths_;
  double zoom_ = 2;
  QPointF pan_;
  QPoint last_;
  bool dragging_ = false;
};

class HeightmapView : public QWidget {
  Q_OBJECT
 public:
  enum class Source { Exact, Fused, FusedNoisy, Capture };
  enum class Layer { Height, Colormap, Labels, CostA, CostB, Difference };
  /// The names of the sources and layers (`inkstudio --heightmap SOURCE:LAYER`): exact, fused,
  /// noisy; height, colormap, labels, costa, costb, difference. False for any other name.
  static bool sourceByName(const QString& name, Source* out);
  static bool layerByName(const QString& name, Layer* out);

  HeightmapView(SceneDocument* doc, LivePlanner* planner, QWidget* parent = nullptr);
  ~HeightmapView() override;

  /// Chooses the source (Fused / FusedNoisy start an observation on the worker thread).
  void setSource(Source s);
  /// Loads a capture folder through core and shows its fusion; false with a message on error.
  bool loadCapture(const QString& dir);
  void setLayer(Layer l);
  /// The hover readout for pixel (col, row), as the label under the image shows it.
  QString readout(int col, int row) const;
  /// The readout label's current text.
  QString readoutText() const;
  /// The line above the image: the layer's legend (cost maps, difference), else the source's
  /// state (fusion, capture).
  QString statusText() const;
  /// The canvas (for tests: synthesized hover).
  HeightmapCanvas* canvas() const { return canvas_; }
  /// The exact terrain of the current scene.
  const ink::Terrain& terrain() const { return terrain_; }
  /// The fused heightmap shown (null until an observation or capture arrived).
  const ink::FusedHeightmap* fused() const { return fused_ ? &*fused_ : nullptr; }
  /// True while an observation is being computed.
  bool observing() const { return observing_; }

 signals:
  /// An observation finished (or failed) and is shown.
  void observationReady();

 private:
  void setSourceStatus(const QString& text);
  void showEvent(QShowEvent* e) override;
  void sceneChanged();
  void refreshNow();
  /// The scene shown: the document's, or, when the latest plan is of the paper's episode after
  /// the oracle's moves, the layout circuit B was planned on (the final one, A's ink on it).
  const ink::Scene& shownScene() const;
  void observe();
  void render();
  void showCameras();
  QPointer<SceneDocument> doc_;
  QPointer<LivePlanner> planner_;
  HeightmapCanvas* canvas_ = nullptr;
  QComboBox* source_ = nullptr;
  QComboBox* layer_ = nullptr;
  QCheckBox* paths_ = nullptr;
  QLabel* readout_ = nullptr;
  QLabel* status_ = nullptr;
  QString sourceStatus_;  ///< the source's state (fusion, capture), shown for plain layers
  QHBoxLayout* strip_ = nullptr;
  QTimer debounce_;
  QTimer coalesce_;  ///< terrain + image rebuilt at most every 30 ms, only while visible
  bool dirty_ = true;
  bool shownAfterOracle_ = false;  ///< terrain_ is of the layout after the oracle's moves
  ink::Terrain terrain_;
  std::optional<ink::FusedHeightmap> fused_;
  std::vector<ink::RgbdImage> images_;
  std::vector<QString> cameraNames_;
  QString captureDir_;
  bool observing_ = false;
  JobRunner jobs_{JobRunner::Mode::NewestWins};  ///< observations (the newest request wins)
};

}  // namespace ink::widgets
