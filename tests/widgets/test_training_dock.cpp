// Training dock on tiny inputs (QtTest, offscreen): one oracle demonstration of remove-obstacle
// generated through the dock, tiny nets on the 4x downsampled image. The dock trains two
// iterations (two points per loss), Stop leaves a checkpoint that Resume continues (iteration
// count and chart continue), a finished run's curves reload from its loss log, a checkpoint is
// evaluated on one test episode, the results table reads an `inkctl table` folder, and bad
// folders and files give one-line messages naming the file.
#include <QDir>
#include <QDoubleSpinBox>
#include <QFile>
#include <QMessageBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <cmath>
#include <filesystem>

#include "core/learning/paper_table.h"
#include "core/learning/trainer.h"
#include "core/learning/training_parameters.h"
#include "core/util/atomic_file.h"
#include "tests/widgets/widget_test_util.h"
#include "widgets/loss_chart.h"
#include "widgets/training_dock.h"

using ink::widgets::LossChart;
using ink::widgets::TrainingDock;
using ink::widgets::test::wait_until;

namespace {

/// Tiny nets on the 4x downsampled observation (80 x 60): a fraction of a second per iteration.
ink::LearningProfile tinyProfile() {
  ink::LearningProfile p;
  p.name = "tiny";
  p.policy.net = ink::NetSize::Tiny;
  p.policy.downsample = 4;
  p.policy.crop = 16;  // 16 cm, like the paper's 64 px at 2.5 mm
  p.iterations = 2;
  p.eval_episodes = 1;
  p.checkpoint_every = 100;
  return p;
}

QPushButton* button(TrainingDock* d, const char* name) {
  auto* b = d->findChild<QPushButton*>(name);
  if (!b) qFatal("no button %s", name);
  return b;
}

/// Clicks a button and waits for the job it starts to end.
bool runJob(TrainingDock* d, const char* name, int ms = 120000) {
  QSignalSpy done(d, &TrainingDock::jobFinished);
  if (!button(d, name)->isEnabled()) return false;
  QTest::mouseClick(button(d, name), Qt::LeftButton);
  return wait_until([&] { return done.count() > 0; }, ms);
}

QList<double> xs(const QList<QPointF>& p) {
  QList<double> out;
  for (const QPointF& q : p) out << q.x();
  return out;
}

}  // namespace

class TestTrainingDock : public QObject {
  Q_OBJECT

 private:
  QTemporaryDir tmp_;
  QString work_;  ///< output folder with the demonstration and the 2-iteration run

  std::unique_ptr<TrainingDock> makeDock(const QString& folder) {
    auto d = std::make_unique<TrainingDock>();
    d->addProfile(tinyProfile());
    d->setProfile("tiny");
    d->setTask("remove-obstacle");
    d->setDemos(1);
    d->setSeed(3);
    d->setOutputFolder(folder);
    d->resize(720, 760);
    d->show();
    return d;
  }
  /// A new output folder holding a copy of work_'s demonstrations.
  QString folderWithDemos(const QString& name) {
    const QString f = tmp_.filePath(name);
    std::filesystem::create_directories((f + "/demos").toStdString());
    std::filesystem::copy((work_ + "/demos/remove-obstacle").toStdString(),
                          (f + "/demos/remove-obstacle").toStdString(),
                          std::filesystem::copy_options::recursive);
    return f;
  }

 private slots:
  void initTestCase() {
    QVERIFY(tmp_.isValid());
    work_ = tmp_.filePath("work");
  }

  void fieldRangesAreCoresDeclaration() {
    // The dock's numbers take the ranges and help core declares (training_parameters.h),
    // the ones inkctl checks.
    TrainingDock d;
    const auto boxes = d.findChildren<QSpinBox*>();
    for (const char* key : {"demos", "iters", "seed", "episodes"}) {
      const ink::TrainingParameter& p = ink::training_parameter(key);
      int found = 0;
      for (QSpinBox* b : boxes)
        if (b->toolTip() == p.help) {
          ++found;
          QCOMPARE(b->minimum(), int(p.min));
          QCOMPARE(b->maximum(), int(p.max));
        }
      QVERIFY2(found == 1, key);
    }
    auto* lr = d.findChild<QDoubleSpinBox*>();
    QVERIFY(lr);
    QCOMPARE(lr->minimum(), ink::training_parameter("learning-rate").min);
    QCOMPARE(lr->maximum(), ink::training_parameter("learning-rate").max);
  }

