// The most expensive scenes within the documented limits (large_scenes.h) load, validate and plan
// to the end; their times are in bench_planning (large/...). Just past each limit, validation
// refuses, so these are the worst files there are.
#include <gtest/gtest.h>

#include "core/planning/circuit_planner.h"
#include "core/scene/scene_io.h"
#include "tests/core/planning/large_scenes.h"

namespace ink {
namespace {

bool has_error(const std::vector<SceneIssue>& issues) {
  for (const auto& i : issues)
    if (i.severity == SceneIssue::Severity::Error) return true;
  return false;
}

TEST(LargeScenes, TheWorstScenesWithinTheLimitsArePlanned) {
  for (testing::LargeKind kind :
       {testing::LargeKind::Objects, testing::LargeKind::RectZones,
        testing::LargeKind::PolygonZones, testing::LargeKind::Strokes, testing::LargeKind::Maze}) {
    const Scene made = testing::large_scene(kind);
    const std::string text = serialize_scene(made);
    ASSERT_LE(text.size(), kMaxSceneBytes) << to_string(kind);
    const Scene s = parse_scene(text, std::string(to_string(kind)) + ".json");  // validates
    EXPECT_FALSE(has_error(validate_scene(s))) << to_string(kind);
    const ScenePlan p = plan_scene(s, PlannerKind::AnyAngle);
    if (kind == testing::LargeKind::Maze) {
      ASSERT_TRUE(p.circuits[0].feasible) << p.circuits[0].reason;
      EXPECT_GT(p.circuits[0].length, 10 * p.circuits[0].mincost);  // through every corridor
    }
    for (const CircuitPlan& c : p.circuits)
      EXPECT_TRUE(c.feasible || !c.reason.empty()) << to_string(kind);
  }
}

TEST(LargeScenes, JustPastEachLimitValidationRefuses) {
  Scene s = testing::large_scene(testing::LargeKind::Maze);
  s.workspace.resolution = s.workspace.size_x / (kMaxRasterSide + 1);
  EXPECT_TRUE(has_error(validate_scene(s)));
  for (testing::LargeKind kind : {testing::LargeKind::Objects, testing::LargeKind::RectZones,
                                  testing::LargeKind::PolygonZones, testing::LargeKind::Strokes}) {
    s = testing::large_scene(kind, 320);
    ASSERT_FALSE(has_error(validate_scene(s))) << to_string(kind);
    switch (kind) {
      case testing::LargeKind::Objects:
        s.objects.push_back(s.objects[0]);
        s.objects.back().id = "one-more";
        break;
      case testing::LargeKind::RectZones:
        s.zones.push_back(s.zones[0]);
        break;
      case testing::LargeKind::PolygonZones:
        s.zones[0].points.push_back({0.4, 0.4});
        break;
      default:
        s.strokes[0].points.push_back({0.4, 0.4, 0});
    }
    EXPECT_TRUE(has_error(validate_scene(s))) << to_string(kind);
  }
}

}  // namespace
}  // namespace ink
