#include "widgets/training_dock.h"

#include <QAbstractItemView>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QThread>
#include <QToolButton>
#include <QVBoxLayout>
#include <cmath>
#include <exception>
#include <filesystem>

#include "core/learning/training_parameters.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"
#include "widgets/loss_chart.h"
#include "widgets/scroll_body.h"

namespace ink::widgets {
namespace {

QString qs(const std::string& s) {
  return QString::fromStdString(s);
}

/// "42 s", "3 min 20 s", "2 h 05 min".
QString duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long long t = std::llround(s);
  if (t < 60) return QString("%1 s").arg(t);
  if (t < 3600) return QString("%1 min %2 s").arg(t / 60).arg(t % 60, 2, 10, QChar('0'));
  return QString("%1 h %2 min").arg(t / 3600).arg((t % 3600) / 60, 2, 10, QChar('0'));
}

/// "mean reward m ± s (standard error) over N episodes"; one episode has no standard error.
QString rewardSummary(const ink::EvalReport& r) {
  if (r.episodes.size() == 1) return QString("reward %1 over 1 episode").arg(r.mean, 0, 'f', 3);
  return QString("mean reward %1 \u00b1 %2 (standard error) over %3 episodes")
      .arg(r.mean, 0, 'f', 3)
      .arg(r.std_error, 0, 'f', 3)
      .arg(r.episodes.size());
}

QTableWidgetItem* cell(const QString& text, Qt::Alignment align = Qt::AlignLeft) {
  auto* it = new QTableWidgetItem(text);
  it->setTextAlignment(align | Qt::AlignVCenter);
  it->setToolTip(text);
  return it;
}

QTableWidget* makeTable(const QStringList& headers, QWidget* parent) {
  auto* t = new QTableWidget(0, headers.size(), parent);
  t->setHorizontalHeaderLabels(headers);
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  t->horizontalHeader()->setStretchLastSection(true);
  t->verticalHeader()->setVisible(false);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->setSelectionBehavior(QAbstractItemView::SelectRows);
  t->setSelectionMode(QAbstractItemView::SingleSelection);
  t->setAlternatingRowColors(true);
  t->verticalHeader()->setDefaultSectionSize(t->fontMetrics().height() + 8);  // compact rows
  return t;
}

/// "+0.120", "-0.014", "0.000" (no "-0.000" for a difference that rounds to zero).
QString difference(double a, double b) {
  const double d = std::round((a - b) * 1000) / 1000;
  return d == 0 ? QString("0.000") : QString::asprintf("%+.3f", d);
}

/// A learned cell reaches the paper's number (given to two decimals) within one standard error:
/// the README's rule for its bold cells.
bool reachesPaper(const ink::TableRow& r) {
  return r.paper >= 0 && r.mean_reward + r.std_error >= r.paper - 0.005;
}

int threadCount() {
  return std::max(1, QThread::idealThreadCount());
}

/// Same folder whatever the spelling ("a/b/" and "a//b").
QString cleanPath(const QString& p) {
  return p.isEmpty() ? p : QDir::cleanPath(p);
}

}  // namespace

