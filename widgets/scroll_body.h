#pragma once
// A dock's body in a frameless, resizable scroll area: the dock's minimum size, and with it the
// main window's, stays small, so no dock pushes the window past the screen (the body scrolls
// instead when the dock is made smaller than it likes).

#include <QScrollArea>

namespace ink::widgets {

inline QScrollArea* scroll_body(QWidget* body, QWidget* parent) {
  auto* scroll = new QScrollArea(parent);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setWidget(body);
  return scroll;
}

}  // namespace ink::widgets
