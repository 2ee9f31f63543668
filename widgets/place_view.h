#pragma once
// The Policy tab's place side: for one decision (a pick and its transport output), the place
// heatmap of one rotation bin large (colour bar, the argmax over pixels and rotations marked,
// the gripper footprint at the pick and at the place with its yaw), the transport's query crop
// beside it, a rotation slider, and all k bins as small multiples. Every bin is read against
// the largest value of all of them (the transport's softmax is joint over pixels and bins), so
// the small multiples compare.

#include <QWidget>
#include <memory>
#include <vector>

#include "core/learning/heatmap_picture.h"

class QLabel;
class QSlider;

namespace ink::widgets {

class PolicyCanvas;

class PlaceView : public QWidget {
  Q_OBJECT
 public:
  explicit PlaceView(QWidget* parent = nullptr);

  /// Shows the place heatmaps of `out` (its pick_pixel is the pick) over `obs`; `crop` is the
  /// transport's crop side in map pixels. The rotation moves to the best bin when `toBest`.
  void setOutput(std::shared_ptr<const ink::FusedHeightmap> obs,
                 std::shared_ptr<const ink::PolicyOutput> out, int crop, bool toBest);
  /// Nothing to show; `why` is drawn in the large view.
  void clear(const QString& why);
  /// Colour scale and heat opacity over the colormap.
  void setLook(ink::HeatScale scale, double opacity);
  /// The bin of the large view.
  int rotation() const;
  void setRotation(int bin);
  /// Number of bins (the checkpoint's k); hides the small multiples beyond it.
  void setRotations(int k);

  PolicyCanvas* canvas() const { return big_; }
  PolicyCanvas* rotationCanvas(int bin) const { return small_.at(bin); }

 signals:
  /// The mouse is over map pixel (col, row) of bin `bin`; col < 0 when it left the maps.
  void hovered(int col, int row, int bin);

 private:
  void render();
  std::shared_ptr<const ink::FusedHeightmap> obs_;
  std::shared_ptr<const ink::PolicyOutput> out_;
  int crop_ = 64;
  ink::HeatScale scale_ = ink::HeatScale::Sqrt;
  double opacity_ = 0.7;
  PolicyCanvas* big_ = nullptr;
  std::vector<PolicyCanvas*> small_;
  QSlider* slider_ = nullptr;
  QLabel *rotationLabel_ = nullptr, *cropLabel_ = nullptr;
};

}  // namespace ink::widgets
