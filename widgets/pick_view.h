#pragma once
// The Policy tab's pick side: the observation's colormap with the pick heatmap (the attention
// softmax, the paper's V_pick) over it, its colour bar, the argmax and the next four distinct
// picks (peaks at least 20 mm apart, ink::top_peaks) marked, the gripper footprint at the pick
// shown, and those five listed with their probabilities. A click on the map or the list chooses
// a pick.

#include <QWidget>
#include <memory>

#include "core/learning/heatmap_picture.h"

class QListWidget;
class QPushButton;

namespace ink::widgets {

class PolicyCanvas;

class PickView : public QWidget {
  Q_OBJECT
 public:
  explicit PickView(QWidget* parent = nullptr);
  /// The observation (null: none) and its name; the heatmap waits for setOutput.
  void setObservation(std::shared_ptr<const ink::FusedHeightmap> obs, const QString& what);
  /// The output shown (null: the bare colormap); `argmax` is the decision's pick pixel.
  void setOutput(std::shared_ptr<const ink::PolicyOutput> out, ink::Pixel argmax);
  /// Colour scale and heat opacity over the colormap.
  void setLook(ink::HeatScale scale, double opacity);
  PolicyCanvas* canvas() const { return canvas_; }

 signals:
  /// A pick was chosen: a click on the map or on a listed pick.
  void pickChosen(int col, int row);
  /// "Use argmax pick".
  void argmaxRequested();
  /// The mouse is over map pixel (col, row); col < 0 when it left the map.
  void hovered(int col, int row);

 private:
  void render();
  std::shared_ptr<const ink::FusedHeightmap> obs_;
  std::shared_ptr<const ink::PolicyOutput> out_;
  ink::Pixel argmax_;
  QString what_;
  ink::HeatScale scale_ = ink::HeatScale::Sqrt;
  double opacity_ = 0.7;
  PolicyCanvas* canvas_ = nullptr;
  QListWidget* top_ = nullptr;
  QPushButton* argmaxButton_ = nullptr;
};

}  // namespace ink::widgets
