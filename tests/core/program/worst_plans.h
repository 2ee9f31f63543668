#pragma once
// The heaviest plan files within the documented limits (core/program/plan_io.h, scene_io.h),
// shared by the limits test and the benchmark. Deterministic: a fixed linear congruential
// sequence, no library distribution.

#include <cmath>
#include <cstdint>
#include <string>

#include "core/program/plan_io.h"
#include "core/scene/scene_io.h"

namespace inktest {

/// Deterministic numbers in [0, 1).
struct Lcg {
  std::uint64_t s;
  double next() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  }
};

/// Which worst case.
enum class Worst {
  Moves,    ///< 10,000 pick/place steps over 1,000 objects on the default table
  Strokes,  ///< 5,000 moves alternating with 5,000 strokes (all the stroke points and length the
            ///< limits allow) on the largest workspace the scene limits allow (kMaxRasterSide
            ///< pixels per side, 2.56 x 2.56 m at 2.5 mm) under 1,000 overlapping objects of a
            ///< fifth of its side each
};

/// The plan as file text.
inline std::string worst_plan_text(Worst w) {
  Lcg r{12345};
  ink::DrawingPlan p;
  p.name = w == Worst::Moves ? "worst: moves" : "worst: strokes";
  p.scene = ink::make_empty_scene(false);
  const bool big = w == Worst::Strokes;
  // The largest workspace: side L (the geometry below is given in units of L).
  const double L = big ? ink::kMaxRasterSide * p.scene.workspace.resolution : 1.0;
  if (big) {
    p.scene.workspace.size_x = p.scene.workspace.size_y = L;
    p.scene.electrodes.bars = ink::default_electrodes(p.scene.workspace, false);
    p.scene.robot.base = {L / 2, L / 2, 0.0};
    p.scene.robot.reach = L;
  }
  const double wx = p.scene.workspace.size_x, wy = p.scene.workspace.size_y;
  const double size = big ? 0.2 * L : 0.01;
  for (std::size_t i = 0; i < ink::kMaxItems; ++i) {
    ink::Object o;
    o.id = "o" + std::to_string(i);
    if (big)
      o.pose = {(0.15 + 0.7 * r.next()) * L, (0.15 + 0.7 * r.next()) * L, 6.28 * r.next()};
    else
      o.pose = {0.05 + 0.70 * (i % 40) / 39.0, 0.05 + 0.50 * (i / 40) / 24.0, 0};
    o.size = {size, size, big ? 0.01 + 0.2 * r.next() : 0.01};
    p.scene.objects.push_back(o);
  }
  const std::size_t n = ink::kMaxPlanSteps;
  const std::size_t strokes = big ? n / 2 : 0;
  const std::size_t per_stroke = strokes ? ink::kMaxPlanPoints / strokes : 0;
  const double stroke_len = strokes ? 0.9999 * ink::kMaxPlanStrokeLength / strokes : 0;
  for (std::size_t i = 0; i < n; ++i) {
    ink::PlanStep s;
    if (big && i % 2 == 1) {
      s.kind = ink::PlanStep::Kind::Stroke;
      s.stroke.circuit = i % 4 == 1 ? "A" : "B";
      s.stroke.speed = 0.02;
      s.stroke.flow = 0.5;
      const double x = (0.1 + 0.8 * r.next()) * L, y = (0.1 + 0.8 * r.next()) * L,
                   a = 6.28 * r.next();
      for (std::size_t k = 0; k < per_stroke; ++k) {
        const double u = stroke_len * k / (per_stroke - 1);
        s.stroke.points.push_back({x + u * std::cos(a), y + u * std::sin(a), 2.0});
      }
    } else {
      s.kind = ink::PlanStep::Kind::PickPlace;
      const ink::Object& o = p.scene.objects[static_cast<std::size_t>(r.next() * ink::kMaxItems)];
      s.pick_place.object = o.id;
      s.pick_place.pick = o.pose;  // approximate: the check is the cost, not the meaning
      s.pick_place.place = {big ? (0.1 + 0.8 * r.next()) * L : 0.05 + 0.70 * r.next(),
                            big ? (0.1 + 0.8 * r.next()) * L : 0.05 + 0.50 * r.next(),
                            6.28 * r.next()};
    }
    p.steps.push_back(s);
  }
  (void)wx;
  (void)wy;
  return ink::serialize_plan(p);
}

}  // namespace inktest
