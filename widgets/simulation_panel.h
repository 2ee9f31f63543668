#pragma once
// The Simulation tab: a view of the SimulationSession (the episode, shared with the Policy tab
// and the 3D view). Reset, Step, Run all, Stop, the oracle or an action file; the planner,
// depth noise and seed of the next reset; each step's pick and place with its primitive status,
// the observation after each step and the reward at the end; the final scene can be opened as
// a new scene.

#include <QImage>
#include <QPointer>
#include <QWidget>

#include "core/scene/scene.h"

class QLabel;
class QTableWidget;
class QPushButton;
class QComboBox;
class QCheckBox;
class QSpinBox;

namespace ink::widgets {

class SimulationSession;

class SimulationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SimulationPanel(SimulationSession* session, QWidget* parent = nullptr);
  ~SimulationPanel() override;

  SimulationSession* session() const { return session_; }

 signals:
  /// "Open final scene as new scene".
  void openScene(const ink::Scene& scene);

 private:
  /// Shows the session's state: buttons, status line, the log's rows.
  void refresh();
  void settingsEdited();
  /// Shows colormap_ as large as the image area allows (whole pixels, aspect kept).
  void showColormap();
  bool eventFilter(QObject* watched, QEvent* event) override;

  QPointer<SimulationSession> session_;
  QTableWidget* table_ = nullptr;
  QLabel* image_ = nullptr;
  QImage colormap_;  ///< fused colormap of the latest observation
  QLabel* status_ = nullptr;
  QLabel* actionsLabel_ = nullptr;
  QPushButton *reset_ = nullptr, *step_ = nullptr, *run_ = nullptr, *stopButton_ = nullptr,
              *open_ = nullptr;
  QComboBox* planner_ = nullptr;
  QCheckBox* noise_ = nullptr;
  QSpinBox* seed_ = nullptr;
};

}  // namespace ink::widgets