  void lossAxesSpanTheDataAndTheRunWithALogOption() {
    LossChart c;
    c.setIterations(1000);
    std::vector<ink::LossRow> rows;
    for (int i = 1; i <= 200; ++i)
      rows.push_back({i, 9.0 - 4.0 * i / 200.0, 9.5 - 1.0 * i / 200.0});  // 9 -> 5, 9.5 -> 8.5
    c.setRows(rows);
    // x: the run's 1,000 iterations, not just the 200 done; y: the data's 5 .. 9.5, not 0 .. 9.5.
    QCOMPARE(c.xRange().x(), 0.0);
    QCOMPARE(c.xRange().y(), 1000.0);
    QVERIFY2(c.yRange().x() > 3 && c.yRange().x() <= 5.0,
             qPrintable(QString::number(c.yRange().x())));
    QVERIFY(c.yRange().y() >= 9.5 && c.yRange().y() < 11);
    c.setLogScale(true);
    QVERIFY(c.logScale());
    QVERIFY(c.yRange().x() > 0 && c.yRange().x() <= 5.0);
    QVERIFY(c.yRange().y() >= 9.5);
    QCOMPARE(c.points(LossChart::Curve::Transport).size(), 200);  // the curves stay
    c.setLogScale(false);
    QVERIFY(!c.logScale());
  }

  void lossChartDrawsInBatchesAndSmooths() {
    LossChart c;
    c.show();
    c.append({1, 10.0, 12.0, 0.1});
    c.append({2, 8.0, 11.0, 0.2});
    c.append({3, 6.0, 9.0, 0.3});
    QCOMPARE(c.points(LossChart::Curve::Attention).size(), 0);  // not yet drawn
    QCOMPARE(c.rows().size(), std::size_t(3));
    QVERIFY(wait_until([&] { return c.points(LossChart::Curve::Attention).size() == 3; }, 2000));
    // Bias-corrected moving average with beta 0.5: s = 5, 6.5, 6.25 divided by 1 - 0.5^t.
    c.setSmoothing(0.5);
    const QList<QPointF> s = c.points(LossChart::Curve::Attention, true);
    QCOMPARE(s.size(), 3);
    QCOMPARE(s[0].y(), 10.0);
    QVERIFY(std::fabs(s[1].y() - 6.5 / 0.75) < 1e-12);
    QVERIFY(std::fabs(s[2].y() - 6.25 / 0.875) < 1e-12);
    c.setSmoothing(0);
    QCOMPARE(c.points(LossChart::Curve::Transport, true), c.points(LossChart::Curve::Transport));
    c.setRows({});
    QCOMPARE(c.points(LossChart::Curve::Transport).size(), 0);
  }

  void generatesDemonstrations() {
    auto d = makeDock(work_);
    QVERIFY(runJob(d.get(), "generateButton"));
    const QDir dir(work_ + "/demos/remove-obstacle");
    QCOMPARE(dir.entryList({"episode_*.inkdemo"}, QDir::Files).size(), 1);
    QVERIFY2(d->statusText().contains("remove-obstacle: 1 demonstrations"),
             qPrintable(d->statusText()));
  }

