// The Transporter policy in LibTorch: its networks, attention and transport (pick heatmap,
// rotated crops correlated with the key features), their training steps and checkpoint state.
// With the oneDNN convolutions (torch_impl/onednn_conv.cpp) and the allocator
// (torch_impl/block_cache.cpp), the only translation units of core/learning that include torch;
// no header does: the rest of the module uses Policy's plain interface.
#include "core/learning/policy.h"

#include <torch/torch.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <sched.h>

#include "core/learning/grasp_yaw.h"
#include "core/learning/torch_impl/block_cache.h"
#include "core/learning/torch_impl/onednn_conv.h"
#include "core/util/error.h"

namespace ink {

// The fully convolutional networks of the Transporter (Ravens' ResNet43_8s and its lighter
// variants), their initialisation and how they run on inputs of any size.
namespace nn = torch::nn;
namespace F = torch::nn::functional;
namespace torch_impl {

/// The networks' output stride: inputs are padded to multiples of it.
constexpr int kStride = 8;

/// A conv layer (padding kernel / 2, no bias change), as the FCNs build them.
nn::Conv2d conv(int in, int out, int kernel, int stride = 1);

/// A conv layer on a blocked x (the first layer: on the N x C x H x W image): by oneDNN, or with
/// `reference` by LibTorch's own conv2d (the tests compare the two, outputs and gradients).
torch::Tensor run_conv(const nn::Conv2d& c, const torch::Tensor& x, bool reference);

/// Ravens' bottleneck block: 1x1 (f1, stride s) -> ReLU -> 3x3 (f2) -> ReLU -> 1x1 (f3), plus
/// the shortcut (a 1x1 conv with stride s in the conv block, the input in the identity block),
/// then ReLU unless it is one of the two head blocks.
struct BlockImpl : nn::Module {
  BlockImpl(int in, int f1, int f2, int f3, int stride, bool conv_shortcut, bool relu_out)
      : relu_out_(relu_out) {
    c1_ = register_module("c1", conv(in, f1, 1, stride));
    c2_ = register_module("c2", conv(f1, f2, 3));
    c3_ = register_module("c3", conv(f2, f3, 1));
    if (conv_shortcut) shortcut_ = register_module("shortcut", conv(in, f3, 1, stride));
  }
  /// In place where autograd allows (no conv keeps its output for the backward pass).
  torch::Tensor forward(const torch::Tensor& x, bool reference) {
    torch::Tensor y = run_conv(c1_, x, reference).relu_();
    y = run_conv(c2_, y, reference).relu_();
    y = run_conv(c3_, y, reference);
    y.add_(shortcut_.is_empty() ? x : run_conv(shortcut_, x, reference));
    return relu_out_ ? y.relu_() : y;
  }
  bool relu_out_;
  nn::Conv2d c1_{nullptr}, c2_{nullptr}, c3_{nullptr}, shortcut_{nullptr};
};
TORCH_MODULE(Block);

/// ResNet43_8s (Ravens): 3x3 conv 64 + ReLU; (conv block, identity block) stages 64 s1,
/// 128 s2, 256 s2, 512 s2, then 256, 128, 64 each followed by bilinear x2, then [16, 16, out]
/// without the last ReLU. No batchnorm. Light: half the filters in every layer.
struct FcnImpl : nn::Module {
  FcnImpl(NetSize size, int in, int out) : out_(out) {
    const int d = size == NetSize::Tiny ? 4 : size == NetSize::Light ? 2 : 1;
    stem_ = register_module("stem", conv(in, 64 / d, 3));
    int ch = 64 / d;
    int index = 0;
    auto stage = [&](int f, int stride, bool up, bool relu) {
      blocks_.push_back(
          register_module("b" + std::to_string(index++), Block(ch, f, f, f, stride, true, relu)));
      ch = f;
      blocks_.push_back(
          register_module("b" + std::to_string(index++), Block(f, f, f, f, 1, false, relu)));
      upsample_.push_back(up);
    };
    for (auto [f, s] : {std::pair{64, 1}, {128, 2}, {256, 2}, {512, 2}})
      stage(f / d, s, false, true);
    for (int f : {256, 128, 64}) stage(f / d, 1, true, true);
    // Head: [16, 16, out] conv block and identity block, no final ReLU.
    const int fh = 16 / d;
    blocks_.push_back(
        register_module("b" + std::to_string(index++), Block(ch, fh, fh, out, 1, true, false)));
    blocks_.push_back(
        register_module("b" + std::to_string(index++), Block(out, fh, fh, out, 1, false, false)));
    upsample_.push_back(false);
  }
  /// N x in x H x W -> N x out x H x W (H, W multiples of 8).
  torch::Tensor forward(const torch::Tensor& image) {
    torch::Tensor x = run_conv(stem_, image, reference_).relu_();
    for (std::size_t s = 0; s < upsample_.size(); ++s) {
      x = blocks_[2 * s]->forward(x, reference_);
      x = blocks_[2 * s + 1]->forward(x, reference_);
      if (upsample_[s]) x = onednn::upsample2(x);
    }
    return onednn::from_blocked(x, out_);
  }
  int out_;
  bool reference_ = false;  ///< LibTorch's conv2d instead of the oneDNN path (tests)
  nn::Conv2d stem_{nullptr};
  std::vector<Block> blocks_;
  std::vector<bool> upsample_;
};
TORCH_MODULE(Fcn);

/// An FCN of `c`'s size on 4 input channels with `out` outputs, initialised as `c` says.
Fcn make_fcn(const PolicyConfig& c, int out);

/// The FCN on an input of any size: padded to the network stride, the output cropped back.
torch::Tensor run_fcn(Fcn& net, const torch::Tensor& x);

nn::Conv2d conv(int in, int out, int kernel, int stride) {
  return nn::Conv2d(nn::Conv2dOptions(in, out, kernel).stride(stride).padding(kernel / 2));
}

torch::Tensor run_conv(const nn::Conv2d& c, const torch::Tensor& x, bool reference) {
  const std::int64_t stride = (*c->options.stride())[0];
  if (reference) {
    const torch::Tensor in = x.dim() == 4 ? x : onednn::from_blocked(x, c->weight.size(1));
    return onednn::to_blocked(torch::conv2d(in, c->weight, c->bias, stride, c->weight.size(2) / 2));
  }
  return onednn::conv(x, c->weight, c->bias, stride);
}

namespace {

int round_up(int v, int m) {
  return (v + m - 1) / m * m;
}

/// Pads bottom/right with zeros to multiples of the network stride.
torch::Tensor pad_to_stride(const torch::Tensor& x) {
  const int h = static_cast<int>(x.size(2)), w = static_cast<int>(x.size(3));
  const int ph = round_up(h, kStride) - h, pw = round_up(w, kStride) - w;
  if (!ph && !pw) return x;
  return F::pad(x, F::PadFuncOptions({0, pw, 0, ph}));
}

}  // namespace

torch::Tensor run_fcn(Fcn& net, const torch::Tensor& x) {
  const auto h = x.size(2), w = x.size(3);
  return net->forward(pad_to_stride(x)).slice(2, 0, h).slice(3, 0, w);
}

namespace {

/// Glorot-uniform weights (limit sqrt(6 / (fan_in + fan_out)), fans counting the kernel
/// area) and zero biases for every convolution of `net`.
void glorot_init(nn::Module& net) {
  torch::NoGradGuard no_grad;
  for (auto& p : net.named_parameters()) {
    if (p.value().dim() == 4)
      nn::init::xavier_uniform_(p.value());
    else
      p.value().zero_();
  }
}

}  // namespace

Fcn make_fcn(const PolicyConfig& c, int out) {
  Fcn f(c.net, 4, out);
  if (c.init == WeightInit::Glorot) glorot_init(*f);
  return f;
}

}  // namespace torch_impl

namespace {

using torch_impl::Fcn;
using torch_impl::kStride;
using torch_impl::make_fcn;
using torch_impl::run_fcn;

torch::Tensor to_tensor(const LearnImage& im) {
  if (im.cols <= 0 || im.rows <= 0 || im.data.size() != 4u * im.cols * im.rows)
    throw std::invalid_argument("LearnImage: expected 4 channels of cols x rows");
  return torch::from_blob(const_cast<float*>(im.data.data()), {1, 4, im.rows, im.cols},
                          torch::kFloat32)
      .clone();
}

/// k rotated crops (crop x crop) around `pick` of `padded` (1 x C x Hp x Wp, the image padded by
/// crop/2): bin b shows the neighbourhood turned by +b * 2 pi / k about the pick pixel's centre
/// (counter-clockwise in the x = col, y = row frame). Bin 0 is an exact copy.
torch::Tensor rotated_crops(const torch::Tensor& padded, Pixel pick, int crop, int k) {
  const int hp = static_cast<int>(padded.size(2)), wp = static_cast<int>(padded.size(3));
  const int h = crop / 2;
  std::vector<float> grid(static_cast<std::size_t>(k) * crop * crop * 2);
  std::size_t i = 0;
  for (int b = 0; b < k; ++b) {
    const double a = bin_angle(b, k), ca = std::cos(a), sa = std::sin(a);
    for (int u = 0; u < crop; ++u)
      for (int v = 0; v < crop; ++v) {
        const double dx = v - h, dy = u - h;
        const double sx = pick.col + h + (ca * dx + sa * dy);  // R(-a) d
        const double sy = pick.row + h + (-sa * dx + ca * dy);
        grid[i++] = static_cast<float>((2 * sx + 1) / wp - 1);
        grid[i++] = static_cast<float>((2 * sy + 1) / hp - 1);
      }
  }
  torch::Tensor g = torch::from_blob(grid.data(), {k, crop, crop, 2}, torch::kFloat32).clone();
  return F::grid_sample(padded.expand({k, -1, -1, -1}), g,
                        F::GridSampleFuncOptions()
                            .mode(torch::kBilinear)
                            .padding_mode(torch::kZeros)
                            .align_corners(false));
}

/// Cross-correlation of query features q (k x C x crop x crop) with key features
/// (1 x C x Hk x Wk, Hk >= rows + crop - 1): out[b, r, c] = sum q[b, ch, u, v] key[ch, r+u, c+v],
/// for r < rows, c < cols. Returns k x rows x cols.
torch::Tensor correlate_features(const torch::Tensor& key, const torch::Tensor& q, int rows,
                                 int cols, Correlation method) {
  if (method == Correlation::Valid)
    return torch::conv2d(key.contiguous(), q.contiguous())  // channels-last: 10x slower
        .squeeze(0)
        .slice(1, 0, rows)
        .slice(2, 0, cols);
  const std::vector<std::int64_t> s{key.size(2), key.size(3)};
  const torch::Tensor kf = torch::fft::rfft2(key, s);  // 1 x C x Hk x (Wk/2+1)
  const torch::Tensor qf = torch::fft::rfft2(q, s);    // k x C x ...
  const torch::Tensor prod = (kf * qf.conj()).sum(1);  // k x Hk x (Wk/2+1)
  return torch::fft::irfft2(prod, s).slice(1, 0, rows).slice(2, 0, cols);
}

std::int64_t count(const nn::Module& m) {
  std::int64_t n = 0;
  for (const auto& p : m.parameters()) n += p.numel();
  return n;
}

}  // namespace

double bin_angle(int bin, int rotations) {
  return 2 * M_PI * bin / rotations;
}

int angle_bin(double angle, int rotations) {
  const double step = 2 * M_PI / rotations;
  int b = static_cast<int>(std::lround(angle / step)) % rotations;
  return b < 0 ? b + rotations : b;
}

const char* to_string(NetSize s) {
  return s == NetSize::Tiny ? "tiny" : s == NetSize::Light ? "light" : "resnet43";
}
const char* to_string(Correlation c) {
  return c == Correlation::Valid ? "valid" : "fft";
}
const char* to_string(WeightInit w) {
  return w == WeightInit::Torch ? "torch" : "glorot";
}
bool parse_weight_init(const std::string& s, WeightInit* out) {
  if (s == "glorot") return *out = WeightInit::Glorot, true;
  if (s == "torch") return *out = WeightInit::Torch, true;
  return false;
}

double transport_logit_scale(const PolicyConfig& c) {
  if (c.logit_scale > 0) return c.logit_scale;
  return c.init == WeightInit::Glorot ? 1.0 / std::sqrt(3.0 * c.crop * c.crop) : 1.0;
}
bool parse_net_size(const std::string& s, NetSize* out) {
  if (s == "resnet43") return *out = NetSize::ResNet43, true;
  if (s == "light") return *out = NetSize::Light, true;
  if (s == "tiny") return *out = NetSize::Tiny, true;
  return false;
}
bool parse_correlation(const std::string& s, Correlation* out) {
  if (s == "fft") return *out = Correlation::Fft, true;
  if (s == "valid") return *out = Correlation::Valid, true;
  return false;
}

struct Policy::Impl {
  Impl(const PolicyConfig& c)
      : frame(c.attention_frame ? c.crop / 2 : 0),
        attention(make_fcn(c, 1)),
        key(make_fcn(c, 3)),
        query(make_fcn(c, 3)),
        logit_scale(transport_logit_scale(c)),
        opt_attention(attention->parameters(), torch::optim::AdamOptions(c.learning_rate)),
        opt_transport(
            [&] {
              auto p = key->parameters();
              for (auto& t : query->parameters()) p.push_back(t);
              return p;
            }(),
            torch::optim::AdamOptions(c.learning_rate)) {}
  int frame;  ///< pixels of table-coloured frame around the attention's input
  Fcn attention, key, query;
  double logit_scale;
  torch::optim::Adam opt_attention, opt_transport;

