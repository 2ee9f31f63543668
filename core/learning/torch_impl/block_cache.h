#pragma once
// Private to core/learning's LibTorch translation units: torch's CPU allocator with a cache of
// freed blocks (block_cache.cpp).

namespace ink::torch_impl {

/// Installs the caching allocator as torch's CPU allocator (once per process; later calls do
/// nothing).
void install_block_cache();

}  // namespace ink::torch_impl
