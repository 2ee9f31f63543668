#include "widgets/simulation_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <exception>

#include "widgets/simulation_session.h"

namespace ink::widgets {

namespace {

QImage colormapImage(const ink::FusedHeightmap& m) {
  QImage img(m.cols, m.rows, QImage::Format_RGB32);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      const std::size_t i = (static_cast<std::size_t>(r) * m.cols + c) * 3;
      img.setPixel(c, m.rows - 1 - r, qRgb(m.rgb[i], m.rgb[i + 1], m.rgb[i + 2]));
    }
  return img;
}

QString pose(const ink::Pose2& p) {
  return QString("(%1, %2 mm, %3\u00b0)")
      .arg(p.x * 1000, 0, 'f', 1)
      .arg(p.y * 1000, 0, 'f', 1)
      .arg(p.yaw * 180 / M_PI, 0, 'f', 1);
}

QString drawnText(const ink::StepInfo& info) {
  QStringList drawn;
  for (const auto& c : info.drawn)
    drawn << (c.feasible ? QString("%1: %2 mm, r %3")
                               .arg(ink::to_string(c.circuit))
                               .arg(c.length * 1000, 0, 'f', 1)
                               .arg(c.reward, 0, 'f', 3)
                         : QString("%1: infeasible (%2)")
                               .arg(ink::to_string(c.circuit), QString::fromStdString(c.reason)));
  return drawn.join("; ");
}

}  // namespace

SimulationPanel::SimulationPanel(SimulationSession* session, QWidget* parent)
    : QWidget(parent), session_(session) {
  auto* l = new QVBoxLayout(this);
  auto* bar = new QHBoxLayout;
  reset_ = new QPushButton("Reset", this);
  step_ = new QPushButton("Step", this);
  run_ = new QPushButton("Run all", this);
  stopButton_ = new QPushButton("Stop", this);
  for (auto* b : {reset_, step_, run_, stopButton_}) bar->addWidget(b);
  bar->addSpacing(12);
  auto* oracle = new QPushButton("Use oracle", this);
  auto* load = new QPushButton("Load actions...", this);
  bar->addWidget(oracle);
  bar->addWidget(load);
  bar->addStretch(1);
  l->addLayout(bar);
  // Second row: what runs and how (one long row made the tab, and the window, too wide).
  bar = new QHBoxLayout;
  actionsLabel_ = new QLabel("actions: the scene's oracle", this);
  bar->addWidget(actionsLabel_);
  bar->addSpacing(12);
  bar->addWidget(new QLabel("planner", this));
  planner_ = new QComboBox(this);
  for (const ink::PlannerInfo& p : ink::all_planners()) planner_->addItem(p.name, int(p.kind));
  bar->addWidget(planner_);
  noise_ = new QCheckBox("depth noise", this);
  bar->addWidget(noise_);
  bar->addWidget(new QLabel("seed", this));
  seed_ = new QSpinBox(this);
  seed_->setRange(0, 1000000);
  bar->addWidget(seed_);
  bar->addStretch(1);
  l->addLayout(bar);

  auto* split = new QSplitter(Qt::Horizontal, this);
  table_ = new QTableWidget(0, 6, split);
  table_->setHorizontalHeaderLabels(
      {"step", "pick", "pick status", "place", "place status", "circuits drawn"});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  image_ = new QLabel(split);
  image_->setAlignment(Qt::AlignCenter);
  image_->setMinimumSize(330, 250);
  image_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);  // the pixmap follows
  image_->installEventFilter(this);
  image_->setToolTip(
      "fused colormap of the latest observation, +y up, scaled to the area (whole pixels)");
  image_->setText(
      "Reset to start an episode of the current scene.\nThe fused colormap of the\nlatest "
      "observation is shown here.");
  split->addWidget(table_);
  split->addWidget(image_);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);
  split->setSizes({900, 520});
  l->addWidget(split, 1);
  auto* bottom = new QHBoxLayout;
  status_ = new QLabel("no episode", this);
  status_->setWordWrap(true);
  open_ = new QPushButton("Open final scene as new scene", this);
  bottom->addWidget(status_, 1);
  bottom->addWidget(open_);
  l->addLayout(bottom);

  connect(reset_, &QPushButton::clicked, session_, &SimulationSession::resetEpisode);
  connect(step_, &QPushButton::clicked, session_, &SimulationSession::step);
  connect(run_, &QPushButton::clicked, session_, &SimulationSession::runAll);
  connect(stopButton_, &QPushButton::clicked, session_, &SimulationSession::stop);
  connect(oracle, &QPushButton::clicked, session_, &SimulationSession::useOracle);
  connect(load, &QPushButton::clicked, this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, "Actions file", {}, "Actions (*.json)");
    if (!p.isEmpty()) session_->loadActions(p);
  });
  connect(open_, &QPushButton::clicked, this, [this] {
    if (const ink::Scene* s = session_->finalScene()) emit openScene(*s);
  });
  connect(planner_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          &SimulationPanel::settingsEdited);
  connect(noise_, &QCheckBox::toggled, this, &SimulationPanel::settingsEdited);
  connect(seed_, qOverload<int>(&QSpinBox::valueChanged), this, &SimulationPanel::settingsEdited);
  connect(session_, &SimulationSession::changed, this, &SimulationPanel::refresh);
  connect(session_, &SimulationSession::observed, this, [this](const ink::FusedHeightmap& m, int) {
    colormap_ = colormapImage(m);
    showColormap();
  });
  settingsEdited();
  refresh();
}

