#pragma once
// Problems of the scene (core's validate_scene, rerun by the document on every change) and of
// a file that failed to load, each with its JSON path. A scene problem names its item the way
// the app does (prism "prism" (objects[3]).pose.x) and gives lengths in mm and angles in
// degrees, as the Properties dock shows them. Clicking one selects its item.

#include <QPointer>
#include <QWidget>
#include <vector>

#include "widgets/scene_document.h"

class QListWidget;
class QLabel;

namespace ink::widgets {

class ValidationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ValidationPanel(SceneDocument* doc, QWidget* parent = nullptr);
  /// Shows the errors of a file that did not load (kept until the next successful load or
  /// the next edit of the open document).
  void showLoadErrors(const QString& file, const std::vector<ink::SceneIssue>& issues);
  /// Lines now listed ("file:json.path: reason" or "error item (json.path): reason").
  QStringList lines() const;
  /// One scene problem as listed: the item's name before its path, a range message's numbers
  /// in mm / degrees for length / angle fields ("must be > 0 (got -4 mm)").
  static QString describe(const ink::Scene& scene, const QString& field, const QString& reason);
  /// Selects the item of line `row` in the document (what a click does).
  void activate(int row);

 signals:
  /// The number of scene errors changed (0 = valid).
  void errorCountChanged(int errors);

 private:
  void refresh();
  QPointer<SceneDocument> doc_;
  QListWidget* list_ = nullptr;
  QLabel* header_ = nullptr;
  QString loadFile_;
  std::vector<ink::SceneIssue> loadIssues_;
};

}  // namespace ink::widgets
