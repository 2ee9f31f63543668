#pragma once
// The Policy tab's agent loop in the shared SimulationSession: asked for n steps, it starts
// an episode of the document's scene when none runs, then executes each decision the tab hands
// it (the policy's action on the simulation's latest observation) with
// SimulationSession::stepWith, until the steps are taken or the episode is done. It records the
// actions it executed (for "Use as plan"), notices steps it did not take (the Simulation tab's
// own buttons) and the final reward.

#include <QObject>
#include <QPointer>
#include <optional>
#include <vector>

#include "core/scene/action_list.h"

namespace ink::widgets {

class SceneDocument;
class SimulationSession;

class PolicyEpisode : public QObject {
  Q_OBJECT
 public:
  PolicyEpisode(SimulationSession* sim, SceneDocument* doc, QObject* parent = nullptr);

  /// Asks for up to `n` steps (resetting the simulation when no episode runs); false with the
  /// reason when it cannot start (no simulation, busy, an invalid scene).
  bool start(int n, QString* why);
  /// No further steps after the running one.
  void stop();
  /// The policy's decision on the simulation's latest observation: executed when steps are
  /// wanted.
  void decided(const ink::Action& action);
  /// Steps are wanted or one runs.
  bool active() const { return pending_ > 0 || awaiting_; }
  /// Actions this loop executed since the episode's reset.
  const std::vector<ink::Action>& actions() const { return actions_; }
  /// Why these actions are no plan of the current document ("" when they are).
  QString planProblem() const;
  /// The final reward of an episode this loop ended.
  std::optional<double> finalReward() const { return reward_; }

 signals:
  /// Text for the tab's episode line (progress, the final reward, a failure).
  void progress(const QString& text, bool error);
  /// The episode ended on a step of this loop.
  void finished(double reward);
  /// Active or not any more (buttons).
  void changed();

 private:
  void observed(int step);
  void progressed();
  QPointer<SimulationSession> sim_;
  QPointer<SceneDocument> doc_;
  int pending_ = 0;
  bool awaiting_ = false, foreign_ = false;
  ink::Action stepped_;
  std::vector<ink::Action> actions_;
  quint64 revision_ = 0;
  std::optional<double> reward_;
};

}  // namespace ink::widgets
