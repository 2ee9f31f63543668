#include "widgets/policy_tab.h"

#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenu>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSlider>
#include <QSplitter>
#include <QToolButton>
#include <QVBoxLayout>
#include <climits>
#include <cmath>
#include <exception>

#include "core/learning/demo_dataset.h"
#include "core/perception/rgbd_capture.h"
#include "core/sim/environment.h"
#include "core/sim/pick_place.h"
#include "widgets/pick_view.h"
#include "widgets/place_view.h"
#include "widgets/policy_canvas.h"
#include "widgets/policy_episode.h"
#include "widgets/simulation_session.h"

namespace ink::widgets {

/// The worker's state: only touched on the runner's single thread.
struct PolicyTab::Worker {
  std::unique_ptr<ink::Environment> env;  ///< renders and fuses the document's scene
};

namespace {

const char* kRecentKey = "policy/recentCheckpoints";

QString pose(const ink::Pose2& p) {
  return QString("(%1, %2 mm, %3)")
      .arg(p.x * 1000, 0, 'f', 1)
      .arg(p.y * 1000, 0, 'f', 1)
      .arg(degrees(p.yaw));
}

bool same(ink::Pixel a, ink::Pixel b) {
  return a.col == b.col && a.row == b.row;
}

}  // namespace

PolicyTab::PolicyTab(SceneDocument* doc, SimulationSession* sim, QWidget* parent)
    : QWidget(parent), doc_(doc), sim_(sim), worker_(std::make_shared<Worker>()) {
  auto* l = new QVBoxLayout(this);
  l->setContentsMargins(4, 4, 4, 4);

  auto* top = new QHBoxLayout;
  load_ = new QPushButton("Load checkpoint...", this);
  recent_ = new QToolButton(this);
  recent_->setText("Recent");
  recent_->setPopupMode(QToolButton::InstantPopup);
  recent_->setMenu(new QMenu(recent_));
  config_ = new QLabel("no checkpoint", this);
  config_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  config_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  busyBar_ = new QProgressBar(this);
  busyBar_->setRange(0, 0);
  busyBar_->setMaximumWidth(110);
  busyBar_->setFormat("working");
  busyBar_->setToolTip("a checkpoint, an observation or an inference is being computed");
  top->addWidget(load_);
  top->addWidget(recent_);
  top->addWidget(config_, 1);
  top->addWidget(busyBar_);
  l->addLayout(top);

  auto* bar = new QHBoxLayout;
  bar->addWidget(new QLabel("Observation:", this));
  sourceBox_ = new QComboBox(this);
  sourceBox_->addItems({"document scene", "simulation (latest)", "file (none loaded)"});
  sourceBox_->setToolTip(
      "document scene: rendered and fused like the simulation's first observation (seed 0, no "
      "noise; inkctl infer --scene)\nsimulation: the Simulation tab's latest observation\nfile: a "
      "demonstration's first step or a capture folder");
  auto* open = new QToolButton(this);
  open->setText("Open...");
  open->setPopupMode(QToolButton::InstantPopup);
  auto* openMenu = new QMenu(open);
  openMenu->addAction("Demonstration file (.inkdemo)...", this,
                      &PolicyTab::loadObservationInteractive);
  openMenu->addAction("Capture folder...", this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, "Capture folder");
    if (!d.isEmpty()) loadObservationFile(d);
  });
  open->setMenu(openMenu);
  bar->addWidget(sourceBox_);
  bar->addWidget(open);
  bar->addSpacing(16);
  bar->addWidget(new QLabel("Scale:", this));
  scaleBox_ = new QComboBox(this);
  scaleBox_->addItems({"linear", "sqrt", "log"});
  scaleBox_->setCurrentIndex(int(scale_));
  scaleBox_->setToolTip(
      "colour level of a probability p against the map's largest value max:\nlinear p/max, sqrt "
      "sqrt(p/max) (inkctl's pictures), log 1 + log10(p/max)/4 (four decades)");
  bar->addWidget(scaleBox_);
  bar->addWidget(new QLabel("Heat opacity:", this));
  opacitySlider_ = new QSlider(Qt::Horizontal, this);
  opacitySlider_->setRange(0, 100);
  opacitySlider_->setValue(int(opacity_ * 100));
  opacitySlider_->setMaximumWidth(140);
  bar->addWidget(opacitySlider_);
  bar->addStretch(1);
  l->addLayout(bar);
  status_ = new QLabel(this);
  status_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  l->addWidget(status_);

  auto* split = new QSplitter(Qt::Horizontal, this);
  pick_ = new PickView(split);
  place_ = new PlaceView(split);
  split->addWidget(pick_);
  split->addWidget(place_);
  split->setStretchFactor(0, 1);
  split->setStretchFactor(1, 1);
  l->addWidget(split, 1);

  readout_ = new QLabel("hover a heatmap for pixel, position, probability and rank", this);
  readout_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  readout_->setWordWrap(true);  // long readouts wrap instead of widening the window
  action_ = new QLabel(this);
  action_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  action_->setWordWrap(true);
  l->addWidget(readout_);
  l->addWidget(action_);
  auto* bottom = new QHBoxLayout;
  step_ = new QPushButton("Step", this);
  step_->setToolTip("execute the policy's action in the Simulation tab's environment");
  run_ = new QPushButton("Run episode", this);
  stop_ = new QPushButton("Stop", this);
  episodeLabel_ = new QLabel(this);
  plan_ = new QPushButton("Use as plan", this);
  plan_->setToolTip("hand the policy's actions to the Plan dock (operator approval)");
  export_ = new QPushButton("Export PNG...", this);
  export_->setToolTip("the heatmaps overview inkctl infer --png writes");
  for (auto* b : {step_, run_, stop_}) bottom->addWidget(b);
  bottom->addWidget(episodeLabel_, 1);
  bottom->addWidget(plan_);
  bottom->addWidget(export_);
  l->addLayout(bottom);

  connect(load_, &QPushButton::clicked, this, &PolicyTab::loadCheckpointInteractive);
  connect(sourceBox_, &QComboBox::activated, this,
          [this](int i) { setSource(static_cast<Source>(i)); });
  connect(scaleBox_, &QComboBox::activated, this,
          [this](int i) { setScale(static_cast<ink::HeatScale>(i)); });
  connect(opacitySlider_, &QSlider::valueChanged, this, [this](int v) { setOpacity(v / 100.0); });
  connect(pick_, &PickView::pickChosen, this, &PolicyTab::choosePick);
  connect(pick_, &PickView::argmaxRequested, this, &PolicyTab::useArgmaxPick);
  connect(pick_, &PickView::hovered, this,
          [this](int c, int r) { readout_->setText(c < 0 ? QString() : readout(c, r, -1)); });
  connect(place_, &PlaceView::hovered, this, [this](int c, int r, int bin) {
    readout_->setText(c < 0 ? QString() : readout(c, r, bin));
  });
  connect(step_, &QPushButton::clicked, this, &PolicyTab::step);
  connect(run_, &QPushButton::clicked, this, &PolicyTab::runEpisode);
  connect(stop_, &QPushButton::clicked, this, &PolicyTab::stopEpisode);
  connect(plan_, &QPushButton::clicked, this, &PolicyTab::useAsPlan);
  connect(export_, &QPushButton::clicked, this, &PolicyTab::exportPngInteractive);
  debounce_.setSingleShot(true);
  debounce_.setInterval(400);
  connect(&debounce_, &QTimer::timeout, this, &PolicyTab::refreshObservation);
  connect(doc_, &SceneDocument::changed, this, [this] {
    if (source_ != Source::Document) return;
    dirty_ = true;
    if (isVisible()) debounce_.start();
  });
  agent_ = new PolicyEpisode(sim_, doc_, this);
  connect(agent_, &PolicyEpisode::changed, this, &PolicyTab::updateButtons);
  connect(agent_, &PolicyEpisode::finished, this, &PolicyTab::episodeFinished);
  connect(agent_, &PolicyEpisode::progress, this, [this](const QString& text, bool error) {
    episodeLabel_->setText(text);
    if (error) setStatus(text, true);
  });
  if (sim_)  // after the agent's own connection: it has counted the step by then
    connect(sim_, &SimulationSession::observed, this,
            [this](const ink::FusedHeightmap&, int step) { simulationObserved(step); });
  connect(&jobs_, &JobRunner::busyChanged, this, &PolicyTab::updateButtons);
  connect(&jobs_, &JobRunner::failed, this, [this](const QString& m) { setStatus(m, true); });
  rebuildRecent();
  setStatus("Load a checkpoint (a .inkckpt file written by inkctl train or the Training dock).");
  setShown(nullptr);
}