  void trainsTwoIterationsWithTwoPointsPerLoss() {
    auto d = makeDock(work_);
    QVERIFY(!button(d.get(), "resumeButton")->isEnabled());  // no run yet
    QSignalSpy done(d.get(), &TrainingDock::jobFinished);
    QVERIFY(runJob(d.get(), "trainButton"));
    QCOMPARE(done.count(), 1);
    QCOMPARE(done.at(0).at(1).toBool(), true);
    QVERIFY2(d->statusText().contains("finished at iteration 2"), qPrintable(d->statusText()));
    for (auto c : {LossChart::Curve::Attention, LossChart::Curve::Transport})
      for (bool smoothed : {false, true}) {
        const QList<QPointF> p = d->chart()->points(c, smoothed);
        QCOMPARE(xs(p), (QList<double>{1, 2}));
        for (const QPointF& q : p) QVERIFY(std::isfinite(q.y()) && q.y() > 0);
      }
    // The chart shows what the trainer logged.
    const auto log =
        ink::read_loss_log((work_ + "/runs/remove-obstacle_n1/loss.csv").toStdString());
    QCOMPARE(log.size(), std::size_t(2));
    QCOMPARE(d->chart()->points(LossChart::Curve::Transport)[1].y(), log[1].transport);
    // The bias-corrected average starts at the first value.
    QCOMPARE(d->chart()->points(LossChart::Curve::Attention, true)[0].y(), log[0].attention);
    QCOMPARE(d->checkpointCount(), 1);
    QCOMPARE(d->checkpointInfo(0).header.iteration, 2);
    QCOMPARE(d->checkpointInfo(0).header.config.profile, std::string("tiny"));
    QCOMPARE(d->checkpointTable()->item(0, 1)->text(), QString("2/2"));
    // Train again refuses to overwrite the run, naming its checkpoint.
    QSignalSpy msg(d.get(), &TrainingDock::message);
    QVERIFY(runJob(d.get(), "trainButton"));
    QVERIFY(!msg.isEmpty());
    QVERIFY2(msg.last().at(0).toString().contains("runs/remove-obstacle_n1/checkpoint.inkckpt: "
                                                  "the run folder already holds a run"),
             qPrintable(msg.last().at(0).toString()));
    QCOMPARE(d->chart()->points(LossChart::Curve::Attention).size(), 2);
  }

  void stopLeavesACheckpointThatResumeContinues() {
    const QString f = folderWithDemos("stop");
    auto d = makeDock(f);
    d->setIterations(100000);
    QSignalSpy done(d.get(), &TrainingDock::jobFinished);
    QTest::mouseClick(button(d.get(), "trainButton"), Qt::LeftButton);
    QVERIFY(d->isTraining());
    QVERIFY(!button(d.get(), "trainButton")->isEnabled());
    // Points arrive while the job runs (the GUI thread is free to draw them).
    QVERIFY(wait_until([&] { return d->chart()->points(LossChart::Curve::Attention).size() >= 3; },
                       120000));
    QVERIFY(d->isTraining());
    QTest::mouseClick(button(d.get(), "stopButton"), Qt::LeftButton);
    QVERIFY(wait_until([&] { return done.count() == 1; }, 60000));
    QCOMPARE(done.at(0).at(1).toBool(), false);  // stopped, not finished
    QVERIFY(!d->isBusy());
    QCOMPARE(d->checkpointCount(), 1);
    const int k = d->checkpointInfo(0).header.iteration;
    QVERIFY(k >= 3 && k < 100000);
    QVERIFY2(d->statusText().contains(QString("stopped at iteration %1/100000").arg(k)),
             qPrintable(d->statusText()));
    const QList<QPointF> before = d->chart()->points(LossChart::Curve::Transport);
    QCOMPARE(before.size(), k);
    // Resume continues from k: the old points stay, new ones follow.
    QVERIFY(button(d.get(), "resumeButton")->isEnabled());
    QTest::mouseClick(button(d.get(), "resumeButton"), Qt::LeftButton);
    QVERIFY(d->isTraining());
    QVERIFY(wait_until(
        [&] { return d->chart()->points(LossChart::Curve::Transport).size() >= k + 2; }, 120000));
    d->requestStopAndWait();  // what the window's close does after asking
    QVERIFY(!d->isBusy());
    const QList<QPointF> after = d->chart()->points(LossChart::Curve::Transport);
    const int m = d->checkpointInfo(0).header.iteration;
    QVERIFY(m >= k + 2);
    QCOMPARE(after.size(), m);
    QCOMPARE(after.mid(0, k), before);
    for (int i = 0; i < m; ++i) QCOMPARE(after[i].x(), double(i + 1));
    QCOMPARE(ink::read_loss_log((f + "/runs/remove-obstacle_n1/loss.csv").toStdString()).size(),
             std::size_t(m));
  }

