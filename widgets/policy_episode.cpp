#include "widgets/policy_episode.h"

#include "widgets/scene_document.h"
#include "widgets/simulation_session.h"

namespace ink::widgets {

PolicyEpisode::PolicyEpisode(SimulationSession* sim, SceneDocument* doc, QObject* parent)
    : QObject(parent), sim_(sim), doc_(doc) {
  if (!sim_) return;
  connect(sim_, &SimulationSession::observed, this,
          [this](const ink::FusedHeightmap&, int step) { observed(step); });
  connect(sim_, &SimulationSession::changed, this, &PolicyEpisode::progressed);
}

bool PolicyEpisode::start(int n, QString* why) {
  if (!sim_) return *why = "no simulation to step", false;
  if (sim_->busy() || active()) return *why = "the simulation is busy", false;
  pending_ = n;
  reward_.reset();
  if (!sim_->episodeRunning()) {
    sim_->resetEpisode();  // its observation arrives through observed(0)
    if (!sim_->busy()) {
      pending_ = 0;
      return *why = "the simulation did not start (is the scene valid?)", false;
    }
  }
  emit changed();
  return true;
}

void PolicyEpisode::stop() {
  pending_ = 0;
  emit changed();
}

void PolicyEpisode::decided(const ink::Action& action) {
  if (pending_ <= 0 || !sim_ || sim_->busy()) return;
  if (!sim_->episodeRunning()) {
    pending_ = 0;
    emit changed();
    return;
  }
  --pending_;
  awaiting_ = true;
  stepped_ = action;
  emit progress(
      QString("step %1 of %2 running\u2026").arg(sim_->stepsTaken() + 1).arg(sim_->episodeSteps()),
      false);
  sim_->stepWith(action);
  emit changed();
}

QString PolicyEpisode::planProblem() const {
  if (foreign_) return "the simulated episode has steps the policy did not take";
  if (doc_ && doc_->revision() != revision_)
    return "the scene changed since the simulated episode started";
  return {};
}

void PolicyEpisode::observed(int step) {
  if (step == 0) {
    actions_.clear();
    foreign_ = false;
    revision_ = doc_ ? doc_->revision() : 0;
  } else if (awaiting_) {
    actions_.push_back(stepped_);
    awaiting_ = false;
  } else {
    foreign_ = true;  // stepped from the Simulation tab itself
  }
  if (step > 0 && !sim_->episodeRunning()) {
    if (!foreign_ && !actions_.empty()) {
      reward_ = sim_->reward();
      emit progress(QString("<b>episode done</b>: %1 steps, total reward %2")
                        .arg(step)
                        .arg(*reward_, 0, 'f', 3),
                    false);
      emit finished(*reward_);
    }
    pending_ = 0;
  } else if (step > 0) {
    emit progress(QString("%1 of %2 steps taken").arg(step).arg(sim_->episodeSteps()), false);
  }
  emit changed();
}

void PolicyEpisode::progressed() {
  if (!sim_->busy() && awaiting_) {  // the step failed before it observed anything
    awaiting_ = false;
    pending_ = 0;
    emit progress("the simulation did not step: see the Simulation tab", true);
  }
  emit changed();
}

}  // namespace ink::widgets
