#include "app/inkstudio/main_window.h"

#include <QApplication>
#include <QCloseEvent>
#include <QDesktopServices>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMetaMethod>
#include <QScreen>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QUrl>
#include <algorithm>
#include <exception>

#include "core/util/atomic_file.h"
#include "core/util/resources.h"
#include "core/util/version.h"
#include "widgets/generate_task_dialog.h"
#include "widgets/hardware_dock.h"
#include "widgets/heightmap_view.h"
#include "widgets/log_panel.h"
#include "widgets/plan_dock.h"
#include "widgets/policy_tab.h"
#include "widgets/training_dock.h"
#include "widgets/properties_panel.h"
#include "widgets/scene_editor.h"
#include "widgets/simulation_panel.h"
#include "widgets/simulation_session.h"
#include "widgets/validation_panel.h"
#include "widgets/view3d.h"

namespace inkstudio {

using namespace ink::widgets;

MainWindow::MainWindow() {
  setObjectName("MainWindow");
  resize(1400, 900);
  doc_ = new SceneDocument(this);
  planner_ = new LivePlanner(this);
  log_ = new LogPanel;  // first, so it receives core's log from the start

  tabs_ = new QTabWidget(this);
  tabs_->setDocumentMode(true);
  setCentralWidget(tabs_);
  editor_ = new SceneEditor(doc_, planner_);
  addCentralTab("Scene", editor_);
  heightmap_ = new HeightmapView(doc_, planner_);
  addCentralTab("Heightmap", heightmap_);
  // The episode is a session the Simulation tab, the Policy tab and the 3D view observe.
  simSession_ = new SimulationSession(doc_, this);
  simulation_ = new SimulationPanel(simSession_);
  addCentralTab("Simulation", simulation_);

  properties_ = new PropertiesPanel(doc_);
  addDock("Properties", properties_, Qt::RightDockWidgetArea);
  validation_ = new ValidationPanel(doc_);
  addDock("Validation", validation_, Qt::RightDockWidgetArea);
  addDock("Log", log_, Qt::BottomDockWidgetArea);

  buildMenus();
  planner_->setDocument(doc_);
  addOperatorPanels();
  addLearningPanels();
  // Panels of other issues are added here, one line each, e.g. addDock("Training", ...). They
  // read document() (changed) and planner() (planned); see docs/app.md.

  routeMessages(simSession_);
  connect(simulation_, &SimulationPanel::openScene, this, [this](const ink::Scene& s) {
    if (!maybeSave()) return;
    doc_->reset(s, QString());
    tabs_->setCurrentWidget(editor_);
  });
  connect(doc_, &SceneDocument::modifiedChanged, this, &MainWindow::updateTitle);
  connect(doc_, &SceneDocument::pathChanged, this, &MainWindow::updateTitle);
  connect(planner_, &LivePlanner::planned, this, [this](const PlanOutcome& o) {
    // One line per change of the outcome, not the same line after every edit.
    const QString line = o.planned ? plan_problems(o) : o.error;
    if (line == lastPlanLog_) return;
    lastPlanLog_ = line;
    if (!line.isEmpty())
      log_->append(o.planned ? ink::LogLevel::Info : ink::LogLevel::Warning, line);
  });
  auto* cursor = new QLabel(this);
  cursor->setMinimumWidth(190);
  statusBar()->addPermanentWidget(cursor);
  connect(editor_, &SceneEditor::cursorMoved, cursor, [cursor](double x, double y) {
    cursor->setText(QString("x %1 mm, y %2 mm").arg(x * 1000, 0, 'f', 1).arg(y * 1000, 0, 'f', 1));
  });
  connect(tabs_, &QTabWidget::currentChanged, cursor,
          [this, cursor] { cursor->setVisible(tabs_->currentWidget() == editor_); });
  autosave_.setInterval(30000);
  connect(&autosave_, &QTimer::timeout, this, &MainWindow::autosave);
  autosave_.start();
  updateTitle();
  statusBar()->showMessage("ready");
}

MainWindow::~MainWindow() = default;

int MainWindow::addCentralTab(const QString& name, QWidget* widget) {
  widget->setObjectName(name + "Tab");
  routeMessages(widget);
  return tabs_->addTab(widget, name);
}

void MainWindow::routeMessages(QObject* source) {
  // A panel or session with a message(QString) signal reaches the status bar without wiring
  // of its own.
  const int signal = source->metaObject()->indexOfSignal("message(QString)");
  if (signal < 0) return;
  const int slot = metaObject()->indexOfSlot("showStatusMessage(QString)");
  connect(source, source->metaObject()->method(signal), this, metaObject()->method(slot));
}

void MainWindow::showStatusMessage(const QString& text) { statusBar()->showMessage(text, 8000); }

bool MainWindow::showTab(const QString& name) {
  for (int i = 0; i < tabs_->count(); ++i)
    if (tabs_->tabText(i).compare(name, Qt::CaseInsensitive) == 0) {
      tabs_->setCurrentIndex(i);
      return true;
    }
  return false;
}

QDockWidget* MainWindow::addDock(const QString& name, QWidget* widget, Qt::DockWidgetArea area) {
  auto* dock = qobject_cast<QDockWidget*>(widget);
  if (!dock) {
    dock = new QDockWidget(name, this);
    dock->setWidget(widget);
  } else {
    dock->setParent(this);
    dock->setWindowTitle(name);
  }
  dock->setObjectName(name + "Dock");
  routeMessages(widget);
  addDockWidget(area, dock);
  if (viewMenu_) viewMenu_->addAction(dock->toggleViewAction());
  return dock;
}

void MainWindow::addOperatorPanels() {
  // 3D preview, plan approval and hardware (docs/app-operator.md). Each observes the document
  // and the live planner; the plan dock is the only road from a plan to the hardware dock.
  view3d_ = new View3DPanel;
  addCentralTab("3D", view3d_);
  plan_ = new PlanDock;
  addDock("Plan", plan_, Qt::RightDockWidgetArea);
  hardware_ = new HardwareDock;
  addDock("Hardware", hardware_, Qt::RightDockWidgetArea);
  tabifyDockWidget(plan_, hardware_);
  plan_->raise();

  view3d_->observe(doc_, planner_, simSession_);
  plan_->setDocument(doc_);
  connect(plan_, &PlanDock::planChanged, view3d_, &View3DPanel::setPlan);
  connect(plan_, &PlanDock::planForSendChanged, hardware_, &HardwareDock::setPlanForSend);
  connect(hardware_, &HardwareDock::rigChanged, plan_, &PlanDock::setRig);
  // The 3D view follows the rig: the tool where the arm reports it, the plan up to the part of
  // the program known executed.
  view3d_->observeRig(hardware_->session());

  // The Device menu triggers the docks' own actions and mirrors their enabled state. The
  // hardware dock's E-STOP actions carry the application-wide shortcuts (one owner each, so a
  // shortcut is never ambiguous): Shift+Esc always, Esc while a stream runs or a device moves.
  // They are the window's too, so they work while the dock is tabbed away or closed.
  addAction(hardware_->estopAction());
  addAction(hardware_->escAction());
  const std::pair<DeviceAction, QAction*> forward[] = {
      {DeviceAction::Connect, hardware_->connectAction()},
      {DeviceAction::StartEmulator, hardware_->startEmulatorAction()},
      {DeviceAction::ApprovePlan, plan_->approveAction()},
      {DeviceAction::Send, hardware_->sendAction()},
      {DeviceAction::EStop, hardware_->estopAction()}};
  QAction* estop = deviceAction(DeviceAction::EStop);
  estop->setShortcut(QKeySequence());
  estop->setText("E-&STOP\tShift+Esc");
  for (const auto& [which, target] : forward) {
    QAction* menu = deviceAction(which);
    connect(menu, &QAction::triggered, target, &QAction::trigger);
    auto mirror = [menu, target] {
      menu->setEnabled(target->isEnabled());
      menu->setToolTip(target->toolTip());
    };
    connect(target, &QAction::changed, menu, mirror);
    mirror();
  }
  runMenu_->addSeparator();
  runMenu_->addAction(plan_->makePlanAction());
}

void MainWindow::addLearningPanels() {
  // The Policy tab runs a checkpoint on the scene, the simulation or a file, drives the
  // Simulation tab's environment (its worldUpdated reaches the 3D view) and hands its actions
  // to the Plan dock (docs/app.md "Policy tab").
  policy_ = new PolicyTab(doc_, simSession_);
  addCentralTab("Policy", policy_);
  connect(policy_, &PolicyTab::planRequested, plan_, &PlanDock::planActions);
  auto* learn = new QMenu("&Learn", this);
  menuBar()->insertMenu(viewMenu_->menuAction(), learn);  // before View
  auto toPolicy = [this](void (PolicyTab::*slot)()) {
    return [this, slot] {
      tabs_->setCurrentWidget(policy_);
      (policy_->*slot)();
    };
  };
  learn->addAction("Load &checkpoint...", QKeySequence(Qt::CTRL | Qt::Key_L), this,
                   toPolicy(&PolicyTab::loadCheckpointInteractive));
  learn->addAction("Open &observation...", this, toPolicy(&PolicyTab::loadObservationInteractive));
  learn->addAction("&Export heatmaps...", this, toPolicy(&PolicyTab::exportPngInteractive));
  learn->addSeparator();
  learn->addAction("Policy &step", QKeySequence(Qt::Key_F11), this, toPolicy(&PolicyTab::step));
  learn->addAction("&Run policy episode", QKeySequence(Qt::SHIFT | Qt::Key_F11), this,
                   toPolicy(&PolicyTab::runEpisode));
  learn->addAction("Use policy as &plan", this, toPolicy(&PolicyTab::useAsPlan));

  // The Training dock generates demonstrations, trains, evaluates and shows the results table;
  // a double-clicked checkpoint opens in the Policy tab.
  training_ = new TrainingDock;
  addDock("Training", training_, Qt::BottomDockWidgetArea);
  training_->hide();  // shown from Learn > Training dock (or View)
  connect(training_, &TrainingDock::checkpointActivated, this, [this](const QString& path) {
    tabs_->setCurrentWidget(policy_);
    policy_->loadCheckpoint(path);
  });
  learn->addSeparator();
  learn->addAction("&Training dock", QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_T), this,
                   &MainWindow::showTrainingDock);
}