TrainingDock::TrainingDock(QWidget* parent) : QDockWidget("Training", parent) {
  setObjectName("TrainingDock");
  // jobs_ keeps one worker thread for the dock's life: torch's thread settings stay with it.
  connect(&jobs_, &JobRunner::progress, this, &TrainingDock::setProgress);
  connect(&jobs_, &JobRunner::failed, this,
          [this](const QString& error) { endJob(error, Outcome{}); });
  for (const char* name : {"quick", "paper"}) profiles_.push_back(ink::learning_profile(name));

  auto* body = new QWidget(this);
  auto* l = new QVBoxLayout(body);
  auto* fields = fields_ = new QWidget(body);
  auto* g = new QGridLayout(fields);
  g->setContentsMargins(0, 0, 0, 0);
  taskBox_ = new QComboBox(fields);
  for (const auto& t : ink::paper_task_names()) taskBox_->addItem(qs(t));
  taskBox_->setToolTip("the task of the demonstrations, the run and the evaluation");
  profileBox_ = new QComboBox(fields);
  for (const auto& p : profiles_) profileBox_->addItem(qs(p.name));
  profileBox_->setToolTip(
      "network size and image resolution (docs/learning.md): paper = ResNet43-8s on 320 x 240, "
      "quick = light nets on the 2x downsampled image");
  // Ranges and help from core's declaration (training_parameters.h), as inkctl checks them.
  auto whole = [fields](const char* key) {
    const ink::TrainingParameter& p = ink::training_parameter(key);
    auto* box = new QSpinBox(fields);
    box->setRange(static_cast<int>(p.min), static_cast<int>(p.max));
    box->setToolTip(p.help);
    box->setObjectName(key);
    return box;
  };
  demos_ = whole("demos");
  iterations_ = whole("iters");
  lr_ = new QDoubleSpinBox(fields);
  lr_->setDecimals(6);
  lr_->setRange(ink::training_parameter("learning-rate").min,
                ink::training_parameter("learning-rate").max);
  lr_->setSingleStep(1e-5);
  lr_->setToolTip(ink::training_parameter("learning-rate").help);
  seed_ = whole("seed");
  evalEpisodes_ = whole("episodes");
  folder_ = new QLineEdit(fields);
  folder_->setObjectName("outputFolder");
  folder_->setPlaceholderText("output folder (demos/, runs/, table.csv)");
  folder_->setToolTip(
      "OUT/demos/<task>/: demonstrations; OUT/runs/<task>_n<N>/: checkpoint and loss log; "
      "OUT/table.csv: results of `inkctl table --out OUT`");
  auto* browse = new QToolButton(fields);
  browse->setText("\u2026");
  browse->setToolTip("choose the output folder");
  int row = 0;
  auto pair = [&](const char* label, QWidget* w, int col) {
    g->addWidget(new QLabel(label, fields), row, col);
    g->addWidget(w, row, col + 1);
  };
  pair("Task", taskBox_, 0);
  pair("Profile", profileBox_, 2);
  ++row;
  pair("Demos", demos_, 0);
  pair("Iterations", iterations_, 2);
  ++row;
  pair("Learning rate", lr_, 0);
  pair("Seed", seed_, 2);
  ++row;
  pair("Eval episodes", evalEpisodes_, 0);
  ++row;
  g->addWidget(new QLabel("Output folder", fields), row, 0);
  auto* folderRow = new QHBoxLayout;
  folderRow->addWidget(folder_, 1);
  folderRow->addWidget(browse);
  g->addLayout(folderRow, row, 1, 1, 3);
  g->setColumnStretch(1, 1);
  g->setColumnStretch(3, 1);
  l->addWidget(fields);

  runLabel_ = new QLabel(body);
  runLabel_->setObjectName("runLabel");
  runLabel_->setWordWrap(true);
  runLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  l->addWidget(runLabel_);

  auto* buttons = new QHBoxLayout;
  generate_ = new QPushButton("Generate demos", body);
  train_ = new QPushButton("Train", body);
  stop_ = new QPushButton("Stop", body);
  resume_ = new QPushButton("Resume", body);
  evaluate_ = new QPushButton("Evaluate", body);
  tableButton_ = new QPushButton("Table", body);
  generate_->setObjectName("generateButton");
  train_->setObjectName("trainButton");
  stop_->setObjectName("stopButton");
  resume_->setObjectName("resumeButton");
  evaluate_->setObjectName("evaluateButton");
  tableButton_->setObjectName("tableButton");
  generate_->setToolTip("oracle episodes of the task into OUT/demos/<task>/ (rerun resumes)");
  train_->setToolTip("a new run on the first N demonstrations, into OUT/runs/<task>_n<N>/");
  stop_->setToolTip("stops the running job; training writes a checkpoint that Resume continues");
  resume_->setToolTip("continues the run of the task and N from its checkpoint");
  evaluate_->setToolTip(
      "test episodes of the task with the selected checkpoint (or the current run's)");
  tableButton_->setToolTip("the results table of OUT/table.csv beside the paper's numbers");
  for (auto* b : {generate_, train_, stop_, resume_, evaluate_, tableButton_})
    buttons->addWidget(b);
  l->addLayout(buttons);

  progress_ = new QProgressBar(body);
  progress_->setRange(0, 1000);
  progress_->setValue(0);
  progress_->setTextVisible(true);
  progress_->setFormat("idle");
  l->addWidget(progress_);
  status_ = new QLabel(body);
  status_->setObjectName("status");
  status_->setTextFormat(Qt::RichText);  // errors in red; all text HTML-escaped
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  l->addWidget(status_);

  tabs_ = new QTabWidget(body);
  chart_ = new LossChart(tabs_);
  tabs_->addTab(chart_, "Loss");
  checkpoints_ = makeTable(
      {"run", "iteration", "attention", "transport", "trained", "saved", "profile"}, tabs_);
  checkpoints_->setObjectName("checkpoints");
  checkpoints_->setToolTip(
      "the runs of the output folder; select one to see its curves and evaluate it, "
      "double-click to open it in the Policy tab");
  tabs_->addTab(checkpoints_, "Checkpoints");
  auto* evalPage = new QWidget(tabs_);
  auto* el = new QVBoxLayout(evalPage);
  el->setContentsMargins(0, 0, 0, 0);
  evalSummary_ = new QLabel("no evaluation yet", evalPage);
  evalSummary_->setWordWrap(true);
  evalSummary_->setTextFormat(Qt::RichText);
  evalSummary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  episodes_ = makeTable({"episode", "seed", "reward", "steps", "pick failures", "place failures"},
                        evalPage);
  episodes_->horizontalHeader()->setStretchLastSection(false);
  el->addWidget(evalSummary_);
  el->addWidget(episodes_, 1);
  tabs_->addTab(evalPage, "Evaluation");
  auto* tablePage = new QWidget(tabs_);
  auto* tl = new QVBoxLayout(tablePage);
  tl->setContentsMargins(0, 0, 0, 0);
  tableNote_ =
      new QLabel("Table reads OUT/table.csv written by `inkctl table --out OUT`.", tablePage);
  tableNote_->setWordWrap(true);
  table_ = makeTable({"task", "row", "demos", "reward", "\u00b1 s.e.", "episodes", "success",
                      "gain", "paper", "reward \u2212 paper"},
                     tablePage);
  table_->horizontalHeaderItem(6)->setToolTip("success rate: episodes with both circuits drawn");
  table_->horizontalHeaderItem(7)->setToolTip(
      "normalised gain (learned \u2212 noop) / (oracle \u2212 noop): 0 = no better than doing "
      "nothing, 1 = as good as the oracle");
  table_->horizontalHeader()->setStretchLastSection(false);
  tl->addWidget(tableNote_);
  tl->addWidget(table_, 1);
  tabs_->addTab(tablePage, "Table");
  l->addWidget(tabs_, 1);
  setWidget(scroll_body(body, this));

  connect(browse, &QToolButton::clicked, this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, "Output folder", outputFolder());
    if (!d.isEmpty()) setOutputFolder(d);
  });
  connect(folder_, &QLineEdit::editingFinished, this, &TrainingDock::folderChanged);
  connect(profileBox_, &QComboBox::currentIndexChanged, this, &TrainingDock::applyProfile);
  auto runChanged = [this] {  // task or N name another run folder
    updateRunLabel();
    updateButtons();
    reloadCurves();
  };
  connect(taskBox_, &QComboBox::currentIndexChanged, this, runChanged);
  connect(demos_, &QSpinBox::valueChanged, this, runChanged);
  connect(generate_, &QPushButton::clicked, this, &TrainingDock::generateDemos);
  connect(train_, &QPushButton::clicked, this, &TrainingDock::train);
  connect(stop_, &QPushButton::clicked, this, &TrainingDock::stop);
  connect(resume_, &QPushButton::clicked, this, &TrainingDock::resume);
  connect(evaluate_, &QPushButton::clicked, this, &TrainingDock::evaluate);
  connect(tableButton_, &QPushButton::clicked, this, &TrainingDock::showTable);
  connect(checkpoints_, &QTableWidget::itemSelectionChanged, this, [this] {
    showSelectedRun();
    reloadCurves();
    updateButtons();
  });
  connect(checkpoints_, &QTableWidget::cellDoubleClicked, this, [this](int r, int) {
    if (r >= 0 && r < checkpointCount() && runs_[r].error.empty())
      emit checkpointActivated(QFileInfo(qs(runs_[r].checkpoint)).absoluteFilePath());
  });

  demos_->setValue(1);
  setProfile("quick");
  updateRunLabel();
  updateButtons();
}

