// Hardware dock against the in-process emulator on pseudo-terminals: the approved real-world
// plan streams with every line acknowledged; an injected fault stops the stream with the pump
// off and offers the right resume line; Esc reaches the emulator as a reset within 100 ms
// while the rig moves and never while it is idle (Shift+Esc always); after every stop the
// dock shows the state the device reports; the log view follows; the progress never goes back.
#include <QApplication>
#include <QMainWindow>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollBar>
#include <QSignalSpy>
#include <QTest>
#include <QTimer>

#include "core/program/gcode_writer.h"
#include "core/program/plan_builder.h"
#include "core/scene/scene_io.h"
#include "hw/pty_emulator.h"
#include "widgets/hardware_dock.h"
#include "widgets/plan_dock.h"

using ink::widgets::HardwareDock;
using ink::widgets::PlanDock;

namespace {

/// The real-world plan made and approved through the plan dock, feeding `hw`.
struct Rig {
  QMainWindow window;
  PlanDock* plan = new PlanDock(&window);
  HardwareDock* hw = new HardwareDock(&window);

  bool start(const ink::widgets::EmulatorSettings& emu) {
    window.addDockWidget(Qt::RightDockWidgetArea, plan);
    window.addDockWidget(Qt::RightDockWidgetArea, hw);
    hw->setSessionLogDir(QDir::tempPath() + "/inkstudio-test-sessions");
    QObject::connect(plan, &PlanDock::planForSendChanged, hw, &HardwareDock::setPlanForSend);
    plan->setScene(
        ink::load_scene(std::string(INK_SOURCE_DIR) + "/scenes/real-world-all-in-one.json"));
    QSignalSpy done(plan, &PlanDock::planningFinished);
    plan->makePlan();
    if (!done.wait(30000) || !plan->approve("Ada")) return false;
    if (!hw->startEmulator(emu)) return false;
    hw->connectAll();
    return QTest::qWaitFor([&] { return hw->rigConnected(); }, 10000) && hw->canSend();
  }
  ink::MachineProgram program() const { return ink::make_program(plan->plan()); }
  ink::hw::StreamReport stream(std::function<void()> start, int timeout_ms = 60000) {
    QSignalSpy fin(hw, &HardwareDock::streamFinished);
    start();
    if (!fin.wait(timeout_ms)) return {ink::hw::StreamStatus::Refused, {}, {}, "no report"};
    return *hw->lastReport();
  }
};

std::vector<std::string> lines_for(const ink::MachineProgram& p, ink::Device d) {
  std::vector<std::string> out;
  for (const auto& l : p.lines)
    if (l.device == d) out.push_back(l.text);
  return out;
}

/// Time of the first real-time byte `c` the emulator received at or after `since`, or -1.
double first_realtime(const ink::hw::PtyEmulator& e, char c, double since) {
  for (const auto& ev : e.stats().realtime)
    if (ev.byte == c && ev.time >= since) return ev.time;
  return -1;
}

/// The program index of the n-th arm trace line (G1 X... while the pump pumps) and, in
/// `arm_line`, its number among the arm's lines counted from 1 (the emulator's fault option).
long nth_inked_trace(const ink::MachineProgram& prog, int n, long* arm_line) {
  bool pumping = false;
  int trace = 0;
  *arm_line = 0;
  for (std::size_t i = 0; i < prog.lines.size(); ++i) {
    const auto& l = prog.lines[i];
    if (l.device == ink::Device::Pump) pumping = l.text.rfind("M3", 0) == 0;
    if (l.device != ink::Device::Arm) continue;
    ++*arm_line;
    if (pumping && l.text.rfind("G1 X", 0) == 0 && ++trace == n) return long(i);
  }
  return -1;
}

}  // namespace

