#include "network.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ompl_ddp::model {

namespace F = torch::nn::functional;

torch::Tensor fastMish(const torch::Tensor& x) {
  // fastMish(x) = x tanh(softplus(x)) = x (1 - 2 r^2 / (1 + r^2)) with r = sigmoid(-x): the same
  // function, about 6x faster than torch::mish in this libtorch build (whose mish kernel is
  // not vectorised), and stable for large |x|.
  if (torch::GradMode::is_enabled()) {
    const torch::Tensor r2 = torch::sigmoid(-x).square();
    return x * (1 - 2 * r2 / (r2 + 1));
  }
  torch::Tensor r2 = torch::sigmoid(-x).square_();
  const torch::Tensor d = r2 + 1;
  return x * r2.sub_(1).neg_().div_(d);
}

Conv1dBlockImpl::Conv1dBlockImpl(int in, int out, int kernel, int groups) {
  conv = register_module("conv", torch::nn::Conv1d(torch::nn::Conv1dOptions(in, out, kernel).padding(kernel / 2)));
  norm = register_module("norm", torch::nn::GroupNorm(torch::nn::GroupNormOptions(std::min(groups, out), out)));
}

torch::Tensor Conv1dBlockImpl::forward(const torch::Tensor& x) { return fastMish(norm(conv(x))); }

ResidualBlockImpl::ResidualBlockImpl(int in, int out, int embed_dim, int kernel, int groups) {
  first = register_module("first", Conv1dBlock(in, out, kernel, groups));
  second = register_module("second", Conv1dBlock(out, out, kernel, groups));
  embed = register_module("embed", torch::nn::Linear(embed_dim, out));
  if (in != out) residual = register_module("residual", torch::nn::Conv1d(torch::nn::Conv1dOptions(in, out, 1)));
}

torch::Tensor ResidualBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& embedding) {
  torch::Tensor h = first(x) + embed(fastMish(embedding)).unsqueeze(-1);
  h = second(h);
  return h + (residual ? residual(x) : x);
}

namespace {

// Sinusoidal embedding of the diffusion step, as in the transformer position encoding.
struct SinusoidalImpl : torch::nn::Module {
  explicit SinusoidalImpl(int d) : dim(d) {}
  torch::Tensor forward(const torch::Tensor& k) {
    const int half = dim / 2;
    const double scale = std::log(10000.0) / (half - 1);
    const torch::Tensor freqs = torch::exp(torch::arange(half, k.options().dtype(torch::kFloat32)) * -scale);
    const torch::Tensor args = k.to(torch::kFloat32).unsqueeze(1) * freqs.unsqueeze(0);
    return torch::cat({args.sin(), args.cos()}, 1);
  }
  int dim;
};
TORCH_MODULE(Sinusoidal);

struct MishImpl : torch::nn::Module {
  torch::Tensor forward(const torch::Tensor& x) { return fastMish(x); }
};
TORCH_MODULE(Mish);

}  // namespace

TemporalUnetImpl::TemporalUnetImpl(const NetworkConfig& cfg) : config(cfg), dim(cfg.base_dim) {
  const int embed_dim = 2 * dim;  // step embedding and return embedding, concatenated
  time_mlp = register_module("time_mlp", torch::nn::Sequential(Sinusoidal(dim), torch::nn::Linear(dim, 4 * dim),
                                                                 Mish(), torch::nn::Linear(4 * dim, dim)));
  cond_mlp = register_module("cond_mlp", torch::nn::Sequential(torch::nn::Linear(1, dim), Mish(),
                                                                 torch::nn::Linear(dim, 4 * dim), Mish(),
                                                                 torch::nn::Linear(4 * dim, dim)));
  std::vector<int> dims{cfg.state_dim + (cfg.mask_channel ? 1 : 0) + cfg.sceneChannels() + cfg.endChannels()};
  for (int m : cfg.dim_mults) dims.push_back(dim * m);
  const std::size_t levels = cfg.dim_mults.size();
  for (std::size_t i = 0; i < levels; ++i) {
    const std::string n = std::to_string(i);
    down_a.push_back(register_module("down_a" + n, ResidualBlock(dims[i], dims[i + 1], embed_dim, cfg.kernel, cfg.groups)));
    down_b.push_back(register_module("down_b" + n, ResidualBlock(dims[i + 1], dims[i + 1], embed_dim, cfg.kernel, cfg.groups)));
    if (i + 1 < levels) {
      downsample.push_back(register_module(
          "downsample" + n, torch::nn::Conv1d(torch::nn::Conv1dOptions(dims[i + 1], dims[i + 1], 3).stride(2).padding(1))));
    }
  }
  const int mid = dims.back();
  mid_a = register_module("mid_a", ResidualBlock(mid, mid, embed_dim, cfg.kernel, cfg.groups));
  mid_b = register_module("mid_b", ResidualBlock(mid, mid, embed_dim, cfg.kernel, cfg.groups));
  for (std::size_t i = levels - 1; i >= 1; --i) {
    // Up from level i (dims[i+1] channels) to level i-1, joined with that level's skip (dims[i]).
    const std::string n = std::to_string(i);
    upsample.push_back(register_module(
        "upsample" + n,
        torch::nn::ConvTranspose1d(torch::nn::ConvTranspose1dOptions(dims[i + 1], dims[i + 1], 4).stride(2).padding(1))));
    up_a.push_back(register_module("up_a" + n, ResidualBlock(dims[i + 1] + dims[i], dims[i], embed_dim, cfg.kernel, cfg.groups)));
    up_b.push_back(register_module("up_b" + n, ResidualBlock(dims[i], dims[i], embed_dim, cfg.kernel, cfg.groups)));
  }
  final_block = register_module("final_block", Conv1dBlock(dim, dim, cfg.kernel, cfg.groups));
  final_conv = register_module("final_conv", torch::nn::Conv1d(torch::nn::Conv1dOptions(dim, cfg.state_dim, 1)));
}