TrainingDock::~TrainingDock() = default;  // jobs_ cancels the running job and waits for it

void TrainingDock::addProfile(const ink::LearningProfile& p) {
  profiles_.push_back(p);
  profileBox_->addItem(qs(p.name));
}

const ink::LearningProfile& TrainingDock::profile() const {
  return profiles_.at(std::max(0, profileBox_->currentIndex()));
}

void TrainingDock::setOutputFolder(const QString& dir) {
  folder_->setText(dir);
  folderChanged();
}

void TrainingDock::folderChanged() {
  const QString out = outputFolder();
  if (out != profileFolder_) {
    profileFolder_ = out;
    // A table's cells are made with one profile: training or evaluating there with another
    // would give runs and numbers the table cannot use (other iterations, test episodes).
    const QString p = out.isEmpty() ? QString() : qs(ink::table_profile(out.toStdString()));
    if (!p.isEmpty() && p != profileName() && profileBox_->findText(p) >= 0) {
      setProfile(p);
      showStatus(QString("%1: a table of the %2 profile; profile set to %2").arg(out, p));
    }
  }
  refreshCheckpoints();
}

QString TrainingDock::outputFolder() const {
  return cleanPath(folder_->text().trimmed());
}

void TrainingDock::setTask(const QString& task) {
  taskBox_->setCurrentText(task);
}