PolicyTab::~PolicyTab() = default;  // jobs_ drops what runs and waits for it

// ---- jobs -------------------------------------------------------------------------------

void PolicyTab::submit(Kind kind, std::function<Apply()> work) {
  // A queued older request of this kind is skipped, a running one's result dropped; an
  // exception's message goes to the status line (jobs_.failed).
  jobs_.submit(
      kind, [work = std::move(work)](const JobContext&) { return work(); },
      [this](const Apply& apply) {
        if (apply) apply();
        updateButtons();
      });
  updateButtons();
}

void PolicyTab::invalidate(Kind kind) {
  jobs_.cancel(kind);
}

void PolicyTab::loadCheckpoint(const QString& path) {
  setStatus("loading " + path + "\u2026");
  const std::string file = path.toStdString();
  submit(Load, [this, path, file]() -> Apply {
    ink::Checkpoint c;
    std::shared_ptr<const ink::Policy> policy;
    try {
      c = ink::load_checkpoint(file);
      policy = std::make_shared<const ink::Policy>(ink::make_policy(c, file));
    } catch (const std::exception& e) {
      // The current policy stays; the message names the file.
      QString m = QString::fromStdString(e.what());
      if (!m.contains(path)) m = path + ": " + m;
      return [this, m] {
        setStatus(m, true);
        emit checkpointLoaded(false, m);
      };
    }
    c.weights.clear();
    return [this, path, c, policy] {
      policy_ = policy;
      checkpoint_ = c;
      checkpointPath_ = path;
      addRecent(path);
      place_->setRotations(policy->config().rotations);
      config_->setText(configText());
      config_->setToolTip(path);
      setStatus("loaded " + path);
      emit checkpointLoaded(true, path);
      decision_.reset();  // the old policy's: gone until this one has decided
      decisionFor_ = nullptr;
      setShown(nullptr);
      infer();
    };
  });
}

