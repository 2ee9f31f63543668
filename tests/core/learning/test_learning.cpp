// Learning on tiny inputs (seconds, seeded): the attention and the transport overfit one
// demonstration, checkpoints reload to identical outputs, a resumed run equals an
// uninterrupted one; demo files round-trip and fail loudly; augmentation keeps its labels;
// the grasp yaw follows the object's long axis.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/learning/demo_dataset.h"
#include "core/learning/evaluator.h"
#include "core/learning/grasp_yaw.h"
#include "core/learning/paper_table.h"
#include "core/learning/trainer.h"
#include "core/scene/scene.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace ink {
namespace {

std::string temp_dir(const std::string& name) {
  const std::string d =
      (std::filesystem::temp_directory_path() / ("ink_learning_" + name)).string();
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// A 40 x 32 heightmap at 1 cm with a 6 x 3 cm block (long side along x, turned by `yaw`) at
/// (cx, cy), red on a grey table.
FusedHeightmap toy_map(double cx, double cy, double yaw = 0, double len = 0.06, double wid = 0.03) {
  FusedHeightmap m;
  m.cols = 40, m.rows = 32, m.resolution = 0.01;
  m.height.assign(m.cols * m.rows, 0.f);
  m.rgb.assign(3 * m.cols * m.rows, 120);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      const double x = (c + 0.5) * m.resolution - cx, y = (r + 0.5) * m.resolution - cy;
      const double u = std::cos(yaw) * x + std::sin(yaw) * y,
                   v = -std::sin(yaw) * x + std::cos(yaw) * y;
      if (std::fabs(u) <= len / 2 && std::fabs(v) <= wid / 2) {
        const std::size_t i = static_cast<std::size_t>(r) * m.cols + c;
        m.height[i] = 0.03f;
        m.rgb[3 * i] = 220, m.rgb[3 * i + 1] = 40, m.rgb[3 * i + 2] = 30;
      }
    }
  return m;
}

PolicyConfig tiny_config(std::uint64_t seed = 1) {
  PolicyConfig c;
  c.net = NetSize::Tiny;
  c.crop = 16;
  c.threads = 2;  // with OMP_WAIT_POLICY=PASSIVE (ctest sets it): oneDNN for every conv
  c.seed = seed;
  return c;
}

DemoEpisode toy_demo(std::uint64_t seed, double px, double py, double qx, double qy, double turn) {
  DemoEpisode d;
  d.task = "toy";
  d.seed = seed;
  d.reward = 1;
  d.threshold = 0.9;
  DemoStep s;
  s.observation = toy_map(px, py);
  s.action.pick = {px, py, 0};
  s.action.place = {qx, qy, turn};
  d.steps.push_back(s);
  return d;
}

/// One toy demonstration saved in `demo_dir` (created) and loaded back as a dataset.
DemoDataset one_demo_dataset(const std::string& demo_dir) {
  std::filesystem::create_directories(demo_dir);
  save_demo(demo_dir + "/" + demo_file_name(0), toy_demo(0, 0.12, 0.20, 0.30, 0.10, M_PI / 2));
  return DemoDataset::load(demo_dir);
}

/// Tiny nets, `iterations` iterations, a checkpoint only at the end.
TrainConfig tiny_train_config(std::uint64_t seed, int iterations) {
  TrainConfig tc;
  tc.policy = tiny_config(seed);
  tc.iterations = iterations;
  tc.checkpoint_every = 0;
  return tc;
}

std::size_t argmax(const std::vector<float>& v) {
  std::size_t a = 0;
  for (std::size_t i = 1; i < v.size(); ++i)
    if (v[i] > v[a]) a = i;
  return a;
}

TEST(Learning, AttentionOverfitsOneDemonstration) {
  // lr 1e-3 instead of the paper's 1e-4 so that 80 steps suffice on a 40 x 32 image. Around
  // step 40 the loss still jumps between 0.1 and 10 nats, and where it lands depends on float
  // rounding (LibTorch's conv2d and the oneDNN Winograd path ended at 0.84 and 2.4 nats, one
  // pixel apart); by step 70 both stay below 0.01 nats.
  constexpr int kSteps = 80;
  PolicyConfig c = tiny_config();
  c.learning_rate = 1e-3;
  Policy p(c);
  const LearnImage im = make_learn_image(toy_map(0.12, 0.20));
  const Pixel label = im.pixel_of(0.12, 0.20);
  double first = 0, last = 0;
  for (int i = 0; i < kSteps; ++i) {
    last = p.train_attention(im, label);
    if (i == 0) first = last;
  }
  const Heatmap h = p.pick_heatmap(im);
  const std::size_t a = argmax(h.p);
  std::printf("attention loss %.3f -> %.3f\n", first, last);
  EXPECT_LT(last, first * 0.5);
  EXPECT_EQ(static_cast<int>(a % h.cols), label.col);
  EXPECT_EQ(static_cast<int>(a / h.cols), label.row);
}

TEST(Learning, AttentionFrameIsTableAroundTheImage) {
  // The framed attention on an image is the bare attention on that image inside a real table
  // border of crop / 2 pixels, cropped back to the image: the frame is the table (each
  // channel's median), the picks stay inside the image. Same seed, same weights.
  PolicyConfig framed = tiny_config(4);  // crop 16: a frame of 8 px
  PolicyConfig bare = framed;
  bare.attention_frame = false;
  Policy pf(framed), pb(bare);
  const LearnImage im = make_learn_image(toy_map(0.12, 0.20));
  constexpr int kFrame = 8;
  LearnImage big = im;
  big.cols = im.cols + 2 * kFrame;
  big.rows = im.rows + 2 * kFrame;
  big.data.assign(4u * big.cols * big.rows, 0.f);
  for (int k = 0; k < 4; ++k)
    for (int r = 0; r < big.rows; ++r)
      for (int c = 0; c < big.cols; ++c) {
        const bool in = r >= kFrame && c >= kFrame && r < kFrame + im.rows && c < kFrame + im.cols;
        big.at(k, c, r) = in ? im.at(k, c - kFrame, r - kFrame) : im.at(k, 0, 0);  // the table
      }
  const Heatmap hf = pf.pick_heatmap(im), hb = pb.pick_heatmap(big);
  ASSERT_EQ(hf.cols, im.cols);
  ASSERT_EQ(hf.rows, im.rows);
  // Log-probability differences to pixel (0, 0) agree: the same logits up to a constant.
  double worst = 0;
  for (int r = 0; r < im.rows; ++r)
    for (int c = 0; c < im.cols; ++c) {
      const double f = std::log(hf.at(c, r)) - std::log(hf.at(0, 0));
      const double b =
          std::log(hb.at(c + kFrame, r + kFrame)) - std::log(hb.at(kFrame, kFrame));
      worst = std::max(worst, std::fabs(f - b));
    }
  EXPECT_LT(worst, 1e-3);
  // And the bare attention on the bare image is another function near the border.
  const Heatmap hbare = pb.pick_heatmap(im);
  double differ = 0;
  for (int r = 0; r < im.rows; ++r)
    differ = std::max(differ, std::fabs(double(std::log(hbare.at(0, r))) -
                                        std::log(hbare.at(0, 0)) - std::log(hf.at(0, r)) +
                                        std::log(hf.at(0, 0))));
  EXPECT_GT(differ, 1e-3);
}

TEST(Learning, TransportOverfitsOneDemonstration) {
  constexpr int kSteps = 80;
  PolicyConfig c = tiny_config(2);
  c.learning_rate = 1e-3;
  Policy p(c);
  const LearnImage im = make_learn_image(toy_map(0.12, 0.20));
  const PlaceLabel label{im.pixel_of(0.12, 0.20), im.pixel_of(0.30, 0.10), 3};
  double first = 0, last = 0;
  for (int i = 0; i < kSteps; ++i) {
    last = p.train_transport(im, label);
    if (i == 0) first = last;
  }
  const std::vector<float> l = p.place_logits(im, label.pick);
  const std::size_t a = argmax(l), plane = static_cast<std::size_t>(im.cols) * im.rows;
  std::printf("transport loss %.3f -> %.3f\n", first, last);
  EXPECT_LT(last, first * 0.5);
  EXPECT_EQ(static_cast<int>(a / plane), label.bin);
  EXPECT_EQ(static_cast<int>(a % plane % im.cols), label.place.col);
  EXPECT_EQ(static_cast<int>(a % plane / im.cols), label.place.row);
}

TEST(Learning, CheckpointReloadsToIdenticalOutputs) {
  const std::string dir = temp_dir("ckpt");
  DemoDataset ds;
  const std::string demo_dir = dir + "/toy";
  std::filesystem::create_directories(demo_dir);
  save_demo(demo_dir + "/" + demo_file_name(0), toy_demo(0, 0.12, 0.20, 0.30, 0.10, M_PI / 2));
  ds = DemoDataset::load(demo_dir);
  TrainConfig tc;
  tc.policy = tiny_config(4);
  tc.iterations = 3;
  tc.checkpoint_every = 0;
  Trainer t(tc, ds, dir + "/run");
  EXPECT_EQ(t.run(), TrainStatus::Finished);
  const Policy q = load_policy(Trainer::checkpoint_file(dir + "/run"), 2);
  const LearnImage im = make_learn_image(toy_map(0.25, 0.15));
  EXPECT_EQ(t.policy().pick_heatmap(im).p, q.pick_heatmap(im).p);
  EXPECT_EQ(t.policy().place_logits(im, {20, 12}), q.place_logits(im, {20, 12}));
  // A checkpoint of another configuration is refused with the file named.
  PolicyConfig other = tiny_config();
  other.net = NetSize::Light;
  Policy big(other);
  try {
    big.load_state(t.policy().save_state(), "x.inkckpt");
    FAIL() << "loaded tiny weights into the light nets";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.inkckpt:weights"), std::string::npos) << e.what();
  }
  // One flipped byte inside the weights is refused (it used to load as other weights).
  const std::string file = Trainer::checkpoint_file(dir + "/run");
  std::string bytes = read_file(file, 1u << 30);
  bytes[bytes.size() - 100] ^= 0x20;
  write_file_atomic(file, bytes);
  try {
    load_policy(file, 2);
    FAIL() << "loaded a damaged checkpoint";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(":weights: corrupt (CRC-32"), std::string::npos)
        << e.what();
  }
}

