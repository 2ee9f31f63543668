#pragma once
// Training dock: demonstrations, training, checkpoints and evaluation of the Transporter
// policy (core/learning) from the app. The output folder has the layout of an `inkctl table`
// folder (core/learning/table_layout.h): demonstrations in OUT/demos/<task>/, the
// run on the first N of them in OUT/runs/<task>_n<N>/ (checkpoint.inkckpt, loss.csv), the
// results table in OUT/table.csv. So a table folder opens here as it is.
//
// Every job (Generate demos, Train, Resume, Evaluate) runs on the dock's JobRunner (one worker
// thread) with core's ProgressFn and CancelToken; results come back as queued calls. Stop
// cancels: training writes a checkpoint at the next iteration, which Resume continues. Errors are
// one line naming the file, shown in the dock and sent as message().

#include <QDockWidget>
#include <memory>
#include <vector>

#include "core/learning/evaluator.h"
#include "core/learning/paper_table.h"
#include "core/learning/trainer.h"
#include "core/util/progress.h"
#include "widgets/job_runner.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTabWidget;
class QTableWidget;

namespace ink::widgets {

class LossChart;

/// The training dock (a QDockWidget, object name "TrainingDock").
class TrainingDock : public QDockWidget {
  Q_OBJECT

 public:
  /// What the worker is doing.
  enum class Job { None, Demos, Train, Evaluate };
  Q_ENUM(Job)

  explicit TrainingDock(QWidget* parent = nullptr);
  /// Cancels a running job and waits for it (training leaves its checkpoint).
  ~TrainingDock() override;

  /// Adds a profile beside core's paper and quick (e.g. tiny nets for a smoke run).
  void addProfile(const ink::LearningProfile& profile);

  /// The fields (what the buttons use).
  void setOutputFolder(const QString& dir);
  QString outputFolder() const;
  void setTask(const QString& task);
  QString task() const;
  void setDemos(int n);
  void setIterations(int n);
  void setLearningRate(double lr);
  void setSeed(int seed);
  /// Selects a profile by name and takes its iterations and evaluation episodes. Setting the
  /// output folder to a table folder selects the profile its cells were made with.
  void setProfile(const QString& name);
  QString profileName() const;
  void setEvalEpisodes(int n);
  /// The run folder of the current task and number of demos (OUT/runs/<task>_n<N>).
  QString runFolder() const;
  /// The table cell of the current task and number of demos (OUT/cells/<task>_n<N>.json).
  QString cellFile() const;

  /// True while a job runs / while training runs.
  bool isBusy() const { return job_ != Job::None; }
  bool isTraining() const { return job_ == Job::Train; }
  /// Cancels the running job and blocks until it has returned and its results are shown
  /// (training stops at the next iteration and writes a checkpoint). For the window's close.
  void requestStopAndWait();
  /// For the window's close: true when nothing runs; while a job runs, asks whether to stop it
  /// (then stops and waits: true) or to keep it running (false).
  bool confirmClose();

  /// The loss curves, the checkpoint list, the evaluation and the table (tests, harness).
  LossChart* chart() const { return chart_; }
  int checkpointCount() const { return static_cast<int>(runs_.size()); }
  const ink::RunInfo& checkpointInfo(int row) const { return runs_.at(row); }
  QTableWidget* checkpointTable() const { return checkpoints_; }
  /// Selects a row of the checkpoint list (its curves are shown; Evaluate uses it).
  void selectCheckpoint(int row);
  /// The latest evaluation (valid when hasEvaluation()).
  bool hasEvaluation() const { return hasEval_; }
  const ink::EvalReport& evaluation() const { return eval_; }
  QTableWidget* evaluationTable() const { return episodes_; }
  QTableWidget* resultsTable() const { return table_; }
  /// The status line (the last result or error).
  QString statusText() const;
  /// The line about the run folder the task and demos select (what Train and Resume would do).
  QString runText() const;
  /// Shows a tab of the lower area: "Loss", "Checkpoints", "Evaluation" or "Table".
  void showTab(const QString& name);

