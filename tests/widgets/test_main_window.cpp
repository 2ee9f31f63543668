// The main window: its tabs, docks and menus; extension points for other panels (3D, Plan,
// Hardware, Policy, Training); title and modified mark; a file that does not load; the
// unsaved-changes prompt; autosave and recovery after a crash.
#include <gtest/gtest.h>

#include <thread>

#include <atomic>
#include <memory>

#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTimer>
#include <QTest>
#include <QScreen>
#include "core/program/plan_io.h"

#include "core/util/version.h"
#include "app/inkstudio/main_window.h"
#include "core/scene/scene_io.h"
#include "core/sim/environment.h"
#include "tests/widgets/widget_test_util.h"
#include "widgets/hardware_dock.h"
#include "widgets/live_planner.h"
#include "widgets/log_panel.h"
#include "widgets/plan_dock.h"
#include "widgets/policy_tab.h"
#include "widgets/training_dock.h"
#include "widgets/properties_panel.h"
#include "widgets/scene_editor.h"
#include "widgets/simulation_session.h"
#include "widgets/validation_panel.h"
#include "widgets/view3d.h"

namespace ink::widgets {
namespace {

using inkstudio::DeviceAction;
using inkstudio::MainWindow;

/// Clicks `button` on the next modal message box (polls until one opens).
void answer_next_box(QMessageBox::StandardButton button) {
  auto* timer = new QTimer;
  timer->setInterval(20);
  QObject::connect(timer, &QTimer::timeout, [timer, button] {
    if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
      timer->stop();
      timer->deleteLater();
      box->button(button)->click();
    }
  });
  timer->start();
}

QStringList menu_texts(QMenu* m) {
  QStringList out;
  for (QAction* a : m->actions())
    if (!a->isSeparator()) out << a->text().remove('&');
  return out;
}

QMenu* menu(MainWindow& w, const QString& title) {
  for (QAction* a : w.menuBar()->actions())
    if (a->text().remove('&') == title) return a->menu();
  return nullptr;
}

void clearRecovery() {
  QFile::remove(MainWindow::recoveryPath());
}

TEST(MainWindow, TabsDocksMenusAndExtensionPoints) {
  clearRecovery();
  MainWindow w;
  auto* tabs = w.findChild<QTabWidget*>();
  ASSERT_NE(tabs, nullptr);
  ASSERT_EQ(tabs->count(), 5);
  EXPECT_EQ(tabs->tabText(0), "Scene");
  EXPECT_EQ(tabs->tabText(1), "Heightmap");
  EXPECT_EQ(tabs->tabText(2), "Simulation");
  EXPECT_EQ(tabs->tabText(3), "3D");
  EXPECT_EQ(tabs->tabText(4), "Policy");
  EXPECT_NE(w.policyTab(), nullptr);
  for (const char* d : {"PropertiesDock", "ValidationDock", "LogDock"})
    EXPECT_NE(w.findChild<QDockWidget*>(d), nullptr) << d;
  ASSERT_NE(menu(w, "File"), nullptr);
  EXPECT_EQ(menu_texts(menu(w, "File")),
            QStringList({"New", "Open...", "Open Recent", "Save", "Save As...",
                         "Export view as PNG...", "Quit"}));
  QStringList edit = menu_texts(menu(w, "Edit"));
  edit.erase(
      std::remove_if(edit.begin(), edit.end(),
                     [](const QString& s) { return s.startsWith("Undo") || s.startsWith("Redo"); }),
      edit.end());
  EXPECT_EQ(edit, QStringList({"Cut", "Copy", "Paste", "Delete", "Duplicate", "Select All"}));
  EXPECT_EQ(menu_texts(menu(w, "Scene")),
            QStringList({"Add cuboid", "Add prism", "Add ramp", "Add forbidden zone",
                         "Add waste zone", "Generate task scene...", "Validate"}));
  EXPECT_EQ(menu_texts(menu(w, "Run")),
            QStringList({"Plan circuits", "Plan after oracle", "Run oracle in simulation", "Step",
                         "Reset", "Make plan"}));
  // Run > Plan after oracle and the Scene tab's toggle are one setting.
  QAction* after = menu(w, "Run")->actions()[1];
  ASSERT_TRUE(after->isCheckable());
  after->setChecked(true);
  EXPECT_TRUE(w.sceneEditor()->planAfterOracle());
  w.sceneEditor()->setPlanAfterOracle(false);
  EXPECT_FALSE(after->isChecked());
  EXPECT_EQ(menu_texts(menu(w, "Device")),
            QStringList({"Connect", "Start emulator", "Approve plan...", "Send", "E-STOP\tShift+Esc"}));
  EXPECT_EQ(menu_texts(menu(w, "Learn")),
            QStringList({"Load checkpoint...", "Open observation...", "Export heatmaps...",
                         "Policy step", "Run policy episode", "Use policy as plan",
                         "Training dock"}));
  EXPECT_EQ(menu_texts(menu(w, "Help")), QStringList({"Documentation", "About InkStudio"}));
  EXPECT_EQ(menu(w, "Help")->actions()[0]->shortcut(), QKeySequence(Qt::Key_F1));
  EXPECT_EQ(menu(w, "File")->actions()[4]->shortcut(), QKeySequence("Ctrl+Shift+S"));
  EXPECT_TRUE(w.aboutText().contains(QString("InkStudio ") + ink::version())) << w.aboutText().toStdString();
  EXPECT_TRUE(w.aboutText().contains(QString("commit ") + ink::commit()));
  // The Training dock exists, hidden until asked for from the Learn menu.
  ASSERT_NE(w.trainingDock(), nullptr);
  EXPECT_EQ(w.findChild<QDockWidget*>("TrainingDock"), w.trainingDock());
  // The Device menu mirrors the docks' actions: nothing to approve, send or stop yet.
  EXPECT_TRUE(w.deviceAction(DeviceAction::StartEmulator)->isEnabled());
  EXPECT_FALSE(w.deviceAction(DeviceAction::ApprovePlan)->isEnabled());
  EXPECT_FALSE(w.deviceAction(DeviceAction::Send)->isEnabled());
  EXPECT_FALSE(w.deviceAction(DeviceAction::EStop)->isEnabled());
  EXPECT_TRUE(w.showTab("3d"));
  EXPECT_EQ(tabs->currentIndex(), 3);
  // Device > Start emulator reaches the hardware dock: emulated arm and pump come up.
  w.deviceAction(DeviceAction::StartEmulator)->trigger();
  ASSERT_NE(w.hardwareDock(), nullptr);
  EXPECT_NE(w.hardwareDock()->emulator(ink::Device::Arm), nullptr);
  EXPECT_NE(w.hardwareDock()->emulator(ink::Device::Pump), nullptr);
  w.hardwareDock()->stopEmulator();
  w.addDock("Extra", new QLabel("extra"));
  EXPECT_EQ(w.addCentralTab("Extra", new QLabel("extra")), 5);
  // Every dock, the added ones too, can be restored from the View menu.
  const QStringList view = menu_texts(menu(w, "View"));
  for (const char* d : {"Properties", "Validation", "Log", "Plan", "Hardware", "Training", "Extra"})
    EXPECT_TRUE(view.contains(d)) << d;
}

TEST(MainWindow, EveryPanelsMessagesReachTheStatusBarWithoutWiringOfItsOwn) {
  // addCentralTab / addDock route a panel's message(QString) to the status bar; the
  // simulation session's refusals arrive the same way.
  clearRecovery();
  MainWindow w;
  int panels = 0;
  QList<QWidget*> all;
  auto* tabs = w.findChild<QTabWidget*>();
  for (int i = 0; i < tabs->count(); ++i) all << tabs->widget(i);
  for (QDockWidget* d : w.findChildren<QDockWidget*>()) all << d << d->widget();
  for (QWidget* panel : all) {
    if (!panel || panel->metaObject()->indexOfSignal("message(QString)") < 0) continue;
    ++panels;
    const QString text = QString("hello from %1").arg(panel->metaObject()->className());
    ASSERT_TRUE(QMetaObject::invokeMethod(panel, "message", Q_ARG(QString, text)));
    EXPECT_EQ(w.statusBar()->currentMessage(), text);
  }
  EXPECT_GE(panels, 5);  // Scene, Policy, Plan, Hardware, Training at least
  w.simulationSession()->stepWith({});
  EXPECT_TRUE(w.statusBar()->currentMessage().contains("Reset first"))
      << w.statusBar()->currentMessage().toStdString();
}

TEST(MainWindow, PolicyActionsBecomeThePlanDocksPlan) {
  clearRecovery();
  MainWindow w;
  ASSERT_TRUE(w.openFile(QString::fromStdString(test::scene_file("remove-obstacle.json")), false));
  ink::Environment env;
  env.reset(w.document()->scene(), 0);
  ink::Action a;
  ASSERT_TRUE(env.oracle_action(&a));
  // What the Policy tab's "Use as plan" emits: the plan dock plans the scene with that action.
  emit w.policyTab()->planRequested({a}, "policy test.inkckpt (1 executed)");
  ASSERT_TRUE(
      test::wait_until([&] { return w.planDock()->hasPlan() && !w.planDock()->busy(); }, 60000));
  EXPECT_FALSE(w.planDock()->plan().steps.empty());
}

TEST(MainWindow, TrainingDocksCheckpointOpensInThePolicyTab) {
  clearRecovery();
  MainWindow w;
  w.show();
  // Learn > Training dock shows it.
  QAction* show = nullptr;
  for (QAction* a : menu(w, "Learn")->actions())
    if (a->text().remove('&') == "Training dock") show = a;
  ASSERT_NE(show, nullptr);
  show->trigger();
  EXPECT_TRUE(w.trainingDock()->isVisible());
  // A double-clicked checkpoint (here one that is not a checkpoint) goes to the Policy tab,
  // which names the file in its error; the window switches to that tab.
  const QString bad = QDir::temp().filePath("inkstudio_mw_not_a_checkpoint.inkckpt");
  {
    QFile f(bad);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("garbage");
  }
  QSignalSpy loaded(w.policyTab(), &ink::widgets::PolicyTab::checkpointLoaded);
  emit w.trainingDock()->checkpointActivated(bad);
  EXPECT_EQ(w.findChild<QTabWidget*>()->currentWidget(), w.policyTab());
  ASSERT_TRUE(test::wait_until([&] { return loaded.count() == 1; }, 30000));
  EXPECT_FALSE(loaded.at(0).at(0).toBool());
  EXPECT_TRUE(loaded.at(0).at(1).toString().contains("inkstudio_mw_not_a_checkpoint.inkckpt"))
      << loaded.at(0).at(1).toString().toStdString();
  // Nothing trains: closing does not ask.
  EXPECT_FALSE(w.trainingDock()->isTraining());
  QFile::remove(bad);
}

TEST(MainWindow, TitleShowsFileAndModifiedMark) {
  clearRecovery();
  MainWindow w;
  ASSERT_TRUE(
      w.openFile(QString::fromStdString(test::scene_file("real-world-all-in-one.json")), false));
  EXPECT_TRUE(w.windowTitle().startsWith("real-world-all-in-one.json \u2014"))
      << w.windowTitle().toStdString();
  w.document()->setSelection({{ItemKind::Object, 0}});
  w.sceneEditor()->duplicateSelection();
  EXPECT_TRUE(w.windowTitle().startsWith("real-world-all-in-one.json*"))
      << w.windowTitle().toStdString();
  w.document()->undoStack()->undo();
  EXPECT_FALSE(w.windowTitle().contains("*"));
}

TEST(MainWindow, AnUndoBackToThePlannedSceneShowsTheApprovalAgain) {
  clearRecovery();
  MainWindow w;
  ASSERT_TRUE(
      w.openFile(QString::fromStdString(test::scene_file("real-world-all-in-one.json")), false));
  PlanDock* plan = w.planDock();
  QSignalSpy done(plan, &PlanDock::planningFinished);
  plan->makePlan();
  ASSERT_TRUE(done.wait(60000));
  ASSERT_TRUE(plan->approve("Ada"));
  ASSERT_TRUE(plan->sendable());
  const std::string approved = plan->plan().approval.hash;
  // An edit voids it...
  w.document()->setSelection({{ItemKind::Object, 0}});
  w.sceneEditor()->duplicateSelection();
  EXPECT_FALSE(plan->sendable());
  EXPECT_TRUE(plan->approvalText().contains("VOID")) << plan->approvalText().toStdString();
  // ...and the undo brings back the scene the approved plan (same hash) was made on.
  w.document()->undoStack()->undo();
  QString why;
  EXPECT_TRUE(plan->sendable(&why)) << why.toStdString();
  EXPECT_TRUE(plan->approvalText().contains("Approved by Ada")) << plan->approvalText().toStdString();
  EXPECT_EQ(ink::plan_hash(plan->plan()), approved);
}

TEST(MainWindow, The3DViewObservesTheDocumentThePlannerAndTheSimulation) {
  // Nobody feeds the 3D view: it follows the document, the live plan's paths and the simulated
  // world by itself (View3DPanel::observe).
  clearRecovery();
  MainWindow w;
  ASSERT_TRUE(w.openFile(QString::fromStdString(test::scene_file("remove-obstacle.json")), false));
  const ink::widgets::View3D* v = w.view3dPanel()->view();
  EXPECT_EQ(ink::serialize_scene(v->scene()), ink::serialize_scene(w.document()->scene()));
  w.simulationSession()->resetEpisode();
  ASSERT_TRUE(test::wait_until([&] { return !w.simulationSession()->busy(); }, 120000));
  ASSERT_NE(w.simulationSession()->finalScene(), nullptr);
  EXPECT_EQ(ink::serialize_scene(v->scene()),
            ink::serialize_scene(*w.simulationSession()->finalScene()));
}

TEST(MainWindow, The3DViewFollowsTheRigWhileStreaming) {
  clearRecovery();
  MainWindow w;
  ASSERT_TRUE(
      w.openFile(QString::fromStdString(test::scene_file("real-world-all-in-one.json")), false));
  QSignalSpy done(w.planDock(), &PlanDock::planningFinished);
  w.planDock()->makePlan();
  ASSERT_TRUE(done.wait(60000));
  ASSERT_TRUE(w.planDock()->approve("Ada"));
  HardwareDock* hw = w.hardwareDock();
  ink::widgets::EmulatorSettings emu;
  emu.time_scale = 0.02;
  ASSERT_TRUE(hw->startEmulator(emu));
  hw->connectAll();
  ASSERT_TRUE(test::wait_until([&] { return hw->rigConnected(); }, 10000));
  View3D* view = w.view3dPanel()->view();
  // Connected and idle: the pin stands where the arm says it is.
  ASSERT_TRUE(test::wait_until([&] { return view->liveToolShown(); }, 3000));
  std::vector<double> times;
  QObject::connect(view, &View3D::timeChanged, [&](double t) { times.push_back(t); });
  QSignalSpy fin(hw, &HardwareDock::streamFinished);
  hw->send(true);
  ASSERT_TRUE(fin.wait(60000));
  ASSERT_EQ(hw->lastReport()->status, ink::hw::StreamStatus::Done);
  // The view's time went forward with the program to the end of the episode...
  ASSERT_GT(times.size(), 3u);
  for (std::size_t i = 1; i < times.size(); ++i) EXPECT_GE(times[i], times[i - 1]) << i;
  EXPECT_NEAR(view->time(), view->duration(), 1e-9);
  // ...and the pin is at the last position the arm reported (the program's end point).
  const auto& s = hw->session()->status(ink::Device::Arm);
  ASSERT_TRUE(test::wait_until([&] { return s.has_position; }, 2000));
  EXPECT_NEAR(view->liveTool().x, s.position[0] / 1000, 1e-9);
  EXPECT_NEAR(view->liveTool().y, s.position[1] / 1000, 1e-9);
  EXPECT_NEAR(view->liveTool().z, s.position[2] / 1000, 1e-9);
  hw->disconnectAll();
  ASSERT_TRUE(test::wait_until([&] { return !view->liveToolShown(); }, 3000));
}

TEST(MainWindow, ThePlannersLineIsLoggedOncePerChangeNotAfterEveryEdit) {
  clearRecovery();
  MainWindow w;
  ASSERT_TRUE(
      w.openFile(QString::fromStdString(test::scene_file("real-world-all-in-one.json")), false));
  ASSERT_TRUE(test::wait_until([&] { return w.planner()->latest().planned; }, 30000));
  for (double x : {0.90, 0.95, 1.0}) {  // three edits, each beyond the table
    ink::Scene s = w.document()->scene();
    s.objects[0].pose.x = x;
    w.document()->edit("move", s);
    ASSERT_TRUE(test::wait_until([&] { return !w.planner()->latest().planned; }, 30000));
    QTest::qWait(100);
  }
  const QString error = w.planner()->latest().error;
  ASSERT_FALSE(error.isEmpty());
  EXPECT_EQ(w.logPanel()->toPlainText().count(error), 1) << w.logPanel()->toPlainText().toStdString();
}

TEST(MainWindow, NeverFreezesInAResizeLoopAtSmallWindowSizes) {
  // At 1024 x 700 the Scene tab's view once fitted itself, toggled its scroll bars, resized and
  // fitted again, forever. A watchdog turns such a hang into a failure.
  clearRecovery();
  QSettings().remove("window");
  std::atomic<bool> done{false};
  std::thread watchdog([&] {
    for (int i = 0; i < 900 && !done; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!done) {
      std::fprintf(stderr, "the window did not settle after a resize\n");
      std::abort();
    }
  });
  {
    MainWindow w;
    w.show();
    w.restoreLayout();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
    ASSERT_TRUE(
        w.openFile(QString::fromStdString(test::scene_file("real-world-all-in-one.json")), false));
    for (int h = 680; h <= 720; h += 2)
      for (int wd = 1000; wd <= 1040; wd += 4) {
        w.resize(wd, h);
        QTest::qWait(5);
      }
  }
  done = true;
  watchdog.join();
}

TEST(MainWindow, OnAShortScreenThePropertiesShareATabWithThePlanAndShowEveryField) {
  // First start (no saved layout) in a window under 900 px high: three docks stacked on the
  // right left the Properties two lines; there it is a tab beside Plan and Hardware, raised.
  clearRecovery();
  QSettings().remove("window");
  QSettings().setValue("window/frame", QRect(0, 0, 1000, 680));  // a frame, no dock layout
  MainWindow w;
  w.show();
  w.restoreLayout();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  ASSERT_LT(w.height(), 900);
  auto* props = w.findChild<QDockWidget*>("PropertiesDock");
  auto* plan = w.findChild<QDockWidget*>("PlanDock");
  ASSERT_TRUE(props && plan);
  EXPECT_TRUE(w.tabifiedDockWidgets(props).contains(plan));
  QTest::qWait(50);
  EXPECT_FALSE(props->visibleRegion().isEmpty());
  EXPECT_GT(props->height(), 300);
  QSettings().remove("window");
}

/// A fresh window as its last session left it at `frame`, its Training dock just opened (null
/// when the window is never exposed).
std::unique_ptr<MainWindow> windowWithTrainingDock(const QRect& frame) {
  clearRecovery();
  QSettings().remove("window");
  QSettings().setValue("window/frame", frame);
  auto w = std::make_unique<MainWindow>();
  w->show();
  w->restoreLayout();
  if (!QTest::qWaitForWindowExposed(w.get())) return nullptr;
  w->showTrainingDock();
  QTest::qWait(100);
  return w;
}

TEST(MainWindow, TheTrainingDockOpensWithRoomForItsFormAndChart) {
  const auto w = windowWithTrainingDock(QRect(0, 0, 1000, 680));
  ASSERT_TRUE(w);
  EXPECT_TRUE(w->trainingDock()->isVisible());
  EXPECT_GE(w->trainingDock()->height(), 300)
      << "opened " << w->trainingDock()->height() << " px high";
  const QRect avail = w->screen()->availableGeometry();
  EXPECT_TRUE(avail.contains(w->trainingDock()->geometry())) << "within the screen";
  QSettings().remove("window");
}

TEST(MainWindow, TheTrainingDockOpensWithRoomBesideTheLogOnATallScreen) {
  // 1600 x 1000: docked beside the log it opened 150 px high and a third of the width.
  const auto w = windowWithTrainingDock(QRect(0, 0, 1600, 1000));
  ASSERT_TRUE(w);
  QSettings().remove("window");
  if (w->height() < 900) GTEST_SKIP() << "the screen is " << w->height() << " px high";
  EXPECT_FALSE(w->trainingDock()->isFloating());
  // As high as the central view's and the side docks' minimum sizes let it (393 px here).
  EXPECT_GE(w->trainingDock()->height(), 350) << "opened " << w->trainingDock()->height() << " px";
  EXPECT_GE(w->trainingDock()->width(), w->width() / 2) << "opened " << w->trainingDock()->width();
}

TEST(MainWindow, ReopensWhereItWasAndNeverLargerThanTheScreen) {
  clearRecovery();
  QSettings().remove("window");
  QRect closed_at;
  {
    MainWindow w;
    w.show();
    w.restoreLayout();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
    w.resize(1000, 700);
    w.move(120, 60);
    QTest::qWait(100);
    closed_at = QRect(w.frameGeometry().topLeft(), w.size());
    w.close();
  }
  {
    MainWindow w;
    w.show();
    w.restoreLayout();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
    QTest::qWait(100);
    EXPECT_EQ(QRect(w.frameGeometry().topLeft(), w.size()), closed_at);
    // A layout saved on a bigger screen, partly off this one.
    w.close();
  }
  QSettings().setValue("window/frame", QRect(300, 200, 2400, 1500));
  MainWindow w;
  w.show();
  w.restoreLayout();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  QTest::qWait(100);
  const QRect avail = w.screen()->availableGeometry();
  EXPECT_TRUE(avail.contains(w.frameGeometry()))
      << w.frameGeometry().x() << "," << w.frameGeometry().y() << " " << w.frameGeometry().width()
      << "x" << w.frameGeometry().height();
  QSettings().remove("window");
}

TEST(MainWindow, NoDockWidensTheWindowBeyondTheScreen) {
  clearRecovery();
  MainWindow w;
  const QRect screen = w.screen()->availableGeometry();
  w.resize(std::min(1280, screen.width()), std::min(800, screen.height()));
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  auto within = [&](const char* after) {
    QCoreApplication::processEvents();
    QTest::qWait(50);
    EXPECT_LE(w.frameGeometry().width(), screen.width()) << after;
    EXPECT_LE(w.frameGeometry().height(), screen.height()) << after;
  };
  ASSERT_TRUE(
      w.openFile(QString::fromStdString(test::scene_file("real-world-all-in-one.json")), false));
  QSignalSpy done(w.planDock(), &PlanDock::planningFinished);
  w.planDock()->makePlan();
  ASSERT_TRUE(done.wait(60000));
  within("Make plan");
  ASSERT_TRUE(w.planDock()->approve("Ada"));
  within("approve");
  w.trainingDock()->show();
  w.trainingDock()->raise();
  within("Training dock");
  for (auto* dock : w.findChildren<QDockWidget*>()) {
    dock->hide();
    dock->show();
  }
  within("reopening every dock");
  // The window can be made as small as a 1024 x 700 screen (toolbars and docks shrink).
  EXPECT_LE(w.minimumSizeHint().width(), 1024);
  EXPECT_LE(w.minimumSizeHint().height(), 700);
  // At 1280 x 800 the Hardware dock keeps E-STOP, Send and Pause on screen.
  w.hardwareDock()->show();
  w.hardwareDock()->raise();
  QCoreApplication::processEvents();
  QTest::qWait(50);
  for (const char* text : {"E-STOP  (Shift+Esc)", "Send", "Pause"}) {
    QPushButton* found = nullptr;
    for (auto* b : w.hardwareDock()->findChildren<QPushButton*>())
      if (b->text() == text) found = b;
    ASSERT_NE(found, nullptr) << text;
    EXPECT_TRUE(found->isVisible()) << text;
    const QRect r(found->mapTo(&w, QPoint(0, 0)), found->size());
    EXPECT_TRUE(w.rect().contains(r)) << text << " at " << r.x() << "," << r.y();
  }
}

TEST(MainWindow, FileThatDoesNotLoadIsListedAndTheAppKeepsRunning) {
  clearRecovery();
  MainWindow w;
  ASSERT_TRUE(w.openFile(QString::fromStdString(test::scene_file("remove-obstacle.json")), false));
  const std::string before = w.document()->text();
  QTemporaryDir dir;
  const QString bad = dir.filePath("bad.json");
  QFile f(bad);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write(
      R"({"format": "inkstudio-scene", "version": 1, "objects": [{"id": "a", "kind": "cone"}]})");
  f.close();
  EXPECT_FALSE(w.openFile(bad, false));
  EXPECT_EQ(w.document()->text(), before);  // the open document is kept
  bool listed = false;
  for (const QString& l : w.validationPanel()->lines())
    listed |= l.startsWith(bad + ":objects[0].kind: ");
  EXPECT_TRUE(listed) << w.validationPanel()->lines().join("\n").toStdString();
  auto* box = w.findChild<QMessageBox*>();
  ASSERT_NE(box, nullptr);
  EXPECT_TRUE(box->detailedText().contains("objects[0].kind"));
  box->close();
  // The next edit of the open document clears the failed file's errors.
  w.sceneEditor()->addObject(ink::ObjectKind::Cuboid);
  for (const QString& l : w.validationPanel()->lines())
    EXPECT_FALSE(l.startsWith(bad)) << l.toStdString();
  EXPECT_FALSE(w.openFile(dir.filePath("missing.json"), false));
}

TEST(MainWindow, AnOutOfRangeFieldOpensForRepairAndBlocksSavingUntilFixed) {
  clearRecovery();
  MainWindow w;
  QTemporaryDir dir;
  const QString path = dir.filePath("repair.json");
  ink::Scene s = ink::load_scene(test::scene_file("real-world-all-in-one.json"));
  const int prism = s.find_object("prism");
  s.objects[prism].size.z = -0.004;  // out of range: validate_scene refuses it
  {
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(QByteArray::fromStdString(ink::serialize_scene(s)));
  }
  const QByteArray written = [&] {
    QFile f(path);
    f.open(QIODevice::ReadOnly);
    return f.readAll();
  }();
  ASSERT_TRUE(w.openFile(path, false));
  EXPECT_EQ(w.document()->path(), path);
  EXPECT_FALSE(w.document()->isValid());
  bool listed = false;
  for (const QString& l : w.validationPanel()->lines())
    listed |= l.contains("prism") && l.contains("size") && l.contains("-4 mm");
  EXPECT_TRUE(listed) << w.validationPanel()->lines().join("\n").toStdString();
  ASSERT_TRUE(test::wait_until([&] { return !w.planner()->latest().planned; }, 10000));
  // Saving waits: the file keeps what it had.
  QAction* save = nullptr;
  for (QAction* a : menu(w, "File")->actions())
    if (a->text().remove('&') == "Save") save = a;
  ASSERT_NE(save, nullptr);
  save->trigger();
  {
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::ReadOnly));
    EXPECT_EQ(f.readAll(), written);
  }
  // Repaired, it plans and saves.
  ink::Scene fixed = w.document()->scene();
  fixed.objects[prism].size.z = 0.03;
  w.document()->edit("fix", fixed);
  EXPECT_TRUE(w.document()->isValid());
  ASSERT_TRUE(test::wait_until([&] { return w.planner()->latest().planned; }, 30000));
  save->trigger();
  EXPECT_NEAR(ink::load_scene(path.toStdString()).objects[prism].size.z, 0.03, 1e-12);
}