TEST(Learning, ActAtAGivenPickIsTheDecisionForThatPick) {
  const Policy p(tiny_config(5));
  const FusedHeightmap m = toy_map(0.12, 0.20);
  const PolicyOutput d = p.act(m);
  // At the argmax pick: the decision's transport half, exactly.
  const PolicyOutput at = p.act(m, d.pick_pixel);
  EXPECT_TRUE(at.pick.p.empty());
  ASSERT_EQ(at.place.size(), d.place.size());
  for (std::size_t b = 0; b < d.place.size(); ++b) EXPECT_EQ(at.place[b].p, d.place[b].p);
  EXPECT_EQ(at.place_bin, d.place_bin);
  EXPECT_EQ(at.action.place.x, d.action.place.x);
  EXPECT_EQ(at.action.pick.yaw, d.action.pick.yaw);
  // Elsewhere: that pick's place maps (the query crop moved), the pick pose at that pixel.
  const Pixel other{(d.pick_pixel.col + 17) % m.cols, (d.pick_pixel.row + 11) % m.rows};
  const PolicyOutput o = p.act(m, other);
  EXPECT_EQ(o.pick_pixel.col, other.col);
  EXPECT_NEAR(o.action.pick.x, (other.col + 0.5) * m.resolution, 1e-12);
  EXPECT_NE(o.place[0].p, d.place[0].p);
  EXPECT_THROW(p.act(m, {m.cols, 0}), std::invalid_argument);
}

