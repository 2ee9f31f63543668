// inkstudio [SCENE.json]: the desktop app. Opens the scene (planned live), or the shipped
// real-world all-in-one scene when no file is given.
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QTabWidget>
#include <QTimer>
#include <cstdio>
#include <cstdlib>

#include <unistd.h>

#include "widgets/heightmap_view.h"
#include "widgets/policy_tab.h"
#include "widgets/scene_editor.h"
#include "widgets/simulation_session.h"

#include "app/inkstudio/main_window.h"
#include "core/util/resources.h"
#include "core/util/version.h"

namespace {

/// The shipped default scene (core/util/resources.h: $INK_SCENE_DIR, the installed
/// share/inkstudio/scenes, the source tree's scenes/).
QString defaultScene() {
  const QString p = QString::fromStdString(ink::scene_dir()) + "/real-world-all-in-one.json";
  return QFileInfo::exists(p) ? QFileInfo(p).absoluteFilePath() : QString();
}

}  // namespace

int main(int argc, char** argv) {
  // LibTorch's OpenMP threads spin between jobs by default and take the GUI thread's core while
  // training. libgomp reads OMP_WAIT_POLICY when it is loaded, before main: start once more
  // with it set (a user's own setting is kept).
  if (!std::getenv("OMP_WAIT_POLICY")) {
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: go on with the spinning default
  }
  QApplication app(argc, argv);
  QApplication::setOrganizationName("InkStudio");
  QApplication::setApplicationName("inkstudio");
  QApplication::setApplicationVersion(QString::fromStdString(ink::version_string()));
  QGuiApplication::setDesktopFileName("io.github.inkstudio.InkStudio");
  QCommandLineParser cli;
  cli.setApplicationDescription(
      "InkStudio: author robot workspaces, watch the ink circuits re-plan live, debug what the\n"
      "robot sees and simulate the episode, debug the learned policy's heatmaps (Policy tab)\n"
      "and train it (Learn > Training dock), approve the plan and send it to the rig.");
  cli.addHelpOption();
  cli.addVersionOption();
  cli.addPositionalArgument("scene",
                            "scene file to open (default: scenes/real-world-all-in-one.json)");
  QCommandLineOption tab("tab", "start on this tab (Scene, Heightmap, Simulation, ...)", "name");
  QCommandLineOption afterOracle("plan-after-oracle", "plan the circuits after the oracle's moves");
  QCommandLineOption heightmap("heightmap",
                               "heightmap source and layer, e.g. fused:difference (sources: exact, "
                               "fused, noisy; layers: height, colormap, labels, costa, costb, "
                               "difference)",
                               "source:layer");
  QCommandLineOption simulate("simulate", "run the oracle in the simulation tab at start");
  QCommandLineOption policy("policy", "load this checkpoint into the Policy tab", "checkpoint");
  QCommandLineOption select("select", "select the object with this id", "id");
  QCommandLineOption quitAfter(
      "quit-after",
      "close the window after this many milliseconds (smoke tests; unsaved "
      "edits go to the recovery file, offered at the next start)",
      "ms");
  cli.addOptions({tab, afterOracle, heightmap, simulate, policy, select, quitAfter});
  cli.process(app);

  inkstudio::MainWindow w;
  w.show();
  w.restoreLayout();  // after show(), so first-start dock sizes apply
  const QStringList args = cli.positionalArguments();
  const QString file = args.isEmpty() ? defaultScene() : args.front();
  if (!file.isEmpty()) w.openFile(file, true);
  if (cli.isSet(tab) && !w.showTab(cli.value(tab)))
    std::fprintf(stderr, "inkstudio: --tab: no tab named %s\n", qPrintable(cli.value(tab)));
  if (cli.isSet(afterOracle)) w.sceneEditor()->setPlanAfterOracle(true);
  if (cli.isSet(select)) {
    const int i = w.document()->scene().find_object(cli.value(select).toStdString());
    if (i >= 0) w.document()->setSelection({{ink::widgets::ItemKind::Object, i}});
  }
  if (cli.isSet(heightmap)) {
    using HV = ink::widgets::HeightmapView;
    const QStringList parts = cli.value(heightmap).toLower().split(':');
    HV::Layer layer;
    if (parts.size() > 1) {
      if (HV::layerByName(parts[1], &layer))
        w.heightmapView()->setLayer(layer);
      else
        std::fprintf(stderr, "inkstudio: --heightmap: unknown layer %s\n", qPrintable(parts[1]));
    }
    HV::Source source;
    if (HV::sourceByName(parts[0], &source))
      w.heightmapView()->setSource(source);
    else
      std::fprintf(stderr, "inkstudio: --heightmap: unknown source %s\n", qPrintable(parts[0]));
  }
  if (cli.isSet(policy)) w.policyTab()->loadCheckpoint(cli.value(policy));
  if (cli.isSet(simulate))
    QTimer::singleShot(0, w.simulationSession(), &ink::widgets::SimulationSession::runAll);
  if (cli.isSet(quitAfter)) {
    QTimer::singleShot(cli.value(quitAfter).toInt(), &w,
                       &inkstudio::MainWindow::closeKeepingRecovery);
  } else {
    QTimer::singleShot(0, &w, &inkstudio::MainWindow::offerRecovery);
  }
  return app.exec();
}
