#include "widgets/scene_editor.h"

#include <cmath>

#include <QApplication>
#include <QCheckBox>
#include <QClipboard>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMimeData>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>
#include <exception>

namespace ink::widgets {
namespace {
constexpr const char* kMime = "application/x-inkstudio-scene";
constexpr double kOffset = 0.02;
}  // namespace

SceneEditor::SceneEditor(SceneDocument* doc, LivePlanner* planner, QWidget* parent)
    : QWidget(parent), doc_(doc), planner_(planner) {
  auto* l = new QVBoxLayout(this);
  l->setContentsMargins(0, 0, 0, 0);
  l->setSpacing(2);
  auto* bar = new QToolBar(this);
  bar->setToolButtonStyle(Qt::ToolButtonTextOnly);
  bar->addWidget(new QLabel(" Add: "));
  for (const ink::ObjectKindInfo& k : ink::all_object_kinds())
    bar->addAction(k.label, this, [this, kind = k.kind] { addObject(kind); })
        ->setToolTip(QString("Add %1").arg(k.description));
  bar->addAction("Zone", this, &SceneEditor::addZone)->setToolTip("Add a forbidden zone");
  bar->addAction("Waste", this, &SceneEditor::addWaste)->setToolTip("Add the waste zone");
  bar->addSeparator();
  view_ = new SceneView(doc, this);
  connect(view_, &SceneView::cursorMoved, this, &SceneEditor::cursorMoved);
  bar->addAction("Fit", view_, &SceneView::fitWorkspace);
  bar->addAction("1:1", view_, &SceneView::trueScale)->setToolTip("True scale on this screen");
  // Second row: how the scene is shown and planned (one row hid the planner behind "»" in a
  // 1024 px window).
  auto* bar2 = new QToolBar(this);
  bar2->setToolButtonStyle(Qt::ToolButtonTextOnly);
  bar2->addWidget(new QLabel(" Planner: "));
  plannerBox_ = new QComboBox(this);
  QStringList tips;
  for (const ink::PlannerInfo& p : ink::all_planners()) {
    plannerBox_->addItem(p.name, int(p.kind));
    tips << QString("%1: %2").arg(p.name, p.description);
  }
  plannerBox_->setToolTip(tips.join("\n"));
  bar2->addWidget(plannerBox_);
  afterOracle_ = new QCheckBox("Plan after oracle", this);
  afterOracle_->setToolTip(
      "Show the circuits the paper's episode rule draws after the oracle's moves");
  bar2->addWidget(afterOracle_);
  connect(afterOracle_, &QCheckBox::toggled, this, &SceneEditor::planAfterOracleChanged);
  bar2->addSeparator();
  auto* snap = new QCheckBox("Snap 5 mm / 15\u00b0", this);
  snap->setChecked(view_->snap());
  connect(snap, &QCheckBox::toggled, view_, &SceneView::setSnap);
  bar2->addWidget(snap);
  auto* oracle = new QCheckBox("Oracle moves", this);
  oracle->setChecked(view_->showOracle());
  connect(oracle, &QCheckBox::toggled, view_, &SceneView::setShowOracle);
  bar2->addWidget(oracle);
  // The palette and the toolbars' buttons are in the Tab order (keyboard users reach them).
  for (QToolBar* b : {bar, bar2})
    for (QAction* a : b->actions())
      if (QWidget* w = b->widgetForAction(a)) w->setFocusPolicy(Qt::TabFocus);
  l->addWidget(bar);
  l->addWidget(bar2);
  l->addWidget(view_, 1);
  // The strip never changes its size with its text: no relayout of the view while dragging.
  auto* strip = new QWidget(this);
  // Background and text both set: a dark palette must not give light text on this light strip.
  strip->setStyleSheet("QWidget { background: #f4f4f0; color: #202020; } QLabel { padding: 3px; }");
  auto* row = new QHBoxLayout(strip);
  row->setContentsMargins(0, 0, 0, 0);
  busy_ = new QLabel(strip);
  busy_->setFixedWidth(busy_->fontMetrics().horizontalAdvance("planning\u2026") + 12);
  summary_ = new QLabel(strip);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  summary_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  summary_->setFixedHeight(summary_->fontMetrics().height() + 8);
  row->addWidget(summary_, 1);
  row->addWidget(busy_);
  l->addWidget(strip);
  if (planner_) {
    connect(plannerBox_, &QComboBox::currentIndexChanged, this, [this] {
      planner_->setPlanner(static_cast<ink::PlannerKind>(plannerBox_->currentData().toInt()));
    });
    connect(afterOracle_, &QCheckBox::toggled, planner_, &LivePlanner::setAfterOracle);
    connect(planner_, &LivePlanner::planned, this, &SceneEditor::onPlanned);
    connect(planner_, &LivePlanner::started, this, [this] { busy_->setText("planning\u2026"); });
  }
}

QString SceneEditor::summary() const {
  return summary_->text();
}

void SceneEditor::onPlanned(const PlanOutcome& o) {
  view_->setPlan(o);
  QString html = plan_summary(o).toHtmlEscaped();
  html.replace("A: ", "<b style='color:#d00'>A</b>: ")
      .replace("B: ", "<b style='color:#14e'>B</b>: ");
  summary_->setText(html);
  summary_->setToolTip(plan_summary(o));
  busy_->setText(planner_ && planner_->busy() ? "planning\u2026" : "");
  const QString p = plan_problems(o);
  emit message(p.isEmpty() ? QString("planned in %1 ms").arg(o.milliseconds, 0, 'f', 0) : p);
}

ink::Vec2 SceneEditor::newItemCentre() const {
  ink::Vec2 c = view_->visibleCentre();
  if (view_->snap()) {  // on the grid, like a dragged item
    c.x = std::round(c.x / SceneView::kSnapStep) * SceneView::kSnapStep;
    c.y = std::round(c.y / SceneView::kSnapStep) * SceneView::kSnapStep;
  }
  return c;
}

void SceneEditor::addObject(ink::ObjectKind kind) {
  ink::Scene s = doc_->scene();
  s.objects.push_back(default_object(s, kind, newItemCentre()));
  doc_->edit(QString("Add %1").arg(ink::to_string(kind)), s);
  doc_->setSelection({{ItemKind::Object, int(doc_->scene().objects.size()) - 1}});
}

void SceneEditor::addZone() {
  ink::Scene s = doc_->scene();
  s.zones.push_back(default_zone(s, newItemCentre()));
  doc_->edit("Add forbidden zone", s);
  doc_->setSelection({{ItemKind::Zone, int(doc_->scene().zones.size()) - 1}});
}

void SceneEditor::addWaste() {
  if (!doc_->scene().waste) {
    ink::Scene s = doc_->scene();
    s.waste = default_waste(newItemCentre());
    doc_->edit("Add waste zone", s);
  }
  doc_->setSelection({{ItemKind::Waste, 0}});
}

void SceneEditor::deleteSelection() {
  const auto sel = doc_->selectedItems();
  if (!deletable(sel)) {
    if (!sel.empty())
      emit message("electrodes cannot be deleted (a scene has four); move them instead");
    return;
  }
  doc_->setSelection({});
  doc_->edit("Delete", delete_items(doc_->scene(), sel));
}

void SceneEditor::duplicateSelection() {
  std::vector<ItemRef> added;
  const ink::Scene s = duplicate_items(doc_->scene(), doc_->selectedItems(), kOffset, 0, &added);
  if (added.empty()) return;
  doc_->edit("Duplicate", s);
  doc_->setSelection(QList<ItemRef>(added.begin(), added.end()));
}

void SceneEditor::copy() {
  const auto sel = doc_->selectedItems();
  if (std::none_of(sel.begin(), sel.end(), [](const ItemRef& r) {
        return r.kind == ItemKind::Object || r.kind == ItemKind::Zone;
      })) {
    emit message("select objects or zones to copy");
    return;
  }
  const QByteArray text = QByteArray::fromStdString(items_to_fragment(doc_->scene(), sel));
  auto* mime = new QMimeData;
  mime->setData(kMime, text);
  mime->setText(QString::fromUtf8(text));
  QApplication::clipboard()->setMimeData(mime);
}

void SceneEditor::cut() {
  copy();
  deleteSelection();
}

void SceneEditor::paste() {
  const QMimeData* mime = QApplication::clipboard()->mimeData();
  if (!mime) return;
  const QByteArray text = mime->hasFormat(kMime) ? mime->data(kMime) : mime->text().toUtf8();
  if (text.isEmpty()) return;
  std::vector<ItemRef> added;
  try {
    const ink::Scene s =
        paste_fragment(doc_->scene(), text.toStdString(), kOffset, -kOffset, &added);
    if (added.empty()) return;
    doc_->edit("Paste", s);
    doc_->setSelection(QList<ItemRef>(added.begin(), added.end()));
  } catch (const std::exception& e) {
    emit message(QString("clipboard holds no scene objects: %1")
                     .arg(QString::fromStdString(e.what()).left(200)));
  }
}

void SceneEditor::setPlanAfterOracle(bool on) {
  afterOracle_->setChecked(on);
}

bool SceneEditor::planAfterOracle() const {
  return afterOracle_->isChecked();
}

void SceneEditor::selectAll() {
  const auto all = all_items(doc_->scene());
  doc_->setSelection(QList<ItemRef>(all.begin(), all.end()));
}

}  // namespace ink::widgets