TEST(Learning, CheckpointRecordsTheTaskOfItsDemonstrations) {
  const std::string dir = temp_dir("task");
  const std::string demo_dir = dir + "/toy";
  std::filesystem::create_directories(demo_dir);
  save_demo(demo_dir + "/" + demo_file_name(0), toy_demo(0, 0.12, 0.20, 0.30, 0.10, 0));
  const DemoDataset ds = DemoDataset::load(demo_dir);
  TrainConfig tc;
  tc.policy = tiny_config(6);
  tc.iterations = 1;
  tc.checkpoint_every = 0;
  Trainer t(tc, ds, dir + "/run");
  t.run();
  const Checkpoint c = load_checkpoint(Trainer::checkpoint_file(dir + "/run"));
  EXPECT_EQ(c.task, "toy");
  EXPECT_TRUE(c.extra.empty());  // a known field, not an unknown one
}

TEST(Learning, ResumedRunEqualsUninterruptedRun) {
  const std::string dir = temp_dir("resume");
  const std::string demo_dir = dir + "/toy";
  std::filesystem::create_directories(demo_dir);
  save_demo(demo_dir + "/" + demo_file_name(0), toy_demo(0, 0.12, 0.20, 0.30, 0.10, M_PI / 2));
  save_demo(demo_dir + "/" + demo_file_name(2), toy_demo(2, 0.25, 0.08, 0.05, 0.25, M_PI / 4));
  const DemoDataset ds = DemoDataset::load(demo_dir);
  TrainConfig tc;
  tc.policy = tiny_config(7);
  tc.iterations = 6;
  tc.checkpoint_every = 2;
  tc.seed = 11;
  Trainer whole(tc, ds, dir + "/whole");
  ASSERT_EQ(whole.run(), TrainStatus::Finished);
  {
    Trainer part(tc, ds, dir + "/part");
    ASSERT_EQ(part.run({}, nullptr, 3), TrainStatus::Stopped);
  }
  Trainer resumed = Trainer::resume(ds, dir + "/part", 2);
  EXPECT_EQ(resumed.iteration(), 3);
  ASSERT_EQ(resumed.run(), TrainStatus::Finished);
  const LearnImage im = make_learn_image(toy_map(0.2, 0.2));
  EXPECT_EQ(whole.policy().pick_heatmap(im).p, resumed.policy().pick_heatmap(im).p);
  EXPECT_EQ(whole.policy().place_logits(im, {10, 10}), resumed.policy().place_logits(im, {10, 10}));
  ASSERT_EQ(whole.losses().size(), resumed.losses().size());
  for (std::size_t i = 0; i < whole.losses().size(); ++i) {
    EXPECT_NEAR(whole.losses()[i].attention, resumed.losses()[i].attention, 1e-6);
    EXPECT_NEAR(whole.losses()[i].transport, resumed.losses()[i].transport, 1e-6);
  }
  // The resumed run refuses another dataset.
  const std::string other = dir + "/other/toy";
  std::filesystem::create_directories(other);
  save_demo(other + "/" + demo_file_name(4), toy_demo(4, 0.12, 0.20, 0.30, 0.10, 0));
  const DemoDataset ds2 = DemoDataset::load(other);
  EXPECT_THROW(Trainer::resume(ds2, dir + "/part", 2), Error);
}

TEST(Learning, DemoFilesRoundTripAndFailWithTheFileNamed) {
  const std::string dir = temp_dir("demo") + "/toy";
  std::filesystem::create_directories(dir);
  DemoEpisode d = toy_demo(6, 0.12, 0.20, 0.30, 0.10, 1.0);
  d.extra["note"] = "kept";
  const std::string f = dir + "/" + demo_file_name(6);
  save_demo(f, d);
  const DemoEpisode e = load_demo(f);
  EXPECT_EQ(e.seed, 6u);
  EXPECT_EQ(e.steps[0].observation.height, d.steps[0].observation.height);
  EXPECT_EQ(e.steps[0].observation.rgb, d.steps[0].observation.rgb);
  EXPECT_EQ(e.steps[0].action.place.yaw, 1.0);
  EXPECT_EQ(e.extra.value("note", ""), "kept");
  auto error_of = [](const std::string& file) {
    try {
      load_demo(file);
    } catch (const Error& err) {
      return std::string(err.what());
    }
    return std::string("no error");
  };
  const std::string bytes = read_file(f, 1 << 24);
  const std::string cut_dir = temp_dir("demo_cut");
  const std::string cut = cut_dir + "/" + demo_file_name(6);
  write_file_atomic(cut, bytes.substr(0, bytes.size() - 10));
  EXPECT_NE(error_of(cut).find(cut + ":payload"), std::string::npos) << error_of(cut);
  write_file_atomic(cut, bytes.substr(0, 20));
  EXPECT_NE(error_of(cut).find(cut + ":header"), std::string::npos) << error_of(cut);
  write_file_atomic(cut, "{\"not\": \"a demo\"}");
  EXPECT_NE(error_of(cut).find("bad magic"), std::string::npos) << error_of(cut);
  const std::string misnamed = dir + "/" + demo_file_name(10);
  write_file_atomic(misnamed, bytes);
  EXPECT_NE(error_of(misnamed).find(misnamed + ":seed"), std::string::npos) << error_of(misnamed);
  EXPECT_THROW(DemoDataset::load(dir), Error);  // the folder now holds damaged files
}

TEST(Learning, TrainAndTestSeedsAreDisjoint) {
  for (std::uint64_t a = 0; a < 50; ++a)
    for (std::uint64_t b = 0; b < 50; ++b)
      for (int i = 0; i < 20; ++i)
        EXPECT_NE(train_seed(a, i), test_seed(b, i + static_cast<int>(a % 3)));
}