TEST(MainWindow, UnsavedChangesPromptCancelKeepsTheWindowDiscardCloses) {
  clearRecovery();
  MainWindow w;
  w.show();
  w.sceneEditor()->addObject(ink::ObjectKind::Cuboid);
  ASSERT_TRUE(w.document()->isModified());
  answer_next_box(QMessageBox::Cancel);
  EXPECT_FALSE(w.close());
  EXPECT_TRUE(w.isVisible());
  answer_next_box(QMessageBox::Discard);
  EXPECT_TRUE(w.close());
}

TEST(MainWindow, AScriptedCloseAsksNothingAndKeepsTheEditsForRecovery) {
  // --quit-after closes with closeKeepingRecovery(): no Save question (nobody answers it in a
  // scripted run), the unsaved edit in the recovery file, offered back at the next start.
  clearRecovery();
  const QString original = QString::fromStdString(test::scene_file("remove-obstacle.json"));
  std::string edited;
  {
    MainWindow w;
    ASSERT_TRUE(w.openFile(original, false));
    w.show();
    w.sceneEditor()->addObject(ink::ObjectKind::Cuboid);
    edited = w.document()->text();
    w.closeKeepingRecovery();  // a Save question here would block the test: none comes
    EXPECT_FALSE(w.isVisible());
  }
  ASSERT_TRUE(QFile::exists(MainWindow::recoveryPath()));
  MainWindow next;
  answer_next_box(QMessageBox::Yes);
  next.offerRecovery();
  EXPECT_EQ(next.document()->text(), edited);
  // Unmodified, it leaves nothing behind.
  clearRecovery();
  {
    MainWindow w;
    ASSERT_TRUE(w.openFile(original, false));
    w.show();
    w.closeKeepingRecovery();
    EXPECT_FALSE(w.isVisible());
  }
  EXPECT_FALSE(QFile::exists(MainWindow::recoveryPath()));
}