void MainWindow::showTrainingDock() {
  // Docked beside the log it opened a few lines high on a short screen (1024 x 700): there it
  // opens as its own window over this one, most of the screen, to dock back when wanted.
  if (height() < 900 && !training_->isFloating() && screen()) {
    training_->setFloating(true);
    const QRect avail = screen()->availableGeometry();
    const QSize size(std::min(1000, avail.width() * 9 / 10),
                     std::min(700, avail.height() * 9 / 10));
    training_->setGeometry(
        QRect(avail.center() - QPoint(size.width() / 2, size.height() / 2), size));
  }
  training_->show();
  training_->raise();
  // Docked on a taller screen it shared the bottom area with the log at the log's 150 px and
  // a third of the width: four fields and no chart. Give it room the first time it opens.
  if (!training_->isFloating() && training_->height() < 400) {
    resizeDocks({training_}, {std::min(600, height() * 55 / 100)}, Qt::Vertical);
    auto* log = findChild<QDockWidget*>("LogDock");
    if (log && log->isVisible() && !log->isFloating() &&
        dockWidgetArea(log) == dockWidgetArea(training_))
      resizeDocks({log, training_}, {width() * 35 / 100, width() * 65 / 100}, Qt::Horizontal);
  }
}

QAction* MainWindow::deviceAction(DeviceAction a) const {
  return device_[static_cast<int>(a)];
}

