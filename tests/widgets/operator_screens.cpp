// Screenshot harness for the operator docs: the 3D panel with the plan and hardware docks on the
// real-world scene.
//   operator_screens [--approve] [--emulator] [--stream] [--time T] [--preset top|front|side|iso]
//                    [--time-scale S] [--fault-arm-line N] [--show-plan|--show-hardware]
//                    [--quit-after S]
// --approve makes and approves the plan, --emulator starts the in-process emulator and
// connects, --stream sends the plan. For screenshots under xvfb-run with `import -window root`.
#include <QApplication>
#include <QMainWindow>
#include <QSignalSpy>
#include <QTimer>

#include "core/scene/scene_io.h"
#include "widgets/hardware_dock.h"
#include "widgets/plan_dock.h"
#include "widgets/view3d.h"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  const QStringList args = app.arguments();
  auto opt = [&](const char* name) { return args.contains(name); };
  auto value = [&](const char* name) {
    const int i = args.indexOf(name);
    return i >= 0 && i + 1 < args.size() ? args[i + 1] : QString();
  };
  QMainWindow w;
  w.setWindowTitle("InkStudio - operator screens");
  auto* view = new ink::widgets::View3DPanel(&w);
  auto* plan = new ink::widgets::PlanDock(&w);
  auto* hw = new ink::widgets::HardwareDock(&w);
  w.setCentralWidget(view);
  w.addDockWidget(Qt::RightDockWidgetArea, plan);
  w.addDockWidget(Qt::RightDockWidgetArea, hw);
  w.tabifyDockWidget(plan, hw);
  QObject::connect(plan, &ink::widgets::PlanDock::planForSendChanged, hw,
                   &ink::widgets::HardwareDock::setPlanForSend);
  QObject::connect(plan, &ink::widgets::PlanDock::planChanged, view,
                   &ink::widgets::View3DPanel::setPlan);
  QObject::connect(hw, &ink::widgets::HardwareDock::rigChanged, plan,
                   &ink::widgets::PlanDock::setRig);
  const ink::Scene scene =
      ink::load_scene(std::string(INK_SOURCE_DIR) + "/scenes/real-world-all-in-one.json");
  view->setScene(scene);
  plan->setScene(scene);
  w.resize(1280, 1000);
  w.show();
  if (opt("--approve") || opt("--stream")) {
    QSignalSpy done(plan, &ink::widgets::PlanDock::planningFinished);
    plan->makePlan();
    done.wait(30000);
    plan->approve("Ada Lovelace");
  }
  if (opt("--emulator") || opt("--stream")) {
    ink::widgets::EmulatorSettings s;
    s.time_scale = value("--time-scale").isEmpty() ? 0.2 : value("--time-scale").toDouble();
    s.arm.error_on_line = value("--fault-arm-line").toLong();
    hw->startEmulator(s);
    hw->connectAll();
    QSignalSpy c(hw, &ink::widgets::HardwareDock::connectedChanged);
    while (!hw->rigConnected() && c.wait(5000)) {
    }
  }
  if (opt("--show-hardware")) hw->raise();
  if (opt("--show-plan")) plan->raise();
  if (opt("--stream")) hw->send(true);
  if (!value("--time").isEmpty()) view->view()->setTime(value("--time").toDouble());
  const QString preset = value("--preset");
  if (preset == "top") view->view()->setPreset(ink::widgets::View3D::Preset::Top);
  if (preset == "front") view->view()->setPreset(ink::widgets::View3D::Preset::Front);
  if (preset == "side") view->view()->setPreset(ink::widgets::View3D::Preset::Side);
  const QString quit = value("--quit-after");
  if (!quit.isEmpty()) QTimer::singleShot(int(quit.toDouble() * 1000), &app, &QApplication::quit);
  return app.exec();
}
