// Plan dock: making a plan on the worker thread, the summary, approval and its invalidation,
// and the road to the hardware dock (Send disabled until approval, again after a scene change).
#include <QApplication>
#include <QFile>
#include <QInputDialog>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>
#include <QTemporaryDir>
#include <QTimer>
#include <QTreeWidget>

#include "core/program/plan_io.h"
#include "core/scene/scene_io.h"
#include "widgets/hardware_dock.h"
#include "widgets/plan_dock.h"

using ink::widgets::HardwareDock;
using ink::widgets::PlanDock;

namespace {

ink::Scene real_world() {
  return ink::load_scene(std::string(INK_SOURCE_DIR) + "/scenes/real-world-all-in-one.json");
}

bool make_plan(PlanDock& dock) {
  QSignalSpy done(&dock, &PlanDock::planningFinished);
  dock.makePlan();
  if (!done.wait(30000)) return false;
  return done.first().at(0).toBool();
}

}  // namespace

class TestPlanDock : public QObject {
  Q_OBJECT

 private slots:
  void makesThePlanOfTheSceneOnAWorkerThread() {
    PlanDock dock;
    dock.setScene(real_world());
    QVERIFY(!dock.hasPlan());
    QSignalSpy changed(&dock, &PlanDock::planChanged);
    dock.makePlan();
    QVERIFY(dock.busy());  // returned at once: the work is elsewhere
    QTRY_VERIFY_WITH_TIMEOUT(dock.hasPlan(), 30000);
    QCOMPARE(changed.count(), 1);
    QCOMPARE(dock.plan().steps.size(), std::size_t(5));
    QCOMPARE(dock.summary().hash, ink::plan_hash(dock.plan()));
    QVERIFY(dock.summary().problems.empty());
    auto* tree = dock.findChild<QTreeWidget*>();
    QVERIFY(tree);
    QCOMPARE(tree->topLevelItemCount(), 5);
    QCOMPARE(tree->topLevelItem(2)->text(1), QString("stroke A"));
    QCOMPARE(tree->topLevelItem(3)->text(1), QString("move ramp"));
    QCOMPARE(tree->topLevelItem(3)->child(0)->text(0), QString("pick  (620.0, 90.0) mm, 0.0 deg"));
    QCOMPARE(tree->topLevelItem(3)->child(1)->text(0),
             QString("place (199.0, 360.0) mm, 45.0 deg"));
    QVERIFY(tree->topLevelItem(4)->text(2).toDouble() > 100);  // stroke B length, mm
    QString why;
    QVERIFY(!dock.sendable(&why));
    QVERIFY(why.contains("not approved"));
  }

  void theNewestRequestWins() {
    PlanDock dock;
    ink::Scene a = real_world();
    dock.setScene(a);
    QSignalSpy done(&dock, &PlanDock::planningFinished);
    dock.makePlan();
    ink::Scene b = a;
    b.name = "second";
    dock.setScene(b);
    dock.makePlan();
    QVERIFY(done.wait(30000));
    QTest::qWait(200);
    QCOMPARE(done.count(), 1);
    QCOMPARE(dock.plan().scene.name, std::string("second"));
  }

  void sendDisabledUntilApprovalAndAgainAfterASceneChange() {
    PlanDock plan;
    HardwareDock hw;
    hw.setSessionLogDir(QDir::tempPath() + "/inkstudio-test-sessions");
    connect(&plan, &PlanDock::planForSendChanged, &hw, &HardwareDock::setPlanForSend);
    ink::widgets::EmulatorSettings emu;
    emu.time_scale = 0;
    QVERIFY(hw.startEmulator(emu));
    hw.connectAll();
    QTRY_VERIFY_WITH_TIMEOUT(hw.rigConnected(), 10000);
    const ink::Scene scene = real_world();
    plan.setScene(scene);
    QVERIFY(make_plan(plan));
    QString why;
    QVERIFY(!hw.canSend(&why));
    QVERIFY2(why.contains("not approved"), qPrintable(why));
    QVERIFY(!hw.sendAction()->isEnabled());

    QVERIFY(!plan.approve("   "));  // a name is needed
    QVERIFY(plan.approve("Ada"));
    QVERIFY2(hw.canSend(&why), qPrintable(why));
    QVERIFY(hw.sendAction()->isEnabled());
    QVERIFY(plan.approvalText().contains("Approved by Ada"));
    QCOMPARE(plan.plan().approval.hash, ink::plan_hash(plan.plan()));

    ink::Scene edited = scene;  // an edit in the document
    edited.objects[0].pose.y += 0.002;
    plan.setScene(edited);
    QVERIFY(!hw.canSend(&why));
    QVERIFY2(why.contains("scene changed"), qPrintable(why));
    QVERIFY(!hw.sendAction()->isEnabled());
    QVERIFY(plan.approvalText().contains("VOID"));
    QVERIFY(!plan.approveAction()->isEnabled());

    // Back to the very scene the plan was made from (undo): the hash still matches.
    plan.setScene(scene);
    QVERIFY(hw.canSend());
    ink::Scene moved = scene;
    moved.objects[0].pose.x += 0.001;
    plan.setScene(moved);
    QVERIFY(!hw.canSend());
    QVERIFY(plan.approvalText().contains("VOID"));
    // A new plan of the changed scene needs a new approval.
    QVERIFY(make_plan(plan));
    QVERIFY(!hw.canSend(&why));
    QVERIFY(why.contains("not approved"));
  }

