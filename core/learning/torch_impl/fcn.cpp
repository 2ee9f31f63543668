#include "core/learning/torch_impl/fcn.h"

namespace ink::torch_impl {

namespace F = torch::nn::functional;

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

}  // namespace ink::torch_impl
