#include "widgets/scene_document.h"

#include <QUndoCommand>

namespace ink::widgets {

/// One edit: the scene before and after (snapshots, so undo restores it exactly).
class SceneEditCommand : public QUndoCommand {
 public:
  SceneEditCommand(SceneDocument* doc, const QString& what, ink::Scene before, ink::Scene after,
                   int mergeKey)
      : QUndoCommand(what),
        doc_(doc),
        before_(std::move(before)),
        after_(std::move(after)),
        key_(mergeKey) {}
  void undo() override { doc_->setScene(before_); }
  void redo() override { doc_->setScene(after_); }
  int id() const override { return key_ != 0 ? 1 : -1; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* o = static_cast<const SceneEditCommand*>(other);
    if (o->key_ != key_) return false;
    after_ = o->after_;
    return true;
  }

 private:
  SceneDocument* doc_;
  ink::Scene before_, after_;
  int key_;
};

SceneDocument::SceneDocument(QObject* parent) : QObject(parent) {
  scene_ = ink::make_empty_scene(false);
  scene_.name = "untitled";
  revalidate();
  connect(&stack_, &QUndoStack::cleanChanged, this,
          [this](bool clean) { emit modifiedChanged(!clean); });
}

std::vector<ink::SceneIssue> SceneDocument::issuesOf(const ItemRef& item) const {
  std::vector<ink::SceneIssue> out;
  for (const auto& is : issues_) {
    ItemRef r;
    if (item_for_field(is.field, &r) && r == item) out.push_back(is);
  }
  return out;
}

void SceneDocument::reset(const ink::Scene& scene, const QString& path) {
  const bool wasModified = isModified();
  stack_.clear();
  selection_.clear();
  path_ = path;
  emit pathChanged(path_);  // also for the same path: a reload replaces what was shown
  setScene(scene);
  emit selectionChanged();
  if (wasModified) emit modifiedChanged(false);
}

void SceneDocument::load(const QString& path) {
  const ink::Scene s = ink::load_scene(path.toStdString());
  reset(s, path);
}

void SceneDocument::save(const QString& path) {
  ink::save_scene(scene_, path.toStdString());
  stack_.setClean();
  if (path != path_) {
    path_ = path;
    emit pathChanged(path_);
  }
}

std::string SceneDocument::text() const {
  return ink::serialize_scene(scene_);
}

void SceneDocument::edit(const QString& what, const ink::Scene& after, int mergeKey) {
  if (ink::serialize_scene(after) == ink::serialize_scene(scene_)) return;
  stack_.push(new SceneEditCommand(this, what, scene_, after, mergeKey));
}

void SceneDocument::setSelection(const QList<ItemRef>& items) {
  QList<ItemRef> sel;
  for (const auto& it : items)
    if (item_exists(scene_, it) && !sel.contains(it)) sel.push_back(it);
  if (sel == selection_) return;
  selection_ = sel;
  emit selectionChanged();
}

void SceneDocument::setScene(const ink::Scene& scene) {
  scene_ = scene;
  ++revision_;
  revalidate();
  QList<ItemRef> kept;
  for (const auto& it : selection_)
    if (item_exists(scene_, it)) kept.push_back(it);
  const bool selChanged = kept != selection_;
  selection_ = kept;
  emit changed();
  if (selChanged) emit selectionChanged();
}

void SceneDocument::revalidate() {
  issues_ = ink::validate_scene(scene_);
  errors_ = 0;
  for (const auto& is : issues_) errors_ += is.severity == ink::SceneIssue::Severity::Error;
}

}  // namespace ink::widgets
