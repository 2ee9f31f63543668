#include "widgets/simulation_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <exception>

#include "core/scene/action_list.h"

namespace ink::widgets {

/// The worker's state: only touched on the runner's single thread.
struct SimulationPanel::Session {
  std::unique_ptr<ink::Environment> env;
};

/// What a Reset, Step or Run all was started with (the same for each of its steps).
struct SimulationPanel::Run {
  ink::Scene scene;
  ink::PlannerKind planner = ink::PlannerKind::AnyAngle;
  bool noisy = false;
  std::uint64_t seed = 0;
  std::vector<ink::Action> actions;
  bool fromFile = false;
  bool all = false;
  std::optional<ink::Action> external;
};

/// What a job reports back to the GUI thread.
struct SimulationPanel::Result {
  bool reset = false;
  QString error;
  int steps = 0, total = 0;
  bool done = false;
  double reward = 0;
  bool stepped = false;
  ink::Action action;
  ink::StepInfo info;
  QImage colormap;
  std::shared_ptr<const ink::FusedHeightmap> observation;
  ink::Scene scene;
};

namespace {

QImage colormapImage(const ink::FusedHeightmap& m) {
  QImage img(m.cols, m.rows, QImage::Format_RGB32);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      const std::size_t i = (static_cast<std::size_t>(r) * m.cols + c) * 3;
      img.setPixel(c, m.rows - 1 - r, qRgb(m.rgb[i], m.rgb[i + 1], m.rgb[i + 2]));
    }
  return img;
}

QString pose(const ink::Pose2& p) {
  return QString("(%1, %2 mm, %3\u00b0)")
      .arg(p.x * 1000, 0, 'f', 1)
      .arg(p.y * 1000, 0, 'f', 1)
      .arg(p.yaw * 180 / M_PI, 0, 'f', 1);
}

}  // namespace

SimulationPanel::SimulationPanel(SceneDocument* doc, QWidget* parent)
    : QWidget(parent), doc_(doc), session_(std::make_shared<Session>()) {
  auto* l = new QVBoxLayout(this);
  auto* bar = new QHBoxLayout;
  reset_ = new QPushButton("Reset", this);
  step_ = new QPushButton("Step", this);
  run_ = new QPushButton("Run all", this);
  stopButton_ = new QPushButton("Stop", this);
  for (auto* b : {reset_, step_, run_, stopButton_}) bar->addWidget(b);
  bar->addSpacing(12);
  auto* oracle = new QPushButton("Use oracle", this);
  auto* load = new QPushButton("Load actions...", this);
  bar->addWidget(oracle);
  bar->addWidget(load);
  bar->addStretch(1);
  l->addLayout(bar);
  // Second row: what runs and how (one long row made the tab, and the window, too wide).
  bar = new QHBoxLayout;
  actionsLabel_ = new QLabel("actions: the scene's oracle", this);
  bar->addWidget(actionsLabel_);
  bar->addSpacing(12);
  bar->addWidget(new QLabel("planner", this));
  planner_ = new QComboBox(this);
  planner_->addItem("anyangle", int(ink::PlannerKind::AnyAngle));
  planner_->addItem("paper", int(ink::PlannerKind::Paper));
  planner_->addItem("reference", int(ink::PlannerKind::Reference));
  bar->addWidget(planner_);
  noise_ = new QCheckBox("depth noise", this);
  bar->addWidget(noise_);
  bar->addWidget(new QLabel("seed", this));
  seed_ = new QSpinBox(this);
  seed_->setRange(0, 1000000);
  bar->addWidget(seed_);
  bar->addStretch(1);
  l->addLayout(bar);

  auto* split = new QSplitter(Qt::Horizontal, this);
  table_ = new QTableWidget(0, 6, split);
  table_->setHorizontalHeaderLabels(
      {"step", "pick", "pick status", "place", "place status", "circuits drawn"});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  image_ = new QLabel(split);
  image_->setAlignment(Qt::AlignCenter);
  image_->setMinimumSize(330, 250);
  image_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);  // the pixmap follows
  image_->installEventFilter(this);
  image_->setToolTip(
      "fused colormap of the latest observation, +y up, scaled to the area (whole pixels)");
  image_->setText(
      "Reset to start an episode of the current scene.\nThe fused colormap of the\nlatest "
      "observation is shown here.");
  split->addWidget(table_);
  split->addWidget(image_);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);
  split->setSizes({900, 520});
  l->addWidget(split, 1);
  auto* bottom = new QHBoxLayout;
  status_ = new QLabel("no episode", this);
  status_->setWordWrap(true);
  open_ = new QPushButton("Open final scene as new scene", this);
  bottom->addWidget(status_, 1);
  bottom->addWidget(open_);
  l->addLayout(bottom);

  connect(reset_, &QPushButton::clicked, this, &SimulationPanel::resetEpisode);
  connect(step_, &QPushButton::clicked, this, &SimulationPanel::step);
  connect(run_, &QPushButton::clicked, this, &SimulationPanel::runAll);
  connect(stopButton_, &QPushButton::clicked, this, &SimulationPanel::stop);
  connect(oracle, &QPushButton::clicked, this, &SimulationPanel::useOracle);
  connect(load, &QPushButton::clicked, this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, "Actions file", {}, "Actions (*.json)");
    if (!p.isEmpty()) loadActions(p);
  });
  connect(open_, &QPushButton::clicked, this, [this] {
    if (hasFinal_) emit openScene(final_);
  });
  updateButtons();
}