void PolicyTab::setSource(Source s) {
  source_ = s;
  sourceBox_->setCurrentIndex(int(s));
  if (s == Source::Document) {
    refreshObservation();
  } else if (s == Source::Simulation) {
    invalidate(Observe);
    if (sim_ && sim_->latestObservation())
      setObservation(sim_->latestObservation(),
                     QString("simulation, %1 steps taken").arg(sim_->stepsTaken()));
    else
      setStatus("no simulated observation yet: Reset or Step in the Simulation tab, or Step here");
  } else {
    invalidate(Observe);
    if (fileObs_)
      setObservation(fileObs_, fileWhat_);
    else
      setStatus("no observation file loaded: Open... a demonstration or a capture folder");
  }
}

void PolicyTab::refreshObservation() {
  if (source_ != Source::Document || !doc_) return;
  dirty_ = false;
  if (!doc_->isValid()) {
    setStatus("the scene is invalid (see Validation): not observed", true);
    return;
  }
  const ink::Scene scene = doc_->scene();
  setStatus("rendering and fusing the document's scene\u2026");
  auto worker = worker_;
  submit(Observe, [this, worker, scene]() -> Apply {
    if (!worker->env) worker->env = std::make_unique<ink::Environment>();
    auto obs = std::make_shared<const ink::FusedHeightmap>(worker->env->reset(scene, 0).heightmap);
    return [this, obs] { setObservation(obs, "document scene"); };
  });
}

