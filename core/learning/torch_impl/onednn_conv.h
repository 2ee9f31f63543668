#pragma once
// Private to core/learning's LibTorch translation units: the FCNs' convolutions by oneDNN
// directly (onednn_conv.cpp), on activations in oneDNN's blocked layout.

#include <cstdint>

namespace at {
class Tensor;  // at::Tensor; the definition stays in the .cpp files that include torch
}

namespace ink::onednn {

/// N x C x H x W -> the blocked layout N x ceil(C/B) x H x W x B (channels beyond C zero).
at::Tensor to_blocked(const at::Tensor& x);
/// The first c channels of a blocked tensor as N x c x H x W (a view when they fit one block).
at::Tensor from_blocked(const at::Tensor& x, std::int64_t c);
/// Bilinear x2 (align_corners false) of a blocked tensor.
at::Tensor upsample2(const at::Tensor& x);
/// Convolution with padding kernel / 2 of x (blocked, or the N x C x H x W image of a first
/// layer) by `weight` and `bias`; differentiable when grad mode is on (oneDNN's backward
/// passes), else the forward primitive alone.
at::Tensor conv(const at::Tensor& x, const at::Tensor& weight, const at::Tensor& bias,
                std::int64_t stride);

}  // namespace ink::onednn