SimulationPanel::~SimulationPanel() = default;  // jobs_ drops a running step and waits for it

bool SimulationPanel::loadActions(const QString& path) {
  try {
    actions_ = ink::load_actions(path.toStdString());
  } catch (const std::exception& e) {
    status_->setText(QString("<span style='color:#c00'>%1</span>")
                         .arg(QString::fromStdString(e.what()).toHtmlEscaped()));
    emit message(QString::fromStdString(e.what()));
    return false;
  }
  fromFile_ = true;
  actionsLabel_->setText(
      QString("actions: %1 (%2)").arg(QFileInfo(path).fileName()).arg(actions_.size()));
  return true;
}

void SimulationPanel::useOracle() {
  fromFile_ = false;
  actions_.clear();
  actionsLabel_->setText("actions: the scene's oracle");
}

QString SimulationPanel::stepStatus(int k) const {
  // Rows are numbered by step (1, 2, ...); a "0 (reset)" row lists what reset() drew.
  for (int row = 0; row < table_->rowCount(); ++row)
    if (table_->item(row, 0)->text() == QString::number(k + 1))
      return table_->item(row, 2)->text() + " / " + table_->item(row, 4)->text();
  return {};
}

void SimulationPanel::resetEpisode() {
  submit(true, false);
}

void SimulationPanel::step() {
  submit(!started_ || done_, false);
}

void SimulationPanel::runAll() {
  submit(!started_ || done_, true);
}

void SimulationPanel::stop() {
  stopping_ = true;
  status_->setText(status_->text() + " \u2014 stopping after this step");
}

void SimulationPanel::stepWith(const ink::Action& action) {
  QString why;
  if (busy_)
    why = "the simulation is busy";
  else if (!episodeRunning())
    why = done_ ? "the episode is done: Reset first" : "no episode: Reset first";
  if (!why.isEmpty()) {
    emit message("simulation: " + why);
    return;
  }
  submit(false, false, action);
}

void SimulationPanel::submit(bool reset, bool all, const std::optional<ink::Action>& external) {
  if (busy_) return;
  if (!doc_->isValid()) {
    status_->setText("the scene is invalid (see Validation): not simulated");
    return;
  }
  busy_ = true;
  stopping_ = false;
  updateButtons();
  if (reset) {
    table_->setRowCount(0);
    hasFinal_ = false;
    status_->setText("loading the robot and resetting\u2026");
  } else {
    status_->setText(QString("step %1 running\u2026").arg(steps_ + 1));
  }
  auto run = std::make_shared<Run>();
  run->scene = doc_->scene();
  run->planner = static_cast<ink::PlannerKind>(planner_->currentData().toInt());
  run->noisy = noise_->isChecked();
  run->seed = seed_->value();
  run->actions = actions_;
  run->fromFile = fromFile_;
  run->all = all;
  run->external = external;
  runStep(run, reset);
}

void SimulationPanel::runStep(std::shared_ptr<const Run> run, bool first) {
  auto session = session_;
  jobs_.submit(
      [session, run, first](const JobContext&) {
        Result r;
        try {
          if (first) {
            ink::EnvironmentOptions opt;
            opt.planner = run->planner;
            if (run->noisy) opt.depth_noise = {0.0002, 0.0008};
            session->env = std::make_unique<ink::Environment>(opt);
            const ink::Observation o = session->env->reset(run->scene, run->seed);
            r.reset = true;
            r.info.drawn = session->env->drawn_at_reset();  // inverted, one step: circuit A
            r.colormap = colormapImage(o.heightmap);
            r.observation = std::make_shared<const ink::FusedHeightmap>(o.heightmap);
          } else if (session->env) {
            auto& env = *session->env;
            const int k = env.steps_taken();
            bool have = false;
            if (run->external) {
              have = true;
              r.action = *run->external;
            } else if (run->fromFile) {
              have = k < static_cast<int>(run->actions.size());
              if (have) r.action = run->actions[k];
            } else {
              have = env.oracle_action(&r.action);
            }
            if (!have) {
              r.error = run->fromFile ? "the action list has no action left"
                                      : "the oracle has no step left";
            } else {
              const ink::StepResult s = env.step(r.action);
              r.stepped = true;
              r.info = s.info;
              r.done = s.done;
              r.reward = s.done ? s.reward : 0;
              r.colormap = colormapImage(s.observation.heightmap);
              r.observation = std::make_shared<const ink::FusedHeightmap>(s.observation.heightmap);
            }
          } else {
            r.error = "no episode: press Reset";
          }
          if (session->env) {
            r.steps = session->env->steps_taken();
            r.total = session->env->episode_steps();
            r.done = r.done || r.steps >= r.total;
            r.scene = session->env->scene();
          }
        } catch (const std::exception& e) {
          r.error = QString::fromStdString(e.what());
        }
        return r;
      },
      [this, run](const Result& r) {
        const bool more = run->all && r.error.isEmpty() && !r.done && !stopping_;
        if (more) runStep(run, false);  // the next step runs while this one is shown
        apply(r);
        if (!more) {
          busy_ = false;
          updateButtons();
        }
        emit progressed();
      });
}