void PolicyTab::loadObservationFile(const QString& path) {
  const std::string file = path.toStdString();
  const ink::Workspace ws = doc_ ? doc_->scene().workspace : ink::Workspace{};
  setStatus("loading " + path + "\u2026");
  submit(Observe, [this, path, file, ws]() -> Apply {
    std::shared_ptr<const ink::FusedHeightmap> obs;
    if (QFileInfo(path).isDir()) {
      const ink::RgbdCapture cap = ink::load_capture(file);
      obs = std::make_shared<const ink::FusedHeightmap>(
          ink::HeightmapFusion(cap.cameras, ws).fuse(cap.images));
    } else {
      const ink::DemoEpisode d = ink::load_demo(file);
      if (d.steps.empty()) throw ink::Error(file, "steps", "no steps");
      obs = std::make_shared<const ink::FusedHeightmap>(d.steps.front().observation);
    }
    return [this, path, obs] {
      fileObs_ = obs;
      fileWhat_ = QFileInfo(path).fileName();
      sourceBox_->setItemText(int(Source::File), "file: " + fileWhat_);
      source_ = Source::File;
      sourceBox_->setCurrentIndex(int(Source::File));
      setObservation(obs, fileWhat_);
    };
  });
}

void PolicyTab::setObservation(std::shared_ptr<const ink::FusedHeightmap> obs,
                               const QString& what) {
  obs_ = std::move(obs);
  obsWhat_ = what;
  decision_.reset();
  decisionFor_ = nullptr;
  invalidate(Infer);
  invalidate(Pick);
  setStatus("observation: " + what);
  pick_->setObservation(obs_, what);
  setShown(nullptr);
  infer();
}

void PolicyTab::infer() {
  if (!policy_ || !obs_) return;
  auto policy = policy_;
  auto obs = obs_;
  invalidate(Pick);
  submit(Infer, [this, policy, obs]() -> Apply {
    auto out = std::make_shared<const ink::PolicyOutput>(policy->act(*obs));
    return [this, obs, out] {
      if (obs != obs_) return;
      decision_ = out;
      decisionFor_ = obs.get();
      setStatus(QString("observation: %1 \u2014 inferred").arg(obsWhat_));
      setShown(out);
      emit inferred();
      continueEpisode();
    };
  });
}

void PolicyTab::choosePick(int col, int row) {
  if (!policy_ || !obs_ || !decision_) return;
  auto policy = policy_;
  auto obs = obs_;
  const ink::Pixel pick{col, row};
  auto decision = decision_;
  submit(Pick, [this, policy, obs, pick, decision]() -> Apply {
    auto out = std::make_shared<ink::PolicyOutput>(policy->act(*obs, pick));
    out->pick = decision->pick;
    return [this, obs, out] {
      if (obs != obs_) return;
      setShown(out);
      emit inferred();
    };
  });
}

void PolicyTab::useArgmaxPick() {
  if (!decision_) return;
  invalidate(Pick);
  setShown(decision_);
}

// ---- episode ----------------------------------------------------------------------------

void PolicyTab::step() {
  startSteps(1);
}

void PolicyTab::runEpisode() {
  startSteps(INT_MAX);
}

void PolicyTab::stopEpisode() {
  agent_->stop();
}

void PolicyTab::startSteps(int n) {
  if (!policy_) return setStatus("load a checkpoint first", true);
  const bool running = sim_ && sim_->episodeRunning();
  QString why;
  if (!agent_->start(n, &why)) return setStatus(why, true);
  episodeLabel_->clear();
  if (!running) {  // a new episode: its first observation arrives from the simulation
    source_ = Source::Simulation;
    sourceBox_->setCurrentIndex(int(source_));
    invalidate(Observe);
  } else if (source_ != Source::Simulation || obs_ != sim_->latestObservation()) {
    setSource(Source::Simulation);  // infers, then continues
  } else if (decision_ && decisionFor_ == obs_.get()) {
    agent_->decided(decision_->action);
  }  // else: the inference of this observation is on its way and continues when it arrives
}

void PolicyTab::continueEpisode() {
  if (sim_ && source_ == Source::Simulation && decision_ && obs_ == sim_->latestObservation())
    agent_->decided(decision_->action);
}

void PolicyTab::simulationObserved(int step) {
  if (source_ == Source::Simulation)
    setObservation(sim_->latestObservation(), step == 0
                                                  ? QString("simulation, after the reset")
                                                  : QString("simulation, after step %1").arg(step));
}