  void reloadsTheCurvesOfAFinishedRun() {
    auto d = makeDock(work_);
    QCOMPARE(xs(d->chart()->points(LossChart::Curve::Attention)), (QList<double>{1, 2}));
    QCOMPARE(xs(d->chart()->points(LossChart::Curve::Transport, true)), (QList<double>{1, 2}));
    // Selecting the run in the list shows the same log.
    d->selectCheckpoint(0);
    QCOMPARE(d->chart()->points(LossChart::Curve::Attention).size(), 2);
    // A damaged loss log: one line naming the file and the line, no points.
    const std::string log = (work_ + "/runs/remove-obstacle_n1/loss.csv").toStdString();
    const std::string good = ink::read_file(log, 1 << 20);
    ink::write_file_atomic(log, good + "3,oops,1,1\n");
    QSignalSpy msg(d.get(), &TrainingDock::message);
    d->refreshCheckpoints();
    QVERIFY(!msg.isEmpty());
    QVERIFY2(msg.last().at(0).toString().contains(
                 "remove-obstacle_n1/loss.csv:line 4: attention_loss: not a number: oops"),
             qPrintable(msg.last().at(0).toString()));
    QCOMPARE(d->chart()->points(LossChart::Curve::Attention).size(), 0);
    ink::write_file_atomic(log, good);
  }

  void evaluatesACheckpoint() {
    auto d = makeDock(work_);
    d->setEvalEpisodes(1);
    // Selecting a run in the list makes the fields its own: the episodes are of its task.
    d->setTask("all-in-one");
    d->setDemos(10);
    d->selectCheckpoint(0);
    QCOMPARE(d->task(), QString("remove-obstacle"));
    QCOMPARE(d->runFolder(), work_ + "/runs/remove-obstacle_n1");
    QVERIFY(runJob(d.get(), "evaluateButton", 300000));
    QVERIFY(d->hasEvaluation());
    QCOMPARE(d->evaluation().episodes.size(), std::size_t(1));
    QCOMPARE(d->evaluation().task, std::string("remove-obstacle"));
    const double r = d->evaluation().episodes[0].reward;
    QVERIFY(r >= 0 && r <= 1);
    QCOMPARE(d->evaluation().episodes[0].seed % 2, std::uint64_t(1));  // a test seed
    QCOMPARE(d->evaluationTable()->rowCount(), 1);
    QCOMPARE(d->evaluationTable()->item(0, 2)->text(), QString::number(r, 'f', 4));
    QVERIFY2(d->statusText().contains(QString("reward %1 over 1 episode").arg(r, 0, 'f', 3)),
             qPrintable(d->statusText()));
  }

  void showsTheResultsTableBesideThePaper() {
    const QString f = tmp_.filePath("table");
    QDir().mkpath(f);
    QVERIFY(
        QFile::copy(QString(INK_SOURCE_DIR) + "/results/quick-table/table.csv", f + "/table.csv"));
    const auto rows = ink::read_paper_table(f.toStdString());
    QVERIFY(!rows.empty());
    auto d = makeDock(f);
    QTest::mouseClick(button(d.get(), "tableButton"), Qt::LeftButton);
    QTableWidget* t = d->resultsTable();
    QCOMPARE(t->rowCount(), int(rows.size()));
    int learned = 0;
    for (int i = 0; i < t->rowCount(); ++i) {
      QCOMPARE(t->item(i, 0)->text(), QString::fromStdString(rows[i].task));
      QCOMPARE(t->item(i, 3)->text(), QString::number(rows[i].mean_reward, 'f', 3));
      if (rows[i].row != "learned") continue;
      ++learned;
      QCOMPARE(t->item(i, 8)->text(),
               QString::number(ink::paper_reward(rows[i].task, rows[i].demos), 'f', 2));
    }
    QVERIFY(learned > 0);
    // A table with the no-op row, success rates and normalised gains shows them.
    ink::write_file_atomic((f + "/table.csv").toStdString(),
                           "task,row,demos,mean_reward,std_error,episodes,paper,success_rate,gain\n"
                           "all-in-one,learned,100,0.8,0.04,100,0.77,0.72,0.6\n"
                           "all-in-one,oracle,,1,0,100,,1,\nall-in-one,noop,,0.5,0,100,,0,\n"
                           "bridge-forbidden-zone,learned,1,0.966,0.003,100,0.98,1,0.88\n"
                           "draw-above-circuit,learned,10,0.86,0.01,100,0.87,1,0.72\n");
    QTest::mouseClick(button(d.get(), "tableButton"), Qt::LeftButton);
    QCOMPARE(t->rowCount(), 5);
    // Three decimals: a standard error of 0.003 is not shown as "0.00".
    QCOMPARE(t->item(3, 3)->text(), QString("0.966"));
    QCOMPARE(t->item(3, 4)->text(), QString("0.003"));
    QCOMPARE(t->item(3, 9)->text(), QString("-0.014"));
    // Bold where the paper's number is reached within one standard error (the README's rule).
    QVERIFY(t->item(0, 3)->font().bold());   // 0.80 >= 0.77
    QVERIFY(!t->item(3, 3)->font().bold());  // 0.966 + 0.003 < 0.98
    QVERIFY(t->item(4, 3)->font().bold());   // 0.86 + 0.01 >= 0.87
    QVERIFY(!t->item(1, 3)->font().bold());  // a reference row
    QVERIFY(!t->item(0, 0)->font().bold());  // the reward only, as in the README
    QCOMPARE(t->item(0, 6)->text(), QString("72 %"));
    QCOMPARE(t->item(0, 7)->text(), QString("0.60"));
    QCOMPARE(t->item(2, 1)->text(), QString("noop"));
    QCOMPARE(t->item(2, 6)->text(), QString("0 %"));
    QCOMPARE(t->item(2, 7)->text(), QString());
  }

