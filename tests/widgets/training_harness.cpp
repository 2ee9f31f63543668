// Dev harness: the Training dock alone in a window, for looking at it and for screenshots
// (docs/screenshots/training*.png, tools/screenshots.sh). Not a test, not part of the app.
//   training_harness [--folder DIR] [--task T] [--demos N] [--profile quick|paper]
//                    [--iterations I] [--episodes E] [--select ROW] [--train] [--evaluate]
//                    [--table] [--tab Loss|Checkpoints|Evaluation|Table] [--quit-after S]
//                    [--heartbeat]
// --train starts a new run of the task on its first N demonstrations of DIR/demos/,
// --evaluate runs E test episodes with the selected checkpoint, --table reads DIR/table.csv.
// --heartbeat prints, at quit, the longest gap of a 10 ms timer while a job ran (how long the
// GUI thread was ever unable to react) and the GUI thread's own CPU time in that gap. Under
// xvfb-run with `import -window root`.
#include <QApplication>
#include <QElapsedTimer>
#include <QMainWindow>
#include <QTimer>
#include <algorithm>
#include <ctime>

#include "widgets/training_dock.h"

/// CPU time of the calling thread (ms): tells the GUI's own work from time the OS gave others.
static double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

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
  QElapsedTimer beat;
  qint64 longest = 0, busyMs = 0;
  double cpuInLongest = 0, lastCpu = 0;
  QTimer heartbeat;
  if (args.contains("--heartbeat")) {
    beat.start();
    QObject::connect(&heartbeat, &QTimer::timeout, [&] {
      const qint64 gap = beat.restart();
      const double cpu = threadCpuMs();
      if (dock->isBusy() && gap > longest) longest = gap, cpuInLongest = cpu - lastCpu;
      if (dock->isBusy()) busyMs += gap;
      lastCpu = cpu;
    });
    heartbeat.start(10);
  }
  const QString quit = value("--quit-after");
  if (!quit.isEmpty())
    QTimer::singleShot(int(quit.toDouble() * 1000), &app, [&] {
      if (heartbeat.isActive())
        qInfo(
            "heartbeat: longest gap %lld ms (10 ms timer; GUI thread CPU in it %.1f ms) over "
            "%.1f s with a job running",
            longest, cpuInLongest, busyMs / 1000.0);
      dock->requestStopAndWait();
      QApplication::quit();
    });
  return app.exec();
}
