// inkstudio [SCENE.json]: the desktop app. Opens the scene (planned live), or the shipped
// real-world all-in-one scene when no file is given.
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QTabWidget>
#include <QTimer>

#include "app/inkstudio/main_window.h"

namespace {

/// The shipped default scene: $INK_SCENE_DIR, ./scenes, next to the executable's source tree.
QString defaultScene() {
  QStringList dirs;
  if (qEnvironmentVariableIsSet("INK_SCENE_DIR")) dirs << qEnvironmentVariable("INK_SCENE_DIR");
  dirs << "scenes" << QStringLiteral(INK_SOURCE_DIR) + "/scenes";
  for (const QString& d : dirs) {
    const QString p = d + "/real-world-all-in-one.json";
    if (QFileInfo::exists(p)) return QFileInfo(p).absoluteFilePath();
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setOrganizationName("InkStudio");
  QApplication::setApplicationName("inkstudio");
  QApplication::setApplicationVersion("0.1");
  QCommandLineParser cli;
  cli.setApplicationDescription(
      "InkStudio: author robot workspaces, watch the ink circuits re-plan live, debug what the\n"
      "robot sees and simulate the episode.");
  cli.addHelpOption();
  cli.addVersionOption();
  cli.addPositionalArgument("scene", "scene file to open (default: scenes/real-world-all-in-one.json)");
  QCommandLineOption tab("tab", "start on this tab (Scene, Heightmap, Simulation, ...)", "name");
  cli.addOption(tab);
  cli.process(app);

  inkstudio::MainWindow w;
  w.restoreLayout();
  w.show();
  const QStringList args = cli.positionalArguments();
  const QString file = args.isEmpty() ? defaultScene() : args.front();
  if (!file.isEmpty()) w.openFile(file, true);
  if (cli.isSet(tab)) {
    if (auto* tabs = w.findChild<QTabWidget*>())
      for (int i = 0; i < tabs->count(); ++i)
        if (tabs->tabText(i).compare(cli.value(tab), Qt::CaseInsensitive) == 0) tabs->setCurrentIndex(i);
  }
  QTimer::singleShot(0, &w, &inkstudio::MainWindow::offerRecovery);
  return app.exec();
}
