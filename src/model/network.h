// The denoising networks (libtorch). Private to model/ and sampling/: nothing outside those two
// folders includes torch. Both are Conv1d residual networks over time with Mish, a sinusoidal
// step embedding + MLP and a return embedding MLP phi(c) concatenated with it; both are fully
// convolutional, so a net trained on 33 states samples any horizon. The temporal U-Net follows
// Diffuser; the Eq-Net keeps one resolution and normalises each state on its own (config.h).
#pragma once

#include <torch/torch.h>

#include "ompl_ddp/model/config.h"

namespace ompl_ddp::model {

/// Mish activation, computed through the sigmoid (see network.cpp).
torch::Tensor fastMish(const torch::Tensor& x);

struct Conv1dBlockImpl : torch::nn::Module {
  Conv1dBlockImpl(int in, int out, int kernel, int groups);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Conv1d conv{nullptr};
  torch::nn::GroupNorm norm{nullptr};
};
TORCH_MODULE(Conv1dBlock);

/// The interface every denoiser has. x: (B, state_dim, L) noisy paths; mask: (B, 1, L)
/// known-state mask (ignored without a mask channel); k: (B) int64 diffusion steps; cond: (B, 1)
/// scaled returns; keep: (B, 1) 1 to use the condition, 0 to drop it (its embedding is zeroed);
/// scene: (B, sceneChannels(), L) the scene features (model/scene_features.h), undefined for a
/// network without scene input; scene_code: (B, sceneCodeSize()) the scene's code
/// (SceneInput::DistanceGlobal), undefined otherwise. Returns the prediction (B, state_dim, L) of
/// TrainConfig::prediction.
struct DenoiserImpl : torch::nn::Module {
  ~DenoiserImpl() override = default;
  virtual torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& mask, const torch::Tensor& k,
                                const torch::Tensor& cond, const torch::Tensor& keep, const torch::Tensor& scene,
                                const torch::Tensor& scene_code = {}) = 0;
};

/// The network's input channels: the states, the mask channel, the scene's and the ends' (NetworkConfig::end_input).
torch::Tensor networkInput(const NetworkConfig& config, const torch::Tensor& x, const torch::Tensor& mask, const torch::Tensor& scene);
using Denoiser = std::shared_ptr<DenoiserImpl>;

/// x̂_0 from the network's prediction at the noise level of x (sqrt(ab) and sqrt(1 - ab), each a
/// number or a tensor that broadcasts against x): from eps (x - sqrt(1 - ab) eps) / sqrt(ab),
/// from v sqrt(ab) x - sqrt(1 - ab) v, x0 as it is.
torch::Tensor predictedClean(Prediction kind, const torch::Tensor& x, const torch::Tensor& prediction, const torch::Tensor& sqrt_ab,
                             const torch::Tensor& sqrt_1mab);

/// The network of `config.architecture`.
Denoiser makeDenoiser(const NetworkConfig& config);

struct ResidualBlockImpl : torch::nn::Module {
  ResidualBlockImpl(int in, int out, int embed_dim, int kernel, int groups);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& embedding);
  Conv1dBlock first{nullptr}, second{nullptr};
  torch::nn::Linear embed{nullptr};
  torch::nn::Conv1d residual{nullptr};  // 1x1 when in != out
};
TORCH_MODULE(ResidualBlock);

struct TemporalUnetImpl : DenoiserImpl {
  explicit TemporalUnetImpl(const NetworkConfig& config);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& mask, const torch::Tensor& k,
                        const torch::Tensor& cond, const torch::Tensor& keep, const torch::Tensor& scene,
                        const torch::Tensor& scene_code = {}) override;

  NetworkConfig config;
  int dim;
  torch::nn::Sequential time_mlp{nullptr};
  torch::nn::Sequential cond_mlp{nullptr};
  std::vector<ResidualBlock> down_a, down_b, up_a, up_b;
  std::vector<torch::nn::Conv1d> downsample;
  std::vector<torch::nn::ConvTranspose1d> upsample;
  ResidualBlock mid_a{nullptr}, mid_b{nullptr};
  Conv1dBlock final_block{nullptr};
  torch::nn::Conv1d final_conv{nullptr};
};

/// LayerNorm over the channels of each state (B, C, L): statistics never mix states, so the
/// network stays shift-equivariant and does not depend on the path's length.
struct StateNormImpl : torch::nn::Module {
  explicit StateNormImpl(int channels);
  torch::Tensor forward(const torch::Tensor& x);
  torch::Tensor weight, bias;
};
TORCH_MODULE(StateNorm);

/// conv (replicate padding) -> StateNorm -> Mish -> + embedding -> conv -> StateNorm -> Mish,
/// plus the input (1x1 convolution when the widths differ).
struct LocalBlockImpl : torch::nn::Module {
  LocalBlockImpl(int in, int out, int embed_dim, int kernel);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& embedding);
  torch::nn::Conv1d conv1{nullptr}, conv2{nullptr};
  StateNorm norm1{nullptr}, norm2{nullptr};
  torch::nn::Linear embed{nullptr};
  torch::nn::Conv1d residual{nullptr};
};
TORCH_MODULE(LocalBlock);

struct EqNetImpl : DenoiserImpl {
  explicit EqNetImpl(const NetworkConfig& config);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& mask, const torch::Tensor& k,
                        const torch::Tensor& cond, const torch::Tensor& keep, const torch::Tensor& scene,
                        const torch::Tensor& scene_code = {}) override;

  NetworkConfig config;
  torch::nn::Sequential time_mlp{nullptr};
  torch::nn::Sequential cond_mlp{nullptr};
  torch::nn::Sequential code_mlp{nullptr};  // SceneInput::DistanceGlobal only
  std::vector<LocalBlock> blocks;
  torch::nn::Conv1d final_conv{nullptr};
};

/// Parameter count, for reports.
std::int64_t parameterCount(torch::nn::Module& module);

}  // namespace ompl_ddp::model