  void aPlanChangedAfterApprovalIsVoid() {
    PlanDock plan;
    plan.setScene(real_world());
    QVERIFY(make_plan(plan));
    QVERIFY(plan.approve("Ada"));
    ink::DrawingPlan p = plan.plan();
    p.steps[2].stroke.speed += 0.001;  // edited after approval, e.g. in the file
    plan.setPlan(p);
    QString why;
    QVERIFY(!plan.sendable(&why));
    QVERIFY2(why.contains("changed after approval"), qPrintable(why));
    QVERIFY(plan.approvalText().contains("VOID"));
    QVERIFY(plan.approve("Bob"));
    QVERIFY(plan.sendable());
  }

  void exportWritesTheApprovedPlansGcodeForAStockSender() {
    PlanDock plan;
    plan.setScene(real_world());
    QVERIFY(make_plan(plan));
    auto* button = plan.findChild<QPushButton*>("exportGcode");
    QVERIFY(button);
    QVERIFY(!button->isEnabled());  // not approved yet
    QTemporaryDir dir;
    const QString file = dir.filePath("rw.nc");
    QSignalSpy msg(&plan, &PlanDock::message);
    QVERIFY(!plan.exportGcode(file));
    QVERIFY2(msg.last().at(0).toString().contains("not approved"),
             qPrintable(msg.last().at(0).toString()));
    QVERIFY(!QFile::exists(dir.filePath("rw.arm.nc")));
    QVERIFY(plan.approve("Ada"));
    QVERIFY(button->isEnabled());
    QVERIFY(plan.exportGcode(file));
    // The arm rig: the arm's and the pump's programs, each headed by the plan hash.
    for (const char* name : {"rw.arm.nc", "rw.pump.nc"}) {
      QFile f(dir.filePath(name));
      QVERIFY2(f.open(QIODevice::ReadOnly), name);
      const QString text = QString::fromLatin1(f.readAll());
      QVERIFY(text.contains("(plan " + QString::fromStdString(ink::plan_hash(plan.plan())) + ")"));
      QVERIFY(text.contains("(approved by Ada at "));
    }
  }

  void approveAsksForTheNameAndSavesToThePlanFile() {
    PlanDock plan;
    plan.setScene(real_world());
    QVERIFY(make_plan(plan));
    const QString path = QDir::tempPath() +
                         QString("/plan-dock-%1.plan.json").arg(QCoreApplication::applicationPid());
    ink::save_plan(plan.plan(), path.toStdString());
    plan.setPlan(plan.plan(), path);
    bool answered = false;
    QTimer::singleShot(100, [&] {
      for (QWidget* w : QApplication::topLevelWidgets())
        if (auto* d = qobject_cast<QInputDialog*>(w)) {
          d->setTextValue("Grace Hopper");
          d->accept();
          answered = true;
        }
    });
    plan.approveInteractive();
    QVERIFY(answered);
    QCOMPARE(plan.plan().approval.by, std::string("Grace Hopper"));
    const ink::DrawingPlan saved = ink::load_plan(path.toStdString());
    QFile::remove(path);
    QCOMPARE(saved.approval.by, std::string("Grace Hopper"));
    QCOMPARE(saved.approval.hash, ink::plan_hash(saved));
    QCOMPARE(ink::approval_state(saved), ink::ApprovalState::Valid);
  }

  void anInvalidSceneIsNotPlanned() {
    PlanDock plan;
    ink::Scene s = real_world();
    s.objects[0].size.x = -1;
    plan.setScene(s);
    QSignalSpy done(&plan, &PlanDock::planningFinished);
    plan.makePlan();
    QVERIFY(done.wait(30000));
    QCOMPARE(done.first().at(0).toBool(), false);
    QVERIFY(done.first().at(1).toString().contains("invalid-scene"));
    QVERIFY(!plan.hasPlan());
  }
};

QTEST_MAIN(TestPlanDock)
#include "test_plan_dock.moc"
