// Frame rate of the 3D view (run it under xvfb-run to measure Mesa llvmpipe):
//   xvfb-run -a -s "-screen 0 1280x1024x24" build/tests/bench/bench_view3d [--seconds S]
//            [--size WxH]
// Renders the default scene (the real-world all-in-one layout with its oracle plan) while
// playing the episode: every frame moves the arm (IK keys interpolated), carries objects and
// grows the strokes. Each frame is drawn and finished (glFinish via grabFramebuffer-free
// repaint + makeCurrent/glFinish), so the figure is what the GPU path sustains.
#include <QApplication>
#include <QElapsedTimer>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/program/plan_builder.h"
#include "core/scene/scene_io.h"
#include "widgets/view3d.h"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  double seconds = 3;
  int w = 1024, h = 768;
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--seconds")) seconds = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--size")) std::sscanf(argv[i + 1], "%dx%d", &w, &h);
  }
  const ink::Scene s =
      ink::load_scene(std::string(INK_SOURCE_DIR) + "/scenes/real-world-all-in-one.json");
  const ink::DrawingPlan plan = ink::build_plan(s, s.task.oracle).plan;
  ink::widgets::View3D view;
  view.resize(w, h);
  view.setPlan(plan);
  view.show();
  for (int i = 0; i < 20; ++i) app.processEvents();
  const char* renderer = "?";
  view.makeCurrent();
  if (auto* ctx = QOpenGLContext::currentContext())
    renderer = reinterpret_cast<const char*>(ctx->functions()->glGetString(GL_RENDERER));
  std::printf("renderer: %s, OpenGL %d.%d, %dx%d\n", renderer, view.format().majorVersion(),
              view.format().minorVersion(), w, h);
  {  // where the time goes: the state update (IK interpolation, objects) alone
    QElapsedTimer u;
    u.start();
    for (int i = 0; i < 200; ++i) view.setTime(std::fmod(i * 0.5, view.duration()));
    std::printf("state update: %.2f ms per frame\n", u.nsecsElapsed() / 1e6 / 200);
  }
  QElapsedTimer t;
  t.start();
  long frames = 0;
  double worst = 0;
  while (t.elapsed() < seconds * 1000) {
    const qint64 f0 = t.nsecsElapsed();
    view.setTime(std::fmod(frames * 0.5, view.duration()));  // 0.5 s of episode per frame
    view.repaint();
    view.makeCurrent();
    QOpenGLContext::currentContext()->functions()->glFinish();
    app.processEvents();
    worst = std::max(worst, (t.nsecsElapsed() - f0) / 1e6);
    ++frames;
  }
  const double fps = frames / (t.elapsed() / 1000.0);
  std::printf("on screen: %ld frames in %.2f s: %.1f fps (slowest frame %.1f ms)\n", frames,
              t.elapsed() / 1000.0, fps, worst);
  // The rendering alone, into the widget's framebuffer object (no window compositing, but a
  // read-back of the image), for comparison.
  QElapsedTimer g;
  g.start();
  long grabs = 0;
  while (g.elapsed() < seconds * 1000) {
    view.setTime(std::fmod(grabs * 0.5, view.duration()));
    (void)view.grabFramebuffer();
    ++grabs;
  }
  std::printf("offscreen (render + read-back): %.1f fps\n", grabs / (g.elapsed() / 1000.0));
  return 0;
}