class TestHardwareDock : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { qRegisterMetaType<ink::hw::StreamReport>(); }

  void streamsTheApprovedRealWorldPlanWithEveryLineAcknowledged() {
    Rig rig;
    ink::widgets::EmulatorSettings emu;
    emu.time_scale = 0;  // motion instant: the test checks the protocol, not the clock
    QVERIFY(rig.start(emu));
    const ink::MachineProgram prog = rig.program();
    const auto r = rig.stream([&] { rig.hw->send(true); });
    QCOMPARE(ink::hw::to_string(r.status), "done");
    QCOMPARE(r.last_acked, long(prog.lines.size()) - 1);
    QCOMPARE(r.lines_sent, long(prog.lines.size()));
    // Each device received exactly its lines, once each, in order.
    const auto* arm = rig.hw->emulator(ink::Device::Arm);
    const auto* pump = rig.hw->emulator(ink::Device::Pump);
    QVERIFY(arm->stats().lines == lines_for(prog, ink::Device::Arm));
    QVERIFY(pump->stats().lines == lines_for(prog, ink::Device::Pump));
    QCOMPARE(pump->stats().pump_rate, 0);
    QCOMPARE(rig.hw->resumeLine(), -1L);
    QVERIFY(rig.hw->canSend());  // may be sent again
    // The session log was written live.
    QFile log(rig.hw->sessionLogPath());
    QVERIFY(log.open(QIODevice::ReadOnly));
    const QByteArray text = log.readAll();
    QVERIFY(text.contains("end: done"));
    QVERIFY(text.contains("pump > M3 S500"));
  }

  void anInjectedFaultStopsWithThePumpOffAndOffersTheResumeLine() {
    Rig rig;
    ink::widgets::EmulatorSettings emu;
    emu.time_scale = 0;
    // The arm rejects the third trace line of stroke A, while the pump pumps.
    QVERIFY(rig.start(emu));
    const ink::MachineProgram prog = rig.program();
    long arm_count = 0;
    const long fault_index = nth_inked_trace(prog, 3, &arm_count);
    QVERIFY(fault_index > 0);
    ink::hw::FaultOptions f;
    f.error_on_line = arm_count;
    rig.hw->emulator(ink::Device::Arm)->set_faults(f);
    const auto r = rig.stream([&] { rig.hw->send(true); });
    QCOMPARE(ink::hw::to_string(r.status), "fault");
    QCOMPARE(ink::hw::to_string(r.fault), "device error");
    QCOMPARE(r.last_acked, fault_index - 1);
    // The fault came with the ink on: the resume traces the stroke again from its step's first
    // line (its travel moves, then the pump's own M3), never from inside it.
    long stroke_start = fault_index;
    while (stroke_start > 0 && prog.lines[std::size_t(stroke_start - 1)].step ==
                                   prog.lines[std::size_t(fault_index)].step)
      --stroke_start;
    QVERIFY(stroke_start < fault_index);
    QCOMPARE(rig.hw->resumeLine(), stroke_start);
    QTRY_COMPARE_WITH_TIMEOUT(rig.hw->emulator(ink::Device::Pump)->stats().pump_rate, 0, 2000);
    QString why;
    QVERIFY(!rig.hw->canSend(&why));  // no restart from line 0 by accident
    QVERIFY2(why.contains("resumed from line"), qPrintable(why));
    // The operator confirms: the rest of the program goes out, nothing before it again.
    rig.hw->emulator(ink::Device::Arm)->set_faults({});
    const std::size_t before = rig.hw->emulator(ink::Device::Arm)->stats().lines.size();
    const auto r2 = rig.stream([&] { rig.hw->resumeFromFault(true); });
    QCOMPARE(ink::hw::to_string(r2.status), "done");
    QCOMPARE(r2.last_acked, long(prog.lines.size()) - 1);
    const auto arm_lines = rig.hw->emulator(ink::Device::Arm)->stats().lines;
    // After the restore preamble ($X, G21 G90, F) the stroke's first arm line is the first
    // program line sent again.
    std::vector<std::string> after(arm_lines.begin() + long(before), arm_lines.end());
    std::size_t first_arm = std::size_t(stroke_start);
    while (prog.lines[first_arm].device != ink::Device::Arm) ++first_arm;
    QVERIFY(after.size() > 3);
    QCOMPARE(after[3], prog.lines[first_arm].text);
    QVERIFY(std::find(after.begin(), after.end(), prog.lines[std::size_t(fault_index)].text) !=
            after.end());
    QCOMPARE(rig.hw->emulator(ink::Device::Pump)->stats().pump_rate, 0);
  }

  void escStopsOnlyWhatMovesAndShiftEscAlwaysStops() {
    Rig rig;
    ink::widgets::EmulatorSettings emu;
    emu.time_scale = 1;  // real-time motion: the stream is still running when Esc comes
    QVERIFY(rig.start(emu));
    rig.window.show();
    QApplication::setActiveWindow(&rig.window);
    QVERIFY(QTest::qWaitForWindowActive(&rig.window));
    auto* arm = rig.hw->emulator(ink::Device::Arm);
    auto* pump = rig.hw->emulator(ink::Device::Pump);

    // Idle, connected: Esc is the focused widget's (clearing a selection), not an E-STOP.
    double t0 = ink::hw::PtyEmulator::now();
    QTest::keyClick(rig.plan, Qt::Key_Escape);
    QTest::qWait(300);
    QCOMPARE(first_realtime(*arm, 0x18, t0), -1.0);
    QCOMPARE(first_realtime(*pump, 0x18, t0), -1.0);
    QCOMPARE(first_realtime(*arm, '!', t0), -1.0);
    QCOMPARE(rig.hw->stateText(ink::Device::Arm), QString("Idle"));

    // Shift+Esc stops whatever the state.
    t0 = ink::hw::PtyEmulator::now();
    QTest::keyClick(rig.plan, Qt::Key_Escape, Qt::ShiftModifier);
    QTRY_VERIFY_WITH_TIMEOUT(
        first_realtime(*arm, 0x18, t0) > 0 && first_realtime(*pump, 0x18, t0) > 0, 2000);
    QVERIFY2(first_realtime(*arm, 0x18, t0) - t0 < 0.1,
             qPrintable(QString::number(first_realtime(*arm, 0x18, t0) - t0)));
    QVERIFY(first_realtime(*pump, 0x18, t0) - t0 < 0.1);
    QVERIFY(first_realtime(*arm, '!', t0) > 0);
    qInfo("Shift+Esc while idle: reset at the arm after %.1f ms, at the pump after %.1f ms",
          (first_realtime(*arm, 0x18, t0) - t0) * 1000,
          (first_realtime(*pump, 0x18, t0) - t0) * 1000);
    // A reset while idle leaves GRBL idle (no motion was lost): the dock says what it says.
    QTRY_COMPARE_WITH_TIMEOUT(rig.hw->stateText(ink::Device::Arm),
                              QString::fromStdString(arm->stats().state), 2000);

    // While streaming, Esc stops within 100 ms.
    QSignalSpy fin(rig.hw, &HardwareDock::streamFinished);
    rig.hw->send(true);
    QVERIFY(rig.hw->isStreaming());
    QVERIFY(rig.hw->escAction()->isEnabled());
    QTRY_VERIFY_WITH_TIMEOUT(arm->stats().lines.size() > 5, 10000);
    t0 = ink::hw::PtyEmulator::now();
    QTest::keyClick(rig.hw, Qt::Key_Escape);
    QTRY_VERIFY_WITH_TIMEOUT(
        first_realtime(*arm, 0x18, t0) > 0 && first_realtime(*pump, 0x18, t0) > 0, 2000);
    const double da = first_realtime(*arm, 0x18, t0) - t0;
    const double dp = first_realtime(*pump, 0x18, t0) - t0;
    qInfo("E-STOP while streaming: reset at the arm after %.1f ms, at the pump after %.1f ms",
          da * 1000, dp * 1000);
    QVERIFY2(da < 0.1 && dp < 0.1, qPrintable(QString("arm %1 s, pump %2 s").arg(da).arg(dp)));
    QTRY_COMPARE_WITH_TIMEOUT(fin.count(), 1, 5000);
    QCOMPARE(rig.hw->lastReport()->status, ink::hw::StreamStatus::EStopped);
    QCOMPARE(pump->stats().pump_rate, 0);
    QVERIFY(rig.hw->resumeLine() >= 0);
    // The reset during motion put the arm in alarm: the dock shows the device's own state,
    // not the Run of the last report before the stop.
    QCOMPARE(QString::fromStdString(arm->stats().state), QString("Alarm"));
    QTRY_COMPARE_WITH_TIMEOUT(rig.hw->stateText(ink::Device::Arm), QString("Alarm"), 2000);
    QTRY_COMPARE_WITH_TIMEOUT(rig.hw->stateText(ink::Device::Pump),
                              QString::fromStdString(pump->stats().state), 2000);
    QVERIFY(!rig.hw->escAction()->isEnabled());  // nothing moves any more
  }

  void abortAndAFaultShowTheStateTheDevicesReport() {
    Rig rig;
    ink::widgets::EmulatorSettings emu;
    emu.time_scale = 1;
    QVERIFY(rig.start(emu));
    auto* arm = rig.hw->emulator(ink::Device::Arm);
    QSignalSpy fin(rig.hw, &HardwareDock::streamFinished);
    rig.hw->send(true);
    QTRY_VERIFY_WITH_TIMEOUT(arm->stats().state == "Run", 10000);
    QTRY_COMPARE_WITH_TIMEOUT(rig.hw->stateText(ink::Device::Arm), QString("Run"), 2000);
    rig.hw->abort();
    QTRY_COMPARE_WITH_TIMEOUT(fin.count(), 1, 5000);
    QCOMPARE(rig.hw->lastReport()->status, ink::hw::StreamStatus::Cancelled);
    QCOMPARE(QString::fromStdString(arm->stats().state), QString("Alarm"));
    QTRY_COMPARE_WITH_TIMEOUT(rig.hw->stateText(ink::Device::Arm), QString("Alarm"), 2000);
    // And it stays the device's word: the idle poll keeps asking.
    QTest::qWait(600);
    QCOMPARE(rig.hw->stateText(ink::Device::Arm), QString("Alarm"));
  }

  void shiftEscInAModalDialogStillReachesTheDevices() {
    Rig rig;
    ink::widgets::EmulatorSettings emu;
    emu.time_scale = 0;
    QVERIFY(rig.start(emu));
    rig.window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&rig.window));
    auto* arm = rig.hw->emulator(ink::Device::Arm);
    QMessageBox box(QMessageBox::Question, "Resume", "Resume?", QMessageBox::Yes | QMessageBox::No,
                    &rig.window);
    box.setModal(true);
    box.show();
    QVERIFY(QTest::qWaitForWindowExposed(&box));
    QApplication::setActiveWindow(&box);
    QTRY_VERIFY(QApplication::activeModalWidget() == &box);
    // Nothing moves: Esc only answers the dialog.
    double t0 = ink::hw::PtyEmulator::now();
    QTest::keyClick(&box, Qt::Key_Escape);
    QTest::qWait(200);
    QCOMPARE(first_realtime(*arm, 0x18, t0), -1.0);
    box.show();
    QVERIFY(QTest::qWaitForWindowExposed(&box));
    QApplication::setActiveWindow(&box);
    QTRY_VERIFY(QApplication::activeModalWidget() == &box);
    t0 = ink::hw::PtyEmulator::now();
    QTest::keyClick(&box, Qt::Key_Escape, Qt::ShiftModifier);
    QTRY_VERIFY_WITH_TIMEOUT(first_realtime(*arm, 0x18, t0) > 0, 2000);
    QVERIFY(first_realtime(*arm, 0x18, t0) - t0 < 0.1);
    // Once per key press: one reset, not one per widget the event passed through.
    QTest::qWait(200);
    int resets = 0;
    for (const auto& e : arm->stats().realtime) resets += e.byte == 0x18 && e.time >= t0;
    QCOMPARE(resets, 1);
  }

  void sendAsksFirstNamingThePlanTheDevicesAndHowToStop() {
    Rig rig;
    ink::widgets::EmulatorSettings emu;
    emu.time_scale = 0;
    QVERIFY(rig.start(emu));
    QCOMPARE(rig.hw->progressText(), QString("not sent yet"));
    QString asked;
    auto answer = [&](QMessageBox::StandardButton button) {
      QTimer::singleShot(0, [&asked, button] {
        auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
        if (!box) return;
        asked = box->text();
        box->button(button)->click();
      });
    };
    answer(QMessageBox::Cancel);
    rig.hw->send();
    QVERIFY(!asked.isEmpty());
    QVERIFY(!rig.hw->isStreaming());
    const QString hash = QString::fromStdString(rig.plan->plan().approval.hash.substr(0, 12));
    QVERIFY2(asked.contains(hash), qPrintable(asked));
    QVERIFY2(asked.contains("Ada"), qPrintable(asked));
    QVERIFY2(asked.contains(rig.hw->emulator(ink::Device::Arm)->slave_path().c_str()),
             qPrintable(asked));
    QVERIFY2(asked.contains(rig.hw->emulator(ink::Device::Pump)->slave_path().c_str()),
             qPrintable(asked));
    QVERIFY2(asked.contains("Shift+Esc") && asked.contains("E-STOP"), qPrintable(asked));
    QVERIFY2(asked.contains(" s of motion") || asked.contains(" min of motion"), qPrintable(asked));
    QCOMPARE(rig.hw->emulator(ink::Device::Arm)->stats().lines.size(), std::size_t(0));
    asked.clear();
    QSignalSpy fin(rig.hw, &HardwareDock::streamFinished);
    answer(QMessageBox::Yes);
    rig.hw->send();
    QVERIFY(!asked.isEmpty());
    QVERIFY(fin.wait(60000));
    QCOMPARE(rig.hw->lastReport()->status, ink::hw::StreamStatus::Done);
  }

  void theProgressNeverGoesBackOverAResumeAndPauseShowsItsState() {
    Rig rig;
    ink::widgets::EmulatorSettings emu;
    emu.time_scale = 0.02;
    QVERIFY(rig.start(emu));
    const ink::MachineProgram prog = rig.program();
    // A fault with the ink on, so the resume starts below what was acknowledged.
    long arm_count = 0;
    QVERIFY(nth_inked_trace(prog, 6, &arm_count) > 0);
    ink::hw::FaultOptions f;
    f.error_on_line = arm_count;
    rig.hw->emulator(ink::Device::Arm)->set_faults(f);
    std::vector<int> values;
    QTimer sample;
    QObject::connect(&sample, &QTimer::timeout, [&] { values.push_back(rig.hw->progressValue()); });
    sample.start(5);
    const auto r = rig.stream([&] { rig.hw->send(true); });
    QCOMPARE(r.status, ink::hw::StreamStatus::Fault);
    QVERIFY(r.resume_from() <= r.last_acked);  // lines acknowledged but not done go again
    const int at_fault = rig.hw->progressValue();
    QVERIFY(at_fault > 0);
    rig.hw->emulator(ink::Device::Arm)->set_faults({});
    QSignalSpy fin(rig.hw, &HardwareDock::streamFinished);
    rig.hw->resumeFromFault(true);
    QVERIFY(rig.hw->isStreaming());
    QTRY_VERIFY_WITH_TIMEOUT(rig.hw->progressValue() > at_fault, 20000);
    rig.hw->pause();
    QVERIFY(rig.hw->isPaused());
    QVERIFY2(rig.hw->progressText().contains("PAUSED"), qPrintable(rig.hw->progressText()));
    QTest::qWait(200);
    rig.hw->resume();
    QVERIFY(!rig.hw->isPaused());
    QVERIFY(!rig.hw->progressText().contains("PAUSED"));
    QVERIFY(fin.wait(60000));
    QCOMPARE(rig.hw->lastReport()->status, ink::hw::StreamStatus::Done);
    sample.stop();
    values.push_back(rig.hw->progressValue());
    QVERIFY(values.size() > 20);
    for (std::size_t i = 1; i < values.size(); ++i)
      QVERIFY2(
          values[i] >= values[i - 1],
          qPrintable(QString("%1 -> %2 at sample %3").arg(values[i - 1]).arg(values[i]).arg(i)));
    QCOMPARE(values.back(), int(prog.lines.size()));
  }

  void theLogViewKeepsFollowingAfterAnEStop() {
    Rig rig;
    ink::widgets::EmulatorSettings emu;
    emu.time_scale = 1;
    QVERIFY(rig.start(emu));
    rig.window.resize(1280, 800);
    rig.window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&rig.window));
    rig.hw->raise();
    auto* arm = rig.hw->emulator(ink::Device::Arm);
    QSignalSpy fin(rig.hw, &HardwareDock::streamFinished);
    rig.hw->send(true);
    QTRY_VERIFY_WITH_TIMEOUT(arm->stats().lines.size() > 5, 20000);
    rig.hw->estop();
    QVERIFY(fin.wait(5000));
    // The idle poll goes on writing the log; the view shows its last complete line.
    QTest::qWait(800);
    auto last_line = [](const QString& text) {
      const QStringList lines = text.split('\n', Qt::SkipEmptyParts);
      return lines.isEmpty() ? QString() : lines.back();
    };
    QTRY_VERIFY_WITH_TIMEOUT(
        [&] {
          QFile log(rig.hw->sessionLogPath());
          if (!log.open(QIODevice::ReadOnly)) return false;
          return last_line(QString::fromUtf8(log.readAll())) == last_line(rig.hw->logViewText());
        }(),
        3000);
    auto* view = rig.hw->findChild<QPlainTextEdit*>();
    QVERIFY(view);
    QTRY_VERIFY_WITH_TIMEOUT(
        view->verticalScrollBar()->value() >= view->verticalScrollBar()->maximum() - 2, 2000);
  }

  void aDisconnectIsResumedOnReconnectedDevices() {
    Rig rig;
    ink::widgets::EmulatorSettings emu;
    emu.time_scale = 0;
    QVERIFY(rig.start(emu));
    ink::hw::FaultOptions f;
    f.disconnect_after = 30;  // the arm's cable comes off after 30 lines
    rig.hw->emulator(ink::Device::Arm)->set_faults(f);
    const auto r = rig.stream([&] { rig.hw->send(true); });
    QCOMPARE(r.status, ink::hw::StreamStatus::Fault);
    QCOMPARE(r.fault, ink::hw::FaultKind::Disconnect);
    QTRY_VERIFY_WITH_TIMEOUT(!rig.hw->isConnected(ink::Device::Arm), 2000);
    const long from = rig.hw->resumeLine();
    QVERIFY(from > 0);
    QVERIFY(!rig.hw->canSend());
    // New "cable": the emulators again (new ptys), connect, confirm the resume.
    rig.hw->disconnectAll();
    QTRY_VERIFY_WITH_TIMEOUT(!rig.hw->isConnected(ink::Device::Pump), 2000);
    QVERIFY(rig.hw->startEmulator(emu));
    rig.hw->connectAll();
    QTRY_VERIFY_WITH_TIMEOUT(rig.hw->rigConnected(), 10000);
    QCOMPARE(rig.hw->resumeLine(), from);
    const auto r2 = rig.stream([&] { rig.hw->resumeFromFault(true); });
    QCOMPARE(ink::hw::to_string(r2.status), "done");
    const ink::MachineProgram prog = rig.program();
    QCOMPARE(r2.last_acked, long(prog.lines.size()) - 1);
    // Nothing before the resume line was sent to the new devices (after the restore preamble).
    const auto lines = rig.hw->emulator(ink::Device::Arm)->stats().lines;
    const auto first = std::find(lines.begin(), lines.end(), prog.lines[std::size_t(from)].text);
    QVERIFY(first != lines.end());
    QVERIFY(first - lines.begin() <= 3);
  }

  void pauseIsAFeedHoldAndResumeFinishesTheStream() {
    Rig rig;
    ink::widgets::EmulatorSettings emu;
    emu.time_scale = 0.02;  // the episode's 215 s of motion in about 4 s
    QVERIFY(rig.start(emu));
    auto* arm = rig.hw->emulator(ink::Device::Arm);
    QSignalSpy fin(rig.hw, &HardwareDock::streamFinished);
    rig.hw->send(true);
    QTRY_VERIFY_WITH_TIMEOUT(arm->stats().state == "Run", 5000);
    rig.hw->pause();
    QTRY_VERIFY_WITH_TIMEOUT(arm->stats().state.rfind("Hold", 0) == 0, 1000);
    QTest::qWait(300);
    QVERIFY(arm->stats().state.rfind("Hold", 0) == 0);  // held, the stream waits
    QVERIFY(rig.hw->isStreaming());
    rig.hw->resume();
    QTRY_COMPARE_WITH_TIMEOUT(fin.count(), 1, 30000);
    QCOMPARE(rig.hw->lastReport()->status, ink::hw::StreamStatus::Done);
    QCOMPARE(rig.hw->lastReport()->last_acked, long(rig.program().lines.size()) - 1);
  }

  void sendStaysDisabledWithoutConnectedDevices() {
    PlanDock plan;
    HardwareDock hw;
    connect(&plan, &PlanDock::planForSendChanged, &hw, &HardwareDock::setPlanForSend);
    plan.setScene(ink::load_scene(std::string(INK_SOURCE_DIR) + "/scenes/remove-obstacle.json"));
    QSignalSpy done(&plan, &PlanDock::planningFinished);
    plan.makePlan();
    QVERIFY(done.wait(30000));
    QVERIFY(plan.approve("Ada"));
    QString why;
    QVERIFY(!hw.canSend(&why));
    QVERIFY2(why.contains("connect"), qPrintable(why));
    // A forged "sendable" verdict with a wrong approval hash is refused by the dock itself.
    ink::DrawingPlan forged = plan.plan();
    forged.approval.hash = std::string(64, '0');
    hw.setPlanForSend(forged, true, {});
    QVERIFY(!hw.canSend(&why));
    QVERIFY2(why.contains("approval"), qPrintable(why));
  }
};

QTEST_MAIN(TestHardwareDock)
#include "test_hardware_dock.moc"