QString TrainingDock::task() const {
  return taskBox_->currentText();
}

void TrainingDock::setDemos(int n) {
  demos_->setValue(n);
}

void TrainingDock::setIterations(int n) {
  iterations_->setValue(n);
}

void TrainingDock::setLearningRate(double lr) {
  lr_->setValue(lr);
}

void TrainingDock::setSeed(int seed) {
  seed_->setValue(seed);
}

void TrainingDock::setProfile(const QString& name) {
  const int i = profileBox_->findText(name);
  if (i < 0) return;
  QSignalBlocker block(profileBox_);
  profileBox_->setCurrentIndex(i);
  applyProfile();
}

QString TrainingDock::profileName() const {
  return qs(profile().name);
}

void TrainingDock::applyProfile() {
  iterations_->setValue(profile().iterations);
  evalEpisodes_->setValue(profile().eval_episodes);
  lr_->setValue(profile().policy.learning_rate);
}

void TrainingDock::setEvalEpisodes(int n) {
  evalEpisodes_->setValue(n);
}

QString TrainingDock::runFolder() const {
  const QString out = outputFolder();
  if (out.isEmpty()) return {};
  return qs(ink::table_run_dir(out.toStdString(), task().toStdString(), demos_->value()));
}

QString TrainingDock::cellFile() const {
  const QString out = outputFolder();
  if (out.isEmpty()) return {};
  return qs(ink::table_cell_file(out.toStdString(), task().toStdString(),
                                 "n" + std::to_string(demos_->value())));
}

QString TrainingDock::statusText() const {
  return statusPlain_;
}

QString TrainingDock::runText() const {
  return runLabel_->text();
}

void TrainingDock::showTab(const QString& name) {
  for (int i = 0; i < tabs_->count(); ++i)
    if (tabs_->tabText(i) == name) tabs_->setCurrentIndex(i);
}

bool TrainingDock::startJob(Job job, const QString& what, Work work) {
  if (isBusy()) return false;
  job_ = job;
  updateButtons();
  updateRunLabel();
  setProgress(0, what);
  showStatus(what);
  jobs_.submit(
      [work = std::move(work)](const JobContext& context) {
        Outcome outcome;
        work(context, &outcome);
        return outcome;
      },
      [this](const Outcome& outcome) { endJob({}, outcome); });
  return true;
}

void TrainingDock::endJob(const QString& error, const Outcome& outcome) {
  const Job job = job_;
  job_ = Job::None;
  chart_->flush();
  progress_->setFormat(error.isEmpty() ? (outcome.cancelled ? "stopped" : "done") : "failed");
  refreshCheckpoints();  // first: the job's outcome is the last word in the status line
  if (error.isEmpty()) {
    showStatus(outcome.text);
    emit message(outcome.text);
  } else {
    showError(error);
    if (job == Job::Evaluate)
      evalSummary_->setText(
          QString("<span style='color:#c00'>%1</span>").arg(error.toHtmlEscaped()));
  }
  updateButtons();
  emit jobFinished(job, error.isEmpty() && !outcome.cancelled);
}

void TrainingDock::setProgress(double fraction, const QString& text) {
  const double f = std::clamp(fraction, 0.0, 1.0);
  progress_->setValue(static_cast<int>(std::lround(f * 1000)));
  // One decimal below 10 %: a long run shows it moves ("0.5 %", not "0 %").
  progress_->setFormat(QString::number(f * 100, 'f', f < 0.1 ? 1 : 0) + " % \u00b7 " + text);
}

void TrainingDock::showError(const QString& text) {
  status_->setText(QString("<span style='color:#c00'>%1</span>").arg(text.toHtmlEscaped()));
  status_->setToolTip(text);
  statusPlain_ = text;
  emit message(text);
}

void TrainingDock::showStatus(const QString& text) {
  status_->setText(text.toHtmlEscaped());
  status_->setToolTip(text);
  statusPlain_ = text;
}

