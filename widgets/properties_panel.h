#pragma once
// Properties of the selected items (or of the scene when nothing is selected): every field
// with its unit, millimetres and degrees shown, SI stored. An edited value is applied to every
// selected item that has the field, as one undo command. A typed value outside the field's
// range (or not a number) is never stored: it stays shown, marked, with the reason below.

#include <QPointer>
#include <QWidget>
#include <functional>
#include <vector>

#include "widgets/scene_document.h"

class QFormLayout;
class QLabel;

namespace ink::widgets {

/// One editable number of an item: how to show it and how to read and write it (SI).
struct PropertyField {
  enum class Unit { Millimetre, Degree, Plain, Bool };
  QString key;    ///< stable name, shared by the kinds that have the field ("x", "size.z")
  QString label;  ///< shown name
  Unit unit = Unit::Millimetre;
  double min = -1e9, max = 1e9;  ///< in the units shown (mm, degrees)
  bool minExclusive = false;     ///< only values above min
  std::function<double(const ink::Scene&, const ItemRef&)> get;
  std::function<void(ink::Scene&, const ItemRef&, double)> set;
};

/// The fields of an item (scene-wide fields when `item` is null).
std::vector<PropertyField> fields_of(const ink::Scene& scene, const ItemRef* item);

class PropertiesPanel : public QWidget {
  Q_OBJECT
 public:
  explicit PropertiesPanel(SceneDocument* doc, QWidget* parent = nullptr);
  /// Sets field `key` of every selected item (or the scene) to `value` in display units
  /// (mm, degrees) as one command; false when the field is not shown (not common to the
  /// whole selection).
  bool applyValue(const QString& key, double displayValue);
  /// The keys of the fields now shown.
  QStringList shownKeys() const;
  /// The entries not applied, one line each ("size x: -5 mm is below the minimum 1 mm - not
  /// applied"); empty when every field holds a stored value.
  QString problemText() const;
  /// The scene's description, shown while nothing is selected (empty otherwise).
  QString descriptionText() const;

 private:
  void rebuild();
  void refresh();
  void showProblems();
  QPointer<SceneDocument> doc_;
  QFormLayout* form_ = nullptr;
  QLabel* title_ = nullptr;
  QLabel* problems_ = nullptr;
  QLabel* description_ = nullptr;
  std::vector<PropertyField> fields_;
  std::vector<QWidget*> editors_;
  QString layoutKey_;
};

}  // namespace ink::widgets