  torch::Tensor attention_logits(const torch::Tensor& x) {
    if (frame == 0) return run_fcn(attention, x).reshape({-1});
    const int64_t c = x.size(1), h = x.size(2), w = x.size(3);
    const torch::Tensor median = std::get<0>(x.flatten(2).median(2));  // 1 x C
    torch::Tensor framed =
        median.view({1, c, 1, 1}).expand({1, c, h + 2 * frame, w + 2 * frame}).clone();
    framed.slice(2, frame, frame + h).slice(3, frame, frame + w).copy_(x);
    return run_fcn(attention, framed)
        .slice(2, frame, frame + h)
        .slice(3, frame, frame + w)
        .reshape({-1});
  }
  torch::Tensor transport_logits(const torch::Tensor& x, Pixel pick, int crop, int k,
                                 Correlation method) {
    const int rows = static_cast<int>(x.size(2)), cols = static_cast<int>(x.size(3));
    const int h = crop / 2;
    const torch::Tensor padded = F::pad(x, F::PadFuncOptions({h, h, h, h}));
    const torch::Tensor kf = run_fcn(key, padded);
    const torch::Tensor qf = query->forward(rotated_crops(padded, pick, crop, k));
    const torch::Tensor l = correlate_features(kf, qf, rows, cols, method);  // k x rows x cols
    return logit_scale == 1.0 ? l : l * logit_scale;
  }
};

int default_threads() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return std::max(1, CPU_COUNT(&set));
}

