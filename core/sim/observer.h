#pragma once
// Observation of a SimWorld: the three rig cameras render the world (CPU rasterizer; the arm,
// parked outside the view, is not drawn unless asked for pictures), optional depth noise,
// fusion into heightmap+colormap.

#include <cstdint>
#include <vector>

#include "core/perception/camera.h"
#include "core/perception/depth_noise.h"
#include "core/perception/heightmap_fusion.h"
#include "core/perception/rasterizer.h"
#include "core/sim/sim_world.h"

namespace ink {

/// One observation: the camera frames and their fusion.
struct Observation {
  std::vector<RgbdImage> images;  ///< one per camera, same order as Observer::cameras()
  FusedHeightmap heightmap;       ///< 320 x 240 heightmap + colormap
};

/// Renders and fuses observations of worlds.
class Observer {
 public:
  /// Observer with the given cameras (default: the rig) and depth noise (default: none).
  explicit Observer(std::vector<Camera> cameras = default_rig_cameras(), Workspace workspace = {},
                    DepthNoise noise = {});
  /// Renders every camera and fuses. `seed` drives the depth noise (same seed, same images).
  /// `with_arm` draws the arm too (pictures; the policy's observations leave it out).
  Observation observe(const SimWorld& world, std::uint64_t seed = 0, bool with_arm = false) const;
  /// Same for a scene spec (no physics), e.g. the exact scene before simulation.
  Observation observe(const Scene& scene, std::uint64_t seed = 0) const;
  /// The cameras.
  const std::vector<Camera>& cameras() const { return fusion_.cameras(); }

 private:
  Observation observe_mesh(const TriangleMesh& mesh, std::uint64_t seed) const;
  HeightmapFusion fusion_;
  DepthNoise noise_;
  Rasterizer rasterizer_;
};

}  // namespace ink