TEST(Learning, AugmentationMovesLabelsWithTheImage) {
  const LearnImage base = make_learn_image(toy_map(0.12, 0.20));
  Augmentation uniform;
  uniform.kind = AugmentKind::Uniform;
  uniform.max_shift_px = 6;
  for (const Augmentation& how : {uniform, Augmentation{}}) {
    std::uint64_t rng = 5;
    int moved = 0;
    for (int trial = 0; trial < 20; ++trial) {
      LearnImage im = base;
      PlaceLabel l{base.pixel_of(0.12, 0.20), base.pixel_of(0.30, 0.10), 2};
      augment(&im, &l, &rng, how);
      ASSERT_TRUE(im.contains(l.pick));
      ASSERT_TRUE(im.contains(l.place));
      EXPECT_EQ(l.bin, 2);
      moved += l.pick.col != base.pixel_of(0.12, 0.20).col;
      // The block's centre carries the block's height after the transform.
      EXPECT_GT(im.at(3, l.pick.col, l.pick.row), 1.0f)
          << to_string(how.kind) << " trial " << trial;
    }
    EXPECT_GT(moved, 10) << to_string(how.kind);
  }
  // Kind none leaves image and labels alone and draws nothing.
  {
    LearnImage im = base;
    PlaceLabel l{{12, 20}, {30, 10}, 1};
    std::uint64_t rng = 5;
    Augmentation none;
    none.kind = AugmentKind::None;
    augment(&im, &l, &rng, none);
    EXPECT_EQ(im.data, base.data);
    EXPECT_EQ(l.pick.col, 12);
    EXPECT_EQ(rng, 5u);
  }
  // Same seed, same transform.
  LearnImage a = base, b = base;
  PlaceLabel la{{12, 20}, {30, 10}, 0}, lb = la;
  std::uint64_t s1 = 9, s2 = 9;
  augment(&a, &la, &s1);
  augment(&b, &lb, &s2);
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(la.pick.col, lb.pick.col);
}

TEST(Learning, AugmentationFillsUncoveredPixelsWithTheTableNotBlack) {
  // A table image (one colour, height 0) with one block: whatever a rotation uncovers must look
  // like the table (the median) under the default, and like raw black at height 0 under black.
  const LearnImage base = make_learn_image(toy_map(0.12, 0.20));
  const float table[4] = {base.at(0, 0, 0), base.at(1, 0, 0), base.at(2, 0, 0), base.at(3, 0, 0)};
  const float black[4] = {-kColorMean / kColorStd, -kColorMean / kColorStd,
                          -kColorMean / kColorStd, -kHeightMean / kHeightStd};
  ASSERT_GT(std::fabs(table[0] - black[0]), 1.0f);
  for (AugmentFill fill : {AugmentFill::Median, AugmentFill::Black}) {
    Augmentation how;
    how.fill = fill;
    std::uint64_t rng = 21;
    const float* want = fill == AugmentFill::Median ? table : black;
    int uncovered = 0;
    for (int trial = 0; trial < 10; ++trial) {
      LearnImage im = base;
      PlaceLabel l{base.pixel_of(0.12, 0.20), base.pixel_of(0.30, 0.10), 0};
      augment(&im, &l, &rng, how);
      // A corner pixel is uncovered by most transforms: count those showing the fill in every
      // channel. Under the median fill no pixel anywhere is black.
      for (Pixel p : {Pixel{0, 0}, Pixel{im.cols - 1, 0}, Pixel{0, im.rows - 1},
                      Pixel{im.cols - 1, im.rows - 1}}) {
        bool is_fill = true;
        for (int k = 0; k < 4; ++k) is_fill = is_fill && im.at(k, p.col, p.row) == want[k];
        uncovered += is_fill;
      }
      if (fill == AugmentFill::Median) {
        for (int r = 0; r < im.rows; ++r)
          for (int c = 0; c < im.cols; ++c) ASSERT_NE(im.at(0, c, r), black[0]) << c << "," << r;
      }
    }
    EXPECT_GT(uncovered, 0) << to_string(fill);
  }
  // Parsed by name; the names round-trip.
  AugmentFill f = AugmentFill::Black;
  EXPECT_TRUE(parse_augment_fill("median", &f));
  EXPECT_EQ(f, AugmentFill::Median);
  EXPECT_STREQ(to_string(AugmentFill::Black), "black");
  EXPECT_FALSE(parse_augment_fill("white", &f));
}

TEST(Learning, RavensAugmentationDrawsItsDistribution) {
  // Rotation ~ N(0, 60 deg), shift ~ N(0, min(H, W) / 6) px per axis, for the image in use.
  const Augmentation how;
  for (auto [rows, cols] : {std::pair{240, 320}, {120, 160}}) {
    std::uint64_t rng = 11;
    constexpr int kDraws = 20000;
    double sa = 0, saa = 0, sx = 0, sxx = 0, sy = 0, syy = 0;
    for (int i = 0; i < kDraws; ++i) {
      const RigidTransform t = draw_transform(how, rows, cols, &rng);
      sa += t.angle, saa += t.angle * t.angle;
      sx += t.tx, sxx += t.tx * t.tx;
      sy += t.ty, syy += t.ty * t.ty;
    }
    const double sigma_t = std::min(rows, cols) / 6.0;
    // Standard errors of the mean (sigma / 141) and of the std (~ sigma / 200) are far inside.
    EXPECT_NEAR(sa / kDraws, 0.0, 0.03);
    EXPECT_NEAR(std::sqrt(saa / kDraws), M_PI / 3, 0.03 * M_PI / 3);
    EXPECT_NEAR(sx / kDraws, 0.0, 0.03 * sigma_t);
    EXPECT_NEAR(std::sqrt(sxx / kDraws), sigma_t, 0.03 * sigma_t);
    EXPECT_NEAR(std::sqrt(syy / kDraws), sigma_t, 0.03 * sigma_t);
    EXPECT_NEAR(sy / kDraws, 0.0, 0.03 * sigma_t);
  }
  // The uniform kind stays in its box.
  Augmentation u;
  u.kind = AugmentKind::Uniform;
  std::uint64_t rng = 3;
  for (int i = 0; i < 1000; ++i) {
    const RigidTransform t = draw_transform(u, 240, 320, &rng);
    EXPECT_GE(t.angle, 0.0);
    EXPECT_LT(t.angle, 2 * M_PI);
    EXPECT_LE(std::fabs(t.tx), 20.0);
    EXPECT_LE(std::fabs(t.ty), 20.0);
  }
}

