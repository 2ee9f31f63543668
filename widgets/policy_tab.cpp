#include "widgets/policy_tab.h"

#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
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
#include "widgets/policy_canvas.h"
#include "widgets/simulation_panel.h"

namespace ink::widgets {

/// The worker's state: only touched on the pool's single thread.
struct PolicyTab::Worker {
  std::unique_ptr<ink::Environment> env;  ///< renders and fuses the document's scene
};

namespace {

constexpr int kTop = 5;
const char* kRecentKey = "policy/recentCheckpoints";
const QColor kPickColour(0, 230, 255), kPlaceColour(80, 255, 120), kChosenColour(255, 80, 255);

QImage toQImage(const ink::RgbImage& im) {
  QImage q(im.rgb.data(), im.width, im.height, im.width * 3, QImage::Format_RGB888);
  return q.copy();  // own the pixels
}

/// World position (m) of the centre of map pixel p for maps of `res` meters per pixel.
QPointF world(ink::Pixel p, double res) {
  ink::LearnImage grid;
  grid.resolution = res;
  double x = 0, y = 0;
  grid.world_of(p, &x, &y);
  return {x, y};
}

QString deg(double rad) {
  return QString::number(rad * 180 / M_PI, 'f', 0) + "\u00b0";
}

QString pose(const ink::Pose2& p) {
  return QString("(%1, %2 mm, %3)")
      .arg(p.x * 1000, 0, 'f', 1)
      .arg(p.y * 1000, 0, 'f', 1)
      .arg(deg(p.yaw));
}

QPointF centre(ink::Pixel p) {
  return {p.col + 0.5, p.row + 0.5};
}

}  // namespace

PolicyTab::PolicyTab(SceneDocument* doc, SimulationPanel* sim, QWidget* parent)
    : QWidget(parent),
      doc_(doc),
      sim_(sim),
      worker_(std::make_shared<Worker>()),
      alive_(std::make_shared<bool>(true)),
      latest_(std::make_shared<std::array<std::atomic<quint64>, kKinds>>()) {
  pool_.setMaxThreadCount(1);
  for (auto& g : *latest_) g = 0;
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
  auto* left = new QWidget(split);
  auto* ll = new QVBoxLayout(left);
  ll->setContentsMargins(0, 0, 0, 0);
  pickCanvas_ = new PolicyCanvas(left);
  pickCanvas_->setTitle("pick heatmap (attention)");
  ll->addWidget(pickCanvas_, 1);
  auto* topRow = new QHBoxLayout;
  top_ = new QListWidget(left);
  top_->setMaximumHeight(100);
  top_->setToolTip("the five most probable picks; click one to see its place heatmaps");
  argmax_ = new QPushButton("Use argmax pick", left);
  topRow->addWidget(top_, 1);
  topRow->addWidget(argmax_, 0, Qt::AlignTop);
  ll->addLayout(topRow);

  auto* right = new QWidget(split);
  auto* rl = new QVBoxLayout(right);
  rl->setContentsMargins(0, 0, 0, 0);
  auto* bigRow = new QHBoxLayout;
  placeCanvas_ = new PolicyCanvas(right);
  placeCanvas_->setTitle("place heatmap (transport)");
  bigRow->addWidget(placeCanvas_, 1);
  auto* cropCol = new QVBoxLayout;
  crop_ = new QLabel(right);
  crop_->setFixedSize(136, 136);
  crop_->setAlignment(Qt::AlignCenter);
  crop_->setStyleSheet("background: #343438");
  crop_->setToolTip(
      "the transport's query: the crop around the pick, turned by the rotation shown (+y up)");
  cropCol->addWidget(new QLabel("query crop", right));
  cropCol->addWidget(crop_);
  cropCol->addStretch(1);
  bigRow->addLayout(cropCol);
  rl->addLayout(bigRow, 3);
  auto* rotRow = new QHBoxLayout;
  rotRow->addWidget(new QLabel("Rotation:", right));
  rotationSlider_ = new QSlider(Qt::Horizontal, right);
  rotationSlider_->setRange(0, 7);
  rotationSlider_->setPageStep(1);
  rotationLabel_ = new QLabel("bin 0", right);
  rotationLabel_->setMinimumWidth(150);
  rotRow->addWidget(rotationSlider_, 1);
  rotRow->addWidget(rotationLabel_);
  rl->addLayout(rotRow);
  auto* grid = new QGridLayout;
  grid->setSpacing(3);
  for (int b = 0; b < 8; ++b) {
    auto* c = new PolicyCanvas(right);
    c->setMinimumSize(100, 76);
    grid->addWidget(c, b / 4, b % 4);
    small_.push_back(c);
    connect(c, &PolicyCanvas::clicked, this, [this, b](int, int) { setRotation(b); });
    connect(c, &PolicyCanvas::hovered, this, [this, b](int col, int row) {
      readout_->setText(col < 0 ? QString() : readout(col, row, b));
    });
  }
  rl->addLayout(grid, 2);
  split->addWidget(left);
  split->addWidget(right);
  split->setStretchFactor(0, 1);
  split->setStretchFactor(1, 1);
  l->addWidget(split, 1);

  readout_ = new QLabel("hover a heatmap for pixel, position, probability and rank", this);
  readout_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  action_ = new QLabel(this);
  action_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  l->addWidget(readout_);
  l->addWidget(action_);
  auto* bottom = new QHBoxLayout;
  step_ = new QPushButton("Step", this);
  step_->setToolTip("execute the policy's action in the Simulation tab's environment");
  run_ = new QPushButton("Run episode", this);
  stop_ = new QPushButton("Stop", this);
  episode_ = new QLabel(this);
  plan_ = new QPushButton("Use as plan", this);
  plan_->setToolTip("hand the policy's actions to the Plan dock (operator approval)");
  export_ = new QPushButton("Export PNG...", this);
  export_->setToolTip("the heatmaps overview inkctl infer --png writes");
  for (auto* b : {step_, run_, stop_}) bottom->addWidget(b);
  bottom->addWidget(episode_, 1);
  bottom->addWidget(plan_);
  bottom->addWidget(export_);
  l->addLayout(bottom);

  connect(load_, &QPushButton::clicked, this, &PolicyTab::loadCheckpointInteractive);
  connect(sourceBox_, &QComboBox::activated, this,
          [this](int i) { setSource(static_cast<Source>(i)); });
  connect(scaleBox_, &QComboBox::activated, this,
          [this](int i) { setScale(static_cast<ink::HeatScale>(i)); });
  connect(opacitySlider_, &QSlider::valueChanged, this,
          [this](int v) { setOpacity(v / 100.0); });
  connect(rotationSlider_, &QSlider::valueChanged, this, &PolicyTab::renderPlace);
  connect(pickCanvas_, &PolicyCanvas::clicked, this, &PolicyTab::choosePick);
  connect(pickCanvas_, &PolicyCanvas::hovered, this, [this](int c, int r) {
    readout_->setText(c < 0 ? QString() : readout(c, r, -1));
  });
  connect(placeCanvas_, &PolicyCanvas::hovered, this, [this](int c, int r) {
    readout_->setText(c < 0 ? QString() : readout(c, r, rotation()));
  });
  connect(top_, &QListWidget::itemClicked, this, [this](QListWidgetItem* it) {
    choosePick(it->data(Qt::UserRole).toInt(), it->data(Qt::UserRole + 1).toInt());
  });
  connect(argmax_, &QPushButton::clicked, this, &PolicyTab::useArgmaxPick);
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
  if (sim_) {
    connect(sim_, &SimulationPanel::observed, this,
            [this](const ink::FusedHeightmap&, int step) { simulationObserved(step); });
    connect(sim_, &SimulationPanel::progressed, this, &PolicyTab::simulationProgressed);
  }
  rebuildRecent();
  setStatus("Load a checkpoint (a .inkckpt file written by inkctl train or the Training dock).");
  render();
  updateButtons();
}

PolicyTab::~PolicyTab() {
  *alive_ = false;
  pool_.clear();
  pool_.waitForDone();
}

// ---- jobs -------------------------------------------------------------------------------

void PolicyTab::submit(Kind kind, std::function<Apply()> work) {
  const quint64 gen = ++gen_[kind];
  (*latest_)[kind] = gen;
  ++pending_;
  updateButtons();
  auto latest = latest_;
  auto alive = alive_;
  pool_.start([this, kind, gen, work, latest, alive] {
    Apply apply;
    if ((*latest)[kind] == gen) {  // skipped when a newer request of its kind came meanwhile
      try {
        apply = work();
      } catch (const std::exception& e) {
        const QString m = QString::fromStdString(e.what());
        apply = [this, m] { setStatus(m, true); };
      }
    }
    if (!*alive) return;
    QMetaObject::invokeMethod(
        this,
        [this, kind, gen, apply] {
          --pending_;
          if (apply && gen == gen_[kind]) apply();
          updateButtons();
        },
        Qt::QueuedConnection);
  });
}

void PolicyTab::invalidate(Kind kind) {
  (*latest_)[kind] = ++gen_[kind];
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
      const int k = policy->config().rotations;
      rotationSlider_->setRange(0, k - 1);
      for (int b = 0; b < int(small_.size()); ++b) small_[b]->setVisible(b < k);
      config_->setText(configText());
      config_->setToolTip(path);
      setStatus("loaded " + path);
      emit checkpointLoaded(true, path);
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
  shown_.reset();
  decisionFor_ = nullptr;
  invalidate(Infer);
  invalidate(Pick);
  setStatus("observation: " + what);
  render();
  infer();
}

void PolicyTab::infer() {
  if (!policy_ || !obs_) return;
  auto policy = policy_;
  auto obs = obs_;
  invalidate(Pick);
  submit(Infer, [this, policy, obs]() -> Apply {
    const ink::PolicyOutput out = policy->act(*obs);
    return [this, obs, out] {
      if (obs != obs_) return;
      decision_ = out;
      shown_ = out;
      decisionFor_ = obs.get();
      setStatus(QString("observation: %1 \u2014 inferred").arg(obsWhat_));
      QSignalBlocker block(rotationSlider_);
      rotationSlider_->setValue(out.place_bin);
      render();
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
  submit(Pick, [this, policy, obs, pick]() -> Apply {
    const ink::PolicyOutput out = policy->act(*obs, pick);
    return [this, obs, out] {
      if (obs != obs_ || !decision_) return;
      shown_ = out;
      shown_->pick = decision_->pick;
      QSignalBlocker block(rotationSlider_);
      rotationSlider_->setValue(out.place_bin);
      render();
      emit inferred();
    };
  });
}

void PolicyTab::useArgmaxPick() {
  if (!decision_) return;
  invalidate(Pick);
  shown_ = decision_;
  QSignalBlocker block(rotationSlider_);
  rotationSlider_->setValue(decision_->place_bin);
  render();
}

// ---- episode ----------------------------------------------------------------------------

void PolicyTab::step() {
  startSteps(1);
}

void PolicyTab::runEpisode() {
  startSteps(INT_MAX);
}

void PolicyTab::stopEpisode() {
  pendingSteps_ = 0;
  updateButtons();
}

void PolicyTab::startSteps(int n) {
  if (!sim_) return setStatus("no simulation to step", true);
  if (!policy_) return setStatus("load a checkpoint first", true);
  if (sim_->busy() || pendingSteps_ > 0) return;
  pendingSteps_ = n;
  finalReward_.reset();
  episode_->clear();
  updateButtons();
  if (!sim_->episodeRunning()) {
    source_ = Source::Simulation;
    sourceBox_->setCurrentIndex(int(source_));
    invalidate(Observe);
    sim_->resetEpisode();  // its observation arrives through simulationObserved
    if (!sim_->busy()) {
      pendingSteps_ = 0;
      setStatus("the simulation did not start (is the scene valid?)", true);
      updateButtons();
    }
    return;
  }
  if (source_ != Source::Simulation || obs_ != sim_->latestObservation())
    setSource(Source::Simulation);  // infers, then continues
  else if (decision_ && decisionFor_ == obs_.get())
    continueEpisode();
  // else: the inference of this observation is on its way and continues when it arrives
}

void PolicyTab::continueEpisode() {
  if (pendingSteps_ <= 0 || !sim_ || source_ != Source::Simulation || !decision_ ||
      obs_ != sim_->latestObservation())
    return;
  if (!sim_->episodeRunning() || sim_->busy()) {
    pendingSteps_ = 0;
    updateButtons();
    return;
  }
  --pendingSteps_;
  awaitingStep_ = true;
  stepped_ = decision_->action;
  episode_->setText(QString("step %1 of %2 running\u2026")
                        .arg(sim_->stepsTaken() + 1)
                        .arg(sim_->episodeSteps()));
  sim_->stepWith(stepped_);
  updateButtons();
}

void PolicyTab::simulationObserved(int step) {
  if (step == 0) {
    episodeActions_.clear();
    foreignSteps_ = false;
    episodeRevision_ = doc_ ? doc_->revision() : 0;
  } else if (awaitingStep_) {
    episodeActions_.push_back(stepped_);
    awaitingStep_ = false;
  } else {
    foreignSteps_ = true;  // stepped from the Simulation tab itself
  }
  if (step > 0 && !sim_->episodeRunning()) {
    if (pendingSteps_ > 0 || !episodeActions_.empty()) {
      finalReward_ = sim_->reward();
      episode_->setText(QString("<b>episode done</b>: %1 steps, total reward %2")
                            .arg(step)
                            .arg(*finalReward_, 0, 'f', 3));
      emit episodeFinished(*finalReward_);
    }
    pendingSteps_ = 0;
  } else if (step > 0) {
    episode_->setText(QString("%1 of %2 steps taken").arg(step).arg(sim_->episodeSteps()));
  }
  if (source_ == Source::Simulation)
    setObservation(sim_->latestObservation(),
                   step == 0 ? QString("simulation, after the reset")
                             : QString("simulation, after step %1").arg(step));
  updateButtons();
}

void PolicyTab::simulationProgressed() {
  if (!sim_->busy() && awaitingStep_) {  // the step failed before it observed anything
    awaitingStep_ = false;
    pendingSteps_ = 0;
    setStatus("the simulation did not step: see the Simulation tab", true);
  }
  updateButtons();
}

void PolicyTab::useAsPlan() {
  std::vector<ink::Action> actions = episodeActions_;
  QString what = QString("%1 executed").arg(actions.size());
  if (!actions.empty() && foreignSteps_)
    return setStatus("the simulated episode has steps the policy did not take", true);
  if (!actions.empty() && doc_ && doc_->revision() != episodeRevision_)
    return setStatus("the scene changed since the simulated episode started", true);
  if (actions.empty()) {
    if (!decision_) return setStatus("no decision yet: load a checkpoint and an observation", true);
    actions = {decision_->action};
    what = "on " + obsWhat_;
  }
  emit planRequested(actions, QString("policy %1 (%2)")
                                  .arg(QFileInfo(checkpointPath_).fileName(), what));
  setStatus(QString("%1 action(s) handed to the Plan dock").arg(actions.size()));
}

// ---- views ------------------------------------------------------------------------------

int PolicyTab::rotation() const {
  return rotationSlider_->value();
}

void PolicyTab::setRotation(int bin) {
  rotationSlider_->setValue(bin);
}

void PolicyTab::setScale(ink::HeatScale s) {
  scale_ = s;
  scaleBox_->setCurrentIndex(int(s));
  render();
}

void PolicyTab::setOpacity(double opacity) {
  opacity_ = std::clamp(opacity, 0.0, 1.0);
  QSignalBlocker block(opacitySlider_);
  opacitySlider_->setValue(int(std::lround(opacity_ * 100)));
  render();
}

void PolicyTab::render() {
  const ink::Heatmap none;
  if (!obs_) {
    pickCanvas_->setPicture({}, 0, 0);
    pickCanvas_->setTitle("no observation");
  } else {
    const ink::Heatmap& m = shown_ ? shown_->pick : none;
    pickCanvas_->setPicture(
        toQImage(ink::heat_over_colormap(*obs_, m, ink::heat_max(m), scale_, shown_ ? opacity_ : 0)),
        shown_ ? m.cols : obs_->cols, shown_ ? m.rows : obs_->rows);
    pickCanvas_->setTitle(shown_ ? "pick heatmap (attention)" : obsWhat_);
  }
  top_->clear();
  std::vector<PolicyCanvas::Marker> marks;
  std::vector<PolicyCanvas::Footprint> feet;
  if (shown_) {
    const auto best = ink::top_pixels(shown_->pick, kTop);
    const double res = obs_->resolution * obs_->cols / shown_->pick.cols;
    for (int i = int(best.size()) - 1; i >= 0; --i)
      marks.push_back({centre(best[i].pixel), i == 0 ? kPickColour : QColor(255, 255, 255),
                       QString::number(i + 1), i > 0});
    for (int i = 0; i < int(best.size()); ++i) {
      const QPointF w = world(best[i].pixel, res);
      auto* it = new QListWidgetItem(QString("%1.  pixel (%2, %3)   x %4, y %5 mm   p = %6")
                                         .arg(i + 1)
                                         .arg(best[i].pixel.col)
                                         .arg(best[i].pixel.row)
                                         .arg(w.x() * 1000, 0, 'f', 1)
                                         .arg(w.y() * 1000, 0, 'f', 1)
                                         .arg(best[i].p, 0, 'g', 3));
      it->setData(Qt::UserRole, best[i].pixel.col);
      it->setData(Qt::UserRole + 1, best[i].pixel.row);
      top_->addItem(it);
    }
    const ink::Pixel pick = shown_->pick_pixel;
    if (pick.col != decision_->pick_pixel.col || pick.row != decision_->pick_pixel.row)
      marks.push_back({centre(pick), kChosenColour, "chosen", false});
    const double reach = ink::PickPlaceParams{}.finger_reach / res;
    const bool argmax =
        pick.col == decision_->pick_pixel.col && pick.row == decision_->pick_pixel.row;
    feet.push_back({centre(pick), shown_->action.pick.yaw, reach, argmax ? kPickColour : kChosenColour});
    action_->setText(QString("action: pick %1 \u2192 place %2, rotation bin %3 (%4)%5")
                         .arg(pose(shown_->action.pick), pose(shown_->action.place))
                         .arg(shown_->place_bin)
                         .arg(deg(ink::bin_angle(shown_->place_bin, int(shown_->place.size()))))
                         .arg(shown_->pick_pixel.col == decision_->pick_pixel.col &&
                                      shown_->pick_pixel.row == decision_->pick_pixel.row
                                  ? " \u2014 the policy's decision"
                                  : " \u2014 for the chosen pick (Step executes the decision)"));
  } else {
    action_->setText(policy_ ? (obs_ ? "inferring\u2026" : "no observation") : "no checkpoint");
  }
  pickCanvas_->setMarkers(marks, feet);
  pickCanvas_->setColourBar(shown_.has_value(), scale_, shown_ ? ink::heat_max(shown_->pick) : 1);
  renderPlace();
}

void PolicyTab::renderPlace() {
  const int b = rotation();
  const int k = shown_ ? int(shown_->place.size()) : 0;
  rotationLabel_->setText(
      k ? QString("bin %1: %2%3").arg(b).arg(deg(ink::bin_angle(b, k))).arg(b == shown_->place_bin ? " (best)" : "")
        : QString("bin %1").arg(b));
  if (!shown_ || b >= k) {
    placeCanvas_->setPicture({}, 0, 0);
    placeCanvas_->setTitle(policy_ ? "place heatmaps appear after the inference"
                                   : "load a checkpoint to see the heatmaps");
    placeCanvas_->setMarkers({}, {});
    for (auto* c : small_) c->setPicture({}, 0, 0), c->setMarkers({}, {}), c->setTitle({});
    crop_->clear();
    return;
  }
  const ink::PolicyOutput& o = *shown_;
  const float mx = ink::heat_max(o.place);
  const int cols = o.place[b].cols, rows = o.place[b].rows;
  const double res = obs_->resolution * obs_->cols / cols;
  const double reach = ink::PickPlaceParams{}.finger_reach / res;
  placeCanvas_->setPicture(
      toQImage(ink::heat_over_colormap(*obs_, o.place[b], mx, scale_, opacity_)), cols, rows);
  placeCanvas_->setTitle(QString("place heatmap, rotation bin %1 (%2)").arg(b).arg(deg(ink::bin_angle(b, k))));
  placeCanvas_->setColourBar(true, scale_, mx);
  const ink::RankedPixel inBin = ink::top_pixels(o.place[b], 1).front();
  const double yaw = o.action.pick.yaw + ink::bin_angle(b, k);
  std::vector<PolicyCanvas::Marker> marks = {{centre(o.pick_pixel), kChosenColour, "pick", true}};
  if (b == o.place_bin)
    marks.push_back({centre(o.place_pixel), kPlaceColour, "argmax", false});
  else
    marks.push_back({centre(inBin.pixel), QColor(255, 255, 255), "best in bin", false});
  placeCanvas_->setMarkers(marks, {{centre(o.pick_pixel), o.action.pick.yaw, reach, kChosenColour},
                                   {centre(inBin.pixel), yaw, reach, kPlaceColour}});
  for (int i = 0; i < int(small_.size()) && i < k; ++i) {
    small_[i]->setPicture(toQImage(ink::heat_over_colormap(*obs_, o.place[i], mx, scale_, opacity_)),
                          cols, rows);
    small_[i]->setTitle(QString("%1%2 %3").arg(i == b ? "\u25b6 " : "").arg(i).arg(deg(ink::bin_angle(i, k))));
    std::vector<PolicyCanvas::Marker> m;
    if (i == o.place_bin) m.push_back({centre(o.place_pixel), kPlaceColour, {}, false});
    small_[i]->setMarkers(m, {});
  }
  const int crop = policy_ ? policy_->config().crop : 64;
  const QImage q = toQImage(ink::query_crop(*obs_, obs_->cols / cols, o.pick_pixel, crop,
                                            ink::bin_angle(b, k)));
  crop_->setPixmap(QPixmap::fromImage(q).scaled(crop_->size() - QSize(8, 8), Qt::KeepAspectRatio,
                                                Qt::FastTransformation));
  crop_->setToolTip(QString("query crop: %1 x %1 px around the pick, turned by %2 (bin %3)")
                        .arg(crop)
                        .arg(deg(ink::bin_angle(b, k)))
                        .arg(b));
}

QString PolicyTab::readout(int col, int row, int bin) const {
  if (!obs_) return {};
  const bool place = bin >= 0;
  const ink::Heatmap* m = nullptr;
  if (shown_) m = place ? (bin < int(shown_->place.size()) ? &shown_->place[bin] : nullptr) : &shown_->pick;
  const int cols = m ? m->cols : obs_->cols;
  if (col < 0 || row < 0 || col >= cols || row >= (m ? m->rows : obs_->rows)) return {};
  const QPointF w = world({col, row}, obs_->resolution * obs_->cols / cols);
  QString s = QString("pixel (%1, %2)   x %3 mm, y %4 mm")
                  .arg(col)
                  .arg(row)
                  .arg(w.x() * 1000, 0, 'f', 1)
                  .arg(w.y() * 1000, 0, 'f', 1);
  if (!m) return s;
  const long n = place ? long(m->p.size() * shown_->place.size()) : long(m->p.size());
  const long rank = place ? ink::heat_rank(shown_->place, bin, {col, row}) : ink::heat_rank(*m, {col, row});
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
  return QString("<b>%1</b>: profile %2, task %3, %4 demos, iteration %5 of %6, net %7, "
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
  busyBar_->setVisible(pending_ > 0 || pendingSteps_ > 0 || awaitingStep_);
  const bool canStep = sim_ && policy_ && !simBusy && pendingSteps_ == 0 && !awaitingStep_;
  step_->setEnabled(canStep);
  run_->setEnabled(canStep);
  stop_->setEnabled(pendingSteps_ > 0);
  plan_->setEnabled(decision_.has_value() || !episodeActions_.empty());
  export_->setEnabled(shown_.has_value());
  argmax_->setEnabled(shown_.has_value() && decision_.has_value());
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
  QString p = QFileDialog::getSaveFileName(this, "Export heatmaps", "heatmaps.png",
                                           "PNG images (*.png)");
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
