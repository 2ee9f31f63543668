#include "widgets/validation_panel.h"

#include <QLabel>
#include <QListWidget>
#include <QRegularExpression>
#include <QVBoxLayout>
#include <cmath>

#include "core/scene/scene_parameters.h"
#include "widgets/scene_edit.h"

namespace ink::widgets {

namespace {

/// How a field's numbers are shown in the app: "mm" for lengths (stored in m), "deg" for angles
/// (stored in rad), "" for the rest. Core's declaration first (the scene's and its items'
/// numbers), then by name for the others (workspace, robot, oracle, points).
QString unit_of(const ink::Scene& scene, const QString& field) {
  ink::ParameterUnit u;
  if (ink::declared_unit(scene, field.toStdString(), &u))
    return u == ink::ParameterUnit::Length ? "mm" : u == ink::ParameterUnit::Angle ? "deg" : "";
  QString key = field.section('.', -1);
  key = key.left(key.indexOf('['));  // "points[2]" -> "points"
  static const QStringList lengths = {"x",    "y",     "z",           "size",      "points",
                                      "base", "reach", "grasp_reach", "resolution"};
  if (key == "yaw") return "deg";
  if (lengths.contains(key)) return "mm";
  return {};
}

}  // namespace

QString ValidationPanel::describe(const ink::Scene& scene, const QString& field,
                                  const QString& reason) {
  // The item by its name, then the field's path inside it ("prism \"prism\" (objects[3]).pose.x").
  QString where = field;
  ItemRef r;
  if (item_for_field(field.toStdString(), &r) && item_exists(scene, r)) {
    const QString prefix = QString::fromStdString(field_of_item(r));
    where = QString::fromStdString(item_name(scene, r)) + " (" + prefix + ")" +
            field.mid(prefix.size());
  }
  // The numbers of a range message in the units the app shows ("got -0.004" -> "got -4 mm").
  const QString unit = unit_of(scene, field);
  QString text = reason;
  if (!unit.isEmpty()) {
    static const QRegularExpression number(
        R"(((?:got|>=|>|at most|<=|<)\s+)(-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?))");
    QString out;
    qsizetype at = 0;
    auto it = number.globalMatch(reason);
    while (it.hasNext()) {
      const auto m = it.next();
      const double v = m.captured(2).toDouble();
      const double shown = unit == "mm" ? v * 1000 : v * 180 / M_PI;
      out += reason.mid(at, m.capturedStart(2) - at) + QString::number(shown, 'g', 6) + " " + unit;
      at = m.capturedEnd(2);
    }
    text = out + reason.mid(at);
  }
  return where + ": " + text;
}

ValidationPanel::ValidationPanel(SceneDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
  auto* l = new QVBoxLayout(this);
  l->setContentsMargins(4, 4, 4, 4);
  header_ = new QLabel(this);
  header_->setWordWrap(true);
  list_ = new QListWidget(this);
  list_->setWordWrap(true);
  l->addWidget(header_);
  l->addWidget(list_, 1);
  connect(list_, &QListWidget::itemClicked, this,
          [this](QListWidgetItem* it) { activate(list_->row(it)); });
  connect(doc_, &SceneDocument::changed, this, [this] {
    // An edit of the open document: the failed file's errors are old news.
    loadIssues_.clear();
    refresh();
  });
  connect(doc_, &SceneDocument::pathChanged, this, [this] {
    loadIssues_.clear();
    refresh();
  });
  refresh();
}

void ValidationPanel::showLoadErrors(const QString& file,
                                     const std::vector<ink::SceneIssue>& issues) {
  loadFile_ = file;
  loadIssues_ = issues;
  refresh();
}

QStringList ValidationPanel::lines() const {
  QStringList out;
  for (int i = 0; i < list_->count(); ++i) out << list_->item(i)->text();
  return out;
}

void ValidationPanel::activate(int row) {
  if (row < 0 || row >= list_->count()) return;
  const QString field = list_->item(row)->data(Qt::UserRole).toString();
  ItemRef r;
  if (list_->item(row)->data(Qt::UserRole + 1).toBool() &&
      (item_for_field(field.toStdString(), &r) ||
       oracle_item_for_field(doc_->scene(), field.toStdString(), &r)))
    doc_->setSelection({r});
}

void ValidationPanel::refresh() {
  list_->clear();
  int errors = 0, warnings = 0;
  for (const auto& is : loadIssues_) {
    auto* it = new QListWidgetItem(
        QString("%1:%2: %3")
            .arg(loadFile_, QString::fromStdString(is.field), QString::fromStdString(is.reason)));
    it->setForeground(QColor(200, 0, 0));
    it->setData(Qt::UserRole, QString::fromStdString(is.field));
    it->setData(Qt::UserRole + 1, false);
    list_->addItem(it);
  }
  for (const auto& is : doc_->issues()) {
    const bool err = is.severity == ink::SceneIssue::Severity::Error;
    (err ? errors : warnings)++;
    auto* it = new QListWidgetItem(QString("%1 %2").arg(
        err ? "error" : "warning", describe(doc_->scene(), QString::fromStdString(is.field),
                                            QString::fromStdString(is.reason))));
    it->setForeground(err ? QColor(200, 0, 0) : QColor(150, 100, 0));
    it->setData(Qt::UserRole, QString::fromStdString(is.field));
    it->setData(Qt::UserRole + 1, true);
    list_->addItem(it);
  }
  if (list_->count() == 0) {
    auto* it = new QListWidgetItem("no problems: every field is within its limits");
    it->setForeground(QColor(0, 120, 0));
    it->setFlags(Qt::ItemIsEnabled);
    list_->addItem(it);
  }
  QString h;
  if (!loadIssues_.empty())
    h = QString("<b style='color:#c00'>%1 did not load (%2 problems)</b><br>")
            .arg(loadFile_.toHtmlEscaped())
            .arg(loadIssues_.size());
  h += errors == 0
           ? QString("Scene valid%1")
                 .arg(warnings ? QString(" (%1 %2)")
                                     .arg(warnings)
                                     .arg(warnings == 1 ? "warning" : "warnings")
                               : "")
           : QString("<b style='color:#c00'>%1 %2</b>: the scene is not planned until %3 fixed")
                 .arg(errors)
                 .arg(errors == 1 ? "error" : "errors")
                 .arg(errors == 1 ? "it is" : "they are");
  header_->setText(h);
  emit errorCountChanged(errors);
}

}  // namespace ink::widgets
