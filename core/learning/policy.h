#pragma once
// Transporter-network policy (Zeng et al.; architecture from the paper and the public Ravens /
// CLIPort descriptions): an attention FCN gives the pick heatmap over H x W, a transport
// module (key and query FCNs, the crop around the pick rotated into k bins,
// cross-correlation) gives the place heatmaps over H x W x k. LibTorch lives only in
// policy.cpp: this header is plain C++.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/learning/learning_image.h"
#include "core/sim/environment.h"

namespace ink {

/// Network size: the paper's ResNet43_8s, a light variant with half the filters everywhere
/// (a quarter of the parameters and FLOPs) for the quick profile, and a tiny one with a
/// quarter of the filters for the unit tests (seconds on a busy machine).
enum class NetSize { ResNet43, Light, Tiny };

/// How the transport cross-correlates the rotated query features with the key features.
/// Both give the same logits (tested); Fft is the default because it is the fastest
/// (bench_learning, docs/learning.md).
enum class Correlation {
  Fft,    ///< rfft2 of key and query, product with the conjugate, summed over channels, irfft2
  Valid,  ///< explicit padding by crop/2 then conv2d with a VALID crop x crop kernel
};

/// Weight initialisation of every convolution.
enum class WeightInit {
  Glorot,  ///< Glorot-uniform weights, zero biases (Ravens / Keras); the default
  Torch,   ///< LibTorch's default (kaiming_uniform a = sqrt(5), uniform biases): checkpoints
           ///< made before the choice existed, and the A/B baseline
};

/// The CPUs this process may run on (its affinity mask, as `nproc` counts), at least 1: the
/// default thread count of policies, training and evaluation.
int default_threads();

/// Policy settings (part of every checkpoint).
struct PolicyConfig {
  NetSize net = NetSize::ResNet43;
  Correlation correlation = Correlation::Fft;
  int rotations = 8;            ///< k, the paper's rotation bins
  int crop = 64;                ///< transport crop side in (learning-image) pixels, a multiple of 8
  int downsample = 1;           ///< observation downsampling before the nets (quick profile: 2)
  int threads = default_threads();  ///< at::set_num_threads (OpenMP starts with 1 thread)
  double learning_rate = 1e-4;  ///< Adam, both modules
  std::uint64_t seed = 0;       ///< weight initialisation
  WeightInit init = WeightInit::Glorot;
  /// Factor on the transport's correlation logits; 0 = the default for `init`
  /// (transport_logit_scale()): 1 / sqrt(crop^2 x 3) with Glorot weights, whose features
  /// correlated over crop x crop x 3 values otherwise start with logits in the hundreds (first
  /// loss ~60 nats, later blow-ups), 1 with LibTorch's.
  double logit_scale = 0;
  /// The attention sees the image inside a frame of crop / 2 pixels on every side filled with
  /// each channel's median over the image (the table, which goes on beyond the workspace), and
  /// its logits are cropped back to the image: the convolutions' zero padding meets the frame,
  /// not the image's border (Ravens pads its attention's input as well). Without it one
  /// demonstration trains an attention whose argmax sits in an image corner (docs/learning.md
  /// "The corner picks of one demonstration"). False: the bare image (checkpoints made before).
  bool attention_frame = true;
};

/// The logit factor a configuration uses (its logit_scale, or the default for its init).
double transport_logit_scale(const PolicyConfig& c);

/// A probability map over the image (row-major, row 0 at y = 0), sums to 1 over its support.
struct Heatmap {
  int cols = 0, rows = 0;
  std::vector<float> p;
  float at(int col, int row) const { return p[static_cast<std::size_t>(row) * cols + col]; }
};

/// What the policy decides for one observation.
struct PolicyOutput {
  Heatmap pick;                ///< attention softmax over H x W
  std::vector<Heatmap> place;  ///< transport softmax over H x W x k, one map per bin (joint)
  Pixel pick_pixel, place_pixel;
  int place_bin = 0;
  Action action;  ///< pick (x, y, yaw from the heightmap), place (x, y, pick yaw + bin angle)
};

/// Losses of one training step (cross-entropy, nats).
struct StepLosses {
  double attention = 0, transport = 0;
};

/// Largest differences between two computations of the same FCN, each relative to the largest
/// magnitude of the reference (Policy::compare_kernels).
struct KernelCheck {
  double output = 0;    ///< of the outputs
  double gradient = 0;  ///< of the gradients, worst parameter tensor
};

/// The two Transporter modules with their Adam optimisers.
class Policy {
 public:
  /// Builds both modules (weights seeded by config.seed); sets the torch thread count.
  explicit Policy(PolicyConfig config = {});
  ~Policy();
  Policy(Policy&&) noexcept;
  Policy& operator=(Policy&&) noexcept;

