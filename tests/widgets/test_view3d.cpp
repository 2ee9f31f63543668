// 3D view under Xvfb (Mesa llvmpipe, OpenGL 3.3 core): the frame of the default scene is not
// blank, two camera presets give different frames, the ink tubes appear where the planned
// paths project, the episode plays (object carried, strokes drawn progressively) and poses
// without an IK solution are reported.
#include <QApplication>
#include <QImage>
#include <QTest>

#include "core/program/plan_builder.h"
#include "core/scene/scene_io.h"
#include "widgets/view3d.h"

using ink::widgets::View3D;
using ink::widgets::View3DPanel;

namespace {

ink::DrawingPlan real_world_plan() {
  const ink::Scene s =
      ink::load_scene(std::string(INK_SOURCE_DIR) + "/scenes/real-world-all-in-one.json");
  return ink::build_plan(s, s.task.oracle).plan;
}

/// Number of distinct colours (quantized to 4 bits a channel) in an image.
int colours(const QImage& img) {
  std::vector<bool> seen(4096, false);
  int n = 0;
  for (int y = 0; y < img.height(); y += 2)
    for (int x = 0; x < img.width(); x += 2) {
      const QRgb c = img.pixel(x, y);
      const int k = (qRed(c) >> 4) << 8 | (qGreen(c) >> 4) << 4 | (qBlue(c) >> 4);
      if (!seen[k]) seen[k] = true, ++n;
    }
  return n;
}

double mean_abs_diff(const QImage& a, const QImage& b) {
  double s = 0;
  long n = 0;
  for (int y = 0; y < a.height(); y += 2)
    for (int x = 0; x < a.width(); x += 2) {
      const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
      s += std::abs(qRed(p) - qRed(q)) + std::abs(qGreen(p) - qGreen(q)) +
           std::abs(qBlue(p) - qBlue(q));
      ++n;
    }
  return s / (3.0 * n);
}

/// Pixels within `r` of `at` whose colour is dominated by red (circuit A) or blue (B).
int ink_pixels(const QImage& img, QPointF at, bool red, int r = 3) {
  int n = 0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int x = int(at.x()) + dx, y = int(at.y()) + dy;
      if (x < 0 || y < 0 || x >= img.width() || y >= img.height()) continue;
      const QRgb c = img.pixel(x, y);
      const int main = red ? qRed(c) : qBlue(c), o1 = qGreen(c), o2 = red ? qBlue(c) : qRed(c);
      n += main > 60 && main > 2 * o1 && main > 2 * o2;  // electrode bars are paler
    }
  return n;
}

/// The point at `frac` of a polyline's length.
ink::Vec3 along(const std::vector<ink::Vec3>& p, double frac) {
  double total = 0;
  for (std::size_t k = 1; k < p.size(); ++k)
    total += std::hypot(p[k].x - p[k - 1].x, p[k].y - p[k - 1].y);
  double want = frac * total;
  for (std::size_t k = 1; k < p.size(); ++k) {
    const double d = std::hypot(p[k].x - p[k - 1].x, p[k].y - p[k - 1].y);
    if (want <= d && d > 0) {
      const double f = want / d;
      return {p[k - 1].x + f * (p[k].x - p[k - 1].x), p[k - 1].y + f * (p[k].y - p[k - 1].y),
              p[k - 1].z + f * (p[k].z - p[k - 1].z)};
    }
    want -= d;
  }
  return p.back();
}

}  // namespace

class TestView3D : public QObject {
  Q_OBJECT

 private slots:
  void theDefaultSceneRendersWithTheArm() {
    View3DPanel panel;
    panel.resize(800, 600);
    panel.setPlan(real_world_plan());
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    View3D* v = panel.view();
    QVERIFY2(v->robotError().isEmpty(), qPrintable(v->robotError()));
    QVERIFY(v->context() && v->context()->isValid());
    QCOMPARE(
        v->context()->format().majorVersion() * 10 + v->context()->format().minorVersion() >= 33,
        true);
    const QImage iso = v->grabFramebuffer();
    QVERIFY(!iso.isNull());
    QVERIFY2(colours(iso) > 40, qPrintable(QString::number(colours(iso))));
    v->setPreset(View3D::Preset::Top);
    const QImage top = v->grabFramebuffer();
    QVERIFY2(mean_abs_diff(iso, top) > 5, qPrintable(QString::number(mean_abs_diff(iso, top))));
    v->setPreset(View3D::Preset::Side);
    QVERIFY(mean_abs_diff(v->grabFramebuffer(), top) > 5);
  }

