#pragma once
// Small OpenGL 3.3 core helpers of the 3D view: interleaved vertex arrays (position, normal,
// colour) built from core's geometry (terrain grid, TriangleMesh, ink polylines as tubes) and a
// GPU mesh that owns its VAO/VBO. Geometry building is plain C++ (no GL context needed).

#include <QOpenGLBuffer>
#include <QOpenGLVertexArrayObject>
#include <vector>

#include "core/perception/triangle_mesh.h"
#include "core/scene/scene.h"
#include "core/terrain/terrain.h"

class QOpenGLExtraFunctions;

namespace ink::widgets {

/// One vertex: position (m), normal, colour (0..1).
struct GlVertex {
  float p[3];
  float n[3];
  float c[3];
};

/// Triangles (3 vertices each, or indexed) ready to upload.
struct GlGeometry {
  std::vector<GlVertex> vertices;
  std::vector<unsigned> indices;  ///< empty: vertices are a triangle list
};

/// The terrain as a lit grid, one vertex per pixel centre (cols x rows), coloured by label
/// (table, forbidden zone, waste zone, electrode bars in the scene's colours), smooth normals.
GlGeometry terrain_geometry(const Terrain& terrain, const Scene& scene);
/// A flat-shaded copy of a core triangle mesh (face normals).
GlGeometry mesh_geometry(const TriangleMesh& mesh);
/// A tube of `radius` along a 3D polyline, raised by `radius` so that it lies on the surface
/// the points are on; `sides` facets. Ring k of the tube is at point k, so the first
/// tube_index_count(k) indices draw the tube up to point k.
GlGeometry tube_geometry(const std::vector<Vec3>& points, double radius, Color color,
                         int sides = 8);
/// Index count that draws a tube_geometry() up to point `k` (k >= 1).
int tube_index_count(int k, int sides = 8);

/// A mesh on the GPU. create() and draw() need the widget's context current.
class GlMesh {
 public:
  /// Uploads (replacing what was there).
  void create(const GlGeometry& g);
  /// Draws `count` indices (or vertices), all when negative.
  void draw(QOpenGLExtraFunctions* f, int count = -1);
  /// Frees the GPU objects.
  void destroy();
  /// True once created with at least one triangle.
  bool valid() const { return size_ > 0; }

 private:
  QOpenGLVertexArrayObject vao_;
  QOpenGLBuffer vbo_{QOpenGLBuffer::VertexBuffer};
  QOpenGLBuffer ibo_{QOpenGLBuffer::IndexBuffer};
  int size_ = 0;
  bool indexed_ = false;
};

}  // namespace ink::widgets