TEST(Learning, SymmetricObjectsGetOneCanonicalRotationBin) {
  const LearnImage im = make_learn_image(toy_map(0.12, 0.20));
  auto bin_of = [&](double turn, int symmetry, bool canonical) {
    DemoStep st;
    st.action.pick = {0.12, 0.20, 0.3};
    st.action.place = {0.30, 0.10, 0.3 + turn};
    st.symmetry = symmetry;
    return demo_label(st, im, 8, canonical).bin;
  };
  // A half-turn-symmetric object (cuboid, prism, ramp): 45 deg and 225 deg are one label.
  EXPECT_EQ(bin_of(M_PI / 4, 2, true), 1);
  EXPECT_EQ(bin_of(M_PI / 4 + M_PI, 2, true), 1);
  EXPECT_EQ(bin_of(-M_PI / 4, 2, true), 3);  // bin 7 == bin 3 turned by pi
  EXPECT_EQ(bin_of(M_PI, 2, true), 0);
  // A square cuboid: every quarter turn is the same.
  EXPECT_EQ(bin_of(3 * M_PI / 4, 4, true), 1);
  EXPECT_EQ(bin_of(M_PI / 2, 4, true), 0);
  // No symmetry, or raw labels: the oracle's bin.
  EXPECT_EQ(bin_of(M_PI / 4 + M_PI, 1, true), 5);
  EXPECT_EQ(bin_of(M_PI / 4 + M_PI, 2, false), 5);
  // The kinds: every shipped kind turns onto itself by a half turn.
  Object o;
  o.kind = ObjectKind::Cuboid;
  o.size = {0.06, 0.03, 0.04};
  EXPECT_EQ(rotational_symmetry(o), 2);
  o.size = {0.05, 0.05, 0.04};
  EXPECT_EQ(rotational_symmetry(o), 4);
  o.kind = ObjectKind::Ramp;
  EXPECT_EQ(rotational_symmetry(o), 2);
  o.kind = ObjectKind::Prism;
  EXPECT_EQ(rotational_symmetry(o), 2);
}

TEST(Learning, CheckpointRecordsTheTrainingSettings) {
  const std::string dir = temp_dir("settings");
  const DemoDataset ds = one_demo_dataset(dir + "/toy");
  TrainConfig tc = tiny_train_config(3, 1);
  tc.augmentation.kind = AugmentKind::Uniform;
  tc.augmentation.max_shift_px = 7;
  tc.augmentation.fill = AugmentFill::Black;
  tc.canonical_bins = false;
  tc.policy.init = WeightInit::Torch;
  Trainer(tc, ds, dir + "/run").run();
  // A run folder is accepted wherever a checkpoint file is.
  const Checkpoint c = load_checkpoint(dir + "/run");
  EXPECT_EQ(c.config.augmentation.kind, AugmentKind::Uniform);
  EXPECT_EQ(c.config.augmentation.max_shift_px, 7);
  EXPECT_EQ(c.config.augmentation.fill, AugmentFill::Black);
  EXPECT_FALSE(c.config.canonical_bins);
  EXPECT_EQ(c.config.policy.init, WeightInit::Torch);
  EXPECT_EQ(transport_logit_scale(c.config.policy), 1.0);
  // The defaults: Ravens augmentation, canonical labels, Glorot with the scaled logits.
  Trainer(tiny_train_config(3, 1), ds, dir + "/run2").run();
  const Checkpoint d = load_checkpoint_header(dir + "/run2");
  EXPECT_EQ(d.config.augmentation.kind, AugmentKind::Ravens);
  EXPECT_NEAR(d.config.augmentation.rotation_sigma, M_PI / 3, 1e-12);
  EXPECT_EQ(d.config.augmentation.fill, AugmentFill::Median);
  EXPECT_TRUE(d.config.policy.attention_frame);
  EXPECT_TRUE(d.config.canonical_bins);
  EXPECT_EQ(d.config.policy.init, WeightInit::Glorot);
  EXPECT_NEAR(transport_logit_scale(d.config.policy), 1 / std::sqrt(3.0 * 16 * 16), 1e-12);
  // A header from before these settings reads as what those runs did.
  nlohmann::json old = {{"net", "tiny"},  {"correlation", "fft"}, {"rotations", 8},
                        {"crop", 16},     {"downsample", 1},      {"learning_rate", 1e-4},
                        {"seed", 0u}};
  const PolicyConfig pc = policy_config_from_json(old, "old.inkckpt");
  EXPECT_EQ(pc.init, WeightInit::Torch);
  EXPECT_FALSE(pc.attention_frame);
  EXPECT_EQ(transport_logit_scale(pc), 1.0);
  old["init"] = "he";
  try {
    policy_config_from_json(old, "old.inkckpt");
    FAIL() << "accepted init he";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("old.inkckpt:policy.init"), std::string::npos);
  }
}

TEST(Learning, TransportLossStartsInRangeAndFallsAtThePaperRate) {
  // Glorot weights with the 1 / sqrt(crop^2 d) logit scale: the first loss is near a uniform
  // guess (log of H x W x k), every loss is finite, and the paper's lr 1e-4 brings it down.
  Policy p(tiny_config(7));
  const LearnImage im = make_learn_image(toy_map(0.12, 0.20));
  const PlaceLabel label{im.pixel_of(0.12, 0.20), im.pixel_of(0.30, 0.10), 3};
  const double uniform = std::log(8.0 * im.cols * im.rows);
  std::vector<double> losses;
  for (int i = 0; i < 60; ++i) losses.push_back(p.train_transport(im, label));
  std::printf("transport loss %.3f -> %.3f (uniform %.3f)\n", losses.front(), losses.back(),
              uniform);
  EXPECT_NEAR(losses.front(), uniform, 1.0);
  for (double l : losses) ASSERT_TRUE(std::isfinite(l));
  EXPECT_LT(losses.back(), losses.front() - 2.0);
}

