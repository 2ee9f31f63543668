#include "widgets/policy_canvas.h"

#include <QMouseEvent>
#include <QPainter>
#include <algorithm>
#include <cmath>

namespace ink::widgets {
namespace {

constexpr int kBarWidth = 74;     ///< room for the colour bar and its labels
constexpr int kTitleHeight = 16;  ///< the title's strip above the picture

}  // namespace

QImage toImage(const ink::RgbImage& im) {
  return QImage(im.rgb.data(), im.width, im.height, im.width * 3, QImage::Format_RGB888).copy();
}

QPointF pixelWorld(ink::Pixel p, double resolution) {
  ink::LearnImage grid;  // its pixel <-> world rule, on a map of this resolution
  grid.resolution = resolution;
  double x = 0, y = 0;
  grid.world_of(p, &x, &y);
  return {x, y};
}

QString degrees(double radians) {
  return QString::number(radians * 180 / M_PI, 'f', 0) + "\u00b0";
}

PolicyCanvas::PolicyCanvas(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setMinimumSize(120, 90);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void PolicyCanvas::setPicture(const QImage& picture, int cols, int rows) {
  picture_ = picture;
  cols_ = cols;
  rows_ = rows;
  update();
}

void PolicyCanvas::setMarkers(const std::vector<Marker>& markers,
                              const std::vector<Footprint>& footprints) {
  markers_ = markers;
  footprints_ = footprints;
  update();
}

void PolicyCanvas::setColourBar(bool show, ink::HeatScale scale, double max) {
  bar_ = show;
  scale_ = scale;
  max_ = max;
  update();
}

void PolicyCanvas::setTitle(const QString& title) {
  title_ = title;
  update();
}

QRectF PolicyCanvas::target() const {
  if (picture_.isNull()) return {};
  const QRectF area = QRectF(rect()).adjusted(2, title_.isEmpty() ? 2 : kTitleHeight + 2,
                                              -(bar_ ? kBarWidth : 2), -2);
  const QSizeF pic(picture_.size());
  // Whole screen pixels per picture pixel when at least two fit, else fit exactly.
  const double k = std::floor(std::min(area.width() / pic.width(), area.height() / pic.height()));
  const QSizeF size = k >= 2 ? pic * k : pic.scaled(area.size(), Qt::KeepAspectRatio);
  return QRectF(std::floor(area.center().x() - size.width() / 2),
                std::floor(area.center().y() - size.height() / 2), size.width(), size.height());
}

QPointF PolicyCanvas::toWidget(QPointF map) const {
  const QRectF t = target();
  return {t.left() + map.x() / cols_ * t.width(), t.bottom() - map.y() / rows_ * t.height()};
}

QPoint PolicyCanvas::widgetPoint(int col, int row) const {
  return toWidget(QPointF(col + 0.5, row + 0.5)).toPoint();
}

bool PolicyCanvas::mapPixel(QPointF p, int* col, int* row) const {
  const QRectF t = target();
  if (cols_ <= 0 || !t.contains(p)) return false;
  *col = std::clamp(int(std::floor((p.x() - t.left()) / t.width() * cols_)), 0, cols_ - 1);
  *row = std::clamp(int(std::floor((t.bottom() - p.y()) / t.height() * rows_)), 0, rows_ - 1);
  return true;
}

void PolicyCanvas::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(52, 52, 56));
  if (picture_.isNull()) {
    p.setPen(QColor(190, 190, 190));
    p.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap, title_);
    return;
  }
  const QRectF t = target();
  p.drawImage(t, picture_);
  p.setPen(QColor(150, 150, 150));
  p.drawRect(t.adjusted(-0.5, -0.5, 0.5, 0.5));
  p.setRenderHint(QPainter::Antialiasing);
  const double px = t.width() / std::max(1, cols_);  // screen pixels per map pixel
  for (const Footprint& f : footprints_) {
    const QPointF c = toWidget(f.at);
    // Across the yaw (where the fingertips are) and along it, in screen coordinates (y down).
    const QPointF across(-std::sin(f.yaw) * f.reach * px, -std::cos(f.yaw) * f.reach * px);
    const QPointF along = QPointF(std::cos(f.yaw), -std::sin(f.yaw)) * (0.35 * f.reach * px);
    p.setPen(QPen(f.colour, 1.5, Qt::DashLine));
    p.drawLine(c - across, c + across);
    p.setPen(QPen(f.colour, 4, Qt::SolidLine, Qt::RoundCap));
    for (const QPointF& tip : {c - across, c + across}) p.drawLine(tip - along, tip + along);
    p.setPen(QPen(f.colour, 1.5));
    p.drawEllipse(c, 3, 3);
  }
  QFont small = font();
  small.setPointSize(8);
  p.setFont(small);
  for (const Marker& m : markers_) {
    const QPointF c = toWidget(m.at);
    p.setPen(QPen(QColor(0, 0, 0, 160), 4));
    if (m.ring) {
      p.drawEllipse(c, 6, 6);
      p.setPen(QPen(m.colour, 2));
      p.drawEllipse(c, 6, 6);
    } else {
      for (int pass = 0; pass < 2; ++pass) {
        p.drawLine(c - QPointF(8, 0), c + QPointF(8, 0));
        p.drawLine(c - QPointF(0, 8), c + QPointF(0, 8));
        p.setPen(QPen(m.colour, 2));
      }
    }
  }
  // Labels, the last marker's first (it is drawn on top); one that would overlap a label
  // already drawn is left out, so neighbouring top picks stay readable.
  std::vector<QPointF> placed;
  for (auto it = markers_.rbegin(); it != markers_.rend(); ++it) {
    const QPointF c = toWidget(it->at);
    const bool crowded = std::any_of(placed.begin(), placed.end(), [&](const QPointF& q) {
      return std::abs(q.x() - c.x()) < 14 && std::abs(q.y() - c.y()) < 12;
    });
    if (it->label.isEmpty() || crowded) continue;
    placed.push_back(c);
    p.setPen(Qt::black);
    p.drawText(c + QPointF(9, -6), it->label);
    p.setPen(it->colour);
    p.drawText(c + QPointF(8, -7), it->label);
  }
  if (!title_.isEmpty()) {  // in its strip above the picture
    const QRectF tr(t.left(), t.top() - kTitleHeight - 1, width() - t.left(), kTitleHeight);
    p.setPen(QColor(235, 235, 235));
    p.drawText(tr, Qt::AlignLeft | Qt::AlignVCenter,
               QFontMetrics(small).elidedText(title_, Qt::ElideRight, int(tr.width())));
  }
  if (bar_) {
    const QRectF br(width() - kBarWidth + 8, t.top() + 6, 14, std::max(20.0, t.height() - 26));
    QImage bar(1, 256, QImage::Format_RGB32);
    for (int i = 0; i < 256; ++i) {
      std::uint8_t c[3];
      ink::heat_color((255 - i) / 255.0, c);
      bar.setPixel(0, i, qRgb(c[0], c[1], c[2]));
    }
    p.drawImage(br, bar);
    p.setPen(QColor(220, 220, 220));
    p.drawRect(br);
    for (int i = 0; i <= 4; ++i) {
      const double level = 1 - i / 4.0;
      const double y = br.top() + br.height() * i / 4.0;
      p.drawLine(QPointF(br.right(), y), QPointF(br.right() + 4, y));
      const double v = ink::heat_probability(level, max_, scale_);
      p.drawText(QPointF(br.right() + 6, y + 4), QString::number(v, 'g', 2));
    }
    p.drawText(QRectF(br.left() - 8, br.bottom() + 2, kBarWidth, 14), Qt::AlignLeft,
               ink::to_string(scale_));
  }
}

void PolicyCanvas::mouseMoveEvent(QMouseEvent* e) {
  int c = 0, r = 0;
  if (mapPixel(e->position(), &c, &r))
    emit hovered(c, r);
  else
    emit hovered(-1, -1);
}

void PolicyCanvas::mousePressEvent(QMouseEvent* e) {
  int c = 0, r = 0;
  if (e->button() == Qt::LeftButton && mapPixel(e->position(), &c, &r)) emit clicked(c, r);
}

void PolicyCanvas::leaveEvent(QEvent*) {
  emit hovered(-1, -1);
}

}  // namespace ink::widgets
