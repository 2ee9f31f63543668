#pragma once
// Plan files: versioned JSON ("format": "inkstudio-plan", "version": 1), atomic saves, unknown
// fields kept across load + save, errors "file:field: reason". The stable hash is SHA-256 over
// a canonical serialization (sorted keys, compact, without the "approval" member).

#include <cstddef>
#include <string>

#include "core/program/drawing_plan.h"
#include "core/util/error.h"

namespace ink {

/// Limits on what a plan file may hold (a hostile file is refused before it costs much).
constexpr std::size_t kMaxPlanBytes = 64u << 20;  ///< file size
constexpr int kMaxPlanJsonDepth = 32;             ///< JSON nesting
constexpr std::size_t kMaxPlanJsonKeys = 1000;    ///< keys in one JSON object
constexpr std::size_t kMaxPlanSteps = 10000;      ///< steps
constexpr std::size_t kMaxPlanPoints = 200000;    ///< stroke points, all strokes together
constexpr double kMaxPlanStrokeLength = 200.0;    ///< meters of stroke, all strokes together

/// Parses plan JSON text (`file` names it in messages). Throws ink::Error on the first error.
DrawingPlan parse_plan(const std::string& text, const std::string& file);
/// Reads and parses a plan file.
DrawingPlan load_plan(const std::string& path);
/// Plan as formatted JSON text (unknown fields merged back).
std::string serialize_plan(const DrawingPlan& plan);
/// Writes the plan atomically. Throws ink::Error on failure.
void save_plan(const DrawingPlan& plan, const std::string& path);
/// Canonical text the hash is computed over: sorted keys, no whitespace, no "approval".
std::string canonical_plan_text(const DrawingPlan& plan);
/// Stable SHA-256 of the plan's content as 64 lowercase hex characters.
std::string plan_hash(const DrawingPlan& plan);

}  // namespace ink
