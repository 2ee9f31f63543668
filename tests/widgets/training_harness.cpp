// Dev harness: the Training dock alone in a window, for looking at it and for screenshots
// (docs/screenshots/training*.png, tools/screenshots.sh). Not a test, not part of the app.
//   training_harness [--folder DIR] [--task T] [--demos N] [--profile quick|paper]
//                    [--iterations I] [--episodes E] [--select ROW] [--train] [--evaluate]
//                    [--table] [--tab Loss|Checkpoints|Evaluation|Table] [--quit-after S]
// --train starts a new run of the task on its first N demonstrations of DIR/demos/,
// --evaluate runs E test episodes with the selected checkpoint, --table reads DIR/table.csv. Under
// xvfb-run with `import -window root`.
#include <QApplication>
#include <QMainWindow>
#include <QTimer>

#include "widgets/training_dock.h"

int main(int argc, char** argv) {
  // Torch's OpenMP threads sleep instead of spinning between iterations: the GUI keeps its core.
  if (qEnvironmentVariableIsEmpty("OMP_WAIT_POLICY")) qputenv("OMP_WAIT_POLICY", "PASSIVE");
  QApplication app(argc, argv);
  const QStringList args = app.arguments();
  auto value = [&](const char* name) {
    const int i = args.indexOf(name);
    return i >= 0 && i + 1 < args.size() ? args[i + 1] : QString();
  };
  QMainWindow w;
  w.setWindowTitle("InkStudio - training harness");
  auto* dock = new ink::widgets::TrainingDock(&w);
  w.addDockWidget(Qt::RightDockWidgetArea, dock);
  QObject::connect(dock, &ink::widgets::TrainingDock::message, &w,
                   [](const QString& m) { qInfo("message: %s", qPrintable(m)); });
  if (!value("--profile").isEmpty()) dock->setProfile(value("--profile"));
  if (!value("--task").isEmpty()) dock->setTask(value("--task"));
  if (!value("--demos").isEmpty()) dock->setDemos(value("--demos").toInt());
  if (!value("--iterations").isEmpty()) dock->setIterations(value("--iterations").toInt());
  if (!value("--episodes").isEmpty()) dock->setEvalEpisodes(value("--episodes").toInt());
  dock->setOutputFolder(value("--folder").isEmpty()
                            ? QString(INK_SOURCE_DIR) + "/results/quick-table"
                            : value("--folder"));
  w.resize(1000, 900);
  w.show();
  if (args.contains("--table")) dock->showTable();
  if (!value("--select").isEmpty()) dock->selectCheckpoint(value("--select").toInt());
  if (args.contains("--train")) dock->train();
  if (args.contains("--evaluate")) dock->evaluate();
  if (!value("--tab").isEmpty()) dock->showTab(value("--tab"));
  const QString quit = value("--quit-after");
  if (!quit.isEmpty())
    QTimer::singleShot(int(quit.toDouble() * 1000), &app, [dock] {
      dock->requestStopAndWait();
      QApplication::quit();
    });
  return app.exec();
}
