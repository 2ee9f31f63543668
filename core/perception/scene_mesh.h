#pragma once
// Triangle meshes of a scene spec, shared by the renderer and the physics world:
// table, electrode bars, forbidden/waste zones (flat coloured patches), ink strokes (thin dark
// strips) and the objects (cuboid, triangular prism, ramp).

#include <functional>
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
/// Ink strips laid onto a surface are resampled at this spacing along the stroke (meters).
constexpr double kInkDrapeSpacing = 0.001;
/// Over a sloped surface ink is lifted by kInkLift plus the surface's rise over this distance
/// (the diagonal of a 2.5 mm heightmap pixel), so that it wins the fusion's highest-point test
/// in every pixel it covers, as it does on level surfaces (a 12 mm ramp slope of 45 mm:
/// 0.94 mm more).
constexpr double kInkSlopeReach = 0.0025 * 1.41421356;

/// Height of the surface that ink lies on at (x, y), given the stroke's own z there (z_hint),
/// or NaN where it lies on none it knows.
using InkSurface = std::function<double(double x, double y, double z_hint)>;
/// The surface of a set of objects for ink: the highest top within 4 mm of z_hint (the rule of
/// SimWorld::add_stroke), NaN elsewhere (ink on the table, or covered by an object).
InkSurface objects_ink_surface(std::vector<Object> objects);

/// An ink stroke as a thin strip following its 3D points (lifted by kInkLift). With a surface,
/// the strip is resampled every kInkDrapeSpacing and each of its corners is laid onto the
/// surface (lifted by kInkLift plus the local rise over kInkSlopeReach), so that it drapes over
/// deck edges and tilts with slopes instead of cutting through them.
TriangleMesh build_stroke_mesh(const InkStroke& stroke, const InkSurface& surface = {});
/// The whole scene as the spec places it (statics + strokes + objects).
TriangleMesh build_scene_mesh(const Scene& scene);

}  // namespace ink
