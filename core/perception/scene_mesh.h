#pragma once
// Triangle meshes of a scene spec, shared by the renderer and the physics world:
// table, electrode bars, forbidden/waste zones (flat coloured patches), ink strokes (thin dark
// strips) and the objects (cuboid, triangular prism, ramp).

#include <vector>

#include <Eigen/Geometry>

#include "core/perception/triangle_mesh.h"
#include "core/scene/scene.h"

namespace ink {

/// Table top colour, and how far the table extends beyond the workspace on every side.
constexpr Color kTableColor{228, 220, 200};
constexpr double kTableMargin = 0.15;
/// Patches (zones) and ink lie this far above the surface below them, so they win the
/// z-buffer without changing the measured height noticeably.
constexpr double kPatchLift = 0.0001;
constexpr double kInkLift = 0.0002;
/// Colour of ink as rendered (graphene ink is black).
constexpr Color kInkColor{20, 20, 22};

/// Corner points of an object's convex solid in its local frame (origin at the centre of
/// its footprint, on its base; local x is the ridge / travel axis). Every kind is convex:
/// the ramp's entry slope, deck and exit slope form a convex trapezoid profile.
std::vector<Eigen::Vector3d> object_hull_points(const Object& o);
/// Mesh of an object in its local frame.
TriangleMesh build_object_mesh(const Object& o);
/// Pose of an object's local frame in the world, as the spec places it.
Eigen::Isometry3d object_pose(const Object& o);
/// Everything that does not move: table, bars, zones, waste zone.
TriangleMesh build_static_mesh(const Scene& scene);
/// An ink stroke as a thin strip following its 3D points (lifted by kInkLift).
TriangleMesh build_stroke_mesh(const InkStroke& stroke);
/// The whole scene as the spec places it (statics + strokes + objects).
TriangleMesh build_scene_mesh(const Scene& scene);

}  // namespace ink
