#pragma once
// A number entry that never stores a number other than the one typed: the text stays as the
// user typed it; on Enter or leaving the field it is read (C locale, an optional trailing unit)
// and either reported with valueEntered() or marked invalid (red, tooltip) with the reason
// ("-5 mm is below the minimum 1 mm"). Up/Down step within the range. Replaces QDoubleSpinBox,
// whose validator silently drops a minus sign or clamps a typed value into its range.

#include <QLineEdit>

namespace ink::widgets {

class NumberField : public QLineEdit {
  Q_OBJECT

 public:
  explicit NumberField(QWidget* parent = nullptr);

  /// The accepted range, in the units shown; `minExclusive`: values above min only.
  void setRange(double min, double max, bool minExclusive = false);
  /// Digits after the point when a value is shown.
  void setDecimals(int d) { decimals_ = d; }
  /// Up/Down step.
  void setSingleStep(double s) { step_ = s; }
  /// The unit shown after numbers in messages and accepted after a typed number ("mm", "°").
  void setUnit(const QString& unit) { unit_ = unit; }
  /// Shows `v` (unless the user is editing or an invalid entry is shown) and clears the mark.
  void setValue(double v);
  /// The last value shown or entered.
  double value() const { return value_; }
  /// Why the text is not accepted, or empty.
  const QString& problem() const { return problem_; }

  /// Reads `text` the way the field does: true with `*v` set, or false with `*why` set.
  bool parse(const QString& text, double* v, QString* why) const;

 signals:
  /// A valid number was entered (Enter, focus out, Up/Down).
  void valueEntered(double value);
  /// The entry became invalid (`why`) or valid again (empty).
  void problemChanged(const QString& why);

 protected:
  void keyPressEvent(QKeyEvent* e) override;

 private:
  bool minExclusive_ = false;
  void commit();
  void setProblem(const QString& why);
  QString format(double v) const;

  double min_ = -1e9, max_ = 1e9, step_ = 1, value_ = 0;
  int decimals_ = 2;
  QString unit_;
  QString problem_;
};

}  // namespace ink::widgets
