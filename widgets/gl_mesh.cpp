#include "widgets/gl_mesh.h"

#include <QOpenGLExtraFunctions>
#include <cmath>

#include "core/perception/scene_mesh.h"

namespace ink::widgets {

namespace {

void rgb(Color c, float* out) {
  out[0] = c.r / 255.0f;
  out[1] = c.g / 255.0f;
  out[2] = c.b / 255.0f;
}

}  // namespace

GlGeometry terrain_geometry(const Terrain& t, const Scene& scene) {
  GlGeometry g;
  const int cols = t.cols(), rows = t.rows();
  if (cols < 2 || rows < 2) return g;
  g.vertices.resize(static_cast<std::size_t>(cols) * rows);
  const Color zone = scene.zones.empty() ? Color{140, 90, 50} : scene.zones.front().color;
  const Color waste = scene.waste ? scene.waste->color : Color{70, 110, 220};
  const double res = t.resolution();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const int i = t.index(c, r);
      GlVertex& v = g.vertices[static_cast<std::size_t>(i)];
      const Vec2 p = t.center(c, r);
      v.p[0] = float(p.x);
      v.p[1] = float(p.y);
      v.p[2] = t.height[i];
      // Central differences for the normal.
      const int c0 = std::max(0, c - 1), c1 = std::min(cols - 1, c + 1);
      const int r0 = std::max(0, r - 1), r1 = std::min(rows - 1, r + 1);
      const double dzdx = (t.height[t.index(c1, r)] - t.height[t.index(c0, r)]) / ((c1 - c0) * res);
      const double dzdy = (t.height[t.index(c, r1)] - t.height[t.index(c, r0)]) / ((r1 - r0) * res);
      const double len = std::sqrt(dzdx * dzdx + dzdy * dzdy + 1);
      v.n[0] = float(-dzdx / len);
      v.n[1] = float(-dzdy / len);
      v.n[2] = float(1 / len);
      Color col = kTableColor;
      switch (t.label[i]) {
        case Label::Forbidden:
          col = zone;
          break;
        case Label::Waste:
          col = waste;
          break;
        case Label::Electrode: {
          const int e = t.electrode[i];
          if (e >= 0 && e < int(scene.electrodes.bars.size())) {
            const Electrode& bar = scene.electrodes.bars[std::size_t(e)];
            col = bar.color;
            // Polarity marks: positive bars warmer, negative cooler.
            if (bar.polarity == Polarity::Positive)
              col = {std::uint8_t(std::min(255, col.r + 40)), col.g, std::uint8_t(col.b / 2)};
            else
              col = {std::uint8_t(col.r / 2), col.g, std::uint8_t(std::min(255, col.b + 40))};
          }
          break;
        }
        default:
          break;
      }
      // Forbidden zones under something still show faintly (the zone is there).
      if (t.forbidden[i] && t.label[i] != Label::Forbidden)
        col = {std::uint8_t((col.r + zone.r) / 2), std::uint8_t((col.g + zone.g) / 2),
               std::uint8_t((col.b + zone.b) / 2)};
      rgb(col, v.c);
    }
  // Cells whose four corners share height and colour are merged into one quad per run along
  // the row (the table, zones and bars are flat): the same surface with a few thousand
  // triangles instead of 150,000, which is what keeps llvmpipe at an interactive frame rate.
  const std::vector<GlVertex> grid = std::move(g.vertices);
  g.vertices.clear();
  auto same = [&](const GlVertex& a, const GlVertex& b) {
    return a.p[2] == b.p[2] && a.c[0] == b.c[0] && a.c[1] == b.c[1] && a.c[2] == b.c[2];
  };
  auto flat = [&](int c, int r) {
    const GlVertex& a = grid[std::size_t(t.index(c, r))];
    return same(a, grid[std::size_t(t.index(c + 1, r))]) &&
           same(a, grid[std::size_t(t.index(c, r + 1))]) &&
           same(a, grid[std::size_t(t.index(c + 1, r + 1))]);
  };
  auto quad = [&](const GlVertex& a, const GlVertex& b, const GlVertex& e, const GlVertex& d) {
    const unsigned base = unsigned(g.vertices.size());
    g.vertices.insert(g.vertices.end(), {a, b, e, d});
    g.indices.insert(g.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  };
  for (int r = 0; r + 1 < rows; ++r) {
    int c = 0;
    while (c + 1 < cols) {
      if (!flat(c, r)) {
        quad(grid[std::size_t(t.index(c, r))], grid[std::size_t(t.index(c + 1, r))],
             grid[std::size_t(t.index(c + 1, r + 1))], grid[std::size_t(t.index(c, r + 1))]);
        ++c;
        continue;
      }
      const GlVertex& first = grid[std::size_t(t.index(c, r))];
      int e = c + 1;
      while (e + 1 < cols && flat(e, r) && same(first, grid[std::size_t(t.index(e, r))])) ++e;
      GlVertex v[4] = {first, grid[std::size_t(t.index(e, r))],
                       grid[std::size_t(t.index(e, r + 1))], grid[std::size_t(t.index(c, r + 1))]};
      for (GlVertex& x : v) x.n[0] = 0, x.n[1] = 0, x.n[2] = 1;
      quad(v[0], v[1], v[2], v[3]);
      c = e;
    }
  }
  return g;
}

GlGeometry mesh_geometry(const TriangleMesh& m) {
  GlGeometry g;
  g.vertices.reserve(m.vertices().size());
  for (std::size_t t = 0; t < m.size(); ++t) {
    const Eigen::Vector3f& a = m.vertices()[3 * t];
    const Eigen::Vector3f& b = m.vertices()[3 * t + 1];
    const Eigen::Vector3f& c = m.vertices()[3 * t + 2];
    Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() > 0) n.normalize();
    for (const Eigen::Vector3f* p : {&a, &b, &c}) {
      GlVertex v;
      for (int k = 0; k < 3; ++k) v.p[k] = (*p)[k], v.n[k] = n[k];
      rgb(m.colors()[t], v.c);
      g.vertices.push_back(v);
    }
  }
  return g;
}