void MainWindow::restoreLayout() {
  QSettings s;
  // The frame's top-left and the client size (restoreGeometry() of a saveGeometry() blob reopened
  // the window a title bar lower on X11 each time, the status bar off-screen), then kept within
  // the screen it is on (a layout saved on a bigger screen must not open wider than this one).
  const QRect saved = s.value("window/frame").toRect();
  if (saved.isValid()) {
    resize(saved.size());
    move(saved.topLeft());
    if (s.value("window/maximized").toBool()) showMaximized();
  } else if (screen()) {
    const QRect avail = screen()->availableGeometry();
    setGeometry(avail.adjusted(0, 0, -std::max(0, avail.width() - 1800),
                               -std::max(0, avail.height() - 1100)));
  }
  fitToScreen();
  QTimer::singleShot(0, this, &MainWindow::fitToScreen);  // once the frame is known
  if (!restoreState(s.value("window/state").toByteArray())) {
    // First start: a slim log, properties above validation.
    if (auto* log = findChild<QDockWidget*>("LogDock")) resizeDocks({log}, {150}, Qt::Vertical);
    auto* props = findChild<QDockWidget*>("PropertiesDock");
    auto* val = findChild<QDockWidget*>("ValidationDock");
    if (props && val) {
      // On a short screen three stacked docks leave the Properties a few lines: there it
      // shares a tab group with the Plan and Hardware docks (raised), Validation below it.
      auto* planDock = findChild<QDockWidget*>("PlanDock");
      if (height() < 900 && planDock) {
        tabifyDockWidget(planDock, props);
        props->raise();
        resizeDocks({props, val}, {height() - 260, 140}, Qt::Vertical);
      } else {
        resizeDocks({props, val}, {420, 220}, Qt::Vertical);
      }
      resizeDocks({props}, {340}, Qt::Horizontal);
    }
  }
}

