// bench_live_planning: the GUI thread while an object is dragged with live re-planning.
// A 1 ms heartbeat timer (QElapsedTimer) measures the longest event-loop stall while a
// synthesized mouse drag moves the cuboid of the real-world scene back and forth across
// circuit A for 2 s (a move every 8 ms), with the panels the main window shows (scene editor,
// properties, validation, heightmap tab). Also reports the re-plan latency: from a document
// change to the drawn result of that change (for the results that were not superseded).
//
//   bench_live_planning [--seconds S] [--planner anyangle|paper|reference] [--scene FILE]
// Target (issue #8): no stall over 16 ms. Not a test: it prints figures, it does not judge.
#include <QApplication>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QTabWidget>
#include <QTest>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <vector>

#include "core/planning/path_search.h"
#include "core/scene/scene_io.h"
#include "widgets/heightmap_view.h"
#include "widgets/live_planner.h"
#include "widgets/properties_panel.h"
#include "widgets/scene_editor.h"
#include "widgets/validation_panel.h"

using namespace ink::widgets;

namespace {
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}
}  // namespace

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  double seconds = 2.0;
  std::string scene = std::string(INK_SOURCE_DIR) + "/scenes/real-world-all-in-one.json";
  ink::PlannerKind kind = ink::PlannerKind::AnyAngle;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--seconds")
      seconds = std::atof(argv[i + 1]);
    else if (a == "--scene")
      scene = argv[i + 1];
    else if (a == "--planner" && !ink::parse_planner(argv[i + 1], &kind))
      return std::fprintf(stderr, "unknown planner %s\n", argv[i + 1]), 2;
  }

  SceneDocument doc;
  doc.reset(ink::load_scene(scene), QString());
  LivePlanner planner;
  planner.setPlanner(kind);
  QWidget window;
  window.resize(1400, 900);
  auto* tabs = new QTabWidget(&window);
  auto* editor = new SceneEditor(&doc, &planner);
  tabs->addTab(editor, "Scene");
  tabs->addTab(new HeightmapView(&doc, &planner), "Heightmap");
  auto* props = new PropertiesPanel(&doc, &window);
  auto* validation = new ValidationPanel(&doc, &window);
  tabs->setGeometry(0, 0, 1000, 900);
  props->setGeometry(1000, 0, 400, 450);
  validation->setGeometry(1000, 450, 400, 450);
  window.show();
  if (!QTest::qWaitForWindowExposed(&window))
    return std::fprintf(stderr, "window not exposed\n"), 1;
  editor->view()->fitWorkspace();
  planner.setDocument(&doc);
  QElapsedTimer clock;
  clock.start();
  while (!planner.latest().planned && clock.elapsed() < 10000) QTest::qWait(5);

  const int cuboid = doc.scene().find_object("cuboid");
  const ink::Object start = doc.scene().objects[std::max(cuboid, 0)];
  // Change times by revision, and the latency of each result drawn.
  std::map<quint64, qint64> changedAt;
  QObject::connect(&doc, &SceneDocument::changed,
                   [&] { changedAt[doc.revision()] = clock.nsecsElapsed(); });
  std::vector<double> latency;
  QObject::connect(&planner, &LivePlanner::planned, [&](const PlanOutcome& o) {
    auto it = changedAt.find(o.revision);
    if (it != changedAt.end()) latency.push_back((clock.nsecsElapsed() - it->second) / 1e6);
  });

  // Heartbeat: wall-clock gap between beats, and the GUI thread's own CPU time in that gap (the
  // rest of a long gap is time the OS gave to other processes).
  auto threadCpu = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
  };
  std::vector<double> gaps, gapCpu;
  double lastCpu = threadCpu();
  qint64 last = clock.nsecsElapsed();
  QTimer beat;
  beat.setTimerType(Qt::PreciseTimer);
  beat.setInterval(1);
  QObject::connect(&beat, &QTimer::timeout, [&] {
    const qint64 now = clock.nsecsElapsed();
    const double cpu = threadCpu();
    gaps.push_back((now - last) / 1e6);
    gapCpu.push_back(cpu - lastCpu);
    last = now;
    lastCpu = cpu;
  });

  // The drag: press on the cuboid, move across A (y swings by +-90 mm), release.
  QWidget* port = editor->view()->viewport();
  const QPoint p0 = editor->view()->viewportPoint(start.pose.x, start.pose.y);
  QMouseEvent press(QEvent::MouseButtonPress, QPointF(p0), QPointF(port->mapToGlobal(p0)),
                    Qt::LeftButton, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(port, &press);
  int moves = 0;
  std::vector<double> moveMs;  // handling one mouse move: edit, validation, panels (not the paint)
  const qint64 t0 = clock.nsecsElapsed();
  QTimer mover;
  mover.setTimerType(Qt::PreciseTimer);
  mover.setInterval(8);
  QObject::connect(&mover, &QTimer::timeout, [&] {
    const double t = (clock.nsecsElapsed() - t0) / 1e9;
    const QPoint p = editor->view()->viewportPoint(start.pose.x - 0.05 * std::sin(t * 3.1),
                                                   start.pose.y - 0.09 * std::sin(t * 4.7));
    QMouseEvent move(QEvent::MouseMove, QPointF(p), QPointF(port->mapToGlobal(p)), Qt::NoButton,
                     Qt::LeftButton, Qt::NoModifier);
    QElapsedTimer handling;
    handling.start();
    QApplication::sendEvent(port, &move);
    moveMs.push_back(handling.nsecsElapsed() / 1e6);
    ++moves;
  });
  last = clock.nsecsElapsed();
  lastCpu = threadCpu();
  beat.start();
  mover.start();
  while ((clock.nsecsElapsed() - t0) / 1e9 < seconds)
    QApplication::processEvents(QEventLoop::WaitForMoreEvents, 5);
  mover.stop();
  const QPoint pe = editor->view()->viewportPoint(doc.scene().objects[cuboid].pose.x,
                                                  doc.scene().objects[cuboid].pose.y);
  QMouseEvent release(QEvent::MouseButtonRelease, QPointF(pe), QPointF(port->mapToGlobal(pe)),
                      Qt::LeftButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(port, &release);
  const quint64 finalRevision = doc.revision();
  const qint64 releasedAt = clock.nsecsElapsed();
  while (!(planner.latest().revision == finalRevision && !planner.busy()) &&
         clock.nsecsElapsed() - releasedAt < 20e9)
    QApplication::processEvents(QEventLoop::WaitForMoreEvents, 5);
  const double finalLatency = (clock.nsecsElapsed() - changedAt[finalRevision]) / 1e6;
  beat.stop();

  // Cost of one repaint of the scene view (what each change costs the GUI thread at least).
  QElapsedTimer paint;
  paint.start();
  for (int i = 0; i < 20; ++i) port->repaint();
  const double paintMs = paint.nsecsElapsed() / 1e6 / 20;
  std::printf(
      "bench_live_planning: scene %s, planner %s, %.1f s drag, %d mouse moves, %d document "
      "changes\n",
      scene.c_str(), ink::to_string(kind), seconds, moves, static_cast<int>(changedAt.size()));
  std::printf(
      "  GUI-thread stall (heartbeat gap): max %.1f ms, p99 %.1f ms, median %.2f ms over %zu beats "
      "(target <= 16 ms)\n",
      gaps.empty() ? 0 : *std::max_element(gaps.begin(), gaps.end()), percentile(gaps, 0.99),
      percentile(gaps, 0.5), gaps.size());
  const std::size_t worst =
      gaps.empty() ? 0 : std::max_element(gaps.begin(), gaps.end()) - gaps.begin();
  std::printf(
      "  longest gap: %.1f ms wall, of which %.1f ms GUI-thread CPU (the rest: other processes "
      "had the core); most GUI-thread CPU in one gap %.1f ms\n",
      gaps.empty() ? 0 : gaps[worst], gapCpu.empty() ? 0 : gapCpu[worst],
      gapCpu.empty() ? 0 : *std::max_element(gapCpu.begin(), gapCpu.end()));
  std::printf(
      "  re-plan latency (change -> drawn, results not superseded): median %.1f ms, p90 %.1f ms, "
      "max %.1f ms, %zu drawn\n",
      percentile(latency, 0.5), percentile(latency, 0.9),
      latency.empty() ? 0 : *std::max_element(latency.begin(), latency.end()), latency.size());
  std::printf(
      "  handling one mouse move (edit, validation, properties): median %.2f ms, max %.1f ms\n",
      percentile(moveMs, 0.5),
      moveMs.empty() ? 0 : *std::max_element(moveMs.begin(), moveMs.end()));
  std::printf("  scene view repaint %.1f ms (%dx%d px)\n", paintMs, port->width(), port->height());
  std::printf("  after release: last change drawn %.1f ms later; jobs cancelled %llu\n",
              finalLatency, static_cast<unsigned long long>(planner.cancelledJobs()));
  return 0;
}
