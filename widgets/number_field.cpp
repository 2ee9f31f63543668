#include "widgets/number_field.h"

#include <QKeyEvent>
#include <QLocale>
#include <cmath>

namespace ink::widgets {

NumberField::NumberField(QWidget* parent) : QLineEdit(parent) {
  connect(this, &QLineEdit::editingFinished, this, &NumberField::commit);
  connect(this, &QLineEdit::textEdited, this, [this] {
    if (!problem_.isEmpty()) setProblem({});  // typing again: judged at the next commit
  });
}

void NumberField::setRange(double min, double max, bool minExclusive) {
  min_ = min;
  max_ = max;
  minExclusive_ = minExclusive;
}

QString NumberField::format(double v) const {
  return QLocale::c().toString(v, 'f', decimals_);
}

void NumberField::setValue(double v) {
  value_ = v;
  if (hasFocus() && isModified()) return;  // the user's text stays while they type
  setText(format(v));
  setModified(false);
  setProblem({});
}

bool NumberField::parse(const QString& text, double* v, QString* why) const {
  QString t = text.trimmed();
  if (!unit_.isEmpty() && t.endsWith(unit_)) t.chop(unit_.size());
  t = t.trimmed();
  bool ok = false;
  const double x = QLocale::c().toDouble(t, &ok);
  const QString u = unit_.isEmpty() ? QString() : " " + unit_;
  if (t.isEmpty() || !ok || !std::isfinite(x)) {
    *why = tr("\"%1\" is not a number").arg(text.trimmed());
    return false;
  }
  if (minExclusive_ && x <= min_) {
    *why = tr("%1%2 must be above %3%2").arg(t, u, format(min_));
    return false;
  }
  if (x < min_) {
    *why = tr("%1%2 is below the minimum %3%2").arg(t, u, format(min_));
    return false;
  }
  if (x > max_) {
    *why = tr("%1%2 is above the maximum %3%2").arg(t, u, format(max_));
    return false;
  }
  *v = x;
  return true;
}

void NumberField::commit() {
  if (!isModified() && problem_.isEmpty()) return;
  double v = 0;
  QString why;
  if (!parse(text(), &v, &why)) {
    setProblem(why);  // the text stays as typed; nothing is stored
    return;
  }
  setModified(false);
  setProblem({});
  value_ = v;
  emit valueEntered(v);
}

void NumberField::keyPressEvent(QKeyEvent* e) {
  if ((e->key() == Qt::Key_Up || e->key() == Qt::Key_Down) && problem_.isEmpty()) {
    double v = value_;
    QString why;
    if (isModified() && !parse(text(), &v, &why)) {
      setProblem(why);
      return;
    }
    v = std::clamp(v + (e->key() == Qt::Key_Up ? step_ : -step_), min_, max_);
    setText(format(v));
    setModified(true);
    commit();
    return;
  }
  QLineEdit::keyPressEvent(e);
}

void NumberField::setProblem(const QString& why) {
  if (why == problem_) return;
  problem_ = why;
  setStyleSheet(why.isEmpty()
                    ? QString()
                    : "QLineEdit{border:2px solid #c62828;background:#fdecea;color:#202020;}");
  setToolTip(why);
  emit problemChanged(why);
}

}  // namespace ink::widgets
