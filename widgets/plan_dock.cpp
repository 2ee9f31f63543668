#include "widgets/plan_dock.h"

#include "widgets/scene_document.h"

#include <QAction>
#include <QComboBox>
#include <QFileDialog>
#include <QFontDatabase>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QTabWidget>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <cmath>

#include "core/program/plan_io.h"
#include "core/program/program_export.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"
#include "widgets/scroll_body.h"

namespace ink::widgets {

/// What the worker hands back.
struct PlanDock::Built {
  ink::PlanBuildResult result;
  ink::PlanSummary summary;
  QString error;  ///< an action list that grasps nothing
};

namespace {

/// Cubic meters as microlitres.
QString mm3_to_ul(double m3) {
  return QString::number(m3 * 1e9, 'f', 1);
}

QString duration_text(double s) {
  if (s < 90) return QString::number(s, 'f', 0) + " s";
  return QString("%1 min %2 s").arg(int(s) / 60).arg(int(s) % 60);
}

}  // namespace

PlanDock::PlanDock(QWidget* parent) : QDockWidget(tr("Plan"), parent) {
  setObjectName("PlanDock");
  auto* body = new QWidget(this);
  auto* v = new QVBoxLayout(body);

  makeAction_ = new QAction(tr("Make plan"), this);
  makeAction_->setToolTip(tr("Plan the pick-and-place steps and both circuits (paper's rule)"));
  approveAction_ = new QAction(tr("Approve plan..."), this);
  approveAction_->setToolTip(tr("Record your name, the time and the plan hash"));
  connect(makeAction_, &QAction::triggered, this, &PlanDock::makePlan);
  connect(approveAction_, &QAction::triggered, this, &PlanDock::approveInteractive);

  auto* row = new QHBoxLayout;
  makeButton_ = new QPushButton(makeAction_->text(), body);
  connect(makeButton_, &QPushButton::clicked, makeAction_, &QAction::trigger);
  plannerCombo_ = new QComboBox(body);
  for (const ink::PlannerInfo& p : ink::all_planners())
    plannerCombo_->addItem(p.label, int(p.kind));
  plannerCombo_->setToolTip(tr("Ink path planner"));
  connect(plannerCombo_, &QComboBox::currentIndexChanged, this, [this](int) {
    options_.planner = static_cast<ink::PlannerKind>(plannerCombo_->currentData().toInt());
  });
  approveButton_ = new QPushButton(tr("Approve..."), body);
  connect(approveButton_, &QPushButton::clicked, approveAction_, &QAction::trigger);
  saveButton_ = new QPushButton(tr("Save plan..."), body);
  connect(saveButton_, &QPushButton::clicked, this, &PlanDock::savePlanInteractive);
  row->addWidget(makeButton_);
  row->addWidget(plannerCombo_);
  row->addStretch();
  exportButton_ = new QPushButton(tr("Export G-code..."), body);
  exportButton_->setObjectName("exportGcode");
  exportButton_->setToolTip(
      tr("The approved plan's program as .nc files for a stock sender (docs/hardware.md)"));
  connect(exportButton_, &QPushButton::clicked, this, &PlanDock::exportGcodeInteractive);
  v->addLayout(row);
  // The plan's own actions on a second row: one row of six controls made the dock (and so
  // the window) wider than a 1600 px screen.
  auto* actions = new QHBoxLayout;
  actions->addStretch();
  actions->addWidget(approveButton_);
  actions->addWidget(saveButton_);
  actions->addWidget(exportButton_);
  v->addLayout(actions);

  sourceLabel_ = new QLabel(body);
  sourceLabel_->setWordWrap(true);
  totalsLabel_ = new QLabel(tr("No plan yet: press \"Make plan\"."), body);
  totalsLabel_->setWordWrap(true);
  hashLabel_ = new QLabel(body);
  hashLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  hashLabel_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  approvalLabel_ = new QLabel(body);
  approvalLabel_->setWordWrap(true);
  approvalLabel_->setMargin(4);
  v->addWidget(sourceLabel_);
  v->addWidget(totalsLabel_);
  v->addWidget(hashLabel_);
  v->addWidget(approvalLabel_);

  tabs_ = new QTabWidget(body);
  steps_ = new QTreeWidget(tabs_);
  steps_->setRootIsDecorated(true);
  steps_->setHeaderLabels({tr("#"), tr("Step"), tr("Length mm"), tr("R \u03a9"), tr("Ink \u00b5l"),
                           tr("Time"), tr("Lines")});
  steps_->header()->setSectionResizeMode(1, QHeaderView::Stretch);
  steps_->header()->setStretchLastSection(false);
  steps_->setWordWrap(true);
  problems_ = new QListWidget(tabs_);
  problems_->setWordWrap(true);
  const QFont mono = QFontDatabase::systemFont(QFontDatabase::FixedFont);
  gcodeArm_ = new QPlainTextEdit(tabs_);
  gcodePump_ = new QPlainTextEdit(tabs_);
  for (QPlainTextEdit* e : {gcodeArm_, gcodePump_}) {
    e->setReadOnly(true);
    e->setFont(mono);
    e->setLineWrapMode(QPlainTextEdit::NoWrap);
  }
  tabs_->addTab(steps_, tr("Steps"));
  tabs_->addTab(problems_, tr("Problems"));
  tabs_->addTab(gcodeArm_, tr("G-code arm"));
  tabs_->addTab(gcodePump_, tr("G-code pump"));
  v->addWidget(tabs_, 1);
  setWidget(scroll_body(body, this));

  connect(&jobs_, &JobRunner::busyChanged, this, [this](bool busy) {
    makeButton_->setText(busy ? tr("Planning...") : makeAction_->text());
  });
  connect(&jobs_, &JobRunner::failed, this, [this](const QString& error) {
    const QString text = tr("Make plan: %1").arg(error);
    emit message(text);
    emit planningFinished(false, text);
  });
  refresh();
}

PlanDock::~PlanDock() = default;  // jobs_ cancels the running build and waits for it

void PlanDock::setDocument(SceneDocument* doc) {
  if (docConnection_) disconnect(docConnection_);
  if (!doc) return;
  // The dock compares with the scene its plan was made on: an undo back to that very scene
  // shows the approval valid again (it follows the plan's hash).
  docConnection_ =
      connect(doc, &SceneDocument::changed, this, [this, doc] { setScene(doc->scene()); });
  setScene(doc->scene());
}

void PlanDock::setScene(const ink::Scene& scene) {
  scene_ = scene;
  hasScene_ = true;
  if (hasPlan_) {
    const bool differs = ink::serialize_scene(scene) != planSceneText_;
    if (differs != sceneChanged_) {
      sceneChanged_ = differs;
      refresh();
    }
  } else {
    refresh();
  }
}

void PlanDock::setActions(const std::vector<ink::Action>& actions, const QString& source) {
  actions_ = actions;
  actionsSource_ = source;
  refresh();
}

void PlanDock::planActions(const std::vector<ink::Action>& actions, const QString& source) {
  setActions(actions, source);
  show();
  raise();
  makePlan();
}

void PlanDock::setBuilderOptions(const ink::PlanBuilderOptions& options) {
  options_ = options;
  const int i = plannerCombo_->findData(int(options.planner));
  if (i >= 0) plannerCombo_->setCurrentIndex(i);
}

void PlanDock::setRig(ink::RigProfile rig) {
  if (rig == rig_) return;
  rig_ = rig;
  if (hasPlan_)
    summary_ = ink::summarize_plan(plan_, [&] {
      ink::ProgramOptions po;
      po.rig = rig_;
      return po;
    }());
  refresh();
}

void PlanDock::setPlan(const ink::DrawingPlan& plan, const QString& path) {
  jobs_.cancel();  // a running build's result would replace this plan
  plan_ = plan;
  hasPlan_ = true;
  path_ = path;
  notes_.clear();
  ink::ProgramOptions po;
  po.rig = rig_;
  summary_ = ink::summarize_plan(plan_, po);
  planSceneText_ = ink::serialize_scene(plan_.scene);
  sceneChanged_ = hasScene_ && ink::serialize_scene(scene_) != planSceneText_;
  refresh();
  emit planChanged(plan_);
}

bool PlanDock::busy() const {
  return jobs_.busy();
}

void PlanDock::makePlan() {
  if (!hasScene_) {
    emit message(tr("Make plan: no scene"));
    return;
  }
  const ink::Scene scene = scene_;
  const std::vector<ink::Action> actions = actions_;
  const ink::PlanBuilderOptions options = options_;
  ink::ProgramOptions po;
  po.rig = rig_;
  // The newest request wins: a running build sees its token and returns soon, its result
  // dropped.
  jobs_.submit(
      [scene, actions, options, po](const JobContext& job) {
        Built b;
        std::vector<ink::OracleAction> moves = scene.task.oracle;
        if (!actions.empty()) {
          try {
            moves = ink::moves_from_actions(scene, actions);
          } catch (const ink::Error& e) {
            b.error = QString::fromStdString(e.field() + ": " + e.reason());
            b.result.status = ink::PlanBuildStatus::BadAction;
            return b;
          }
        }
        b.result = ink::build_plan(scene, moves, options, &job.token());
        if (b.result.status == ink::PlanBuildStatus::Ok ||
            b.result.status == ink::PlanBuildStatus::NoCircuit)
          b.summary = ink::summarize_plan(b.result.plan, po);
        return b;
      },
      [this](const Built& b) { showBuilt(b); });
  emit message(tr("Planning the scene..."));
}

void PlanDock::showBuilt(const Built& built) {
  const Built* b = &built;
  const ink::PlanBuildStatus st = b->result.status;
  if (st != ink::PlanBuildStatus::Ok && st != ink::PlanBuildStatus::NoCircuit) {
    QString why = b->error;
    for (const auto& m : b->result.messages)
      why += (why.isEmpty() ? "" : "\n") + QString::fromStdString(m);
    const QString text =
        tr("Make plan: %1%2").arg(ink::to_string(st), why.isEmpty() ? "" : ": " + why);
    emit message(text);
    emit planningFinished(false, text);
    return;
  }
  plan_ = b->result.plan;
  hasPlan_ = true;
  path_.clear();
  // The document may have changed while the job ran.
  planSceneText_ = ink::serialize_scene(plan_.scene);
  sceneChanged_ = ink::serialize_scene(scene_) != planSceneText_;
  summary_ = b->summary;
  notes_.clear();
  for (const auto& m : b->result.messages) notes_ << QString::fromStdString(m);
  notes_ << tr("episode reward %1").arg(b->result.total_reward, 0, 'f', 4);
  refresh();
  emit planChanged(plan_);
  const QString text = tr("Plan made: %1 steps, %2 program lines, reward %3")
                           .arg(plan_.steps.size())
                           .arg(summary_.program.lines.size())
                           .arg(b->result.total_reward, 0, 'f', 4);
  emit message(text);
  emit planningFinished(true, text);
}

bool PlanDock::sendable(QString* why) const {
  QString reason;
  if (!hasPlan_)
    reason = tr("no plan");
  else if (sceneChanged_)
    reason = tr("the scene changed after the plan was made: make the plan again");
  else {
    // The one send gate (core/program, also `inkctl send` / `export` and the hardware dock).
    ink::ProgramOptions po;
    po.rig = rig_;
    const ink::SendGate gate = ink::sendable(plan_, po);
    switch (gate.status) {
      case ink::SendGate::Status::Ok:  // the summary's own problems (e.g. no program) too
        if (!summary_.problems.empty())
          reason = tr("the plan has %1 problem(s)").arg(summary_.problems.size());
        break;
      case ink::SendGate::Status::Invalid:
        reason = tr("the plan has %1 problem(s)").arg(gate.issues.size());
        break;
      case ink::SendGate::Status::NotApproved:
        reason = tr("the plan is not approved");
        break;
      case ink::SendGate::Status::Changed:
        reason = tr("the plan changed after approval");
        break;
    }
  }
  if (why) *why = reason;
  return reason.isEmpty();
}

QString PlanDock::approvalText() const {
  return approvalLabel_->text();
}

bool PlanDock::approve(const QString& name) {
  QString why;
  if (!hasPlan_ || sceneChanged_ || !summary_.problems.empty()) {
    sendable(&why);
    emit message(tr("Cannot approve: %1").arg(why));
    return false;
  }
  try {
    ink::approve_plan(&plan_, name.toStdString());
    if (!path_.isEmpty()) ink::save_plan(plan_, path_.toStdString());
  } catch (const ink::Error& e) {
    emit message(tr("Cannot approve: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  refresh();
  emit message(tr("Plan approved by %1 (hash %2)")
                   .arg(QString::fromStdString(plan_.approval.by),
                        QString::fromStdString(plan_.approval.hash.substr(0, 12))));
  return true;
}

void PlanDock::approveInteractive() {
  bool ok = false;
  const QString name =
      QInputDialog::getText(this, tr("Approve plan"),
                            tr("You approve plan %1 for drawing.\nYour name:")
                                .arg(QString::fromStdString(summary_.hash.substr(0, 12))),
                            QLineEdit::Normal, QString::fromStdString(plan_.approval.by), &ok);
  if (ok) approve(name);
}

void PlanDock::savePlanInteractive() {
  if (!hasPlan_) return;
  const QString file = QFileDialog::getSaveFileName(this, tr("Save plan"), path_,
                                                    tr("Plan files (*.plan.json *.json)"));
  if (file.isEmpty()) return;
  try {
    ink::save_plan(plan_, file.toStdString());
    path_ = file;
    emit message(tr("Plan saved to %1").arg(file));
  } catch (const ink::Error& e) {
    emit message(QString::fromStdString(e.what()));
  }
}

bool PlanDock::exportGcode(const QString& file) {
  QString why;
  if (!sendable(&why)) {
    emit message(tr("Cannot export: %1").arg(why));
    return false;
  }
  ink::ProgramOptions po;
  po.rig = rig_;
  try {
    QStringList paths;
    for (const std::string& p : ink::write_exported_program(plan_, po, file.toStdString()))
      paths << QString::fromStdString(p);
    emit message(tr("G-code exported to %1").arg(paths.join(", ")));
    return true;
  } catch (const ink::Error& e) {
    emit message(tr("Cannot export: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
}

void PlanDock::exportGcodeInteractive() {
  const QString file = QFileDialog::getSaveFileName(this, tr("Export G-code"), QString(),
                                                    tr("G-code (*.nc *.gcode)"));
  if (!file.isEmpty()) exportGcode(file);
}

void PlanDock::refresh() {
  const QString src =
      actions_.empty() ? tr("Actions: the scene's oracle (%1 moves)").arg(scene_.task.oracle.size())
                       : tr("Actions: %1 (%2 picks)")
                             .arg(actionsSource_.isEmpty() ? tr("loaded list") : actionsSource_)
                             .arg(actions_.size());
  sourceLabel_->setText(hasScene_ ? src : tr("No scene."));
  makeButton_->setEnabled(hasScene_);
  makeAction_->setEnabled(hasScene_);
  saveButton_->setEnabled(hasPlan_);
  steps_->clear();
  problems_->clear();
  gcodeArm_->clear();
  gcodePump_->clear();
  if (!hasPlan_) {
    totalsLabel_->setText(tr("No plan yet: press \"Make plan\"."));
    hashLabel_->clear();
    updateApproval();
    emitSendState();
    return;
  }
  const ink::PlanSummary& s = summary_;
  totalsLabel_->setText(tr("%1 steps, %2 program lines; ink %3 mm (%4 \u00b5l); about %5")
                            .arg(plan_.steps.size())
                            .arg(s.program.lines.size())
                            .arg(s.ink_length * 1000, 0, 'f', 1)
                            .arg(mm3_to_ul(s.ink_volume))
                            .arg(duration_text(s.seconds)));
  hashLabel_->setText(tr("hash %1").arg(QString::fromStdString(s.hash)));
  for (std::size_t i = 0; i < s.steps.size(); ++i) {
    const ink::StepSummary& st = s.steps[i];
    const bool stroke = st.kind == ink::PlanStep::Kind::Stroke;
    auto* it = new QTreeWidgetItem(steps_);
    it->setText(0, QString::number(i));
    it->setToolTip(1, QString::fromStdString(st.title));
    // One line per step, its poses (mm, degrees) or stroke parameters in child lines.
    const ink::PlanStep& ps = plan_.steps[i];
    auto detail = [&](const QString& text) {
      auto* c = new QTreeWidgetItem(it);
      c->setText(0, text);
      c->setForeground(0, QColor(90, 90, 90));
      c->setFirstColumnSpanned(true);
    };
    auto pose = [](const ink::Pose2& p) {
      return QString("(%1, %2) mm, %3 deg")
          .arg(p.x * 1000, 0, 'f', 1)
          .arg(p.y * 1000, 0, 'f', 1)
          .arg(std::remainder(p.yaw, 2 * M_PI) * 180 / M_PI, 0, 'f', 1);
    };
    if (stroke) {
      it->setText(1, tr("stroke %1").arg(QString::fromStdString(ps.stroke.circuit)));
      detail(tr("%1 points, %2 mm/s, flow %3")
                 .arg(ps.stroke.points.size())
                 .arg(ps.stroke.speed * 1000, 0, 'f', 1)
                 .arg(ps.stroke.flow, 0, 'f', 2));
    } else {
      it->setText(1, tr("move %1").arg(QString::fromStdString(ps.pick_place.object)));
      detail(tr("pick  %1").arg(pose(ps.pick_place.pick)));
      detail(tr("place %1").arg(pose(ps.pick_place.place)));
    }
    it->setText(2, stroke ? QString::number(st.length * 1000, 'f', 1) : "");
    it->setText(3, stroke ? QString::number(st.resistance, 'f', 1) : "");
    it->setText(4, stroke ? mm3_to_ul(st.ink_volume) : "");
    it->setText(5, duration_text(st.seconds));
    it->setText(6,
                st.first_line < 0
                    ? ""
                    : QString("%1-%2").arg(st.first_line).arg(st.first_line + st.line_count - 1));
    for (int c : {2, 3, 4, 5, 6}) it->setTextAlignment(c, Qt::AlignRight | Qt::AlignVCenter);
  }
  steps_->expandAll();
  for (int c : {0, 2, 3, 4, 5, 6}) steps_->resizeColumnToContents(c);
  for (const auto& p : s.problems) {
    auto* it = new QListWidgetItem(
        QIcon::fromTheme("dialog-error"),
        tr("problem: %1: %2")
            .arg(QString::fromStdString(p.field), QString::fromStdString(p.reason)),
        problems_);
    it->setForeground(QColor(180, 0, 0));
  }
  for (const auto& w : s.warnings)
    new QListWidgetItem(tr("warning: %1").arg(QString::fromStdString(w)), problems_);
  for (const auto& n : notes_) new QListWidgetItem(tr("note: %1").arg(n), problems_);
  tabs_->setTabText(
      1, s.problems.empty() ? tr("Problems (0)") : tr("Problems (%1!)").arg(s.problems.size()));
  QString arm, pump;
  int n_arm = 0, n_pump = 0;
  for (std::size_t i = 0; i < s.program.lines.size(); ++i) {
    const ink::ProgramLine& l = s.program.lines[i];
    const QString line = QString("%1  %2\n").arg(i, 4).arg(QString::fromStdString(l.text));
    if (l.device == ink::Device::Arm)
      arm += line, ++n_arm;
    else
      pump += line, ++n_pump;
  }
  gcodeArm_->setPlainText(arm);
  gcodePump_->setPlainText(pump);
  const bool grbl = s.program.rig == ink::RigProfile::Grbl;
  tabs_->setTabText(2, grbl ? tr("G-code GRBL (%1)").arg(n_arm) : tr("G-code arm (%1)").arg(n_arm));
  tabs_->setTabText(3, tr("G-code pump (%1)").arg(n_pump));
  tabs_->setTabEnabled(3, !grbl);
  updateApproval();
  emitSendState();
}

void PlanDock::updateApproval() {
  QString text, style;
  const bool can_approve = hasPlan_ && !sceneChanged_ && summary_.problems.empty();
  approveButton_->setEnabled(can_approve);
  approveAction_->setEnabled(can_approve);
  exportButton_->setEnabled(sendable());
  if (!hasPlan_) {
    approvalLabel_->clear();
    approvalLabel_->setStyleSheet({});
    return;
  }
  const ink::Approval& a = plan_.approval;
  const ink::ApprovalState st = ink::approval_state(plan_);
  if (st == ink::ApprovalState::Unapproved) {
    text = summary_.problems.empty()
               ? tr("Not approved. Review the steps and the G-code, then Approve.")
               : tr("Not approved: fix the problems first.");
    style = "background:#fff3cd; color:#664d03;";
  } else if (st == ink::ApprovalState::Stale) {
    text = tr("Approval VOID: the plan changed after %1 approved it (approved hash %2).")
               .arg(QString::fromStdString(a.by), QString::fromStdString(a.hash.substr(0, 12)));
    style = "background:#f8d7da; color:#842029; font-weight:bold;";
  } else if (sceneChanged_) {
    text = tr("Approval VOID: the scene changed after %1 approved this plan. Make the plan again.")
               .arg(QString::fromStdString(a.by));
    style = "background:#f8d7da; color:#842029; font-weight:bold;";
  } else {
    text = tr("Approved by %1 at %2 - valid (hash matches)")
               .arg(QString::fromStdString(a.by), QString::fromStdString(a.at));
    style = "background:#d1e7dd; color:#0f5132; font-weight:bold;";
  }
  approvalLabel_->setText(text);
  approvalLabel_->setStyleSheet(style);
}

void PlanDock::emitSendState() {
  QString why;
  const bool ok = sendable(&why);
  emit planForSendChanged(plan_, ok, why);
}

}  // namespace ink::widgets
