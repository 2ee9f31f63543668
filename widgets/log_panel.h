#pragma once
// The log dock: installs core's log sink (thread-safe: messages are queued to the GUI thread)
// and shows every message with its time and level. App code logs through append().

#include <QPlainTextEdit>

#include "core/util/log.h"

namespace ink::widgets {

class LogPanel : public QPlainTextEdit {
  Q_OBJECT
 public:
  /// Installs itself as core's log sink; the destructor restores the default sink.
  explicit LogPanel(QWidget* parent = nullptr);
  ~LogPanel() override;
  /// Adds one line (GUI thread).
  void append(ink::LogLevel level, const QString& message);

 signals:
  /// Emitted from any thread by the sink; connected queued to append().
  void received(int level, const QString& message);
};

}  // namespace ink::widgets