 public slots:
  /// Oracle demonstrations of the task into OUT/demos/<task>/ (resumable).
  void generateDemos();
  /// A new run of the task on its first N demonstrations (refused when the run folder already
  /// holds a checkpoint: Resume it or choose another folder).
  void train();
  /// Continues the run of the task and N from its checkpoint (iteration count continues).
  void resume();
  /// Cancels the running job (training: checkpoint at the next iteration).
  void stop();
  /// N test episodes of the task with the selected checkpoint (or the current run's).
  void evaluate();
  /// Reads OUT/table.csv (an `inkctl table` folder) into the Table tab beside the paper.
  void showTable();
  /// Re-lists the checkpoints of the output folder.
  void refreshCheckpoints();

 signals:
  /// A short message for the status bar (errors: one line naming the file).
  void message(const QString& text);
  /// A checkpoint was double-clicked in the list (absolute path of its .inkckpt).
  void checkpointActivated(const QString& checkpointFile);
  /// A job ended (after its results are shown); ok = finished without error or cancel.
  void jobFinished(ink::widgets::TrainingDock::Job job, bool ok);

 private:
  /// What a job hands back: its result line, and whether it was stopped before the end.
  struct Outcome {
    QString text;
    bool cancelled = false;
  };
  using Work = std::function<void(const JobContext&, Outcome*)>;
  void startTraining(bool resume);
  /// Runs `work` on the worker, then endJob on the GUI thread (an exception's message is the
  /// error); false if a job runs.
  bool startJob(Job job, const QString& what, Work work);
  void applyProfile();
  /// The output folder was set or edited: a table folder's profile (its cells') is taken on
  /// the first time it is seen, then the checkpoints are re-listed.
  void folderChanged();
  /// On the GUI thread: the job ended (error empty = ok).
  void endJob(const QString& error, const Outcome& outcome);
  void showEvaluation(const ink::EvalReport& report, const QString& checkpoint);
  void setProgress(double fraction, const QString& text);
  void showError(const QString& text);
  void showStatus(const QString& text);
  void updateRunLabel();
  void updateButtons();
  /// When idle: Task and Demos become those of the run selected in the checkpoint list (its
  /// header's task and demonstrations), so Evaluate, Train and Resume mean that run.
  void showSelectedRun();
  /// Shows the loss log of the selected run (or of the current run) when idle.
  void reloadCurves();
  QString selectedCheckpoint() const;
  /// The listed run of a folder, or null.
  const ink::RunInfo* findRun(const QString& dir) const;
  const ink::LearningProfile& profile() const;

  JobRunner jobs_;
  Job job_ = Job::None;
  std::vector<ink::LearningProfile> profiles_;
  std::vector<ink::RunInfo> runs_;
  ink::EvalReport eval_;
  bool hasEval_ = false;
  QString statusPlain_;    ///< the status line as plain text
  QString profileFolder_;  ///< the output folder whose table profile was last taken

  QWidget* fields_ = nullptr;
  QComboBox *taskBox_ = nullptr, *profileBox_ = nullptr;
  QSpinBox *demos_ = nullptr, *iterations_ = nullptr, *seed_ = nullptr, *evalEpisodes_ = nullptr;
  QDoubleSpinBox* lr_ = nullptr;
  QLineEdit* folder_ = nullptr;
  QLabel *runLabel_ = nullptr, *status_ = nullptr, *evalSummary_ = nullptr, *tableNote_ = nullptr;
  QPushButton *generate_ = nullptr, *train_ = nullptr, *stop_ = nullptr, *resume_ = nullptr,
              *evaluate_ = nullptr, *tableButton_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  LossChart* chart_ = nullptr;
  QTableWidget *checkpoints_ = nullptr, *episodes_ = nullptr, *table_ = nullptr;
};

}  // namespace ink::widgets