void MainWindow::fitToScreen() {
  QScreen* sc = screen();
  if (!sc || isMaximized() || isFullScreen()) return;
  const QRect avail = sc->availableGeometry();
  const QRect frame = frameGeometry();
  const int deco_w = frame.width() - width(), deco_h = frame.height() - height();
  const QSize size(std::min(width(), avail.width() - deco_w),
                   std::min(height(), avail.height() - deco_h));
  if (size != this->size()) resize(size);
  const QSize outer(size.width() + deco_w, size.height() + deco_h);
  const QPoint at(std::clamp(frame.x(), avail.left(), std::max(avail.left(), avail.right() + 1 - outer.width())),
                  std::clamp(frame.y(), avail.top(), std::max(avail.top(), avail.bottom() + 1 - outer.height())));
  if (at != frame.topLeft()) move(at);  // a window's move() places its frame
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("&New", QKeySequence::New, this, &MainWindow::newScene);
  file->addAction("&Open...", QKeySequence::Open, this, &MainWindow::openDialog);
  recentMenu_ = file->addMenu("Open &Recent");
  rebuildRecentMenu();
  file->addAction("&Save", QKeySequence::Save, this, &MainWindow::save);
  // Qt's SaveAs and HelpContents have no key on a plain X11 session (no desktop environment's
  // theme): name the usual keys too.
  QAction* saveAs = file->addAction("Save &As...", this, &MainWindow::saveAs);
  saveAs->setShortcuts({QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S)});
  file->addSeparator();
  file->addAction("&Export view as PNG...", QKeySequence(Qt::CTRL | Qt::Key_E), this,
                  &MainWindow::exportPng);
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);

  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = doc_->undoStack()->createUndoAction(this, "&Undo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = doc_->undoStack()->createRedoAction(this, "&Redo");
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  edit->addAction("Cu&t", QKeySequence::Cut, editor_, &SceneEditor::cut);
  edit->addAction("&Copy", QKeySequence::Copy, editor_, &SceneEditor::copy);
  edit->addAction("&Paste", QKeySequence::Paste, editor_, &SceneEditor::paste);
  edit->addAction("&Delete", QKeySequence::Delete, editor_, &SceneEditor::deleteSelection);
  edit->addAction("D&uplicate", QKeySequence(Qt::CTRL | Qt::Key_D), editor_,
                  &SceneEditor::duplicateSelection);
  edit->addAction("Select &All", QKeySequence::SelectAll, editor_, &SceneEditor::selectAll);
  // Editing shortcuts act on the scene only while a scene panel has focus, so Ctrl+C and
  // Delete keep working in text fields.
  for (QAction* a : edit->actions()) a->setShortcutContext(Qt::WindowShortcut);

  QMenu* scene = menuBar()->addMenu("&Scene");
  for (const ink::ObjectKindInfo& k : ink::all_object_kinds())
    scene->addAction(QString("Add &%1").arg(QString(k.label).toLower()), this,
                     [this, kind = k.kind] { editor_->addObject(kind); });
  scene->addAction("Add &forbidden zone", editor_, &SceneEditor::addZone);
  scene->addAction("Add &waste zone", editor_, &SceneEditor::addWaste);
  scene->addSeparator();
  scene->addAction("&Generate task scene...", QKeySequence(Qt::CTRL | Qt::Key_G), this,
                   &MainWindow::generateTask);
  scene->addAction("&Validate", QKeySequence(Qt::Key_F7), this, [this] {
    if (auto* d = findChild<QDockWidget*>("ValidationDock")) d->show(), d->raise();
    statusBar()->showMessage(doc_->isValid() ? "scene valid" : "scene has errors (see Validation)");
  });

  QMenu* run = runMenu_ = menuBar()->addMenu("&Run");
  run->addAction("&Plan circuits", QKeySequence(Qt::Key_F5), planner_, &LivePlanner::replan);
  QAction* after = run->addAction("Plan &after oracle");
  after->setCheckable(true);
  after->setToolTip("Show the circuits the paper's episode rule draws after the oracle's moves");
  after->setChecked(editor_->planAfterOracle());
  connect(after, &QAction::toggled, editor_, &SceneEditor::setPlanAfterOracle);
  connect(editor_, &SceneEditor::planAfterOracleChanged, after, &QAction::setChecked);
  run->addAction("Run &oracle in simulation", QKeySequence(Qt::Key_F6), this, [this] {
    tabs_->setCurrentWidget(simulation_);
    simSession_->runAll();
  });
  run->addAction("&Step", QKeySequence(Qt::Key_F10), this, [this] {
    tabs_->setCurrentWidget(simulation_);
    simSession_->step();
  });
  run->addAction("&Reset", QKeySequence(Qt::SHIFT | Qt::Key_F5), this, [this] {
    tabs_->setCurrentWidget(simulation_);
    simSession_->resetEpisode();
  });

  QMenu* device = menuBar()->addMenu("&Device");
  const char* names[5] = {"&Connect", "Start &emulator", "&Approve plan...", "&Send", "E-&STOP"};
  for (int i = 0; i < 5; ++i) {
    device_[i] = device->addAction(names[i]);
  }

  viewMenu_ = menuBar()->addMenu("&View");
  for (QDockWidget* d : findChildren<QDockWidget*>()) viewMenu_->addAction(d->toggleViewAction());

  QMenu* help = menuBar()->addMenu("&Help");
  help->addAction("&Documentation", QKeySequence(Qt::Key_F1), this, [this] {
    const QString page = QString::fromStdString(ink::doc_dir()) + "/app.md";
    if (!QFileInfo::exists(page) || !QDesktopServices::openUrl(QUrl::fromLocalFile(page)))
      statusBar()->showMessage("documentation: " + page + " (could not be opened)");
  });
  help->addAction("&About InkStudio", this,
                  [this] { QMessageBox::about(this, "About InkStudio", aboutText()); });
}

