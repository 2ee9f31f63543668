#include "widgets/log_panel.h"

#include <QDateTime>
#include <QPointer>

namespace ink::widgets {

LogPanel::LogPanel(QWidget* parent) : QPlainTextEdit(parent) {
  setReadOnly(true);
  setMaximumBlockCount(5000);
  setLineWrapMode(QPlainTextEdit::NoWrap);
  QFont f("monospace");
  f.setStyleHint(QFont::TypeWriter);
  f.setPointSize(9);
  setFont(f);
  connect(
      this, &LogPanel::received, this,
      [this](int level, const QString& m) { append(static_cast<ink::LogLevel>(level), m); },
      Qt::QueuedConnection);
  ink::set_log_sink([this](ink::LogLevel level, const std::string& m) {
    emit received(static_cast<int>(level), QString::fromStdString(m));
  });
}

LogPanel::~LogPanel() {
  ink::set_log_sink({});
}

void LogPanel::append(ink::LogLevel level, const QString& message) {
  const QString t = QDateTime::currentDateTime().toString("HH:mm:ss.zzz");
  appendPlainText(
      QString("%1 %2 %3").arg(t, QString(ink::to_string(level)).leftJustified(7), message));
}

}  // namespace ink::widgets
