#include "core/sim/observer.h"

#include "core/perception/scene_mesh.h"

namespace ink {

Observer::Observer(std::vector<Camera> cameras, Workspace workspace, DepthNoise noise)
    : fusion_(std::move(cameras), std::move(workspace)), noise_(noise) {}

Observation Observer::observe(const SimWorld& world, std::uint64_t seed, bool with_arm) const {
  return observe_mesh(world.render_mesh(with_arm), seed);
}

Observation Observer::observe(const Scene& scene, std::uint64_t seed) const {
  return observe_mesh(build_scene_mesh(scene), seed);
}

Observation Observer::observe_mesh(const TriangleMesh& mesh, std::uint64_t seed) const {
  Observation o;
  o.images.resize(fusion_.cameras().size());
  for (std::size_t i = 0; i < o.images.size(); ++i) {
    rasterizer_.render(mesh, fusion_.cameras()[i], &o.images[i]);
    apply_depth_noise(noise_, seed * 7919 + i, &o.images[i]);
  }
  o.heightmap = fusion_.fuse(o.images);
  return o;
}

}  // namespace ink
