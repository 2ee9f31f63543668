#pragma once
// Generate task scene: task, seed and count. Generation runs core's generate_task (scored by
// core's run_episode) on a worker thread. One scene is written to a temporary folder and
// opened; count > 1 writes TASK_SEED.json files into a chosen folder and lists them to pick.

#include <QDialog>

#include "widgets/job_runner.h"

class QComboBox;
class QSpinBox;
class QLineEdit;
class QListWidget;
class QLabel;
class QPushButton;
class QProgressBar;

namespace ink::widgets {

class GenerateTaskDialog : public QDialog {
  Q_OBJECT
 public:
  explicit GenerateTaskDialog(QWidget* parent = nullptr);
  ~GenerateTaskDialog() override;
  /// The scene file to open (valid after the dialog was accepted).
  QString chosenPath() const { return chosen_; }
  /// Sets the inputs (for tests and scripted use).
  void setInputs(const QString& task, int seed, int count, const QString& folder);
  /// Starts generating (what the Generate button does).
  void generate();
  /// Files written so far.
  QStringList written() const { return written_; }

 signals:
  /// Generation finished (written() lists the files).
  void finished();

 private:
  void cancel();
  QComboBox* task_ = nullptr;
  QSpinBox* seed_ = nullptr;
  QSpinBox* count_ = nullptr;
  QLineEdit* folder_ = nullptr;
  QListWidget* list_ = nullptr;
  QLabel* status_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton* go_ = nullptr;
  QPushButton* open_ = nullptr;
  QStringList written_;
  QString chosen_;
  JobRunner jobs_;  ///< the generation
};

}  // namespace ink::widgets
