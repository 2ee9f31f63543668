#include "widgets/simulation_session.h"

#include <QFileInfo>
#include <exception>

#include "core/scene/action_list.h"
#include "widgets/scene_document.h"

namespace ink::widgets {

/// The worker's state: only touched on the runner's single thread.
struct SimulationSession::Worker {
  std::unique_ptr<ink::Environment> env;
};

/// What a Reset, Step or Run all was started with (the same for each of its steps).
struct SimulationSession::Run {
  ink::Scene scene;
  SimulationSettings settings;
  std::vector<ink::Action> actions;
  bool fromFile = false;
  bool all = false;
  std::optional<ink::Action> external;
};

/// What a job reports back to the GUI thread.
struct SimulationSession::Result {
  bool reset = false;
  QString error;
  int steps = 0, total = 0;
  bool done = false;
  double reward = 0;
  bool stepped = false;
  ink::Action action;
  ink::StepInfo info;
  std::shared_ptr<const ink::FusedHeightmap> observation;
  ink::Scene scene;
};

SimulationSession::SimulationSession(SceneDocument* doc, QObject* parent)
    : QObject(parent), doc_(doc), worker_(std::make_shared<Worker>()) {}

SimulationSession::~SimulationSession() = default;

bool SimulationSession::loadActions(const QString& path) {
  try {
    actions_ = ink::load_actions(path.toStdString());
  } catch (const std::exception& e) {
    setStatus(QString::fromStdString(e.what()), true);
    emit message(QString::fromStdString(e.what()));
    return false;
  }
  fromFile_ = true;
  actionsSource_ = QString("%1 (%2)").arg(QFileInfo(path).fileName()).arg(actions_.size());
  emit changed();
  return true;
}

void SimulationSession::useOracle() {
  fromFile_ = false;
  actions_.clear();
  actionsSource_ = "the scene's oracle";
  emit changed();
}

QString SimulationSession::stepStatus(int k) const {
  for (const SimulationRecord& r : log_)
    if (r.step == k)
      return QString(ink::to_string(r.info.pick)) + " / " + ink::to_string(r.info.place);
  return {};
}

void SimulationSession::resetEpisode() {
  submit(true, false);
}

void SimulationSession::step() {
  submit(!started_ || done_, false);
}

void SimulationSession::runAll() {
  submit(!started_ || done_, true);
}

void SimulationSession::stop() {
  if (!busy_) return;
  stopping_ = true;
  setStatus(status_ + " \u2014 stopping after this step");
}

void SimulationSession::stepWith(const ink::Action& action) {
  QString why;
  if (busy_)
    why = "the simulation is busy";
  else if (!episodeRunning())
    why = done_ ? "the episode is done: Reset first" : "no episode: Reset first";
  if (!why.isEmpty()) {
    emit message("simulation: " + why);
    return;
  }
  submit(false, false, action);
}

void SimulationSession::setStatus(const QString& text, bool error) {
  status_ = text;
  statusError_ = error;
  emit changed();
}

void SimulationSession::submit(bool reset, bool all, const std::optional<ink::Action>& external) {
  if (busy_ || !doc_) return;
  if (!doc_->isValid()) {
    setStatus("the scene is invalid (see Validation): not simulated", true);
    return;
  }
  busy_ = true;
  stopping_ = false;
  if (reset) {
    log_.clear();
    hasFinal_ = false;
  }
  setStatus(reset ? QString("loading the robot and resetting\u2026")
                  : QString("step %1 running\u2026").arg(steps_ + 1));
  auto run = std::make_shared<Run>();
  run->scene = doc_->scene();
  run->settings = settings_;
  run->actions = actions_;
  run->fromFile = fromFile_;
  run->all = all;
  run->external = external;
  runStep(run, reset);
}

void SimulationSession::runStep(std::shared_ptr<const Run> run, bool first) {
  auto worker = worker_;
  jobs_.submit(
      [worker, run, first](const JobContext&) {
        Result r;
        try {
          if (first) {
            ink::EnvironmentOptions opt;
            opt.planner = run->settings.planner;
            if (run->settings.depthNoise) opt.depth_noise = {0.0002, 0.0008};
            worker->env = std::make_unique<ink::Environment>(opt);
            const ink::Observation o = worker->env->reset(run->scene, run->settings.seed);
            r.reset = true;
            r.info.drawn = worker->env->drawn_at_reset();  // inverted, one step: circuit A
            r.observation = std::make_shared<const ink::FusedHeightmap>(o.heightmap);
          } else if (worker->env) {
            auto& env = *worker->env;
            const int k = env.steps_taken();
            bool have = false;
            if (run->external) {
              have = true;
              r.action = *run->external;
            } else if (run->fromFile) {
              have = k < static_cast<int>(run->actions.size());
              if (have) r.action = run->actions[k];
            } else {
              have = env.oracle_action(&r.action);
            }
            if (!have) {
              r.error = run->fromFile ? "the action list has no action left"
                                      : "the oracle has no step left";
            } else {
              const ink::StepResult s = env.step(r.action);
              r.stepped = true;
              r.info = s.info;
              r.done = s.done;
              r.reward = s.done ? s.reward : 0;
              r.observation = std::make_shared<const ink::FusedHeightmap>(s.observation.heightmap);
            }
          } else {
            r.error = "no episode: press Reset";
          }
          if (worker->env) {
            r.steps = worker->env->steps_taken();
            r.total = worker->env->episode_steps();
            r.done = r.done || r.steps >= r.total;
            r.scene = worker->env->scene();
          }
        } catch (const std::exception& e) {
          r.error = QString::fromStdString(e.what());
        }
        return r;
      },
      [this, run](const Result& r) {
        const bool more = run->all && r.error.isEmpty() && !r.done && !stopping_;
        if (more) runStep(run, false);  // the next step runs while this one is shown
        busy_ = more;
        apply(r);
      });
}

void SimulationSession::apply(const Result& r) {
  if (r.reset) {
    started_ = true;
    done_ = false;
    reward_ = 0;
  }
  steps_ = r.steps;
  total_ = r.total;
  if (r.observation) observation_ = r.observation;
  if ((r.reset && !r.info.drawn.empty()) || r.stepped) {
    SimulationRecord row;
    row.step = r.stepped ? r.info.step : -1;
    row.action = r.action;
    row.info = r.info;
    log_.push_back(std::move(row));
  }
  if (r.done && r.stepped) {
    done_ = true;
    reward_ = r.reward;
  }
  const bool world = !r.scene.electrodes.bars.empty() && (r.reset || r.stepped);
  if (world) {
    final_ = r.scene;
    hasFinal_ = true;
  }
  // The status first, the signals after: observers of changed() see the observation.
  statusError_ = !r.error.isEmpty();
  if (statusError_)
    status_ = r.error;
  else if (done_)
    status_ = QString("episode done: %1 of %2 steps, total reward %3")
                  .arg(steps_)
                  .arg(total_)
                  .arg(reward_, 0, 'f', 3);
  else if (busy_)
    status_ = QString("%1 of %2 steps taken; step %3 running\u2026")
                  .arg(steps_)
                  .arg(total_)
                  .arg(steps_ + 1);
  else
    status_ = QString("%1 of %2 steps taken").arg(steps_).arg(total_);
  if (statusError_) emit message(r.error);
  if (world) emit worldUpdated(final_, r.info);
  if (r.observation) emit observed(*observation_, steps_);
  emit changed();
}

}  // namespace ink::widgets