torch::Tensor networkInput(const NetworkConfig& config, const torch::Tensor& x, const torch::Tensor& mask, const torch::Tensor& scene) {
  std::vector<torch::Tensor> parts{x};
  if (config.mask_channel) parts.push_back(mask);
  if (config.sceneChannels() > 0) {
    if (!scene.defined() || scene.size(1) != config.sceneChannels()) {
      throw std::invalid_argument("the network needs " + std::to_string(config.sceneChannels()) + " scene channels");
    }
    parts.push_back(scene);
  }
  if (config.end_input) {
    // The first and last states as they are in x (clean: the sampler pins them, the training
    // keeps them known) and the progress, the same along the path.
    const std::int64_t B = x.size(0), L = x.size(2);
    if (L < 2) throw std::invalid_argument("a network with end input needs paths of at least 2 states, got " + std::to_string(L));
    parts.push_back(x.narrow(2, 0, 1).expand({B, x.size(1), L}));
    parts.push_back(x.narrow(2, L - 1, 1).expand({B, x.size(1), L}));
    parts.push_back(torch::linspace(0.0, 1.0, L, x.options()).view({1, 1, L}).expand({B, 1, L}));
  }
  return parts.size() == 1 ? x : torch::cat(parts, 1);
}

torch::Tensor TemporalUnetImpl::forward(const torch::Tensor& x_in, const torch::Tensor& mask, const torch::Tensor& k,
                                        const torch::Tensor& cond, const torch::Tensor& keep, const torch::Tensor& scene,
                                        const torch::Tensor& /*scene_code: none, NetworkConfig::validate*/) {
  const int64_t length = x_in.size(2);
  const int64_t multiple = config.lengthMultiple();
  const int64_t padded = (length + multiple - 1) / multiple * multiple;
  torch::Tensor x = networkInput(config, x_in, mask, scene);
  if (padded != length) x = F::pad(x, F::PadFuncOptions({0, padded - length}).mode(torch::kReplicate));

  const torch::Tensor embedding = torch::cat({time_mlp->forward(k), cond_mlp->forward(cond) * keep}, 1);
  std::vector<torch::Tensor> skips;
  for (std::size_t i = 0; i < down_a.size(); ++i) {
    x = down_a[i]->forward(x, embedding);
    x = down_b[i]->forward(x, embedding);
    if (i < downsample.size()) {
      skips.push_back(x);
      x = downsample[i]->forward(x);
    }
  }
  x = mid_a->forward(x, embedding);
  x = mid_b->forward(x, embedding);
  for (std::size_t i = 0; i < up_a.size(); ++i) {
    x = upsample[i]->forward(x);
    x = torch::cat({x, skips[skips.size() - 1 - i]}, 1);
    x = up_a[i]->forward(x, embedding);
    x = up_b[i]->forward(x, embedding);
  }
  x = final_conv(final_block(x));
  return padded != length ? x.narrow(2, 0, length) : x;
}

StateNormImpl::StateNormImpl(int channels) {
  weight = register_parameter("weight", torch::ones({1, channels, 1}));
  bias = register_parameter("bias", torch::zeros({1, channels, 1}));
}

torch::Tensor StateNormImpl::forward(const torch::Tensor& x) {
  const torch::Tensor mean = x.mean(1, true);
  const torch::Tensor centred = x - mean;
  const torch::Tensor var = centred.square().mean(1, true);
  return centred * torch::rsqrt(var + 1e-5) * weight + bias;
}