SimulationPanel::~SimulationPanel() = default;

void SimulationPanel::settingsEdited() {
  SimulationSettings s;
  s.planner = static_cast<ink::PlannerKind>(planner_->currentData().toInt());
  s.depthNoise = noise_->isChecked();
  s.seed = static_cast<std::uint64_t>(seed_->value());
  session_->setSettings(s);
}

void SimulationPanel::refresh() {
  const SimulationSession& s = *session_;
  const bool busy = s.busy();
  reset_->setEnabled(!busy);
  step_->setEnabled(!busy);
  run_->setEnabled(!busy);
  stopButton_->setEnabled(busy);
  open_->setEnabled(!busy && s.finalScene());
  actionsLabel_->setText("actions: " + s.actionsSource());
  const QString text = s.status().toHtmlEscaped(), done = "episode done";
  status_->setText(s.statusIsError()       ? QString("<span style='color:#c00'>%1</span>").arg(text)
                   : text.startsWith(done) ? "<b>" + done + "</b>" + text.mid(done.size())
                                           : text);
  // The log's rows: rebuilt after a reset, appended as steps come.
  const auto& log = s.log();
  if (table_->rowCount() > static_cast<int>(log.size())) table_->setRowCount(0);
  for (int row = table_->rowCount(); row < static_cast<int>(log.size()); ++row) {
    const SimulationRecord& r = log[row];
    table_->insertRow(row);
    const bool reset = r.step < 0;
    const QString cells[6] = {
        reset ? "0" : QString::number(r.step + 1), reset ? "(reset)" : pose(r.action.pick),
        reset ? "" : ink::to_string(r.info.pick),  reset ? "" : pose(r.action.place),
        reset ? "" : ink::to_string(r.info.place), drawnText(r.info)};
    for (int c = 0; c < 6; ++c) {
      auto* it = new QTableWidgetItem(cells[c]);
      if (!reset && ((c == 2 && r.info.pick != ink::PrimitiveStatus::Ok) ||
                     (c == 4 && r.info.place != ink::PrimitiveStatus::Ok)))
        it->setForeground(QColor(200, 0, 0));
      it->setToolTip(cells[c]);
      table_->setItem(row, c, it);
    }
  }
}

void SimulationPanel::showColormap() {
  if (colormap_.isNull()) return;
  // The largest whole-pixel scale that fits (at least 1): crisp pixels, nothing clipped.
  const int k = std::max(
      1, std::min(image_->width() / colormap_.width(), image_->height() / colormap_.height()));
  const QSize fit = colormap_.size().scaled(image_->size(), Qt::KeepAspectRatio);
  const QSize size = k >= 2 ? colormap_.size() * k : fit;
  image_->setPixmap(QPixmap::fromImage(colormap_).scaled(
      size, Qt::KeepAspectRatio, k >= 2 ? Qt::FastTransformation : Qt::SmoothTransformation));
}

bool SimulationPanel::eventFilter(QObject* watched, QEvent* event) {
  if (watched == image_ && event->type() == QEvent::Resize) showColormap();
  return QWidget::eventFilter(watched, event);
}

}  // namespace ink::widgets