void TrainingDock::generateDemos() {
  const QString out = outputFolder();
  if (out.isEmpty()) return showError("output folder: not set");
  ink::DemoOptions o;
  o.task = task().toStdString();
  o.episodes = demos_->value();
  o.seed = static_cast<std::uint64_t>(seed_->value());
  const std::string root = out.toStdString();
  startJob(Job::Demos, QString("generating %1 demonstrations of %2").arg(o.episodes).arg(task()),
           [o, root](const JobContext& job, Outcome* res) {
             ink::Environment env;
             // generate_demos writes DIR/<task>/, which is table_demos_dir(root, task).
             const ink::DemoReport r =
                 ink::generate_demos(env, o, root + "/demos", job.progress(), &job.token());
             res->cancelled = r.cancelled;
             res->text = QString(
                             "%1: %2 demonstrations in %3 (%4 rejected below reward %5, %6 "
                             "seeds without a scene)")
                             .arg(qs(o.task))
                             .arg(r.accepted)
                             .arg(qs(ink::table_demos_dir(root, o.task)))
                             .arg(r.rejected)
                             .arg(o.threshold)
                             .arg(r.no_scene);
             if (!r.cancelled && r.accepted < o.episodes)
               res->text += QString(": only %1 of %2 wanted").arg(r.accepted).arg(o.episodes);
             if (r.cancelled) res->text += " (stopped)";
           });
}

void TrainingDock::train() {
  startTraining(false);
}

void TrainingDock::resume() {
  startTraining(true);
}

void TrainingDock::startTraining(bool resume) {
  const QString out = outputFolder();
  if (out.isEmpty()) return showError("output folder: not set");
  const std::string task = this->task().toStdString();
  const int n = demos_->value();
  const std::string demosDir = ink::table_demos_dir(out.toStdString(), task);
  const std::string run = ink::table_run_dir(out.toStdString(), task, n);
  // A finished table cell's loss log is that cell's record (committed, its checkpoint maybe not):
  // a new run there would overwrite it.
  const std::string cell = cellFile().toStdString();
  if (!resume && std::filesystem::exists(cell) && !ink::Trainer::has_checkpoint(run))
    return showError(qs(ink::Error(cell, "",
                                   "a finished table cell; its run's loss log is the "
                                   "cell's record: choose another output folder or "
                                   "number of demos")
                            .what()));
  ink::TrainConfig tc;
  const ink::LearningProfile& p = profile();
  tc.policy = p.policy;
  tc.policy.threads = threadCount();
  tc.policy.learning_rate = lr_->value();
  tc.policy.seed = static_cast<std::uint64_t>(seed_->value());
  tc.iterations = iterations_->value();
  tc.checkpoint_every = std::min(p.checkpoint_every, tc.iterations);
  tc.seed = tc.policy.seed;
  tc.profile = p.name;
  checkpoints_->clearSelection();
  chart_->setTitle(qs(run));
  const QString what = resume ? QString("resuming %1").arg(qs(run))
                              : QString("training %1 on %2 demonstrations").arg(qs(task)).arg(n);
  startJob(
      Job::Train, what, [this, resume, tc, n, demosDir, run](const JobContext& job, Outcome* res) {
        const ink::DemoDataset ds = ink::DemoDataset::load(demosDir, n);
        if (ds.size() == 0)
          throw ink::Error(demosDir, "", "no demonstrations (Generate demos first)");
        if (ds.size() < n)
          throw ink::Error(demosDir, "",
                           std::to_string(ds.size()) + " demonstrations, " + std::to_string(n) +
                               " wanted (Generate demos first)");
        if (!resume && ink::Trainer::has_checkpoint(run))
          throw ink::Error(ink::Trainer::checkpoint_file(run), "",
                           "the run folder already holds a run: Resume it, or choose another "
                           "output folder or number of demos");
        if (resume && !ink::Trainer::has_checkpoint(run))
          throw ink::Error(run, "", "no checkpoint to resume (Train first)");
        ink::Trainer t =
            resume ? ink::Trainer::resume(ds, run, tc.policy.threads) : ink::Trainer(tc, ds, run);
        const std::vector<ink::LossRow> rows = t.losses();
        const int total = t.config().iterations;
        const int start = t.iteration();
        job.post([this, rows, total, start] {
          chart_->setIterations(total);
          chart_->setRows(rows);
          setProgress(static_cast<double>(start) / total,
                      QString("iteration %1/%2: starting").arg(start).arg(total));
        });
        t.set_iteration_callback([this, job](const ink::TrainIteration& it) {
          job.post([this, it] {
            chart_->append(it.losses);
            setProgress(static_cast<double>(it.losses.iteration) / it.iterations,
                        QString("iteration %1/%2 \u00b7 %3 it/s \u00b7 ETA %4")
                            .arg(it.losses.iteration)
                            .arg(it.iterations)
                            .arg(it.rate, 0, 'f', it.rate < 10 ? 2 : 0)
                            .arg(duration(it.eta)));
          });
        });
        if (start >= total) {
          res->text = QString("%1: the run is finished (%2/%3 iterations)")
                          .arg(qs(run))
                          .arg(start)
                          .arg(total);
          return;
        }
        const ink::TrainStatus st = t.run({}, &job.token());
        const auto& l = t.losses();
        const QString losses = l.empty() ? QString()
                                         : QString(": attention %1, transport %2, %3 of training")
                                               .arg(l.back().attention, 0, 'f', 4)
                                               .arg(l.back().transport, 0, 'f', 4)
                                               .arg(duration(l.back().seconds));
        res->cancelled = st != ink::TrainStatus::Finished;
        res->text =
            res->cancelled
                ? QString("%1: stopped at iteration %2/%3, checkpoint written (Resume continues)%4")
                      .arg(qs(run))
                      .arg(t.iteration())
                      .arg(total)
                      .arg(losses)
                : QString("%1: finished at iteration %2%3")
                      .arg(qs(run))
                      .arg(t.iteration())
                      .arg(losses);
      });
}

