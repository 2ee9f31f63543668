#include "widgets/generate_task_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardPaths>
#include <QVBoxLayout>
#include <exception>

#include "core/planning/episode.h"
#include "core/scene/scene_io.h"
#include "core/scene/task_generator.h"

namespace ink::widgets {

GenerateTaskDialog::GenerateTaskDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle("Generate task scene");
  auto* l = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  task_ = new QComboBox(this);
  for (const auto& t : ink::paper_task_names()) task_->addItem(QString::fromStdString(t));
  seed_ = new QSpinBox(this);
  seed_->setRange(0, 1000000000);
  count_ = new QSpinBox(this);
  count_->setRange(1, 200);
  auto* folderRow = new QHBoxLayout;
  folder_ = new QLineEdit(
      QStandardPaths::writableLocation(QStandardPaths::TempLocation) + "/inkstudio-generated",
      this);
  auto* browse = new QPushButton("...", this);
  folderRow->addWidget(folder_, 1);
  folderRow->addWidget(browse);
  form->addRow("task", task_);
  form->addRow("seed (first)", seed_);
  form->addRow("count", count_);
  form->addRow("folder", folderRow);
  l->addLayout(form);
  go_ = new QPushButton("Generate", this);
  l->addWidget(go_);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1);
  progress_->setValue(0);
  l->addWidget(progress_);
  status_ =
      new QLabel("Each scene is accepted only when its oracle solves it (core's generator).", this);
  status_->setWordWrap(true);
  l->addWidget(status_);
  list_ = new QListWidget(this);
  l->addWidget(list_, 1);
  auto* buttons = new QDialogButtonBox(this);
  open_ = buttons->addButton("Open selected", QDialogButtonBox::AcceptRole);
  buttons->addButton(QDialogButtonBox::Cancel);
  open_->setEnabled(false);
  l->addWidget(buttons);
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString d =
        QFileDialog::getExistingDirectory(this, "Folder for generated scenes", folder_->text());
    if (!d.isEmpty()) folder_->setText(d);
  });
  connect(go_, &QPushButton::clicked, this, &GenerateTaskDialog::generate);
  connect(list_, &QListWidget::currentRowChanged, this,
          [this](int r) { open_->setEnabled(r >= 0); });
  connect(list_, &QListWidget::itemDoubleClicked, this, [this] { accept(); });
  connect(buttons, &QDialogButtonBox::accepted, this, [this] {
    if (list_->currentRow() >= 0) chosen_ = written_.value(list_->currentRow());
    accept();
  });
  connect(buttons, &QDialogButtonBox::rejected, this, [this] {
    cancel();
    reject();
  });
  connect(this, &QDialog::accepted, this, [this] {
    if (chosen_.isEmpty() && list_->currentRow() >= 0)
      chosen_ = written_.value(list_->currentRow());
  });
  resize(520, 480);
}

GenerateTaskDialog::~GenerateTaskDialog() {
  cancel();
}

void GenerateTaskDialog::cancel() {
  // Drops what the running generation would still list, and waits for the scene it is
  // writing.
  jobs_.cancel();
  jobs_.wait();
}

void GenerateTaskDialog::setInputs(const QString& task, int seed, int count,
                                   const QString& folder) {
  task_->setCurrentText(task);
  seed_->setValue(seed);
  count_->setValue(count);
  folder_->setText(folder);
}

void GenerateTaskDialog::generate() {
  if (jobs_.busy()) return;
  const std::string task = task_->currentText().toStdString();
  const int seed0 = seed_->value(), count = count_->value();
  const QString folder = folder_->text();
  if (!QDir().mkpath(folder)) {
    status_->setText("cannot create " + folder);
    return;
  }
  go_->setEnabled(false);
  list_->clear();
  written_.clear();
  progress_->setRange(0, count);
  progress_->setValue(0);
  jobs_.submit(
      [this, task, seed0, count, folder](const JobContext& job) {
        const ink::EpisodeScorer scorer = [](const ink::Scene& s,
                                             const std::vector<ink::OracleAction>& a) {
          return ink::run_episode(s, a, ink::PlannerKind::AnyAngle).total_reward;
        };
        for (int i = 0; i < count && !job.cancelled(); ++i) {
          const int seed = seed0 + i;
          QString line, path, error;
          try {
            const ink::GeneratedTask g = ink::generate_task(task, seed, scorer);
            path = QString("%1/%2_%3.json").arg(folder, QString::fromStdString(task)).arg(seed);
            ink::save_scene(g.scene, path.toStdString());
            line = QString("%1 seed %2: reward %3 -> %4 (%5 attempts)")
                       .arg(QString::fromStdString(task))
                       .arg(seed)
                       .arg(g.reward_before, 0, 'f', 3)
                       .arg(g.reward_after, 0, 'f', 3)
                       .arg(g.attempts);
          } catch (const std::exception& e) {
            error = QString("seed %1: %2").arg(seed).arg(e.what());
          }
          job.post([this, line, path, error, i] {
            if (!path.isEmpty()) {
              written_ << path;
              list_->addItem(line);
              if (list_->currentRow() < 0) list_->setCurrentRow(0);
            } else {
              list_->addItem(error);
              written_ << QString();
            }
            progress_->setValue(i + 1);
          });
        }
      },
      [this, count] {
        go_->setEnabled(true);
        status_->setText(QString("%1 of %2 generated in %3")
                             .arg(written_.count(QString())
                                      ? written_.size() - written_.count(QString())
                                      : written_.size())
                             .arg(count)
                             .arg(folder_->text()));
        if (count == 1 && !written_.isEmpty() && !written_.front().isEmpty()) {
          chosen_ = written_.front();
          emit finished();
          accept();
          return;
        }
        emit finished();
      });
}

}  // namespace ink::widgets
