#pragma once
// One heatmap picture of the Policy tab: a picture of the workspace (+y up, any resolution)
// covering a map of cols x rows pixels, scaled to fit its area with the aspect kept (whole
// screen pixels per picture pixel when it can), with markers and gripper footprints in map
// pixels, an optional colour bar labelled in probabilities, and the map pixel under the mouse.

#include <QColor>
#include <QImage>
#include <QPointF>
#include <QString>
#include <QWidget>
#include <vector>

#include "core/learning/heatmap_picture.h"

namespace ink::widgets {

/// Colours of the Policy tab's marks: the argmax pick, a chosen pick, the place.
inline const QColor kPickColour(0, 230, 255), kChosenColour(255, 80, 255),
    kPlaceColour(80, 255, 120);
/// A core picture as a QImage (a copy).
QImage toImage(const ink::RgbImage& picture);
/// Map coordinates of the centre of pixel p.
inline QPointF pixelCentre(ink::Pixel p) {
  return {p.col + 0.5, p.row + 0.5};
}
/// World position (m) of the centre of map pixel p, for maps of `resolution` m per pixel.
QPointF pixelWorld(ink::Pixel p, double resolution);
/// An angle in whole degrees ("45°").
QString degrees(double radians);

class PolicyCanvas : public QWidget {
  Q_OBJECT
 public:
  /// A cross (or a ring) at a map point, with an optional label.
  struct Marker {
    QPointF at;  ///< map pixels, (col + 0.5, row + 0.5) is a pixel's centre, y up
    QColor colour;
    QString label;
    bool ring = false;
  };
  /// The two-finger gripper seen from above: the fingertips +/- reach across `yaw`.
  struct Footprint {
    QPointF at;    ///< map pixels
    double yaw;    ///< radians, counter-clockwise from +x
    double reach;  ///< map pixels from the centre to each fingertip
    QColor colour;
  };

  explicit PolicyCanvas(QWidget* parent = nullptr);
  /// The picture (row 0 at the top, +y up) and the map it shows (cols x rows pixels).
  void setPicture(const QImage& picture, int cols, int rows);
  void setMarkers(const std::vector<Marker>& markers, const std::vector<Footprint>& footprints);
  /// A colour bar at the right edge for maps read on `scale` with largest value `max`.
  void setColourBar(bool show, ink::HeatScale scale = ink::HeatScale::Linear, double max = 1);
  /// A title drawn in the top-left corner.
  void setTitle(const QString& title);
  /// Widget point at the centre of map pixel (col, row) (tests, synthesized clicks).
  QPoint widgetPoint(int col, int row) const;
  /// The map pixel under widget point `p`; false outside the picture.
  bool mapPixel(QPointF p, int* col, int* row) const;
  const QImage& picture() const { return picture_; }

 signals:
  /// The mouse is over map pixel (col, row); col < 0 when it left the picture.
  void hovered(int col, int row);
  /// Left click on map pixel (col, row).
  void clicked(int col, int row);

 protected:
  void paintEvent(QPaintEvent*) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void leaveEvent(QEvent*) override;

 private:
  QRectF target() const;
  QPointF toWidget(QPointF map) const;
  QImage picture_;
  int cols_ = 0, rows_ = 0;
  std::vector<Marker> markers_;
  std::vector<Footprint> footprints_;
  bool bar_ = false;
  ink::HeatScale scale_ = ink::HeatScale::Linear;
  double max_ = 1;
  QString title_;
};

}  // namespace ink::widgets