Policy::Policy(PolicyConfig config) : config_(config) {
  if (config_.crop <= 0 || config_.crop % kStride)
    throw std::invalid_argument("PolicyConfig.crop must be a positive multiple of 8");
  if (config_.rotations < 1 || config_.downsample < 1 || config_.threads < 1)
    throw std::invalid_argument("PolicyConfig: rotations, downsample, threads must be >= 1");
  at::set_num_threads(config_.threads);
  torch_impl::install_block_cache();
  torch::manual_seed(config_.seed);
  impl_ = std::make_unique<Impl>(config_);
}

Policy::~Policy() = default;
Policy::Policy(Policy&&) noexcept = default;
Policy& Policy::operator=(Policy&&) noexcept = default;

Heatmap Policy::pick_heatmap(const LearnImage& image) const {
  torch::NoGradGuard no_grad;
  const torch::Tensor p = torch::softmax(impl_->attention_logits(to_tensor(image)), 0).contiguous();
  Heatmap h{image.cols, image.rows, {}};
  h.p.assign(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
  return h;
}

std::vector<float> Policy::place_logits(const LearnImage& image, Pixel pick) const {
  return place_logits(image, pick, config_.correlation);
}

std::vector<float> Policy::place_logits(const LearnImage& image, Pixel pick,
                                        Correlation method) const {
  torch::NoGradGuard no_grad;
  const torch::Tensor l =
      impl_->transport_logits(to_tensor(image), pick, config_.crop, config_.rotations, method)
          .contiguous();
  return {l.data_ptr<float>(), l.data_ptr<float>() + l.numel()};
}

PolicyOutput Policy::act(const FusedHeightmap& observation) const {
  const LearnImage im = make_learn_image(observation, config_.downsample);
  Heatmap pick = pick_heatmap(im);
  std::size_t best = 0;
  for (std::size_t i = 1; i < pick.p.size(); ++i)
    if (pick.p[i] > pick.p[best]) best = i;
  PolicyOutput out = place_for(
      observation, im, {static_cast<int>(best % im.cols), static_cast<int>(best / im.cols)});
  out.pick = std::move(pick);
  return out;
}

PolicyOutput Policy::act(const FusedHeightmap& observation, Pixel pick) const {
  const LearnImage im = make_learn_image(observation, config_.downsample);
  if (!im.contains(pick)) throw std::invalid_argument("Policy::act: pick pixel outside the image");
  return place_for(observation, im, pick);
}

PolicyOutput Policy::place_for(const FusedHeightmap& observation, const LearnImage& im,
                               Pixel pick) const {
  PolicyOutput out;
  out.pick_pixel = pick;
  std::vector<float> logits = place_logits(im, out.pick_pixel);
  // Joint softmax over H x W x k.
  float mx = logits[0];
  std::size_t arg = 0;
  for (std::size_t i = 0; i < logits.size(); ++i)
    if (logits[i] > mx) mx = logits[i], arg = i;
  double sum = 0;
  for (float& v : logits) sum += (v = std::exp(v - mx));
  const std::size_t plane = static_cast<std::size_t>(im.cols) * im.rows;
  for (int b = 0; b < config_.rotations; ++b) {
    Heatmap h{im.cols, im.rows, {}};
    h.p.resize(plane);
    for (std::size_t i = 0; i < plane; ++i)
      h.p[i] = static_cast<float>(logits[b * plane + i] / sum);
    out.place.push_back(std::move(h));
  }
  out.place_bin = static_cast<int>(arg / plane);
  out.place_pixel = {static_cast<int>(arg % plane % im.cols),
                     static_cast<int>(arg % plane / im.cols)};
  out.action = pixel_action(observation, im, out.pick_pixel, out.place_pixel, out.place_bin,
                            config_.rotations);
  return out;
}

Action pixel_action(const FusedHeightmap& observation, const LearnImage& im, Pixel pick,
                    Pixel place, int bin, int rotations) {
  Action a;
  im.world_of(pick, &a.pick.x, &a.pick.y);
  im.world_of(place, &a.place.x, &a.place.y);
  a.pick.yaw = grasp_yaw(observation, a.pick.x, a.pick.y);
  a.place.yaw = std::remainder(a.pick.yaw + bin_angle(bin, rotations), 2 * M_PI);
  return a;
}

double Policy::train_attention(const LearnImage& image, Pixel pick) {
  if (!image.contains(pick)) throw std::invalid_argument("train_attention: label outside image");
  impl_->opt_attention.zero_grad();
  const torch::Tensor logits = impl_->attention_logits(to_tensor(image));
  const torch::Tensor loss =
      -torch::log_softmax(logits, 0)[static_cast<std::int64_t>(pick.row) * image.cols + pick.col];
  loss.backward();
  impl_->opt_attention.step();
  return loss.item<double>();
}

double Policy::train_transport(const LearnImage& image, const PlaceLabel& label) {
  if (!image.contains(label.pick) || !image.contains(label.place) || label.bin < 0 ||
      label.bin >= config_.rotations)
    throw std::invalid_argument("train_transport: label outside image or bin range");
  impl_->opt_transport.zero_grad();
  const torch::Tensor logits = impl_
                                   ->transport_logits(to_tensor(image), label.pick, config_.crop,
                                                      config_.rotations, config_.correlation)
                                   .reshape({-1});
  const std::int64_t idx =
      (static_cast<std::int64_t>(label.bin) * image.rows + label.place.row) * image.cols +
      label.place.col;
  const torch::Tensor loss = -torch::log_softmax(logits, 0)[idx];
  loss.backward();
  impl_->opt_transport.step();
  return loss.item<double>();
}

StepLosses Policy::train_step(const LearnImage& image, const PlaceLabel& label) {
  StepLosses l;
  l.attention = train_attention(image, label.pick);
  l.transport = train_transport(image, label);
  return l;
}

std::int64_t Policy::attention_parameters() const {
  return count(*impl_->attention);
}
std::int64_t Policy::transport_parameters() const {
  return count(*impl_->key) + count(*impl_->query);
}

std::string Policy::save_state() const {
  torch::serialize::OutputArchive root;
  auto put = [&](const char* name, auto&& saver) {
    torch::serialize::OutputArchive a;
    saver(a);
    root.write(name, a);
  };
  put("attention", [&](auto& a) { impl_->attention->save(a); });
  put("key", [&](auto& a) { impl_->key->save(a); });
  put("query", [&](auto& a) { impl_->query->save(a); });
  put("adam_attention", [&](auto& a) { impl_->opt_attention.save(a); });
  put("adam_transport", [&](auto& a) { impl_->opt_transport.save(a); });
  std::ostringstream os;
  root.save_to(os);
  return os.str();
}

void Policy::load_state(const std::string& bytes, const std::string& file) {
  // torch's Module::load replaces parameters whatever their shape: load into fresh modules,
  // compare every shape with this configuration's, and only then take them.
  auto fresh = std::make_unique<Impl>(config_);
  auto shapes = [](Impl& m) {
    std::vector<std::vector<std::int64_t>> s;
    for (Fcn* f : {&m.attention, &m.key, &m.query})
      for (const auto& p : (*f)->parameters()) s.push_back(p.sizes().vec());
    return s;
  };
  const auto expect = shapes(*impl_);
  Impl* target = fresh.get();
  try {
    std::istringstream is(bytes);
    torch::serialize::InputArchive root;
    root.load_from(is);
    auto get = [&](const char* name, auto&& loader) {
      torch::serialize::InputArchive a;
      root.read(name, a);
      loader(a);
    };
    get("attention", [&](auto& a) { target->attention->load(a); });
    get("key", [&](auto& a) { target->key->load(a); });
    get("query", [&](auto& a) { target->query->load(a); });
    if (shapes(*target) != expect)
      throw Error(file, "weights", "do not fit this network configuration (other layer shapes)");
    get("adam_attention", [&](auto& a) { target->opt_attention.load(a); });
    get("adam_transport", [&](auto& a) { target->opt_transport.load(a); });
  } catch (const c10::Error& e) {
    std::string msg = e.what_without_backtrace();
    throw Error(file, "weights", "do not fit this network configuration: " + msg.substr(0, 200));
  }
  impl_ = std::move(fresh);
}

std::int64_t Policy::fcn_parameters(NetSize size, int in_channels, int out_channels) {
  Fcn net(size, in_channels, out_channels);
  return count(*net);
}

std::vector<std::int64_t> Policy::fcn_output_shape(NetSize size, int in_channels, int out_channels,
                                                   int rows, int cols) {
  torch::NoGradGuard no_grad;
  Fcn net(size, in_channels, out_channels);
  const torch::Tensor y = net->forward(torch::zeros({1, in_channels, rows, cols}));
  return {y.size(1), y.size(2), y.size(3)};
}

KernelCheck Policy::compare_kernels(NetSize size, int out_channels, int batch, int rows, int cols,
                                    std::uint64_t seed) {
  torch::manual_seed(seed);
  Fcn net(size, 4, out_channels);
  const torch::Tensor x = torch::randn({batch, 4, rows, cols});
  const torch::Tensor r = torch::randn({batch, out_channels, rows, cols});  // a random linear loss
  std::vector<torch::Tensor> out[2];
  for (int ref = 0; ref < 2; ++ref) {
    net->reference_ = ref == 1;
    for (auto& p : net->parameters()) p.mutable_grad() = torch::Tensor();
    const torch::Tensor y = net->forward(x);
    (y * r).sum().backward();
    out[ref].push_back(y.detach());
    for (const auto& p : net->parameters()) out[ref].push_back(p.grad());
  }
  auto rel = [](const torch::Tensor& a, const torch::Tensor& b) {
    return (a - b).abs().max().item<double>() / std::max(b.abs().max().item<double>(), 1e-30);
  };
  KernelCheck k;
  k.output = rel(out[0][0], out[1][0]);
  for (std::size_t i = 1; i < out[0].size(); ++i)
    k.gradient = std::max(k.gradient, rel(out[0][i], out[1][i]));
  return k;
}

std::vector<float> Policy::correlate(const std::vector<float>& key,
                                     const std::vector<float>& query_source, int channels, int rows,
                                     int cols, Pixel pick, int crop, int rotations,
                                     Correlation method) {
  torch::NoGradGuard no_grad;
  const std::size_t n = static_cast<std::size_t>(channels) * (rows + crop) * (cols + crop);
  if (key.size() != n || query_source.size() != n)
    throw std::invalid_argument("Policy::correlate: feature sizes do not match");
  auto t = [&](const std::vector<float>& v) {
    return torch::from_blob(const_cast<float*>(v.data()), {1, channels, rows + crop, cols + crop},
                            torch::kFloat32)
        .clone();
  };
  const torch::Tensor q = rotated_crops(t(query_source), pick, crop, rotations);
  const torch::Tensor l = correlate_features(t(key), q, rows, cols, method).contiguous();
  return {l.data_ptr<float>(), l.data_ptr<float>() + l.numel()};
}

}  // namespace ink