  void aTableFolderSelectsItsProfile() {
    // The paper table's folder: its cells were made with the paper profile, and training or
    // evaluating there with the quick one would give what the table cannot use.
    const QString f = tmp_.filePath("paper-folder");
    QVERIFY(QDir().mkpath(f + "/cells"));
    ink::write_file_atomic((f + "/cells/remove-obstacle_n1.json").toStdString(),
                           R"({"mean_reward": 0.9, "std_error": 0.01, "profile": "paper"})");
    auto d = makeDock(work_);  // profile tiny
    QCOMPARE(d->profileName(), QString("tiny"));
    d->setOutputFolder(f);
    QCOMPARE(d->profileName(), QString("paper"));
    const auto paper = ink::learning_profile("paper");
    QCOMPARE(d->findChild<QSpinBox*>("iters")->value(), paper.iterations);
    QCOMPARE(d->findChild<QSpinBox*>("episodes")->value(), paper.eval_episodes);
    QVERIFY2(d->statusText().contains("a table of the paper profile"), qPrintable(d->statusText()));
    // The user's choice afterwards stands while the folder stays the same.
    d->setProfile("tiny");
    d->setOutputFolder(f);
    QCOMPARE(d->profileName(), QString("tiny"));
    // A folder without cells leaves the profile as it is.
    d->setOutputFolder(work_);
    QCOMPARE(d->profileName(), QString("tiny"));
  }

  void trainKeepsTheLossLogOfAFinishedTableCell() {
    // A cloned table folder: the cell and its run's loss log are committed, the checkpoint not.
    const QString f = folderWithDemos("finished-cell");
    const std::string log = (f + "/runs/remove-obstacle_n1/loss.csv").toStdString();
    const std::string text = "iteration,attention,transport,seconds\n1,5,9,1.5\n";
    QVERIFY(QDir().mkpath(f + "/cells") && QDir().mkpath(f + "/runs/remove-obstacle_n1"));
    ink::write_file_atomic((f + "/cells/remove-obstacle_n1.json").toStdString(),
                           R"({"mean_reward": 0.9, "std_error": 0.01, "episodes": 100})");
    ink::write_file_atomic(log, text);
    auto d = makeDock(f);
    QVERIFY2(d->runText().contains("the run of a finished table cell"), qPrintable(d->runText()));
    QSignalSpy msg(d.get(), &TrainingDock::message);
    QTest::mouseClick(button(d.get(), "trainButton"), Qt::LeftButton);
    QVERIFY(!d->isBusy());
    QVERIFY(!msg.isEmpty());
    QVERIFY2(msg.last().at(0).toString().contains(
                 "cells/remove-obstacle_n1.json: a finished table cell; its run's loss log is the "
                 "cell's record"),
             qPrintable(msg.last().at(0).toString()));
    QCOMPARE(ink::read_file(log, 1 << 20), text);
  }

