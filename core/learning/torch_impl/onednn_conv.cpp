// Every convolution of the FCNs, forward and backward, by oneDNN (the library LibTorch's own
// CPU convolutions run on), called directly so that the 3x3 stride-1 convolutions can use its
// Winograd F(4x4, 3x3) kernels: half the multiplications of the direct kernels, about half the
// time here (docs/learning.md). LibTorch 1.13 never asks oneDNN for Winograd, and its
// convolution dispatch sends 1x1 convolutions on one thread and small inputs to an im2col path
// on Debian's reference BLAS.
//
// Inside an FCN the activations stay in oneDNN's blocked layout: a torch tensor
// N x ceil(C/B) x H x W x B (nChw16c, B = 16 with AVX-512, else nChw8c), channels beyond C
// zero. Both Winograd and the direct kernels work on it as it is, ReLU and the residual adds
// are plain torch ops on it: no layout conversion between layers. All buffers come from
// torch's allocator (BlockCache).
#include "core/learning/torch_impl/onednn_conv.h"

#include <torch/torch.h>

#include <oneapi/dnnl/dnnl.hpp>

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <unordered_map>

#include <sched.h>

namespace ink::onednn {

namespace F = torch::nn::functional;

using dnnl::memory;
using Tag = memory::format_tag;

const dnnl::engine& engine() {
  static const dnnl::engine e(dnnl::engine::kind::cpu, 0);
  return e;
}

/// Channel block B of the activation layout.
std::int64_t block() {
  static const std::int64_t b = [] {
    const auto isa = static_cast<unsigned>(dnnl::get_effective_cpu_isa());
    const auto avx512 = static_cast<unsigned>(dnnl::cpu_isa::avx512_core);
    return (isa & avx512) == avx512 ? 16 : 8;
  }();
  return b;
}

memory::desc activation_desc(const memory::dims& nchw) {
  return {nchw, memory::data_type::f32, block() == 16 ? Tag::nChw16c : Tag::nChw8c};
}

/// x (N x C x H x W) in the blocked layout.
torch::Tensor to_blocked(const torch::Tensor& x) {
  const std::int64_t n = x.size(0), c = x.size(1), h = x.size(2), w = x.size(3), b = block();
  const std::int64_t cb = (c + b - 1) / b;
  const torch::Tensor p =
      c == cb * b ? x : F::pad(x, F::PadFuncOptions({0, 0, 0, 0, 0, cb * b - c}));
  return p.reshape({n, cb, b, h, w}).permute({0, 1, 3, 4, 2}).contiguous();
}

/// The first c channels of a blocked tensor as N x c x H x W (a view when they fit one block).
torch::Tensor from_blocked(const torch::Tensor& x, std::int64_t c) {
  const std::int64_t n = x.size(0), cb = x.size(1), h = x.size(2), w = x.size(3), b = x.size(4);
  if (cb == 1) return x.select(1, 0).narrow(3, 0, c).permute({0, 3, 1, 2});
  return x.permute({0, 1, 4, 2, 3}).reshape({n, cb * b, h, w}).narrow(1, 0, c);
}

/// Bilinear x2 (align_corners false) of a blocked tensor, by torch's channels-last kernel on
/// the view (N * C/B) x B x H x W; the result is blocked again without a copy.
torch::Tensor upsample2(const torch::Tensor& x) {
  const std::int64_t n = x.size(0), cb = x.size(1), h = x.size(2), w = x.size(3), b = x.size(4);
  const torch::Tensor u = F::interpolate(x.reshape({n * cb, h, w, b}).permute({0, 3, 1, 2}),
                                         F::InterpolateFuncOptions()
                                             .scale_factor(std::vector<double>{2.0, 2.0})
                                             .mode(torch::kBilinear)
                                             .align_corners(false));
  return u.permute({0, 2, 3, 1}).reshape({n, cb, 2 * h, 2 * w, b});
}

/// The primitives of one convolution shape. user_* describe the torch tensors' layouts, the
/// primitive descriptors their own (the same unless oneDNN has no fast kernel for the user
/// layouts, see plan()).
struct Plan {
  dnnl::convolution_forward::primitive_desc fwd;
  dnnl::convolution_backward_data::primitive_desc bwd_data;
  dnnl::convolution_backward_weights::primitive_desc bwd_weights;
  dnnl::convolution_forward run_fwd;
  dnnl::convolution_backward_data run_bwd_data;
  dnnl::convolution_backward_weights run_bwd_weights;
  memory::desc user_x, user_y, user_w;
  std::vector<std::int64_t> y_sizes;  ///< the blocked output tensor
};

/// batch, in and out channels, rows, cols, kernel, stride, input is the N x C x H x W image
/// (else blocked)
using Shape = std::array<std::int64_t, 8>;

/// With `any_layout` oneDNN picks the activation layouts and the calls reorder to and from them.
std::unique_ptr<Plan> make_plan(const Shape& sh, dnnl::algorithm alg, bool any_layout) {
  const auto [n, ic, oc, h, w, k, stride, image_input] = sh;
  const std::int64_t pad = k / 2;
  const std::int64_t oh = (h + 2 * pad - k) / stride + 1, ow = (w + 2 * pad - k) / stride + 1;
  const memory::dims src{n, ic, h, w}, wei{oc, ic, k, k}, bias{oc}, dst{n, oc, oh, ow},
      strides{stride, stride}, pads{pad, pad};
  const auto f32 = memory::data_type::f32;
  auto p = std::make_unique<Plan>();
  p->user_x = image_input ? memory::desc(src, f32, Tag::nchw) : activation_desc(src);
  p->user_y = activation_desc(dst);
  p->user_w = memory::desc(wei, f32, Tag::oihw);
  p->y_sizes = {n, (oc + block() - 1) / block(), oh, ow, block()};
  const memory::desc x = any_layout ? memory::desc(src, f32, Tag::any) : p->user_x;
  const memory::desc y = any_layout ? memory::desc(dst, f32, Tag::any) : p->user_y;
  const memory::desc wd(wei, f32, Tag::any), bd(bias, f32, Tag::x);
  dnnl::primitive_attr attr;  // scratchpads from torch's allocator
  attr.set_scratchpad_mode(dnnl::scratchpad_mode::user);
  p->fwd = {
      {dnnl::prop_kind::forward_training, alg, x, wd, bd, y, strides, pads, pads}, attr, engine()};
  p->bwd_data = {{alg, x, wd, y, strides, pads, pads}, attr, engine(), p->fwd};
  p->bwd_weights = {{alg, x, wd, bd, y, strides, pads, pads}, attr, engine(), p->fwd};
  p->run_fwd = dnnl::convolution_forward(p->fwd);
  p->run_bwd_data = dnnl::convolution_backward_data(p->bwd_data);
  p->run_bwd_weights = dnnl::convolution_backward_weights(p->bwd_weights);
  return p;
}

/// Whether oneDNN would run a plan with its (very slow) reference code; the image's gradient is
/// never needed.
bool slow(const Plan& p, bool image_input) {
  auto ref = [](const std::string& impl) { return impl.find("ref") != std::string::npos; };
  return ref(p.fwd.impl_info_str()) || ref(p.bwd_weights.impl_info_str()) ||
         (!image_input && ref(p.bwd_data.impl_info_str()));
}

/// The cached plan of a shape: Winograd for 3x3 stride 1 where oneDNN has a kernel for it on
/// this CPU (AVX-512, channels multiples of 16), the direct algorithm otherwise; on the
/// activation layout, or on oneDNN's choice where its kernels for the activation layout are
/// only the reference ones (the first layer's 4 channels, channels that are not a multiple of
/// the block).
const Plan& plan(const Shape& sh) {
  static std::mutex mutex;
  static std::map<Shape, std::unique_ptr<Plan>> plans;
  std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<Plan>& p = plans[sh];
  if (p) return *p;
  if (sh[5] == 3 && sh[6] == 1 && sh[1] % 16 == 0 && sh[2] % 16 == 0) {
    try {
      p = make_plan(sh, dnnl::algorithm::convolution_winograd, false);
    } catch (const dnnl::error&) {
    }
  }
  if (!p) p = make_plan(sh, dnnl::algorithm::convolution_direct, false);
  if (slow(*p, sh[7])) p = make_plan(sh, dnnl::algorithm::convolution_direct, true);
  return *p;
}

Shape shape_of(const torch::Tensor& x, const torch::Tensor& weight, std::int64_t stride) {
  return {x.size(0), weight.size(1), weight.size(0), x.size(2),
          x.size(3), weight.size(2), stride,         x.dim() == 4};
}

/// A float tensor big enough for a oneDNN memory of `d`.
torch::Tensor buffer(const memory::desc& d) {
  return torch::empty({static_cast<std::int64_t>((d.get_size() + 3) / 4)}, torch::kFloat32);
}

memory wrap(const memory::desc& d, const torch::Tensor& t) {
  return memory(d, engine(), t.data_ptr());
}

/// The scratchpad argument of a primitive: one buffer per thread, grown to the largest need
/// (Winograd's reach 130 MB at the paper's size), instead of a fresh one per call.
std::pair<const int, memory> scratchpad(const memory::desc& d) {
  thread_local torch::Tensor buf;
  if (!buf.defined() || static_cast<std::size_t>(buf.numel()) * 4 < d.get_size()) buf = buffer(d);
  return {DNNL_ARG_SCRATCHPAD, wrap(d, buf)};
}

void reorder(const memory::desc& from, const torch::Tensor& a, const memory::desc& to,
             const torch::Tensor& b, dnnl::stream& s) {
  memory ma = wrap(from, a), mb = wrap(to, b);
  dnnl::reorder(ma, mb).execute(s, ma, mb);
}

/// `t` (laid out as `from`) in layout `to`: `t` itself when they agree, else a copy.
torch::Tensor convert(const torch::Tensor& t, const memory::desc& from, const memory::desc& to,
                      dnnl::stream& s) {
  if (from == to) return t;
  torch::Tensor out = buffer(to);
  reorder(from, t, to, out, s);
  return out;
}

/// Where a primitive writes a result that belongs in `user` layout in `out`: `out` itself, or
/// a buffer that finish() copies into `out`.
struct Output {
  Output(const memory::desc& primitive, const memory::desc& user, const torch::Tensor& out)
      : primitive(primitive),
        user(user),
        out(out),
        mem(primitive == user ? out : buffer(primitive)) {}
  void finish(dnnl::stream& s) const {
    if (!(primitive == user)) reorder(primitive, mem, user, out, s);
  }
  memory arg() const { return wrap(primitive, mem); }
  memory::desc primitive, user;
  torch::Tensor out, mem;
};

/// Forward pass (x contiguous).
torch::Tensor forward(const Plan& p, const torch::Tensor& x, const torch::Tensor& weight,
                      const torch::Tensor& bias) {
  dnnl::stream s(engine());
  const torch::Tensor src = convert(x, p.user_x, p.fwd.src_desc(), s);
  const torch::Tensor w = convert(weight.contiguous(), p.user_w, p.fwd.weights_desc(), s);
  const torch::Tensor b = bias.contiguous();
  const Output y(p.fwd.dst_desc(), p.user_y, torch::empty(p.y_sizes, x.options()));
  p.run_fwd.execute(s, {{DNNL_ARG_SRC, wrap(p.fwd.src_desc(), src)},
                        {DNNL_ARG_WEIGHTS, wrap(p.fwd.weights_desc(), w)},
                        {DNNL_ARG_BIAS, wrap(p.fwd.bias_desc(), b)},
                        {DNNL_ARG_DST, y.arg()},
                        scratchpad(p.fwd.scratchpad_desc())});
  y.finish(s);
  s.wait();
  return y.out;
}

struct Conv : torch::autograd::Function<Conv> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x_in,
                               const torch::Tensor& weight, const torch::Tensor& bias,
                               std::int64_t stride) {
    const torch::Tensor x = x_in.contiguous();
    const Plan& p = plan(shape_of(x, weight, stride));
    ctx->save_for_backward({x, weight});
    ctx->saved_data["plan"] = reinterpret_cast<std::int64_t>(&p);  // plans live forever
    return onednn::forward(p, x, weight, bias);
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const Plan& p = *reinterpret_cast<const Plan*>(ctx->saved_data["plan"].toInt());
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &x = saved[0], &weight = saved[1];
    const torch::Tensor dy = grads[0].contiguous();
    dnnl::stream s(engine());
    torch::Tensor gx, gw, gb;
    if (ctx->needs_input_grad(0)) {
      const auto& bd = p.bwd_data;
      const torch::Tensor w = convert(weight.contiguous(), p.user_w, bd.weights_desc(), s);
      const torch::Tensor d = convert(dy, p.user_y, bd.diff_dst_desc(), s);
      const Output dx(bd.diff_src_desc(), p.user_x, torch::empty_like(x));
      p.run_bwd_data.execute(s, {{DNNL_ARG_DIFF_DST, wrap(bd.diff_dst_desc(), d)},
                                 {DNNL_ARG_WEIGHTS, wrap(bd.weights_desc(), w)},
                                 {DNNL_ARG_DIFF_SRC, dx.arg()},
                                 scratchpad(bd.scratchpad_desc())});
      dx.finish(s);
      gx = dx.out;
    }
    if (ctx->needs_input_grad(1) || ctx->needs_input_grad(2)) {
      const auto& bw = p.bwd_weights;
      const torch::Tensor src = convert(x, p.user_x, bw.src_desc(), s);
      const torch::Tensor d = convert(dy, p.user_y, bw.diff_dst_desc(), s);
      const Output dw(bw.diff_weights_desc(), p.user_w,
                      torch::empty_like(weight, torch::MemoryFormat::Contiguous));
      gb = torch::empty({weight.size(0)}, weight.options());
      p.run_bwd_weights.execute(s, {{DNNL_ARG_SRC, wrap(bw.src_desc(), src)},
                                    {DNNL_ARG_DIFF_DST, wrap(bw.diff_dst_desc(), d)},
                                    {DNNL_ARG_DIFF_WEIGHTS, dw.arg()},
                                    {DNNL_ARG_DIFF_BIAS, wrap(bw.diff_bias_desc(), gb)},
                                    scratchpad(bw.scratchpad_desc())});
      dw.finish(s);
      gw = dw.out;
    }
    s.wait();
    return {gx, gw, gb, torch::Tensor()};
  }
};

torch::Tensor conv(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias,
                   std::int64_t stride) {
  if (torch::GradMode::is_enabled()) return Conv::apply(x, weight, bias, stride);
  return forward(plan(shape_of(x, weight, stride)), x.contiguous(), weight, bias);
}

}  // namespace ink::onednn
