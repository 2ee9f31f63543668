#pragma once
// Helpers of the GUI tests: waiting on the event loop, shipped scenes, synthesized mouse drags.

#include <QApplication>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QTest>
#include <functional>
#include <string>

namespace ink::widgets::test {

/// Runs the event loop until `done` holds or `ms` passed; returns `done()`.
inline bool wait_until(const std::function<bool()>& done, int ms = 20000) {
  QElapsedTimer t;
  t.start();
  while (!done() && t.elapsed() < ms) QTest::qWait(5);
  return done();
}

/// Path of a shipped scene file.
inline std::string scene_file(const std::string& name) {
  return std::string(INK_SOURCE_DIR) + "/scenes/" + name;
}

/// A mouse move with the left button held (what a drag sends).
inline void drag_move(QWidget* w, QPoint p, Qt::KeyboardModifiers mods = Qt::NoModifier) {
  QMouseEvent e(QEvent::MouseMove, QPointF(p), QPointF(w->mapToGlobal(p)), Qt::NoButton,
                Qt::LeftButton, mods);
  QApplication::sendEvent(w, &e);
}

/// A mouse move without buttons (hover).
inline void hover(QWidget* w, QPoint p) {
  QMouseEvent e(QEvent::MouseMove, QPointF(p), QPointF(w->mapToGlobal(p)), Qt::NoButton,
                Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}

}  // namespace ink::widgets::test