void SimulationPanel::apply(const Result& r) {
  if (r.reset) {
    started_ = true;
    done_ = false;
    reward_ = 0;
  }
  steps_ = r.steps;
  total_ = r.total;
  if (!r.scene.electrodes.bars.empty()) {
    final_ = r.scene;
    hasFinal_ = true;
    if (r.reset || r.stepped) emit worldUpdated(final_, r.info);
  }
  if (!r.colormap.isNull()) {
    colormap_ = r.colormap;
    showColormap();
  }
  if (r.observation) observation_ = r.observation;
  QStringList drawn;
  for (const auto& c : r.info.drawn)
    drawn << (c.feasible ? QString("%1: %2 mm, r %3")
                               .arg(ink::to_string(c.circuit))
                               .arg(c.length * 1000, 0, 'f', 1)
                               .arg(c.reward, 0, 'f', 3)
                         : QString("%1: infeasible (%2)")
                               .arg(ink::to_string(c.circuit), QString::fromStdString(c.reason)));
  if (r.reset && !drawn.isEmpty()) {
    // Inverted electrodes, one step: circuit A is drawn before the first observation.
    const int row = table_->rowCount();
    table_->insertRow(row);
    const QString cells[6] = {"0", "(reset)", "", "", "", drawn.join("; ")};
    for (int c = 0; c < 6; ++c) table_->setItem(row, c, new QTableWidgetItem(cells[c]));
  }
  if (r.stepped) {
    const int row = table_->rowCount();
    table_->insertRow(row);
    const QString cells[6] = {QString::number(r.info.step + 1), pose(r.action.pick),
                              ink::to_string(r.info.pick),      pose(r.action.place),
                              ink::to_string(r.info.place),     drawn.join("; ")};
    for (int c = 0; c < 6; ++c) {
      auto* it = new QTableWidgetItem(cells[c]);
      if ((c == 2 && r.info.pick != ink::PrimitiveStatus::Ok) ||
          (c == 4 && r.info.place != ink::PrimitiveStatus::Ok))
        it->setForeground(QColor(200, 0, 0));
      it->setToolTip(cells[c]);
      table_->setItem(row, c, it);
    }
  }
  if (r.done && r.stepped) {
    done_ = true;
    reward_ = r.reward;
  }
  if (!r.error.isEmpty()) {
    status_->setText(QString("<span style='color:#c00'>%1</span>").arg(r.error.toHtmlEscaped()));
    emit message(r.error);
  } else if (done_) {
    status_->setText(QString("<b>episode done</b>: %1 of %2 steps, total reward %3")
                         .arg(steps_)
                         .arg(total_)
                         .arg(reward_, 0, 'f', 3));
  } else {
    status_->setText(QString("%1 of %2 steps taken").arg(steps_).arg(total_));
  }
  if (r.observation) emit observed(*observation_, steps_);
}

void SimulationPanel::updateButtons() {
  reset_->setEnabled(!busy_);
  step_->setEnabled(!busy_);
  run_->setEnabled(!busy_);
  stopButton_->setEnabled(busy_);
  open_->setEnabled(!busy_ && hasFinal_);
}

void SimulationPanel::showColormap() {
  if (colormap_.isNull()) return;
  // The largest whole-pixel scale that fits (at least 1): crisp pixels, nothing clipped.
  const int k = std::max(
      1, std::min(image_->width() / colormap_.width(), image_->height() / colormap_.height()));
  const QSize fit = colormap_.size().scaled(image_->size(), Qt::KeepAspectRatio);
  const QSize size = k >= 2 ? colormap_.size() * k : fit;
  image_->setPixmap(QPixmap::fromImage(colormap_).scaled(
      size, Qt::KeepAspectRatio, k >= 2 ? Qt::FastTransformation : Qt::SmoothTransformation));
}

bool SimulationPanel::eventFilter(QObject* watched, QEvent* event) {
  if (watched == image_ && event->type() == QEvent::Resize) showColormap();
  return QWidget::eventFilter(watched, event);
}

}  // namespace ink::widgets