TEST(Learning, SnapshotsAndAnExtendedRunEqualAnUninterruptedLongerRun) {
  const std::string dir = temp_dir("extend");
  const DemoDataset ds = one_demo_dataset(dir + "/toy");
  // 6 iterations in one go, snapshots at 2 and 4.
  TrainConfig tc = tiny_train_config(8, 6);
  tc.snapshots = {2, 4};
  Trainer full(tc, ds, dir + "/full");
  ASSERT_EQ(full.run(), TrainStatus::Finished);
  for (int it : {2, 4}) {
    const Checkpoint s = load_checkpoint(Trainer::snapshot_file(dir + "/full", it));
    EXPECT_EQ(s.iteration, it);
    EXPECT_EQ(s.config.snapshots, (std::vector<int>{2, 4}));
  }
  EXPECT_FALSE(std::filesystem::exists(Trainer::snapshot_file(dir + "/full", 6)));
  // 4 iterations, finished, then extended to 6: the same weights as the 6-iteration run.
  Trainer part(tiny_train_config(8, 4), ds, dir + "/part");
  ASSERT_EQ(part.run(), TrainStatus::Finished);
  Trainer more = Trainer::resume(ds, dir + "/part", 2);
  EXPECT_THROW(more.extend(3), std::invalid_argument);
  more.extend(6, {5});
  ASSERT_EQ(more.run(), TrainStatus::Finished);
  EXPECT_EQ(more.iteration(), 6);
  EXPECT_TRUE(std::filesystem::exists(Trainer::snapshot_file(dir + "/part", 5)));
  const LearnImage im = make_learn_image(toy_map(0.25, 0.15));
  EXPECT_EQ(full.policy().pick_heatmap(im).p, more.policy().pick_heatmap(im).p);
  EXPECT_EQ(full.policy().place_logits(im, {20, 12}), more.policy().place_logits(im, {20, 12}));
  EXPECT_EQ(load_checkpoint(dir + "/part").config.iterations, 6);
}

TEST(Learning, GraspYawFollowsTheLongAxis) {
  for (double yaw : {0.0, 0.5, 1.2, -0.7}) {
    const FusedHeightmap m = toy_map(0.2, 0.16, yaw, 0.12, 0.04);
    const double g = grasp_yaw(m, 0.2, 0.16);
    EXPECT_NEAR(std::remainder(g - yaw, M_PI), 0.0, 0.08) << "yaw " << yaw;
  }
  // A block whose y side is the longer one: the gripper turns by pi/2, like the oracle.
  const FusedHeightmap m = toy_map(0.2, 0.16, 0, 0.04, 0.12);
  EXPECT_NEAR(std::fabs(grasp_yaw(m, 0.2, 0.16)), M_PI / 2, 0.08);
  EXPECT_EQ(grasp_yaw(toy_map(0.2, 0.16), 0.05, 0.05), 0.0);  // nothing raised there
}

TEST(Learning, OracleDemonstrationOfTheSimulationLoadsWithItsLabels) {
  const std::string dir = temp_dir("sim");
  Environment env;
  DemoOptions o;
  o.task = "remove-obstacle";
  o.episodes = 1;
  o.seed = 3;
  const DemoReport r = generate_demos(env, o, dir);
  ASSERT_EQ(r.accepted, 1);
  const DemoDataset ds = DemoDataset::load(dir + "/remove-obstacle");
  ASSERT_EQ(ds.size(), 1);
  const DemoEpisode& e = ds.episode(0);
  EXPECT_EQ(e.seed % 2, 0u);
  EXPECT_GE(e.reward, 0.9);
  ASSERT_EQ(e.steps.size(), 1u);
  const FusedHeightmap& m = e.steps[0].observation;
  EXPECT_EQ(m.cols, 320);
  EXPECT_EQ(m.rows, 240);
  // The pick is on the raised obstacle, and the grasp yaw from the heightmap agrees with the
  // oracle's (mod pi).
  const Pose2& pick = e.steps[0].action.pick;
  EXPECT_GT(m.at(static_cast<int>(pick.x / m.resolution), static_cast<int>(pick.y / m.resolution)),
            0.01);
  EXPECT_NEAR(std::remainder(grasp_yaw(m, pick.x, pick.y) - pick.yaw, M_PI), 0.0, 0.1);
  // Rerunning finds the file and does not regenerate it.
  const DemoReport again = generate_demos(env, o, dir);
  EXPECT_EQ(again.accepted, 1);
  EXPECT_EQ(again.tries, 1);
}