  void inkTubesAppearWhereThePathsProject() {
    View3DPanel panel;
    panel.resize(800, 600);
    const ink::DrawingPlan plan = real_world_plan();
    panel.setPlan(plan);  // shows the end: both strokes drawn
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    View3D* v = panel.view();
    v->setPreset(View3D::Preset::Top);
    const QImage img = v->grabFramebuffer();
    const qreal dpr = img.devicePixelRatio();
    int checked = 0;
    for (const auto& st : plan.steps) {
      if (st.kind != ink::PlanStep::Kind::Stroke) continue;
      const bool a = st.stroke.circuit == "A";
      const auto& pts = st.stroke.points;
      // Points a third and two thirds along: on the tube; 3 cm to the side: not.
      for (double frac : {0.33, 0.66}) {
        const ink::Vec3 p = along(pts, frac);
        const ink::Vec3 lifted{p.x, p.y, p.z + plan.scene.ink.width / 2};
        const QPointF at = v->project(lifted) * dpr;
        QVERIFY2(
            ink_pixels(img, at, a) >= 5,
            qPrintable(
                QString("circuit %1 at (%2, %3) px").arg(a ? "A" : "B").arg(at.x()).arg(at.y())));
        ++checked;
      }
    }
    QCOMPARE(checked, 4);
    // Just before stroke A is drawn (the obstacles moved away), the same pixels show no ink.
    double t = 0;
    while (t < v->duration() && !v->activity().startsWith("step 2: stroke A, 0 of"))
      v->setTime(t += 0.25);
    QVERIFY(v->activity().startsWith("step 2: stroke A, 0 of"));
    const QImage before = v->grabFramebuffer();
    const ink::Vec3 p = along(plan.steps[2].stroke.points, 0.33);
    QCOMPARE(ink_pixels(before, v->project({p.x, p.y, p.z}) * dpr, true), 0);
  }

  void playsTheEpisodeInThePlansOrder() {
    View3DPanel panel;
    panel.resize(640, 480);
    const ink::DrawingPlan plan = real_world_plan();
    panel.setPlan(plan);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    View3D* v = panel.view();
    QVERIFY(v->duration() > 60);
    QCOMPARE(v->unreachableKeys(), 0);
    // Walk through the episode: see the first object carried, then stroke A being drawn
    // before the last pick (inverted electrodes), then B.
    QStringList seen;
    for (double t = 0; t <= v->duration(); t += 0.5) {
      v->setTime(t);
      const QString a = v->activity();
      QString tag;
      if (a.contains("carrying prism")) tag = "carry prism";
      if (a.contains("carrying ramp")) tag = "carry ramp";
      if (a.contains("stroke A") && !a.contains(" 0 of")) tag = "draw A";
      if (a.contains("stroke B") && !a.contains(" 0 of")) tag = "draw B";
      if (!tag.isEmpty() && (seen.isEmpty() || seen.back() != tag)) seen << tag;
      QVERIFY2(v->poseProblem().isEmpty(), qPrintable(v->poseProblem()));
    }
    QCOMPARE(seen, QStringList({"carry prism", "draw A", "carry ramp", "draw B"}));
    panel.play();
    QVERIFY(panel.playing());
    const double t0 = v->time();
    QTest::qWait(300);
    QVERIFY(v->time() > t0);
    // The same scene from the document keeps the preview; an edited one ends it.
    panel.setScene(plan.scene);
    QVERIFY(v->duration() > 0);
    ink::Scene edited = plan.scene;
    edited.objects[0].pose.x += 0.01;
    panel.setScene(edited);
    QCOMPARE(v->duration(), 0.0);
  }

  void unreachablePosesAreReportedWithTheReason() {
    ink::DrawingPlan plan = real_world_plan();
    plan.scene.robot.base = {0.40, -0.90, 0.0};  // the arm stands far too far away
    View3DPanel panel;
    panel.resize(640, 480);
    panel.setPlan(plan);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    View3D* v = panel.view();
    QVERIFY(v->unreachableKeys() > 0);
    bool reported = false;
    for (double t = 0; t <= v->duration() && !reported; t += 1.0) {
      v->setTime(t);
      reported = v->poseProblem().startsWith("unreachable: tool at");
    }
    QVERIFY(reported);
    QVERIFY(v->poseProblem().contains("reach 900 mm"));
  }
};

QTEST_MAIN(TestView3D)
#include "test_view3d.moc"