TEST(MainWindow, AutosaveIsOfferedBackAfterACrash) {
  clearRecovery();
  const QString original = QString::fromStdString(test::scene_file("remove-obstacle.json"));
  std::string edited;
  {
    MainWindow crashed;
    ASSERT_TRUE(crashed.openFile(original, false));
    crashed.autosave();
    EXPECT_FALSE(QFile::exists(MainWindow::recoveryPath()));  // nothing to save yet
    crashed.sceneEditor()->addObject(ink::ObjectKind::Prism);
    crashed.autosave();
    ASSERT_TRUE(QFile::exists(MainWindow::recoveryPath()));
    edited = crashed.document()->text();
    // The process "crashes": the window is destroyed without closeEvent, the file stays.
  }
  ASSERT_TRUE(QFile::exists(MainWindow::recoveryPath()));
  MainWindow next;
  answer_next_box(QMessageBox::Yes);
  next.offerRecovery();
  EXPECT_EQ(next.document()->text(), edited);
  EXPECT_TRUE(next.document()->isModified());
  EXPECT_EQ(next.document()->path(), original);
  EXPECT_FALSE(QFile::exists(MainWindow::recoveryPath()));
  // Undo goes back to the file as saved.
  next.document()->undoStack()->undo();
  EXPECT_EQ(next.document()->text(), ink::serialize_scene(ink::load_scene(original.toStdString())));
}

}  // namespace
}  // namespace ink::widgets