void TrainingDock::stop() {
  if (!isBusy()) return;
  jobs_.stop();  // the job returns early; its outcome is still shown
  showStatus(job_ == Job::Train ? "stopping at the next iteration (a checkpoint is written)\u2026"
                                : "stopping after the running episode\u2026");
}

void TrainingDock::requestStopAndWait() {
  if (!isBusy()) return;
  stop();
  jobs_.wait();  // the job's last results are shown before this returns
}

bool TrainingDock::confirmClose() {
  if (!isBusy()) return true;
  const QString what = isTraining() ? "Training is running. Stop it at the next iteration (a "
                                      "checkpoint is written, Resume continues) and close?"
                                    : "A job is running in the Training dock. Stop it and close?";
  if (QMessageBox::question(this, "Training", what, QMessageBox::Yes | QMessageBox::No,
                            QMessageBox::No) != QMessageBox::Yes)
    return false;
  requestStopAndWait();
  return true;
}

QString TrainingDock::selectedCheckpoint() const {
  const auto sel = checkpoints_->selectionModel()->selectedRows();
  if (sel.isEmpty()) return {};
  const int r = sel.first().row();
  return r < checkpointCount() && runs_[r].error.empty() ? qs(runs_[r].checkpoint) : QString();
}

void TrainingDock::selectCheckpoint(int row) {
  if (row < 0 || row >= checkpoints_->rowCount())
    checkpoints_->clearSelection();
  else
    checkpoints_->selectRow(row);
}

void TrainingDock::evaluate() {
  QString file = selectedCheckpoint();
  if (file.isEmpty() && !runFolder().isEmpty())
    file = qs(ink::Trainer::checkpoint_file(runFolder().toStdString()));
  if (file.isEmpty()) return showError("output folder: not set");
  if (!QFileInfo::exists(file))
    return showError(file + ": no checkpoint (Train first, or select one in Checkpoints)");
  const std::string task = this->task().toStdString();
  const int episodes = evalEpisodes_->value();
  const auto seed = static_cast<std::uint64_t>(seed_->value());
  hasEval_ = false;
  episodes_->setRowCount(0);
  evalSummary_->setText(QString("evaluating %1 on %2 test episodes of %3\u2026")
                            .arg(file.toHtmlEscaped())
                            .arg(episodes)
                            .arg(qs(task)));
  showTab("Evaluation");
  const std::string ckpt = file.toStdString();
  startJob(Job::Evaluate, QString("evaluating %1").arg(file),
           [this, ckpt, task, episodes, seed](const JobContext& job, Outcome* res) {
             const ink::Policy policy = ink::load_policy(ckpt, threadCount());
             ink::Environment env;
             const ink::EvalReport r =
                 ink::evaluate(env, task, episodes, seed, ink::policy_agent(policy), "policy",
                               job.progress(), &job.token());
             res->cancelled = r.cancelled;
             res->text = QString("%1 with %2: %3%4")
                             .arg(qs(task))
                             .arg(qs(ckpt))
                             .arg(rewardSummary(r))
                             .arg(r.cancelled ? " (stopped)" : "");
             job.post([this, r, ckpt] { showEvaluation(r, qs(ckpt)); });
           });
}

