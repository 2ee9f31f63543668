#include "core/perception/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ink {
namespace {

struct ScreenVertex {
  float u, v, inv_z;
};

struct ClipVertex {
  Eigen::Vector3f p;  // camera frame
};

}  // namespace

Rasterizer::Rasterizer(double near, Color background) : near_(near), background_(background) {}

RgbdImage Rasterizer::render(const TriangleMesh& mesh, const Camera& camera) const {
  RgbdImage img;
  render(mesh, camera, &img);
  return img;
}

void Rasterizer::render(const TriangleMesh& mesh, const Camera& camera, RgbdImage* out) const {
  const CameraIntrinsics& k = camera.intrinsics();
  const int W = k.width, H = k.height;
  out->resize(W, H);
  std::vector<float> zbuf(static_cast<std::size_t>(W) * H, 0.0f);  // 1/z, 0 = empty
  for (int i = 0; i < W * H; ++i) {
    out->rgb[3 * i] = background_.r;
    out->rgb[3 * i + 1] = background_.g;
    out->rgb[3 * i + 2] = background_.b;
  }
  const Eigen::Matrix3f R = camera.camera_from_world().linear().cast<float>();
  const Eigen::Vector3f t = camera.camera_from_world().translation().cast<float>();
  const Eigen::Vector3f light = Eigen::Vector3f(0.3f, 0.2f, 1.0f).normalized();
  const float fx = static_cast<float>(k.fx), fy = static_cast<float>(k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  const float znear = static_cast<float>(near_);
  const auto& V = mesh.vertices();
  const auto& C = mesh.colors();

  std::vector<Eigen::Vector3f> poly, clipped;
  for (std::size_t tri = 0; tri < C.size(); ++tri) {
    const Eigen::Vector3f& a = V[3 * tri];
    const Eigen::Vector3f& b = V[3 * tri + 1];
    const Eigen::Vector3f& c = V[3 * tri + 2];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    const float nn = n.norm();
    if (nn < 1e-12f) continue;
    const float lambert = std::max(0.0f, n.dot(light) / nn);
    const float shade = 0.6f + 0.4f * lambert;
    const std::uint8_t r = static_cast<std::uint8_t>(std::min(255.0f, C[tri].r * shade + 0.5f));
    const std::uint8_t g = static_cast<std::uint8_t>(std::min(255.0f, C[tri].g * shade + 0.5f));
    const std::uint8_t bl = static_cast<std::uint8_t>(std::min(255.0f, C[tri].b * shade + 0.5f));

    poly = {R * a + t, R * b + t, R * c + t};
    if (poly[0].z() < znear || poly[1].z() < znear || poly[2].z() < znear) {
      // Sutherland-Hodgman against z = near.
      clipped.clear();
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Eigen::Vector3f& p = poly[i];
        const Eigen::Vector3f& q = poly[(i + 1) % poly.size()];
        const bool pin = p.z() >= znear, qin = q.z() >= znear;
        if (pin) clipped.push_back(p);
        if (pin != qin) clipped.push_back(p + (q - p) * ((znear - p.z()) / (q.z() - p.z())));
      }
      poly.swap(clipped);
      if (poly.size() < 3) continue;
    }
    ScreenVertex sv[4];
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const float iz = 1.0f / poly[i].z();
      sv[i] = {fx * poly[i].x() * iz + cx, fy * poly[i].y() * iz + cy, iz};
    }
    for (std::size_t f = 1; f + 1 < poly.size(); ++f) {
      const ScreenVertex &p0 = sv[0], &p1 = sv[f], &p2 = sv[f + 1];
      const float area = (p1.u - p0.u) * (p2.v - p0.v) - (p1.v - p0.v) * (p2.u - p0.u);
      if (std::abs(area) < 1e-9f) continue;
      const int u0 = std::max(0, static_cast<int>(std::ceil(std::min({p0.u, p1.u, p2.u}))));
      const int u1 = std::min(W - 1, static_cast<int>(std::floor(std::max({p0.u, p1.u, p2.u}))));
      const int v0 = std::max(0, static_cast<int>(std::ceil(std::min({p0.v, p1.v, p2.v}))));
      const int v1 = std::min(H - 1, static_cast<int>(std::floor(std::max({p0.v, p1.v, p2.v}))));
      if (u0 > u1 || v0 > v1) continue;
      // Edge functions e_i(u, v) = A_i (u - u0) + B_i (v - v0) + C_i, normalised to barycentric
      // weights and set up in double relative to the bounding-box corner: in absolute float
      // coordinates C_i loses ~1e-3 px^2, which wrecks the weights of sub-pixel slivers.
      const double du0 = u0, dv0 = v0;
      const double inv_area =
          1.0 / ((static_cast<double>(p1.u) - p0.u) * (static_cast<double>(p2.v) - p0.v) -
                 (static_cast<double>(p1.v) - p0.v) * (static_cast<double>(p2.u) - p0.u));
      auto edge = [&](const ScreenVertex& s, const ScreenVertex& e, double* A, double* B,
                      double* Cc) {
        const double su = s.u - du0, sv = s.v - dv0, eu = e.u - du0, ev = e.v - dv0;
        *A = (sv - ev) * inv_area;
        *B = (eu - su) * inv_area;
        *Cc = (su * ev - sv * eu) * inv_area;
      };
      double A0, B0, C0, A1, B1, C1, A2, B2, C2;
      edge(p1, p2, &A0, &B0, &C0);  // weight of p0
      edge(p2, p0, &A1, &B1, &C1);  // weight of p1
      edge(p0, p1, &A2, &B2, &C2);  // weight of p2
      const float eps = -1e-6f;
      const float fA0 = static_cast<float>(A0), fA1 = static_cast<float>(A1),
                  fA2 = static_cast<float>(A2);
      for (int v = v0; v <= v1; ++v) {
        const double dv = v - dv0;
        float w0 = static_cast<float>(B0 * dv + C0), w1 = static_cast<float>(B1 * dv + C1),
              w2 = static_cast<float>(B2 * dv + C2);
        const std::size_t row = static_cast<std::size_t>(v) * W;
        for (int u = u0; u <= u1; ++u, w0 += fA0, w1 += fA1, w2 += fA2) {
          if (w0 < eps || w1 < eps || w2 < eps) continue;
          const float iz = w0 * p0.inv_z + w1 * p1.inv_z + w2 * p2.inv_z;
          const std::size_t idx = row + u;
          if (iz <= zbuf[idx]) continue;
          zbuf[idx] = iz;
          out->rgb[3 * idx] = r;
          out->rgb[3 * idx + 1] = g;
          out->rgb[3 * idx + 2] = bl;
        }
      }
    }
  }
  for (int i = 0; i < W * H; ++i) out->depth[i] = zbuf[i] > 0 ? 1.0f / zbuf[i] : 0.0f;
}

}  // namespace ink
