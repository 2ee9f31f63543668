#pragma once
// Problems of the scene (core's validate_scene, rerun by the document on every change) and of
// a file that failed to load, each with its JSON path. Clicking one selects its item.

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
  /// Lines now listed ("file:json.path: reason" or "json.path: reason").
  QStringList lines() const;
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