void TrainingDock::showEvaluation(const ink::EvalReport& r, const QString& checkpoint) {
  eval_ = r;
  hasEval_ = true;
  episodes_->setRowCount(0);
  for (std::size_t i = 0; i < r.episodes.size(); ++i) {
    const ink::EpisodeResult& e = r.episodes[i];
    const int row = episodes_->rowCount();
    episodes_->insertRow(row);
    const QString cells[6] = {QString::number(i + 1),
                              QString::number(e.seed),
                              QString::number(e.reward, 'f', 4),
                              QString::number(e.steps),
                              QString::number(e.pick_failures),
                              QString::number(e.place_failures)};
    for (int c = 0; c < 6; ++c) episodes_->setItem(row, c, cell(cells[c], Qt::AlignRight));
  }
  evalSummary_->setText(
      QString("<b>%1</b> of %2%3; %4 pick and %5 place failures%6<br>checkpoint %7")
          .arg(rewardSummary(r))
          .arg(qs(r.task))
          .arg(r.skipped_seeds ? QString(" (%1 seeds without a scene skipped)").arg(r.skipped_seeds)
                               : QString())
          .arg(r.pick_failures)
          .arg(r.place_failures)
          .arg(r.cancelled ? " (stopped)" : "")
          .arg(checkpoint.toHtmlEscaped()));
}

void TrainingDock::showTable() {
  const QString out = outputFolder();
  if (out.isEmpty()) return showError("output folder: not set");
  std::vector<ink::TableRow> rows;
  try {
    rows = ink::read_paper_table(out.toStdString());
  } catch (const std::exception& e) {
    return showError(QString::fromStdString(e.what()));
  }
  table_->setRowCount(0);
  for (const ink::TableRow& r : rows) {
    const int row = table_->rowCount();
    table_->insertRow(row);
    const bool paper = r.paper >= 0;
    const QString cells[10] = {
        qs(r.task),
        qs(r.row),
        r.demos ? QString::number(r.demos) : QString(),
        QString::number(r.mean_reward, 'f', 3),
        QString::number(r.std_error, 'f', 3),
        QString::number(r.episodes),
        r.success_rate >= 0 ? QString("%1 %").arg(100 * r.success_rate, 0, 'f', 0) : QString(),
        std::isfinite(r.gain) ? QString::number(r.gain, 'f', 2) : QString(),
        paper ? QString::number(r.paper, 'f', 2) : QString(),
        paper ? difference(r.mean_reward, r.paper) : QString()};
    const bool reached = r.row == "learned" && reachesPaper(r);
    for (int c = 0; c < 10; ++c) {
      auto* it = cell(cells[c], c >= 2 ? Qt::AlignRight : Qt::AlignLeft);
      if (r.row != "learned") it->setForeground(QColor(110, 110, 110));
      if (reached && c == 3) {
        QFont f = it->font();
        f.setBold(true);
        it->setFont(f);
      }
      table_->setItem(row, c, it);
    }
  }
  tableNote_->setText(
      QString(
          "%1/table.csv: %2 rows; paper = the paper's Table (n = 1, 10, 100 "
          "demonstrations); a bold reward reaches it within one standard error; grey rows are the "
          "oracle, no-op (no action) and random references")
          .arg(out)
          .arg(rows.size()));
  showTab("Table");
  showStatus(QString("read %1/table.csv").arg(out));
}

void TrainingDock::refreshCheckpoints() {
  const QString keep = selectedCheckpoint();
  const QString out = outputFolder();
  runs_.clear();
  checkpoints_->setRowCount(0);
  if (!out.isEmpty() && QFileInfo::exists(out)) {
    try {
      runs_ = ink::find_runs(out.toStdString());
    } catch (const std::exception& e) {
      showError(QString::fromStdString(e.what()));
    }
  }
  const QDir base(out);
  QSignalBlocker block(checkpoints_);
  int select = -1;
  for (const ink::RunInfo& r : runs_) {
    const int row = checkpoints_->rowCount();
    checkpoints_->insertRow(row);
    const QString rel = base.relativeFilePath(qs(r.dir));
    checkpoints_->setItem(row, 0, cell(rel == "." ? QString("(this folder)") : rel));
    if (!r.error.empty()) {
      auto* it = cell(qs(r.error));
      it->setForeground(QColor(200, 0, 0));
      checkpoints_->setItem(row, 1, it);
      checkpoints_->setSpan(row, 1, 1, checkpoints_->columnCount() - 1);
      continue;
    }
    const auto& h = r.header;
    checkpoints_->setItem(
        row, 1, cell(QString("%1/%2").arg(h.iteration).arg(h.config.iterations), Qt::AlignRight));
    const QString none = r.loss_error.empty() ? "-" : "bad log";
    checkpoints_->setItem(
        row, 2,
        cell(r.has_loss ? QString::number(r.loss.attention, 'f', 4) : none, Qt::AlignRight));
    checkpoints_->setItem(
        row, 3,
        cell(r.has_loss ? QString::number(r.loss.transport, 'f', 4) : none, Qt::AlignRight));
    checkpoints_->setItem(row, 4,
                          cell(r.has_loss ? duration(r.loss.seconds) : none, Qt::AlignRight));
    if (!r.loss_error.empty())
      for (int c = 2; c <= 4; ++c) {
        checkpoints_->item(row, c)->setToolTip(qs(r.loss_error));
        checkpoints_->item(row, c)->setForeground(QColor(200, 0, 0));
      }
    checkpoints_->setItem(
        row, 5, cell(QFileInfo(qs(r.checkpoint)).lastModified().toString("yyyy-MM-dd hh:mm:ss")));
    checkpoints_->setItem(row, 6, cell(qs(h.config.profile)));
    if (qs(r.checkpoint) == keep) select = row;
  }
  if (select >= 0) checkpoints_->selectRow(select);
  updateRunLabel();
  updateButtons();
  reloadCurves();
}

