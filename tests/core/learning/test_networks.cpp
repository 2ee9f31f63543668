// Transporter networks: parameter count and shapes of ResNet43_8s, the correlation variants
// agree, rotation bins turn the right way.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/learning/policy.h"

namespace ink {
namespace {

TEST(Networks, ResNet43HasAbout9_8MParametersFor4In1Out) {
  const std::int64_t n = Policy::fcn_parameters(NetSize::ResNet43, 4, 1);
  std::printf("ResNet43_8s 4 -> 1: %lld parameters\n", static_cast<long long>(n));
  EXPECT_GT(n, 9'700'000);
  EXPECT_LT(n, 9'900'000);
  const std::int64_t light = Policy::fcn_parameters(NetSize::Light, 4, 1);
  std::printf("light 4 -> 1: %lld parameters\n", static_cast<long long>(light));
  EXPECT_LT(light, n / 3);
}

TEST(Networks, OutputKeepsTheInputSize) {
  for (NetSize s : {NetSize::ResNet43, NetSize::Light, NetSize::Tiny}) {
    const auto shape = Policy::fcn_output_shape(s, 4, 3, 24, 40);
    ASSERT_EQ(shape.size(), 3u);
    EXPECT_EQ(shape[0], 3);
    EXPECT_EQ(shape[1], 24);
    EXPECT_EQ(shape[2], 40);
  }
}

// The oneDNN convolutions (Winograd F(4x4, 3x3) for the 3x3 ones) compute what LibTorch's
// conv2d computes, forward and backward: batch 1 (attention, key) and 8 (query crops), sizes
// that are not multiples of 16, the tiny net (head channels 4: direct kernels) and the light
// one (16-multiple channels: Winograd where the CPU has it).
TEST(Networks, OneDnnConvolutionsMatchLibTorchsOutputsAndGradients) {
  struct Case {
    NetSize size;
    int out, batch, rows, cols;
  };
  for (const Case& c : {Case{NetSize::Tiny, 1, 1, 24, 40}, Case{NetSize::Tiny, 3, 8, 16, 16},
                        Case{NetSize::Light, 3, 1, 40, 56}}) {
    const KernelCheck k = Policy::compare_kernels(c.size, c.out, c.batch, c.rows, c.cols, 7);
    std::printf("%s -> %d, batch %d, %dx%d: output %.2e gradient %.2e\n", to_string(c.size), c.out,
                c.batch, c.rows, c.cols, k.output, k.gradient);
    EXPECT_LT(k.output, 1e-4) << to_string(c.size) << " batch " << c.batch;
    EXPECT_LT(k.gradient, 1e-3) << to_string(c.size) << " batch " << c.batch;
  }
}

LearnImage noise_image(int cols, int rows, std::uint64_t seed) {
  LearnImage im;
  im.cols = cols, im.rows = rows, im.resolution = 0.01;
  im.data.resize(4u * cols * rows);
  for (float& v : im.data) v = static_cast<float>(uniform01(&seed) * 2 - 1);
  return im;
}

TEST(Networks, PolicyHeatmapsCoverTheImageWithoutSquarePadding) {
  PolicyConfig c;
  c.net = NetSize::Tiny;
  c.crop = 16;
  c.seed = 3;
  c.threads = 2;
  Policy p(c);
  const LearnImage im = noise_image(36, 20, 1);  // not multiples of the stride
  const Heatmap h = p.pick_heatmap(im);
  EXPECT_EQ(h.cols, 36);
  EXPECT_EQ(h.rows, 20);
  double sum = 0;
  for (float v : h.p) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-4);
  EXPECT_EQ(p.place_logits(im, {5, 7}).size(), 8u * 36 * 20);
}

/// Standard deviation of a - b (centred) relative to the standard deviation of a: how much
/// of the output's spread comes from the input rather than the weights and biases alone.
double input_share(const std::vector<float>& a, const std::vector<float>& b) {
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= a.size(), mb /= b.size();
  double va = 0, vd = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    va += (a[i] - ma) * (a[i] - ma);
    const double d = (a[i] - ma) - (b[i] - mb);
    vd += d * d;
  }
  return std::sqrt(vd / std::max(va, 1e-30));
}

std::vector<float> log_of(const Heatmap& h) {
  std::vector<float> l(h.p.size());
  for (std::size_t i = 0; i < l.size(); ++i) l[i] = std::log(std::max(h.p[i], 1e-30f));
  return l;
}