TEST(Learning, OracleAgentSolvesTestEpisodesAndRandomDoesWorse) {
  Environment env;
  const EvalReport oracle = evaluate(env, "remove-obstacle", 2, 0, oracle_agent(), "oracle");
  ASSERT_EQ(oracle.episodes.size(), 2u);
  for (const auto& e : oracle.episodes) EXPECT_EQ(e.seed % 2, 1u);
  EXPECT_GT(oracle.mean, 0.9);
  const EvalReport random = evaluate(env, "remove-obstacle", 2, 0, random_agent(1), "random");
  EXPECT_LT(random.mean, oracle.mean);
  // Per episode: both circuits drawn, and every step's choice beside the oracle's.
  EXPECT_DOUBLE_EQ(oracle.success_rate, 1.0);
  for (const auto& e : oracle.episodes) {
    EXPECT_TRUE(e.success);
    ASSERT_EQ(static_cast<int>(e.step_log.size()), e.steps);
    const EvalStep& st = e.step_log[0];
    EXPECT_TRUE(st.has_oracle);
    EXPECT_EQ(st.action.place.x, st.oracle.place.x);
    EXPECT_EQ(st.pick, PrimitiveStatus::Ok);
    EXPECT_EQ(st.pick_col, static_cast<int>(std::floor(st.action.pick.x / 0.0025)));
  }
  const nlohmann::json j = oracle.to_json();
  EXPECT_EQ(j["success_rate"], 1.0);
  EXPECT_TRUE(j["per_episode"][0]["step_log"][0].contains("oracle"));
  EXPECT_EQ(j["per_episode"][0]["step_log"][0]["pick_status"], "ok");
  // The no-op on the same seeds: the obstacle stays on B's way, one circuit only.
  const EvalReport noop = evaluate_noop("remove-obstacle", 2, 0);
  ASSERT_EQ(noop.episodes.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(noop.episodes[i].seed, oracle.episodes[i].seed);
    EXPECT_FALSE(noop.episodes[i].success);
    EXPECT_LT(noop.episodes[i].reward, 0.6);
  }
  EXPECT_DOUBLE_EQ(noop.success_rate, 0.0);
  EXPECT_LT(noop.mean, oracle.mean - 0.3);
}

TEST(Learning, IterationCallbackAndLossLogMatchTheTrainer) {
  const std::string dir = temp_dir("callback");
  const DemoDataset ds = one_demo_dataset(dir + "/toy");
  Trainer t(tiny_train_config(3, 3), ds, dir + "/run");
  std::vector<TrainIteration> seen;
  int progress_calls = 0;
  t.set_iteration_callback([&](const TrainIteration& it) { seen.push_back(it); });
  ASSERT_EQ(t.run([&](double, const std::string&) { ++progress_calls; }), TrainStatus::Finished);
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(progress_calls, 3);  // the text progress still comes
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].losses.iteration, static_cast<int>(i) + 1);
    EXPECT_EQ(seen[i].losses.attention, t.losses()[i].attention);
    EXPECT_EQ(seen[i].losses.transport, t.losses()[i].transport);
    EXPECT_EQ(seen[i].iterations, 3);
    EXPECT_GT(seen[i].rate, 0);
  }
  EXPECT_EQ(seen.back().eta, 0);
  EXPECT_GT(seen.front().eta, 0);
  // The loss log reads back what the trainer logged (9 significant digits).
  const std::vector<LossRow> log = read_loss_log(dir + "/run/loss.csv");
  ASSERT_EQ(log.size(), 3u);
  for (std::size_t i = 0; i < log.size(); ++i) {
    EXPECT_EQ(log[i].iteration, t.losses()[i].iteration);
    EXPECT_NEAR(log[i].attention, t.losses()[i].attention, 1e-6 * t.losses()[i].attention);
    EXPECT_NEAR(log[i].seconds, t.losses()[i].seconds, 1e-6);
  }
  // A damaged log names the file and the line.
  auto fails = [&](const std::string& text, const std::string& expect) {
    const std::string f = dir + "/bad.csv";
    write_file_atomic(f, text);
    try {
      read_loss_log(f);
      ADD_FAILURE() << "read " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(f + ":" + expect), std::string::npos) << e.what();
    }
  };
  const std::string head = "iteration,attention_loss,transport_loss,seconds\n";
  fails(head + "1,2,3,4\n2,x,3,4\n", "line 3: attention_loss: not a number: x");
  fails(head + "1,2,3\n", "line 2: expected 4 comma-separated values, found 3");
  fails(head + "2,2,3,4\n2,2,3,4\n", "line 3: iteration 2 does not follow 2");
  fails("iter,a\n", "line 1: expected the header");
  fails("", "line 1: empty file");
  EXPECT_THROW(read_loss_log(dir + "/none.csv"), Error);
  write_file_atomic(dir + "/header_only.csv", head);
  EXPECT_EQ(read_loss_log(dir + "/header_only.csv").size(), 0u);
}

TEST(Learning, FindRunsListsCheckpointsWithTheirLossesAndErrors) {
  const std::string dir = temp_dir("runs");
  const DemoDataset ds = one_demo_dataset(dir + "/demos/toy");
  TrainConfig tc = tiny_train_config(5, 4);
  tc.profile = "tiny";
  const std::string run = table_run_dir(dir, "toy", 1);
  EXPECT_EQ(run, dir + "/runs/toy_n1");
  Trainer t(tc, ds, run);
  ASSERT_EQ(t.run({}, nullptr, 2), TrainStatus::Stopped);
  std::filesystem::create_directories(dir + "/runs/broken");
  write_file_atomic(dir + "/runs/broken/checkpoint.inkckpt", "INKCKPT\nnot a checkpoint");
  const std::vector<RunInfo> runs = find_runs(dir);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].dir, dir + "/runs/broken");
  EXPECT_NE(runs[0].error.find(dir + "/runs/broken/checkpoint.inkckpt:"), std::string::npos)
      << runs[0].error;
  EXPECT_EQ(runs[1].checkpoint, Trainer::checkpoint_file(run));
  EXPECT_EQ(runs[1].error, "");
  EXPECT_EQ(runs[1].header.iteration, 2);
  EXPECT_EQ(runs[1].header.config.iterations, 4);
  EXPECT_EQ(runs[1].header.config.profile, "tiny");
  EXPECT_TRUE(runs[1].header.weights.empty());
  ASSERT_TRUE(runs[1].has_loss);
  EXPECT_EQ(runs[1].loss.iteration, 2);
  EXPECT_NEAR(runs[1].loss.transport, t.losses()[1].transport, 1e-6 * t.losses()[1].transport);
  // The header read agrees with the full load.
  const Checkpoint full = load_checkpoint(runs[1].checkpoint);
  EXPECT_EQ(full.rng_state, runs[1].header.rng_state);
  EXPECT_EQ(full.demos, runs[1].header.demos);
  EXPECT_FALSE(full.weights.empty());
  // A damaged loss log leaves the checkpoint usable.
  write_file_atomic(run + "/loss.csv",
                    "iteration,attention_loss,transport_loss,seconds\n1,x,1,1\n");
  const std::vector<RunInfo> again = find_runs(dir);
  EXPECT_EQ(again[1].error, "");
  EXPECT_FALSE(again[1].has_loss);
  EXPECT_NE(again[1].loss_error.find(run + "/loss.csv:line 2:"), std::string::npos)
      << again[1].loss_error;
  // Depth 0 looks at the folder itself only; a file is not a folder.
  EXPECT_EQ(find_runs(dir, 0).size(), 0u);
  EXPECT_EQ(find_runs(run, 0).size(), 1u);
  try {
    find_runs(dir + "/demos/toy/" + demo_file_name(0));
    ADD_FAILURE() << "listed a file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a folder"), std::string::npos) << e.what();
  }
}