void TrainingDock::showSelectedRun() {
  const auto sel = checkpoints_->selectionModel()->selectedRows();
  if (isBusy() || sel.isEmpty() || sel.first().row() >= checkpointCount()) return;
  const ink::RunInfo& r = runs_[sel.first().row()];
  if (!r.error.empty() || r.header.task.empty() || taskBox_->findText(qs(r.header.task)) < 0)
    return;  // a checkpoint that predates the task field keeps the fields as they are
  setTask(qs(r.header.task));
  setDemos(static_cast<int>(r.header.demos.size()));
}

void TrainingDock::reloadCurves() {
  if (isTraining()) return;
  QString dir = runFolder();
  const auto sel = checkpoints_->selectionModel()->selectedRows();
  if (!sel.isEmpty() && sel.first().row() < checkpointCount())
    dir = qs(runs_[sel.first().row()].dir);
  if (dir.isEmpty()) {
    chart_->setRows({});
    chart_->setTitle("no output folder");
    return;
  }
  const QString log = dir + "/loss.csv";
  const ink::RunInfo* run = findRun(dir);
  const int total = run && run->error.empty() ? run->header.config.iterations : 0;
  if (!QFileInfo::exists(log)) {
    chart_->setIterations(total);
    chart_->setRows({});
    chart_->setTitle(QString("%1: no loss log yet").arg(dir));
    return;
  }
  try {
    const std::vector<ink::LossRow> rows = ink::read_loss_log(log.toStdString());
    chart_->setIterations(total);
    chart_->setRows(rows);
    chart_->setTitle(QString("%1 (%2 iterations logged)").arg(log).arg(rows.size()));
  } catch (const std::exception& e) {
    chart_->setRows({});
    chart_->setTitle(log);
    showError(QString::fromStdString(e.what()));
  }
}

const ink::RunInfo* TrainingDock::findRun(const QString& dir) const {
  for (const ink::RunInfo& r : runs_)
    if (cleanPath(qs(r.dir)) == cleanPath(dir)) return &r;
  return nullptr;
}

void TrainingDock::updateRunLabel() {
  const QString run = runFolder();
  if (run.isEmpty()) {
    runLabel_->setText("Choose an output folder (an `inkctl table --out` folder works too).");
    return;
  }
  const ink::RunInfo* r = findRun(run);
  const bool cell = QFileInfo::exists(cellFile());
  const QString state =
      isTraining() ? QString("training\u2026")
      : !r && cell ? QString("the run of a finished table cell (its loss log, no checkpoint)")
      : !r         ? (QFileInfo::exists(run + "/loss.csv")
                          ? QString("a loss log but no checkpoint: Train starts a new run")
                          : QString("no checkpoint yet: Train starts it"))
      : !r->error.empty() ? QString("its checkpoint does not load (see Checkpoints)")
      : r->header.iteration >= r->header.config.iterations
          ? QString("finished, %1 iterations").arg(r->header.iteration)
          : QString("checkpoint at iteration %1/%2: Resume continues")
                .arg(r->header.iteration)
                .arg(r->header.config.iterations);
  runLabel_->setText(QString("run folder %1 \u2014 %2").arg(run, state));
}

void TrainingDock::updateButtons() {
  const bool idle = !isBusy();
  const ink::RunInfo* r = findRun(runFolder());
  const bool current = r && r->error.empty();
  const bool resumable = current && r->header.iteration < r->header.config.iterations;
  const bool evaluable = current || !selectedCheckpoint().isEmpty();
  fields_->setEnabled(idle);
  for (auto* b : {generate_, train_, tableButton_}) b->setEnabled(idle);
  resume_->setEnabled(idle && resumable);
  evaluate_->setEnabled(idle && evaluable);
  stop_->setEnabled(!idle);
}

}  // namespace ink::widgets