void PolicyTab::useAsPlan() {
  std::vector<ink::Action> actions = agent_->actions();
  QString what = QString("%1 executed").arg(actions.size());
  if (!actions.empty() && !agent_->planProblem().isEmpty())
    return setStatus(agent_->planProblem(), true);
  if (actions.empty()) {
    if (!decision_) return setStatus("no decision yet: load a checkpoint and an observation", true);
    actions = {decision_->action};
    what = "on " + obsWhat_;
  }
  emit planRequested(actions,
                     QString("policy %1 (%2)").arg(QFileInfo(checkpointPath_).fileName(), what));
  setStatus(QString("%1 action(s) handed to the Plan dock").arg(actions.size()));
}

// ---- views ------------------------------------------------------------------------------

int PolicyTab::rotation() const {
  return place_->rotation();
}

void PolicyTab::setRotation(int bin) {
  place_->setRotation(bin);
}

void PolicyTab::setScale(ink::HeatScale s) {
  scale_ = s;
  scaleBox_->setCurrentIndex(int(s));
  place_->setLook(scale_, opacity_);
  pick_->setLook(scale_, opacity_);
}

void PolicyTab::setOpacity(double opacity) {
  opacity_ = std::clamp(opacity, 0.0, 1.0);
  QSignalBlocker block(opacitySlider_);
  opacitySlider_->setValue(int(std::lround(opacity_ * 100)));
  place_->setLook(scale_, opacity_);
  pick_->setLook(scale_, opacity_);
}

void PolicyTab::setShown(std::shared_ptr<const ink::PolicyOutput> out) {
  shown_ = std::move(out);
  pick_->setOutput(shown_, decision_ ? decision_->pick_pixel : ink::Pixel{});
  if (shown_)
    place_->setOutput(obs_, shown_, policy_->config().crop, true);
  else
    place_->clear(!policy_ ? "load a checkpoint to see the heatmaps"
                  : obs_   ? "inferring\u2026"
                           : "no observation");
  render();
  updateButtons();
}

void PolicyTab::render() {
  if (!shown_) {
    action_->setText(policy_ ? (obs_ ? "inferring\u2026" : "no observation") : "no checkpoint");
    return;
  }
  const bool argmax = same(shown_->pick_pixel, decision_->pick_pixel);
  const int k = int(shown_->place.size());
  action_->setText(QString("action: pick %1 \u2192 place %2, rotation bin %3 (%4) \u2014 %5")
                       .arg(pose(shown_->action.pick), pose(shown_->action.place))
                       .arg(shown_->place_bin)
                       .arg(degrees(ink::bin_angle(shown_->place_bin, k)))
                       .arg(argmax ? "the policy's decision"
                                   : "for the chosen pick (Step executes the decision)"));
}

QString PolicyTab::readout(int col, int row, int bin) const {
  if (!obs_) return {};
  const bool place = bin >= 0;
  const ink::Heatmap* m = nullptr;
  if (shown_)
    m = place ? (bin < int(shown_->place.size()) ? &shown_->place[bin] : nullptr) : &shown_->pick;
  const int cols = m ? m->cols : obs_->cols;
  if (col < 0 || row < 0 || col >= cols || row >= (m ? m->rows : obs_->rows)) return {};
  const QPointF w = pixelWorld({col, row}, obs_->resolution * obs_->cols / cols);
  QString s = QString("pixel (%1, %2)   x %3 mm, y %4 mm")
                  .arg(col)
                  .arg(row)
                  .arg(w.x() * 1000, 0, 'f', 1)
                  .arg(w.y() * 1000, 0, 'f', 1);
  if (!m) return s;
  const long n = place ? long(m->p.size() * shown_->place.size()) : long(m->p.size());
  const long rank =
      place ? ink::heat_rank(shown_->place, bin, {col, row}) : ink::heat_rank(*m, {col, row});
  return s + QString("   %1 p = %2   rank %3 of %4")
                 .arg(place ? QString("place bin %1").arg(bin) : QString("pick"))
                 .arg(m->at(col, row), 0, 'g', 3)
                 .arg(rank)
                 .arg(n);
}

