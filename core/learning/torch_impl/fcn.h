#pragma once
// Private to core/learning's LibTorch translation units: the fully convolutional networks of
// the Transporter (Ravens' ResNet43_8s and its lighter variants), their initialisation and
// how they run on inputs of any size (fcn.cpp).

#include <torch/torch.h>

#include "core/learning/policy.h"
#include "core/learning/torch_impl/onednn_conv.h"

namespace ink::torch_impl {

namespace nn = torch::nn;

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

}  // namespace ink::torch_impl