TEST(Learning, TableProfileIsTheProfileOfTheFoldersCells) {
  const std::string dir = temp_dir("table-profile");
  EXPECT_EQ(table_profile(dir), "");  // no cells folder
  std::filesystem::create_directories(dir + "/cells");
  write_file_atomic(dir + "/cells/a_damaged.json", "{not json");
  write_file_atomic(dir + "/cells/b_n1.json", R"({"mean_reward": 0.9, "episodes": 100})");
  EXPECT_EQ(table_profile(dir), "");  // a damaged cell, a cell without a profile
  write_file_atomic(dir + "/cells/c_n10.json", R"({"mean_reward": 0.9, "profile": "paper"})");
  write_file_atomic(dir + "/cells/d_n100.json", R"({"mean_reward": 0.9, "profile": "quick"})");
  EXPECT_EQ(table_profile(dir), "paper");  // the first cell by name that names one
}

TEST(Learning, PaperTableReadsBackWithThePaperNumbers) {
  const std::string dir = temp_dir("table");
  TableOptions o;
  o.profile = learning_profile("quick");
  o.out_dir = dir;
  o.tasks = {"remove-obstacles"};
  o.demos = {1, 10};
  std::filesystem::create_directories(dir + "/cells");
  write_file_atomic(dir + "/cells/remove-obstacles_n1.json",
                    R"({"mean_reward": 0.8, "std_error": 0.05, "episodes": 50,
                        "success_rate": 0.6})");
  write_file_atomic(dir + "/cells/remove-obstacles_oracle.json",
                    R"({"mean_reward": 1.0, "std_error": 0.0, "episodes": 50, "success_rate": 1})");
  write_file_atomic(dir + "/cells/remove-obstacles_noop.json",
                    R"({"mean_reward": 0.5, "std_error": 0.0, "episodes": 50, "success_rate": 0})");
  write_paper_table(o);
  const std::vector<TableRow> rows = read_paper_table(dir);
  ASSERT_EQ(rows.size(), 3u);  // n=10 and random have no cell yet
  EXPECT_EQ(rows[0].task, "remove-obstacles");
  EXPECT_EQ(rows[0].row, "learned");
  EXPECT_EQ(rows[0].demos, 1);
  EXPECT_DOUBLE_EQ(rows[0].mean_reward, 0.8);
  EXPECT_DOUBLE_EQ(rows[0].std_error, 0.05);
  EXPECT_EQ(rows[0].episodes, 50);
  EXPECT_DOUBLE_EQ(rows[0].paper, paper_reward("remove-obstacles", 1));
  EXPECT_NEAR(rows[0].success_rate, 0.6, 1e-9);
  EXPECT_NEAR(rows[0].gain, (0.8 - 0.5) / (1.0 - 0.5), 1e-6);  // normalised gain
  EXPECT_EQ(rows[1].row, "oracle");
  EXPECT_EQ(rows[1].demos, 0);
  EXPECT_LT(rows[1].paper, 0);
  EXPECT_EQ(rows[2].row, "noop");
  EXPECT_NEAR(rows[2].success_rate, 0.0, 1e-9);
  const std::string md = read_file(dir + "/table.md", 1 << 20);
  EXPECT_NE(md.find("| remove-obstacles | learned (quick) | 0.80 +- 0.05 (0.94) s 60% g 0.60 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| remove-obstacles | noop | 0.50 +- 0.00 s 0% |"), std::string::npos) << md;
  // A table.csv of the earlier layout (no success rate, no gain) still reads.
  const std::string older = temp_dir("table_old");
  write_file_atomic(older + "/table.csv",
                    "task,row,demos,mean_reward,std_error,episodes,paper\n"
                    "remove-obstacle,learned,1,1,0,10,1\nremove-obstacle,random,,0.5,0,10,\n");
  const std::vector<TableRow> old_rows = read_paper_table(older);
  ASSERT_EQ(old_rows.size(), 2u);
  EXPECT_LT(old_rows[0].success_rate, 0);
  EXPECT_TRUE(std::isnan(old_rows[0].gain));
  // The quick cells are never shown (or skipped as done) under the paper profile's name.
  TableOptions paper = o;
  paper.profile = learning_profile("paper");
  try {
    write_paper_table(paper);
    FAIL() << "a 50-episode cell passed as a paper one";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "_oracle.json:episodes: made with 50 test episodes, this table asks for 100"),
              std::string::npos)
        << e.what();
  }
  write_file_atomic(dir + "/cells/remove-obstacles_n10.json",
                    R"({"mean_reward": 0.9, "std_error": 0.05, "episodes": 50, "iterations": 400,
                        "profile": "paper"})");
  EXPECT_THROW(write_paper_table(o), Error);  // a cell labelled paper in a quick table
  write_file_atomic(dir + "/table.csv",
                    "task,row,demos,mean_reward,std_error,episodes,paper\nx,learned,0,1,0,1,\n");
  try {
    read_paper_table(dir);
    FAIL() << "read demos 0";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/table.csv:line 2: demos"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(read_paper_table(dir + "/missing"), Error);
}

}  // namespace
}  // namespace ink