QString MainWindow::aboutText() const {
  return QString(
             "<b>InkStudio %1</b> (commit %2)<br>Author robot workspaces, debug Transporter "
             "policies, approve ink circuits and stream them to the rig.<br><br>Qt %3; "
             "LibTorch 1.13 and oneDNN, Bullet, OpenCV, assimp, urdfdom, orocos-kdl, Eigen, "
             "nlohmann-json (Debian 12 packages).<br>Documentation: %4<br>Licence: Apache-2.0")
      .arg(ink::version(), ink::commit(), qVersion(),
           QString::fromStdString(ink::doc_dir()).toHtmlEscaped());
}

void MainWindow::updateTitle() {
  const QString name = doc_->path().isEmpty() ? "untitled" : QFileInfo(doc_->path()).fileName();
  setWindowTitle(QString("%1%2 \u2014 InkStudio").arg(name, doc_->isModified() ? "*" : ""));
}

bool MainWindow::openFile(const QString& path, bool interactive) {
  try {
    doc_->load(path);
  } catch (const ink::SceneError& e) {
    // A scene that reads but fails validation (a size out of range, an object off the table)
    // opens to be repaired: its problems are the Validation dock's, and planning and saving
    // wait until they are fixed.
    try {
      doc_->reset(ink::load_scene_for_repair(path.toStdString()), path);
    } catch (const ink::SceneError&) {
      QStringList lines;
      for (const auto& is : e.issues())
        lines << QString("%1:%2: %3")
                     .arg(path, QString::fromStdString(is.field),
                          QString::fromStdString(is.reason));
      showLoadFailure(path, e.issues(), lines, interactive);
      return false;
    }
    addRecent(path);
    if (auto* d = findChild<QDockWidget*>("ValidationDock")) d->show(), d->raise();
    const QString m = QString("%1 opened with %2 problem(s) to repair (listed in Validation); "
                              "planning and saving wait until they are fixed")
                          .arg(QFileInfo(path).fileName())
                          .arg(doc_->errorCount());
    log_->append(ink::LogLevel::Warning, m);
    statusBar()->showMessage(m, 15000);
    return true;
  } catch (const std::exception& e) {
    const QString m = QString::fromStdString(e.what());
    showLoadFailure(path, {{ink::SceneIssue::Severity::Error, "", m.toStdString()}}, {m},
                    interactive);
    return false;
  }
  addRecent(path);
  log_->append(ink::LogLevel::Info, "opened " + path);
  statusBar()->showMessage("opened " + path, 5000);
  return true;
}

