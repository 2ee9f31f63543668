#include "core/planning/palette.h"

#include <algorithm>
#include <cmath>

namespace ink {

namespace {

struct Rgb {
  double r, g, b;
};

Rgb mix(Rgb a, Rgb b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

Rgb8 bytes(Rgb c) {
  auto q = [](double v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
  };
  return {q(c.r), q(c.g), q(c.b)};
}

// The height ramp over [0, 1].
Rgb ramp(double t) {
  static const Rgb stops[] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(t, 0.0, 1.0) * 4;
  const int k = std::min(3, static_cast<int>(t));
  return mix(stops[k], stops[k + 1], t - k);
}

constexpr Rgb kTable{236, 232, 222}, kForbidden{140, 90, 50}, kInk{25, 25, 25},
    kWaste{185, 205, 240};

}  // namespace

Rgb8 height_ramp_color(double h, double max_height) {
  return bytes(ramp(max_height > 0 ? h / max_height : 0.0));
}

void heat_color(double v, std::uint8_t* rgb) {
  v = std::clamp(v, 0.0, 1.0);
  rgb[0] = static_cast<std::uint8_t>(std::lround(255 * std::min(1.0, 3 * v)));
  rgb[1] = static_cast<std::uint8_t>(std::lround(255 * std::clamp(3 * v - 1, 0.0, 1.0)));
  rgb[2] = static_cast<std::uint8_t>(std::lround(255 * std::clamp(3 * v - 2, 0.0, 1.0)));
}

Rgb8 diverging_color(double t) {
  t = std::clamp(t, -1.0, 1.0);
  const auto a = static_cast<std::uint8_t>(std::lround(255 * (1 - std::abs(t))));
  return t < 0 ? Rgb8{a, a, 255} : Rgb8{255, a, a};
}

Rgb8 circuit_color(CircuitId circuit) {
  return circuit == CircuitId::A ? Rgb8{220, 30, 30} : Rgb8{30, 90, 230};
}

Rgb8 terrain_color(const Scene& scene, const Terrain& t, int i) {
  const double h = t.height[i];
  Rgb col{};
  switch (t.label[i]) {
    case Label::Table:
      col = kTable;
      break;
    case Label::Obstacle:
      col = ramp(h / 0.06);
      break;
    case Label::Ramp:
      col = mix({250, 200, 80}, {255, 240, 170}, std::clamp(h / 0.015, 0.0, 1.0));
      break;
    case Label::Forbidden:
      col = kForbidden;
      break;
    case Label::Ink:
      col = kInk;
      break;
    case Label::Electrode: {
      const int bar = t.electrode[i];
      const Color ec = bar >= 0 && bar < static_cast<int>(scene.electrodes.bars.size())
                           ? scene.electrodes.bars[bar].color
                           : Color{190, 190, 30};
      col = {double(ec.r), double(ec.g), double(ec.b)};
      break;
    }
    case Label::Waste:
      col = kWaste;
      break;
  }
  // Covered forbidden zones and covered ink show through as a tint.
  if (t.forbidden[i] && t.label[i] != Label::Forbidden) col = mix(col, kForbidden, 0.35);
  if (t.label[i] != Label::Ink && (!std::isnan(t.ink_z[0][i]) || !std::isnan(t.ink_z[1][i])))
    col = mix(col, kInk, 0.5);
  return bytes(col);
}

Rgb8 cost_color(const CostMap& map, int i) {
  return !map.free(i) ? Rgb8{70, 20, 20} : map.flat(i) ? Rgb8{235, 245, 235} : Rgb8{240, 200, 60};
}

}  // namespace ink
