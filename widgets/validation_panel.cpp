#include "widgets/validation_panel.h"

#include <QLabel>
#include <QListWidget>
#include <QVBoxLayout>

namespace ink::widgets {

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
  if (list_->item(row)->data(Qt::UserRole + 1).toBool() && item_for_field(field.toStdString(), &r))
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
    auto* it =
        new QListWidgetItem(QString("%1 %2: %3")
                                .arg(err ? "error" : "warning", QString::fromStdString(is.field),
                                     QString::fromStdString(is.reason)));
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
           ? QString("Scene valid%1").arg(warnings ? QString(" (%1 warnings)").arg(warnings) : "")
           : QString(
                 "<b style='color:#c00'>%1 errors</b>: the scene is not planned until they are "
                 "fixed")
                 .arg(errors);
  header_->setText(h);
  emit errorCountChanged(errors);
}

}  // namespace ink::widgets
