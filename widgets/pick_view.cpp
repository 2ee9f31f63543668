#include "widgets/pick_view.h"

#include <QHBoxLayout>
#include <QListWidget>
#include <QPushButton>
#include <QVBoxLayout>

#include "core/sim/pick_place.h"
#include "widgets/policy_canvas.h"

namespace ink::widgets {
namespace {

constexpr int kTop = 5;

}  // namespace

PickView::PickView(QWidget* parent) : QWidget(parent) {
  auto* l = new QVBoxLayout(this);
  l->setContentsMargins(0, 0, 0, 0);
  canvas_ = new PolicyCanvas(this);
  canvas_->setToolTip("click a pixel to see the place heatmaps for a pick there");
  l->addWidget(canvas_, 1);
  auto* row = new QHBoxLayout;
  top_ = new QListWidget(this);
  top_->setMaximumHeight(100);
  top_->setToolTip(
      "the five most probable distinct picks (peaks at least 20 mm apart); click one to see its "
      "place heatmaps");
  argmaxButton_ = new QPushButton("Use argmax pick", this);
  row->addWidget(top_, 1);
  row->addWidget(argmaxButton_, 0, Qt::AlignTop);
  l->addLayout(row);
  connect(canvas_, &PolicyCanvas::clicked, this, &PickView::pickChosen);
  connect(canvas_, &PolicyCanvas::hovered, this, &PickView::hovered);
  connect(top_, &QListWidget::itemClicked, this, [this](QListWidgetItem* it) {
    emit pickChosen(it->data(Qt::UserRole).toInt(), it->data(Qt::UserRole + 1).toInt());
  });
  connect(argmaxButton_, &QPushButton::clicked, this, &PickView::argmaxRequested);
  render();
}

void PickView::setObservation(std::shared_ptr<const ink::FusedHeightmap> obs, const QString& what) {
  obs_ = std::move(obs);
  what_ = what;
  out_.reset();
  render();
}

void PickView::setOutput(std::shared_ptr<const ink::PolicyOutput> out, ink::Pixel argmax) {
  out_ = std::move(out);
  argmax_ = argmax;
  render();
}

void PickView::setLook(ink::HeatScale scale, double opacity) {
  scale_ = scale;
  opacity_ = opacity;
  render();
}

void PickView::render() {
  const ink::Heatmap none;
  const ink::Heatmap& m = out_ ? out_->pick : none;
  top_->clear();
  argmaxButton_->setEnabled(false);
  if (!obs_) {
    canvas_->setPicture({}, 0, 0);
    canvas_->setTitle("no observation");
    canvas_->setMarkers({}, {});
    canvas_->setColourBar(false);
    return;
  }
  canvas_->setPicture(
      toImage(ink::heat_over_colormap(*obs_, m, ink::heat_max(m), scale_, out_ ? opacity_ : 0)),
      out_ ? m.cols : obs_->cols, out_ ? m.rows : obs_->rows);
  canvas_->setTitle(out_ ? "pick heatmap (attention)" : what_);
  canvas_->setColourBar(out_ != nullptr, scale_, ink::heat_max(m));
  if (!out_) {
    canvas_->setMarkers({}, {});
    return;
  }
  // The top picks (ranks 2..5 as rings, the argmax as a cross), the chosen pick, the gripper.
  std::vector<PolicyCanvas::Marker> marks;
  const double res = obs_->resolution * obs_->cols / m.cols;  // meters per map pixel
  // Distinct picks: peaks at least a finger width (20 mm) apart, not five pixels of one blob.
  const auto best = ink::top_peaks(m, kTop, std::max(2.0, 0.02 / res));
  for (int i = int(best.size()) - 1; i >= 0; --i)
    marks.push_back({pixelCentre(best[i].pixel), i == 0 ? kPickColour : QColor(255, 255, 255),
                     QString::number(i + 1), i > 0});
  for (int i = 0; i < int(best.size()); ++i) {
    const QPointF w = pixelWorld(best[i].pixel, res);
    auto* it = new QListWidgetItem(QString("%1.  pixel (%2, %3)   x %4, y %5 mm   p = %6")
                                       .arg(i + 1)
                                       .arg(best[i].pixel.col)
                                       .arg(best[i].pixel.row)
                                       .arg(w.x() * 1000, 0, 'f', 1)
                                       .arg(w.y() * 1000, 0, 'f', 1)
                                       .arg(best[i].p, 0, 'g', 3));
    it->setData(Qt::UserRole, best[i].pixel.col);
    it->setData(Qt::UserRole + 1, best[i].pixel.row);
    top_->addItem(it);
  }
  const ink::Pixel pick = out_->pick_pixel;
  const bool chosen = pick.col != argmax_.col || pick.row != argmax_.row;
  if (chosen) marks.push_back({pixelCentre(pick), kChosenColour, "chosen"});
  argmaxButton_->setEnabled(chosen);
  canvas_->setMarkers(
      marks, {{pixelCentre(pick), out_->action.pick.yaw, ink::PickPlaceParams{}.finger_reach / res,
               chosen ? kChosenColour : kPickColour}});
}

}  // namespace ink::widgets
