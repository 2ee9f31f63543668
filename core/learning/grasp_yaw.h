#pragma once
// Pick yaw for the two-finger gripper from the heightmap alone (the attention has no
// rotation). The raised region under the pick is the 8-connected set of pixels, flood-filled
// from the pick pixel (or the nearest raised pixel within 3 pixels), whose height exceeds
// the table by `raise` and differs from the pick height by less than `step`, limited to a
// disc of `radius`. Its principal axes (covariance of the pixel centres) give the yaw: the
// gripper yaw is the direction of the major (longer) axis, so the fingers close across the
// narrower side, as Environment::oracle_action does (yaw = object yaw + pi/2 when the object's
// x extent is the shorter one). The result is wrapped into (-pi/2, pi/2]; 0 when the region
// is empty or isotropic.

#include "core/perception/heightmap_fusion.h"

namespace ink {

/// Options of grasp_yaw (meters).
struct GraspYawOptions {
  double raise = 0.004;  ///< a pixel is raised when higher than this above the table
  double step = 0.02;    ///< and within this of the pick pixel's height (same object)
  double radius = 0.12;  ///< search disc around the pick point
};

/// Gripper yaw (radians) for a pick at world point (x, y) on the heightmap.
double grasp_yaw(const FusedHeightmap& map, double x, double y, const GraspYawOptions& opt = {});

}  // namespace ink