  void badFoldersAndFilesGiveOneLineMessages() {
    const QString file = tmp_.filePath("not-a-folder");
    ink::write_file_atomic(file.toStdString(), "x");
    auto d = std::make_unique<TrainingDock>();
    d->show();
    QSignalSpy msg(d.get(), &TrainingDock::message);
    d->setOutputFolder(file);
    QVERIFY(!msg.isEmpty());
    QVERIFY2(msg.last().at(0).toString() == file + ": not a folder",
             qPrintable(msg.last().at(0).toString()));
    auto last = [&] { return msg.isEmpty() ? QString() : msg.last().at(0).toString(); };
    QVERIFY(runJob(d.get(), "trainButton"));
    QVERIFY2(last().startsWith(file + "/demos/remove-obstacle: not a folder"), qPrintable(last()));
    QVERIFY(runJob(d.get(), "generateButton"));
    QVERIFY2(last().startsWith(file + "/demos/remove-obstacle: cannot create the folder"),
             qPrintable(last()));
    QTest::mouseClick(button(d.get(), "tableButton"), Qt::LeftButton);
    QVERIFY2(last().startsWith(file + "/table.csv: cannot open"), qPrintable(last()));
    // An empty demonstrations folder, a damaged checkpoint.
    const QString f = tmp_.filePath("bad");
    QDir().mkpath(f + "/demos/remove-obstacle");
    QDir().mkpath(f + "/runs/remove-obstacle_n1");
    d->setOutputFolder(f);
    d->setTask("remove-obstacle");
    QVERIFY(runJob(d.get(), "trainButton"));
    QVERIFY2(last() == f + "/demos/remove-obstacle: no demonstrations (Generate demos first)",
             qPrintable(last()));
    const std::string ckpt = (f + "/runs/remove-obstacle_n1/checkpoint.inkckpt").toStdString();
    ink::write_file_atomic(ckpt, "INKCKPT\nnot a checkpoint");
    d->refreshCheckpoints();
    QCOMPARE(d->checkpointCount(), 1);
    QVERIFY(!d->checkpointInfo(0).error.empty());
    QVERIFY(d->checkpointTable()->item(0, 1)->text().startsWith(QString::fromStdString(ckpt)));
    d->evaluate();  // the current run's checkpoint
    QVERIFY(wait_until([&] { return !d->isBusy(); }));
    QVERIFY2(last().startsWith(QString::fromStdString(ckpt) + ":"), qPrintable(last()));
    QVERIFY(!last().contains('\n'));
    QVERIFY(!d->isBusy());
  }

  void doubleClickActivatesACheckpoint() {
    auto d = makeDock(work_);
    QSignalSpy act(d.get(), &TrainingDock::checkpointActivated);
    d->showTab("Checkpoints");
    QTableWidget* t = d->checkpointTable();
    QCOMPARE(t->rowCount(), 1);
    const QRect r = t->visualItemRect(t->item(0, 0));
    QTest::mouseClick(t->viewport(), Qt::LeftButton, {}, r.center());
    QTest::mouseDClick(t->viewport(), Qt::LeftButton, {}, r.center());
    QCOMPARE(act.count(), 1);
    QCOMPARE(act.at(0).at(0).toString(),
             QFileInfo(work_ + "/runs/remove-obstacle_n1/checkpoint.inkckpt").absoluteFilePath());
  }

  void closingAsksAndStopsWithACheckpoint() {
    const QString f = folderWithDemos("close");
    auto d = makeDock(f);
    d->setIterations(100000);
    QVERIFY(d->confirmClose());  // nothing runs: no question
    QTest::mouseClick(button(d.get(), "trainButton"), Qt::LeftButton);
    QVERIFY(wait_until([&] { return d->chart()->points(LossChart::Curve::Attention).size() >= 1; },
                       120000));
    auto answer = [](QMessageBox::StandardButton b) {
      QTimer::singleShot(50, [b] {
        auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
        if (box) box->button(b)->click();
      });
    };
    answer(QMessageBox::No);
    QVERIFY(!d->confirmClose());  // keeps training
    QVERIFY(d->isTraining());
    answer(QMessageBox::Yes);
    QVERIFY(d->confirmClose());
    QVERIFY(!d->isBusy());
    const ink::Checkpoint c = ink::load_checkpoint_header(
        (f + "/runs/remove-obstacle_n1/checkpoint.inkckpt").toStdString());
    QVERIFY(c.iteration >= 1);
    QCOMPARE(d->chart()->points(LossChart::Curve::Attention).size(), c.iteration);
  }
};

QTEST_MAIN(TestTrainingDock)
#include "test_training_dock.moc"