void MainWindow::showLoadFailure(const QString& path, const std::vector<ink::SceneIssue>& issues,
                                 const QStringList& lines, bool interactive) {
  validation_->showLoadErrors(path, issues);
  for (const auto& l : lines) log_->append(ink::LogLevel::Error, l);
  if (auto* d = findChild<QDockWidget*>("ValidationDock")) d->show(), d->raise();
  auto* box = new QMessageBox(QMessageBox::Warning, "Scene did not load",
                              QString("%1 could not be loaded (%2 problem%3).")
                                  .arg(QFileInfo(path).fileName())
                                  .arg(lines.size())
                                  .arg(lines.size() == 1 ? "" : "s"),
                              QMessageBox::Ok, this);
  box->setDetailedText(lines.join("\n"));
  box->setInformativeText(lines.mid(0, 8).join("\n"));
  box->setAttribute(Qt::WA_DeleteOnClose);
  interactive ? box->open() : box->show();
}

bool MainWindow::maybeSave() {
  if (!doc_->isModified()) return true;
  const auto r = QMessageBox::warning(
      this, "Unsaved changes",
      QString("Save the changes to %1?")
          .arg(doc_->path().isEmpty() ? "the new scene" : QFileInfo(doc_->path()).fileName()),
      QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  if (r == QMessageBox::Save) return save();
  return r == QMessageBox::Discard;
}

bool MainWindow::savable() {
  if (doc_->isValid()) return true;
  const QString m = QString("Not saved: the scene has %1 error(s); fix them first (Validation "
                            "dock). The autosave keeps your edits meanwhile.")
                        .arg(doc_->errorCount());
  statusBar()->showMessage(m, 15000);
  log_->append(ink::LogLevel::Warning, m);
  if (auto* d = findChild<QDockWidget*>("ValidationDock")) d->show(), d->raise();
  return false;
}

bool MainWindow::save() {
  if (!savable()) return false;
  if (doc_->path().isEmpty()) return saveAs();
  try {
    doc_->save(doc_->path());
  } catch (const std::exception& e) {
    QMessageBox::critical(this, "Save failed", QString::fromStdString(e.what()));
    return false;
  }
  QFile::remove(recoveryPath());
  addRecent(doc_->path());
  statusBar()->showMessage("saved " + doc_->path(), 5000);
  return true;
}

bool MainWindow::saveAs() {
  if (!savable()) return false;
  QString p = QFileDialog::getSaveFileName(this, "Save scene", doc_->path(), "Scenes (*.json)");
  if (p.isEmpty()) return false;
  if (!p.endsWith(".json")) p += ".json";
  try {
    doc_->save(p);
  } catch (const std::exception& e) {
    QMessageBox::critical(this, "Save failed", QString::fromStdString(e.what()));
    return false;
  }
  addRecent(p);
  return true;
}

void MainWindow::newScene() {
  if (!maybeSave()) return;
  ink::Scene s = ink::make_empty_scene(false);
  s.name = "untitled";
  doc_->reset(s, QString());
}

void MainWindow::openDialog() {
  if (!maybeSave()) return;
  const QString p = QFileDialog::getOpenFileName(this, "Open scene", QFileInfo(doc_->path()).path(),
                                                 "Scenes (*.json);;All files (*)");
  if (!p.isEmpty()) openFile(p);
}

void MainWindow::exportPng() {
  QString p = QFileDialog::getSaveFileName(this, "Export view as PNG",
                                           tabs_->tabText(tabs_->currentIndex()).toLower() + ".png",
                                           "PNG images (*.png)");
  if (p.isEmpty()) return;
  if (!p.endsWith(".png")) p += ".png";
  if (!tabs_->currentWidget()->grab().save(p, "PNG"))
    QMessageBox::warning(this, "Export failed", "Could not write " + p);
}

void MainWindow::generateTask() {
  if (!maybeSave()) return;
  GenerateTaskDialog dlg(this);
  if (dlg.exec() != QDialog::Accepted) return;
  const QString p = dlg.chosenPath();
  if (!p.isEmpty()) openFile(p);
}

void MainWindow::addRecent(const QString& path) {
  QSettings s;
  QStringList r = s.value("recentFiles").toStringList();
  const QString abs = QFileInfo(path).absoluteFilePath();
  r.removeAll(abs);
  r.prepend(abs);
  while (r.size() > 8) r.removeLast();
  s.setValue("recentFiles", r);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  if (!recentMenu_) return;
  recentMenu_->clear();
  const QStringList r = QSettings().value("recentFiles").toStringList();
  for (const QString& p : r)
    recentMenu_
        ->addAction(QFileInfo(p).fileName(), this,
                    [this, p] {
                      if (maybeSave()) openFile(p);
                    })
        ->setToolTip(p);
  recentMenu_->setEnabled(!r.isEmpty());
}

QString MainWindow::recoveryPath() {
  const QString dir = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
  QDir().mkpath(dir);
  return dir + "/recovery.json";
}

void MainWindow::autosave() {
  if (!doc_->isModified()) return;
  try {
    ink::write_file_atomic(recoveryPath().toStdString(), doc_->text());
    QSettings().setValue("recovery/original", doc_->path());
  } catch (const std::exception& e) {
    log_->append(ink::LogLevel::Warning, QString("autosave failed: %1").arg(e.what()));
  }
}

void MainWindow::closeKeepingRecovery() {
  autosave();
  keepRecovery_ = true;
  if (!close()) keepRecovery_ = false;  // (a running training's question said no)
}

void MainWindow::offerRecovery() {
  const QString rp = recoveryPath();
  if (!QFile::exists(rp)) return;
  const QString original = QSettings().value("recovery/original").toString();
  ink::Scene recovered;
  try {
    recovered = ink::load_scene(rp.toStdString());
  } catch (const std::exception& e) {
    log_->append(ink::LogLevel::Warning, QString("recovery file unreadable: %1").arg(e.what()));
    QFile::remove(rp);
    return;
  }
  const auto r = QMessageBox::question(
      this, "Recover unsaved changes",
      QString("InkStudio did not close cleanly. Recover the autosaved changes%1?")
          .arg(original.isEmpty() ? "" : " to " + QFileInfo(original).fileName()),
      QMessageBox::Yes | QMessageBox::Discard, QMessageBox::Yes);
  if (r == QMessageBox::Yes) {
    if (original.isEmpty() || !QFile::exists(original) || !openFile(original, false))
      doc_->reset(ink::make_empty_scene(false), original);
    doc_->edit("Recover autosave", recovered);
    log_->append(ink::LogLevel::Info, "recovered autosaved changes from " + rp);
  }
  QFile::remove(rp);
}

void MainWindow::closeEvent(QCloseEvent* e) {
  // Training asks first; Yes stops it at the next iteration with a checkpoint.
  if (training_ && !training_->confirmClose()) {
    e->ignore();
    return;
  }
  if (!keepRecovery_ && !maybeSave()) {
    e->ignore();
    return;
  }
  QSettings s;
  s.setValue("window/maximized", isMaximized());
  if (!isMaximized()) s.setValue("window/frame", QRect(frameGeometry().topLeft(), size()));
  s.setValue("window/state", saveState());
  if (!keepRecovery_ || !doc_->isModified()) QFile::remove(recoveryPath());
  e->accept();
}

}  // namespace inkstudio