TEST(Networks, GlorotOutputsRespondToTheInputAtInitialisation) {
  // Two unrelated observations must give different logits at initialisation: with Glorot
  // weights the difference is of the order of the spread itself for the attention (0.7-1.1
  // measured) and a large part of it for the transport (0.3-0.6), for the paper's ResNet43_8s
  // and the light net.
  // LibTorch's default initialisation, measured the same way, gives the attention an input
  // share of about 0.005 (its output is the biases' pattern whatever the image). Measured on the
  // bare attention: the pattern is mostly the zero padding's at the border, which the framed
  // attention crops away, leaving a nearly flat map whose "share" means nothing; the framed
  // Glorot attention is checked to respond as well.
  const LearnImage a = noise_image(64, 48, 21), b = noise_image(64, 48, 22);
  for (NetSize size : {NetSize::ResNet43, NetSize::Light}) {
    double glorot_attention = 0;
    for (WeightInit init : {WeightInit::Glorot, WeightInit::Torch}) {
      PolicyConfig c;
      c.net = size;
      c.crop = 32;
      c.seed = 5;
      c.threads = 2;
      c.init = init;
      c.attention_frame = false;
      const Policy p(c);
      const double att = input_share(log_of(p.pick_heatmap(a)), log_of(p.pick_heatmap(b)));
      const double tra = input_share(p.place_logits(a, {30, 20}), p.place_logits(b, {30, 20}));
      std::printf("%s, %s init: input share of the spread: attention %.3f, transport %.3f\n",
                  to_string(size), to_string(init), att, tra);
      if (init == WeightInit::Glorot) {
        glorot_attention = att;
        EXPECT_GT(att, 0.5) << to_string(size);
        EXPECT_GT(tra, 0.2) << to_string(size);
        c.attention_frame = true;
        const Policy framed(c);
        const double fa =
            input_share(log_of(framed.pick_heatmap(a)), log_of(framed.pick_heatmap(b)));
        std::printf("%s, glorot init, framed attention: input share %.3f\n", to_string(size), fa);
        EXPECT_GT(fa, 0.5) << to_string(size);
      } else {
        EXPECT_GT(glorot_attention, 10 * att) << to_string(size);
      }
    }
  }
}

TEST(Networks, FftAndValidCorrelationGiveTheSameLogits) {
  PolicyConfig c;
  c.net = NetSize::Tiny;
  c.crop = 16;
  c.seed = 5;
  c.threads = 2;
  Policy p(c);
  const LearnImage im = noise_image(40, 24, 2);
  for (Pixel pick : {Pixel{0, 0}, Pixel{20, 11}, Pixel{39, 23}}) {
    const auto a = p.place_logits(im, pick, Correlation::Fft);
    const auto b = p.place_logits(im, pick, Correlation::Valid);
    ASSERT_EQ(a.size(), b.size());
    double scale = 0, worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      scale = std::max(scale, std::fabs(double(b[i])));
      worst = std::max(worst, std::fabs(double(a[i]) - b[i]));
    }
    EXPECT_LT(worst, 1e-4 * std::max(1.0, scale)) << "pick " << pick.col << "," << pick.row;
  }
}

/// Features of an L-shaped mark (one channel) drawn at `at`, turned by `angle`, into an image
/// padded by crop/2 on every side.
std::vector<float> l_mark(int rows, int cols, int crop, Pixel at, double angle) {
  const int h = crop / 2, w = cols + crop;
  std::vector<float> f(static_cast<std::size_t>(rows + crop) * w, 0.f);
  const double ca = std::cos(angle), sa = std::sin(angle);
  // The L: a long arm along +x (0..5 px), a short arm along +y (0..2 px), sampled finely.
  auto put = [&](double dx, double dy) {
    const int c = static_cast<int>(std::lround(at.col + h + ca * dx - sa * dy));
    const int r = static_cast<int>(std::lround(at.row + h + sa * dx + ca * dy));
    f[static_cast<std::size_t>(r) * w + c] = 1.f;
  };
  for (double t = 0; t <= 5; t += 0.25) put(t, 0);
  for (double t = 0; t <= 2.5; t += 0.25) put(0, t);
  return f;
}

TEST(Networks, TurningThePlaceByOneBinMovesTheArgmaxByOneBin) {
  const int rows = 32, cols = 40, crop = 16, k = 8;
  const Pixel pick{10, 12}, place{28, 18};
  const auto query = l_mark(rows, cols, crop, pick, 0);
  for (int turn = 0; turn < k; ++turn) {
    const auto key = l_mark(rows, cols, crop, place, bin_angle(turn, k));
    for (Correlation m : {Correlation::Fft, Correlation::Valid}) {
      const auto l = Policy::correlate(key, query, 1, rows, cols, pick, crop, k, m);
      std::size_t arg = 0;
      for (std::size_t i = 1; i < l.size(); ++i)
        if (l[i] > l[arg]) arg = i;
      const int bin = static_cast<int>(arg / (rows * cols));
      const int r = static_cast<int>(arg % (rows * cols) / cols), c = static_cast<int>(arg % cols);
      EXPECT_EQ(bin, turn) << to_string(m);
      EXPECT_EQ(r, place.row) << to_string(m) << " turn " << turn;
      EXPECT_EQ(c, place.col) << to_string(m) << " turn " << turn;
    }
  }
}

TEST(Networks, BinAnglesWrap) {
  EXPECT_EQ(angle_bin(0, 8), 0);
  EXPECT_EQ(angle_bin(M_PI / 4, 8), 1);
  EXPECT_EQ(angle_bin(-M_PI / 4, 8), 7);
  EXPECT_EQ(angle_bin(2 * M_PI + 0.1, 8), 0);
  EXPECT_NEAR(bin_angle(3, 8), 3 * M_PI / 4, 1e-12);
}

}  // namespace
}  // namespace ink