LocalBlockImpl::LocalBlockImpl(int in, int out, int embed_dim, int kernel) {
  const auto conv = [&](int a, int b) {
    return torch::nn::Conv1d(torch::nn::Conv1dOptions(a, b, kernel).padding(kernel / 2).padding_mode(torch::kReplicate));
  };
  conv1 = register_module("conv1", conv(in, out));
  conv2 = register_module("conv2", conv(out, out));
  norm1 = register_module("norm1", StateNorm(out));
  norm2 = register_module("norm2", StateNorm(out));
  embed = register_module("embed", torch::nn::Linear(embed_dim, out));
  if (in != out) residual = register_module("residual", torch::nn::Conv1d(torch::nn::Conv1dOptions(in, out, 1)));
}

torch::Tensor LocalBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& embedding) {
  torch::Tensor h = fastMish(norm1(conv1(x))) + embed(fastMish(embedding)).unsqueeze(-1);
  h = fastMish(norm2(conv2(h)));
  return h + (residual ? residual(x) : x);
}

EqNetImpl::EqNetImpl(const NetworkConfig& cfg) : config(cfg) {
  const int dim = cfg.base_dim;
  time_mlp = register_module("time_mlp", torch::nn::Sequential(Sinusoidal(dim), torch::nn::Linear(dim, 4 * dim),
                                                                 Mish(), torch::nn::Linear(4 * dim, dim)));
  cond_mlp = register_module("cond_mlp", torch::nn::Sequential(torch::nn::Linear(1, dim), Mish(),
                                                                 torch::nn::Linear(dim, 4 * dim), Mish(),
                                                                 torch::nn::Linear(4 * dim, dim)));
  int embed_dim = 2 * dim;
  if (cfg.sceneCodeSize() > 0) {
    code_mlp = register_module("code_mlp", torch::nn::Sequential(torch::nn::Linear(cfg.sceneCodeSize(), 2 * dim), Mish(),
                                                                   torch::nn::Linear(2 * dim, dim)));
    embed_dim += dim;
  }
  const int in = cfg.state_dim + (cfg.mask_channel ? 1 : 0) + cfg.sceneChannels() + cfg.endChannels();
  for (int i = 0; i <= cfg.blocks; ++i) {
    blocks.push_back(register_module("block" + std::to_string(i), LocalBlock(i == 0 ? in : dim, dim, embed_dim, cfg.kernel)));
  }
  final_conv = register_module("final_conv", torch::nn::Conv1d(torch::nn::Conv1dOptions(dim, cfg.state_dim, 1)));
}

torch::Tensor EqNetImpl::forward(const torch::Tensor& x_in, const torch::Tensor& mask, const torch::Tensor& k,
                                 const torch::Tensor& cond, const torch::Tensor& keep, const torch::Tensor& scene,
                                 const torch::Tensor& scene_code) {
  torch::Tensor x = networkInput(config, x_in, mask, scene);
  std::vector<torch::Tensor> embeddings{time_mlp->forward(k), cond_mlp->forward(cond) * keep};
  if (code_mlp) {
    if (!scene_code.defined() || scene_code.dim() != 2 || scene_code.size(1) != config.sceneCodeSize()) {
      throw std::invalid_argument("the network needs a scene code of " + std::to_string(config.sceneCodeSize()) + " values a path");
    }
    embeddings.push_back(code_mlp->forward(scene_code.size(0) == x_in.size(0) ? scene_code : scene_code.expand({x_in.size(0), -1})));
  }
  const torch::Tensor embedding = torch::cat(embeddings, 1);
  for (auto& block : blocks) x = block->forward(x, embedding);
  return final_conv(x);
}

torch::Tensor predictedClean(Prediction kind, const torch::Tensor& x, const torch::Tensor& prediction, const torch::Tensor& sqrt_ab,
                             const torch::Tensor& sqrt_1mab) {
  switch (kind) {
    case Prediction::Noise: return (x - sqrt_1mab * prediction) / sqrt_ab;
    case Prediction::Velocity: return sqrt_ab * x - sqrt_1mab * prediction;
    case Prediction::Data: break;
  }
  return prediction.clone();
}

Denoiser makeDenoiser(const NetworkConfig& config) {
  if (config.architecture == Architecture::EqNet) return std::make_shared<EqNetImpl>(config);
  return std::make_shared<TemporalUnetImpl>(config);
}

std::int64_t parameterCount(torch::nn::Module& module) {
  std::int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

}  // namespace ompl_ddp::model