GlGeometry tube_geometry(const std::vector<Vec3>& pts, double radius, Color color, int sides) {
  GlGeometry g;
  if (pts.size() < 2) return g;
  float col[3];
  rgb(color, col);
  const std::size_t n = pts.size();
  for (std::size_t k = 0; k < n; ++k) {
    // Direction: average of the neighbouring segments (horizontal frame per ring).
    const Vec3& p0 = pts[k == 0 ? 0 : k - 1];
    const Vec3& p1 = pts[k + 1 < n ? k + 1 : n - 1];
    Eigen::Vector3d d(p1.x - p0.x, p1.y - p0.y, p1.z - p0.z);
    if (d.norm() < 1e-12) d = Eigen::Vector3d::UnitX();
    d.normalize();
    Eigen::Vector3d side = d.cross(Eigen::Vector3d::UnitZ());
    if (side.norm() < 1e-6) side = Eigen::Vector3d::UnitY();
    side.normalize();
    const Eigen::Vector3d up = side.cross(d).normalized();
    const Eigen::Vector3d c(pts[k].x, pts[k].y, pts[k].z + radius);
    for (int s = 0; s < sides; ++s) {
      const double a = 2 * M_PI * s / sides;
      const Eigen::Vector3d nrm = std::cos(a) * side + std::sin(a) * up;
      const Eigen::Vector3d p = c + radius * nrm;
      GlVertex v;
      for (int i = 0; i < 3; ++i) v.p[i] = float(p[i]), v.n[i] = float(nrm[i]), v.c[i] = col[i];
      g.vertices.push_back(v);
    }
  }
  for (std::size_t k = 0; k + 1 < n; ++k)
    for (int s = 0; s < sides; ++s) {
      const unsigned a = unsigned(k * sides + s), b = unsigned(k * sides + (s + 1) % sides);
      const unsigned c = a + unsigned(sides), d = b + unsigned(sides);
      g.indices.insert(g.indices.end(), {a, c, b, b, c, d});
    }
  return g;
}

int tube_index_count(int k, int sides) {
  return std::max(0, k - 1) * sides * 6;
}

void GlMesh::create(const GlGeometry& g) {
  destroy();
  if (!vao_.isCreated()) vao_.create();
  vao_.bind();
  vbo_.create();
  vbo_.bind();
  vbo_.allocate(g.vertices.data(), int(g.vertices.size() * sizeof(GlVertex)));
  auto* f = QOpenGLContext::currentContext()->extraFunctions();
  for (int a = 0; a < 3; ++a) {
    f->glEnableVertexAttribArray(GLuint(a));
    f->glVertexAttribPointer(GLuint(a), 3, GL_FLOAT, GL_FALSE, sizeof(GlVertex),
                             reinterpret_cast<void*>(sizeof(float) * 3 * a));
  }
  indexed_ = !g.indices.empty();
  if (indexed_) {
    ibo_.create();
    ibo_.bind();
    ibo_.allocate(g.indices.data(), int(g.indices.size() * sizeof(unsigned)));
    size_ = int(g.indices.size());
  } else {
    size_ = int(g.vertices.size());
  }
  vao_.release();
}

void GlMesh::draw(QOpenGLExtraFunctions* f, int count) {
  if (size_ <= 0) return;
  const int n = count < 0 ? size_ : std::min(count, size_);
  if (n <= 0) return;
  vao_.bind();
  if (indexed_)
    f->glDrawElements(GL_TRIANGLES, n, GL_UNSIGNED_INT, nullptr);
  else
    f->glDrawArrays(GL_TRIANGLES, 0, n);
  vao_.release();
}

void GlMesh::destroy() {
  if (vbo_.isCreated()) vbo_.destroy();
  if (ibo_.isCreated()) ibo_.destroy();
  if (vao_.isCreated()) vao_.destroy();
  size_ = 0;
}

}  // namespace ink::widgets
