#pragma once
// The one document of the app: the scene spec, its file, the modified flag, the undo stack,
// the validation findings and the selection. Views read it and change it only through
// edit(), which pushes one QUndoCommand; every change emits `changed` once.

#include <QList>
#include <QObject>
#include <QString>
#include <QUndoStack>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/scene_io.h"
#include "widgets/scene_edit.h"

namespace ink::widgets {

class SceneDocument : public QObject {
  Q_OBJECT
 public:
  /// A document holding the empty default scene, no file.
  explicit SceneDocument(QObject* parent = nullptr);

  /// The current scene.
  const ink::Scene& scene() const { return scene_; }
  /// File the scene was loaded from or saved to (empty for a new scene).
  const QString& path() const { return path_; }
  /// True when the scene differs from the last saved or loaded state.
  bool isModified() const { return !stack_.isClean(); }
  /// The undo stack (for Undo/Redo actions and the history).
  QUndoStack* undoStack() { return &stack_; }
  /// Counts every change of the scene (edits, undo, redo, reset); plans carry it.
  quint64 revision() const { return revision_; }
  /// Validation findings of the current scene (core's validate_scene).
  const std::vector<ink::SceneIssue>& issues() const { return issues_; }
  /// True when validation found no error (warnings allowed): only then is it planned.
  bool isValid() const { return errors_ == 0; }
  /// Errors of validate_scene() in the current scene.
  int errorCount() const { return errors_; }
  /// Issues whose field names this item.
  std::vector<ink::SceneIssue> issuesOf(const ItemRef& item) const;

  /// Replaces the scene (New, Open, recovery): clears the undo history, marks it clean.
  void reset(const ink::Scene& scene, const QString& path);
  /// Loads a file through core's load_scene. Throws ink::SceneError / ink::Error and leaves
  /// the document unchanged on failure.
  void load(const QString& path);
  /// Saves atomically through core's save_scene and marks the document clean. Throws ink::Error.
  void save(const QString& path);
  /// The scene as it would be saved (core's serialize_scene).
  std::string text() const;

  /// Applies `after` as one undo command named `what`. Commands with the same non-zero
  /// `mergeKey` that follow each other merge into one (a drag is one command). No-op when
  /// `after` serializes the same as the current scene.
  void edit(const QString& what, const ink::Scene& after, int mergeKey = 0);
  /// A fresh merge key for a gesture (drag, rotate handle, held arrow key).
  int newMergeKey() { return ++mergeKeys_; }

  /// The selected items (in selection order).
  const QList<ItemRef>& selection() const { return selection_; }
  /// Selected items as a std::vector.
  std::vector<ItemRef> selectedItems() const {
    return std::vector<ItemRef>(selection_.begin(), selection_.end());
  }
  /// Replaces the selection (items that do not exist are dropped); emits selectionChanged.
  void setSelection(const QList<ItemRef>& items);
  /// True when the item is selected.
  bool isSelected(const ItemRef& item) const { return selection_.contains(item); }

 signals:
  /// The scene changed (edit, undo, redo, reset). Emitted once per change.
  void changed();
  /// The selection changed.
  void selectionChanged();
  /// The modified flag changed.
  void modifiedChanged(bool modified);
  /// The file path changed (load, save as, new).
  void pathChanged(const QString& path);

 private:
  friend class SceneEditCommand;
  /// Sets the scene (from a command), revalidates, emits changed.
  void setScene(const ink::Scene& scene);
  void revalidate();

  ink::Scene scene_;
  QString path_;
  QUndoStack stack_;
  quint64 revision_ = 0;
  std::vector<ink::SceneIssue> issues_;
  int errors_ = 0;
  int mergeKeys_ = 0;
  QList<ItemRef> selection_;
};

}  // namespace ink::widgets