QString PolicyTab::readoutText() const {
  return readout_->text();
}

QString PolicyTab::statusText() const {
  return status_->toolTip();
}

QString PolicyTab::configText() const {
  if (!policy_) return "no checkpoint";
  const ink::PolicyConfig& p = checkpoint_.config.policy;
  return QString(
             "<b>%1</b>: profile %2, task %3, %4 demos, iteration %5 of %6, net %7, "
             "downsample %8, crop %9, k %10")
      .arg(QFileInfo(checkpointPath_).fileName().toHtmlEscaped(),
           QString::fromStdString(checkpoint_.config.profile),
           checkpoint_.task.empty() ? QString("unknown") : QString::fromStdString(checkpoint_.task))
      .arg(checkpoint_.demos.size())
      .arg(checkpoint_.iteration)
      .arg(checkpoint_.config.iterations)
      .arg(ink::to_string(p.net))
      .arg(p.downsample)
      .arg(p.crop)
      .arg(p.rotations);
}

void PolicyTab::setStatus(const QString& text, bool error) {
  status_->setToolTip(text);
  status_->setText(error ? QString("<span style='color:#c00'>%1</span>").arg(text.toHtmlEscaped())
                         : text.toHtmlEscaped());
  if (error) emit message(text);
}

void PolicyTab::updateButtons() {
  const bool simBusy = sim_ && sim_->busy();
  busyBar_->setVisible(jobs_.busy() || agent_->active());
  const bool canStep = sim_ && policy_ && !simBusy && !agent_->active();
  step_->setEnabled(canStep);
  run_->setEnabled(canStep);
  stop_->setEnabled(agent_->active());
  plan_->setEnabled(decision_ || !agent_->actions().empty());
  export_->setEnabled(shown_ != nullptr);
}

// ---- files ------------------------------------------------------------------------------

bool PolicyTab::exportPng(const QString& path) {
  if (!shown_ || !obs_) return setStatus("nothing to export yet", true), false;
  try {
    ink::write_heatmaps_png(path.toStdString(), *obs_, *shown_);
  } catch (const std::exception& e) {
    setStatus(QString::fromStdString(e.what()), true);
    return false;
  }
  setStatus("exported " + path);
  return true;
}

void PolicyTab::exportPngInteractive() {
  QString p =
      QFileDialog::getSaveFileName(this, "Export heatmaps", "heatmaps.png", "PNG images (*.png)");
  if (p.isEmpty()) return;
  if (!p.endsWith(".png")) p += ".png";
  exportPng(p);
}

void PolicyTab::loadCheckpointInteractive() {
  const QStringList recent = QSettings().value(kRecentKey).toStringList();
  const QString p = QFileDialog::getOpenFileName(
      this, "Load checkpoint", recent.isEmpty() ? QString() : QFileInfo(recent.front()).path(),
      "Checkpoints (*.inkckpt);;All files (*)");
  if (!p.isEmpty()) loadCheckpoint(p);
}

void PolicyTab::loadObservationInteractive() {
  const QString p = QFileDialog::getOpenFileName(this, "Observation from a demonstration", {},
                                                 "Demonstrations (*.inkdemo);;All files (*)");
  if (!p.isEmpty()) loadObservationFile(p);
}

void PolicyTab::addRecent(const QString& path) {
  QSettings s;
  QStringList r = s.value(kRecentKey).toStringList();
  const QString abs = QFileInfo(path).absoluteFilePath();
  r.removeAll(abs);
  r.prepend(abs);
  while (r.size() > 8) r.removeLast();
  s.setValue(kRecentKey, r);
  rebuildRecent();
}

void PolicyTab::rebuildRecent() {
  QMenu* m = recent_->menu();
  m->clear();
  const QStringList r = QSettings().value(kRecentKey).toStringList();
  for (const QString& p : r)
    m->addAction(QFileInfo(p).fileName(), this, [this, p] { loadCheckpoint(p); })->setToolTip(p);
  recent_->setEnabled(!r.isEmpty());
}

void PolicyTab::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  if (dirty_ && source_ == Source::Document) refreshObservation();
}

}  // namespace ink::widgets