  const PolicyConfig& config() const { return config_; }

  /// Full decision on a fused observation (pick yaw from its heightmap, see grasp_yaw.h).
  PolicyOutput act(const FusedHeightmap& observation) const;
  /// The decision for a given pick pixel of the learning image (e.g. one a user chose): place
  /// heatmaps, place argmax and action as act() computes them for its own pick; `pick` of the
  /// output is left empty (the attention is not run).
  PolicyOutput act(const FusedHeightmap& observation, Pixel pick) const;
  /// Attention softmax of a prepared image.
  Heatmap pick_heatmap(const LearnImage& image) const;
  /// Transport logits for a pick pixel: k * rows * cols values, bin-major.
  std::vector<float> place_logits(const LearnImage& image, Pixel pick) const;
  /// Same with an explicit correlation method (the test that the variants agree).
  std::vector<float> place_logits(const LearnImage& image, Pixel pick, Correlation method) const;

  /// One Adam step of the attention on (image, pick pixel); returns the loss before the step.
  double train_attention(const LearnImage& image, Pixel pick);
  /// One Adam step of the transport on (image, pick, place, bin); returns the loss.
  double train_transport(const LearnImage& image, const PlaceLabel& label);
  /// Both, as one training iteration (batch 1).
  StepLosses train_step(const LearnImage& image, const PlaceLabel& label);

  /// Parameter counts.
  std::int64_t attention_parameters() const;
  std::int64_t transport_parameters() const;

  /// Weights and optimiser state as bytes (torch archive), and back. load_state throws
  /// ink::Error(file, "weights", reason) if the bytes do not fit this configuration.
  std::string save_state() const;
  void load_state(const std::string& bytes, const std::string& file = "");

  /// Parameter count of a bare ResNet43_8s (or light) FCN with the given channels.
  static std::int64_t fcn_parameters(NetSize size, int in_channels, int out_channels);
  /// Output shape {channels, rows, cols} of that FCN on a rows x cols input (rows and cols
  /// multiples of 8).
  static std::vector<std::int64_t> fcn_output_shape(NetSize size, int in_channels, int out_channels,
                                                    int rows, int cols);

  /// The FCN's convolutions as the policy runs them (oneDNN, Winograd for 3x3) against
  /// LibTorch's own conv2d: one FCN (4 -> out_channels, weights seeded), a seeded random
  /// input batch x 4 x rows x cols and a random linear loss; outputs and all parameter
  /// gradients.
  static KernelCheck compare_kernels(NetSize size, int out_channels, int batch, int rows, int cols,
                                     std::uint64_t seed);

  /// Correlation alone on given features (the rotation test on constructed features):
  /// key is channels x (rows + crop) x (cols + crop) (padded by crop/2, channel-major), the
  /// query source has the same layout; the crop around `pick` of the source is rotated into
  /// k bins and correlated with the key. Returns k * rows * cols logits.
  static std::vector<float> correlate(const std::vector<float>& key,
                                      const std::vector<float>& query_source, int channels,
                                      int rows, int cols, Pixel pick, int crop, int rotations,
                                      Correlation method);

 private:
  struct Impl;
  /// act()'s transport half on a prepared image.
  PolicyOutput place_for(const FusedHeightmap& observation, const LearnImage& image,
                         Pixel pick) const;
  PolicyConfig config_;
  std::unique_ptr<Impl> impl_;
};

/// The action a policy takes for given pixels of its learning image `image` (made from
/// `observation`): pick and place at the pixel centres, pick yaw from the observation's
/// heightmap (grasp_yaw.h), place yaw = pick yaw + bin angle. Policy::act uses it for its
/// argmax; training labels replayed through it must solve the demonstration (tested).
Action pixel_action(const FusedHeightmap& observation, const LearnImage& image, Pixel pick,
                    Pixel place, int bin, int rotations);

/// Angle of rotation bin `bin` (radians, counter-clockwise seen from above).
double bin_angle(int bin, int rotations);
/// The bin nearest to an angle (wrapped into [0, k)).
int angle_bin(double angle, int rotations);

/// Names for configs and files.
const char* to_string(NetSize s);
const char* to_string(Correlation c);
const char* to_string(WeightInit w);
bool parse_net_size(const std::string& s, NetSize* out);
bool parse_correlation(const std::string& s, Correlation* out);
bool parse_weight_init(const std::string& s, WeightInit* out);

}  // namespace ink
