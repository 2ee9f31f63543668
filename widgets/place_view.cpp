#include "widgets/place_view.h"

#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPixmap>
#include <QSlider>
#include <QVBoxLayout>

#include "core/sim/pick_place.h"
#include "widgets/policy_canvas.h"

namespace ink::widgets {

PlaceView::PlaceView(QWidget* parent) : QWidget(parent) {
  auto* l = new QVBoxLayout(this);
  l->setContentsMargins(0, 0, 0, 0);
  auto* bigRow = new QHBoxLayout;
  big_ = new PolicyCanvas(this);
  bigRow->addWidget(big_, 1);
  auto* cropCol = new QVBoxLayout;
  cropLabel_ = new QLabel(this);
  cropLabel_->setFixedSize(136, 136);
  cropLabel_->setAlignment(Qt::AlignCenter);
  cropLabel_->setStyleSheet("background: #343438");
  cropCol->addWidget(new QLabel("query crop", this));
  cropCol->addWidget(cropLabel_);
  cropCol->addStretch(1);
  bigRow->addLayout(cropCol);
  l->addLayout(bigRow, 3);
  auto* rotRow = new QHBoxLayout;
  rotRow->addWidget(new QLabel("Rotation:", this));
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setRange(0, 7);
  slider_->setPageStep(1);
  slider_->setToolTip("the rotation bin shown large (place yaw = pick yaw + bin angle)");
  rotationLabel_ = new QLabel("bin 0", this);
  rotationLabel_->setMinimumWidth(150);
  rotRow->addWidget(slider_, 1);
  rotRow->addWidget(rotationLabel_);
  l->addLayout(rotRow);
  auto* grid = new QGridLayout;
  grid->setSpacing(3);
  for (int b = 0; b < 8; ++b) {
    auto* c = new PolicyCanvas(this);
    c->setMinimumSize(100, 76);
    c->setToolTip("click to show this rotation large");
    grid->addWidget(c, b / 4, b % 4);
    small_.push_back(c);
    connect(c, &PolicyCanvas::clicked, this, [this, b](int, int) { setRotation(b); });
    connect(c, &PolicyCanvas::hovered, this,
            [this, b](int col, int row) { emit hovered(col, row, b); });
  }
  l->addLayout(grid, 2);
  connect(slider_, &QSlider::valueChanged, this, &PlaceView::render);
  connect(big_, &PolicyCanvas::hovered, this,
          [this](int col, int row) { emit hovered(col, row, rotation()); });
  clear("load a checkpoint to see the heatmaps");
}

void PlaceView::setOutput(std::shared_ptr<const ink::FusedHeightmap> obs,
                          std::shared_ptr<const ink::PolicyOutput> out, int crop, bool toBest) {
  obs_ = std::move(obs);
  out_ = std::move(out);
  crop_ = crop;
  if (toBest && out_) {
    QSignalBlocker block(slider_);
    slider_->setValue(out_->place_bin);
  }
  render();
}

void PlaceView::clear(const QString& why) {
  out_.reset();
  big_->setTitle(why);
  render();
}

void PlaceView::setLook(ink::HeatScale scale, double opacity) {
  scale_ = scale;
  opacity_ = opacity;
  render();
}

int PlaceView::rotation() const {
  return slider_->value();
}

void PlaceView::setRotation(int bin) {
  slider_->setValue(bin);
}

void PlaceView::setRotations(int k) {
  slider_->setRange(0, k - 1);
  for (int b = 0; b < int(small_.size()); ++b) small_[b]->setVisible(b < k);
}

void PlaceView::render() {
  const int b = rotation();
  const int k = out_ ? int(out_->place.size()) : 0;
  if (!out_ || !obs_ || b >= k) {
    rotationLabel_->setText(QString("bin %1").arg(b));
    big_->setPicture({}, 0, 0);
    big_->setMarkers({}, {});
    big_->setColourBar(false);
    for (auto* c : small_) c->setPicture({}, 0, 0), c->setMarkers({}, {}), c->setTitle({});
    cropLabel_->clear();
    return;
  }
  const ink::PolicyOutput& o = *out_;
  const double angle = ink::bin_angle(b, k);
  rotationLabel_->setText(
      QString("bin %1: %2%3").arg(b).arg(degrees(angle)).arg(b == o.place_bin ? " (best)" : ""));
  const float mx = ink::heat_max(o.place);
  const int cols = o.place[b].cols, rows = o.place[b].rows;
  const double res = obs_->resolution * obs_->cols / cols;  // meters per map pixel
  const double reach = ink::PickPlaceParams{}.finger_reach / res;
  big_->setPicture(toImage(ink::heat_over_colormap(*obs_, o.place[b], mx, scale_, opacity_)), cols,
                   rows);
  big_->setTitle(QString("place heatmap, rotation bin %1 (%2)").arg(b).arg(degrees(angle)));
  big_->setColourBar(true, scale_, mx);
  // The best place of this bin, the gripper there at the pick's yaw turned by the bin angle.
  const ink::Pixel best = ink::top_pixels(o.place[b], 1).front().pixel;
  std::vector<PolicyCanvas::Marker> marks = {
      {pixelCentre(o.pick_pixel), kChosenColour, "pick", true},
      b == o.place_bin
          ? PolicyCanvas::Marker{pixelCentre(o.place_pixel), kPlaceColour, "argmax"}
          : PolicyCanvas::Marker{pixelCentre(best), QColor(255, 255, 255), "best in bin"}};
  big_->setMarkers(marks, {{pixelCentre(o.pick_pixel), o.action.pick.yaw, reach, kChosenColour},
                           {pixelCentre(best), o.action.pick.yaw + angle, reach, kPlaceColour}});
  for (int i = 0; i < int(small_.size()) && i < k; ++i) {
    // Thumbnails at the map's own resolution (they are shown small).
    small_[i]->setPicture(toImage(ink::heat_over_colormap(*obs_, o.place[i], mx, scale_, opacity_,
                                                          obs_->cols / cols)),
                          cols, rows);
    small_[i]->setTitle(
        QString("%1%2: %3").arg(i == b ? "\u25b6 " : "").arg(i).arg(degrees(ink::bin_angle(i, k))));
    std::vector<PolicyCanvas::Marker> m;
    if (i == o.place_bin) m.push_back({pixelCentre(o.place_pixel), kPlaceColour, {}});
    small_[i]->setMarkers(m, {});
  }
  const QImage q = toImage(ink::query_crop(*obs_, obs_->cols / cols, o.pick_pixel, crop_, angle));
  cropLabel_->setPixmap(QPixmap::fromImage(q).scaled(cropLabel_->size() - QSize(8, 8),
                                                     Qt::KeepAspectRatio, Qt::FastTransformation));
  cropLabel_->setToolTip(
      QString("the transport's query: %1 x %1 map pixels around the pick, turned by %2 (bin %3), "
              "+y up")
          .arg(crop_)
          .arg(degrees(angle))
          .arg(b));
}

}  // namespace ink::widgets
