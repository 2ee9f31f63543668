// Path quality of the fast planners against the reference (dense-lattice A*), on the shipped
// scenes and on generated ones, before and after their expert rearrangement.
//
// The reference searches every lattice move up to 8 px; its excess over the continuous optimum
// in free space is bounded by the lattice error (about 0.2 %), so the true optimum lies in
// [ref / (1 + err), ref]. Any-angle <= 1.01 * optimum is then guaranteed by
// any <= 1.005 * ref / (1 + err).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "core/planning/circuit_planner.h"
#include "core/planning/cost_map.h"
#include "core/planning/episode.h"
#include "core/planning/surface_path.h"
#include "core/scene/scene_io.h"
#include "core/scene/task_generator.h"
#include "tests/core/planning/random_scenes.h"

namespace ink {
namespace {

/// The largest any-angle length over ref / (1 + err) seen, and where.
struct Worst {
  double ratio = 0;
  std::string where;
};

/// Any-angle may be this much over the optimum's upper bound ref / (1 + err).
constexpr double kTolerance = 1.005;

/// Plans A then B (A painted as ink) with all three planners and checks any-angle against the
/// reference; returns how many circuits were compared.
int compare_with_reference(const Scene& s, const std::string& what, Worst* worst = nullptr,
                           bool with_paper = true) {
  const double err = reference_lattice_error();
  int compared = 0;
  Scene on = s;  // B with A's ink, as plan_scene() plans it
  Terrain t = build_terrain(s);
  for (CircuitId c : {CircuitId::A, CircuitId::B}) {
    const CostMap m(on, t, c);
    const PathSearch any = find_path(m, PlannerKind::AnyAngle);
    const PathSearch ref = find_path(m, PlannerKind::Reference);
    const bool found = ref.status == PathSearch::Status::Found;
    EXPECT_EQ(any.status == PathSearch::Status::Found, found) << what;
    if (with_paper) {
      const PathSearch paper = find_path(m, PlannerKind::Paper);
      EXPECT_EQ(paper.status == PathSearch::Status::Found, found) << what;
      if (found && any.status == PathSearch::Status::Found) {
        EXPECT_GE(polyline_length(path_polyline(m, paper)),
                  polyline_length(path_polyline(m, any)) * 0.999)
            << what;
      }
    }
    if (!found || any.status != PathSearch::Status::Found) continue;
    const double la = polyline_length(path_polyline(m, any));
    const double lr = polyline_length(path_polyline(m, ref));
    EXPECT_LE(la, kTolerance * lr / (1 + err)) << what << " circuit " << to_string(c);
    if (worst && la / (lr / (1 + err)) > worst->ratio) {
      worst->ratio = la / (lr / (1 + err));
      worst->where = what + " circuit " + to_string(c) + ": any-angle " + std::to_string(la) +
                     " m, reference " + std::to_string(lr) + " m";
    }
    ++compared;
    on.strokes.push_back(InkStroke{c, s.ink.width, path_polyline(m, any), ""});
    paint_ink(t, on.strokes.back());
  }
  return compared;
}

TEST(PlannerQuality, AnyAngleIsWithinOnePercentOfTheReferenceOnShippedScenes) {
  EXPECT_LT(reference_lattice_error(), 0.003);
  int compared = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(INK_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".json") continue;
    compared += compare_with_reference(load_scene(entry.path().string()), entry.path().string());
  }
  EXPECT_GE(compared, 8);
}

TEST(PlannerQuality, AnyAngleIsWithinOnePercentOfTheReferenceOnGeneratedScenes) {
  const EpisodeScorer scorer = [](const Scene& s, const std::vector<OracleAction>& a) {
    return run_episode(s, a, PlannerKind::AnyAngle).total_reward;
  };
  std::vector<std::pair<std::string, std::uint64_t>> cases;
  for (const std::string& task : paper_task_names())
    for (std::uint64_t seed = 2; seed <= 4; ++seed) cases.emplace_back(task, seed);
  // Scenes where an earlier version was more than 1 % longer than the reference: the lattice
  // picked the wrong side of an obstacle and the check found a copy of the path instead of the
  // other side (204, 215), or pulling kept a bend (228).
  for (std::uint64_t seed : {204, 215, 228}) cases.emplace_back("all-in-one", seed);
  int compared = 0;
  for (const auto& [task, seed] : cases) {
    const Scene before = generate_task(task, seed, scorer).scene;
    Scene after = before;
    for (const auto& a : before.task.oracle) after = apply_action(after, a);
    const std::string what = task + " seed " + std::to_string(seed);
    compared += compare_with_reference(before, what + " before");
    compared += compare_with_reference(after, what + " after");
  }
  EXPECT_GE(compared, 66);
}

// Random boxes, prisms, ramps and zones (tests/core/planning/random_scenes.h). The CI runs 60
// scenes; the full set is
//   INK_RANDOM_SCENES=1000 build/tests/core/test_planner_quality --gtest_filter='*Random*'
// which prints the worst circuit.
TEST(PlannerQuality, AnyAngleIsWithinHalfAPercentOfTheOptimumOnRandomScenes) {
  const char* env = std::getenv("INK_RANDOM_SCENES");
  const int count = env ? std::atoi(env) : 60;
  Worst worst;
  int compared = 0;
  for (int k = 0; k < count; ++k)
    compared += compare_with_reference(testing::random_scene(1, k),
                                       "random scene " + std::to_string(k), &worst, false);
  std::cout << "random scenes: " << count << ", circuits compared: " << compared
            << ", worst any-angle / (ref / (1 + err)): " << worst.ratio << " (" << worst.where
            << ")\n";
  EXPECT_GE(compared, count / 2);
}

}  // namespace
}  // namespace ink
