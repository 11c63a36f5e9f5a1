#include "reverse_process.h"

#include <cmath>

namespace ompl_ddp::sampling {

Conditioning makeConditioning(const geometry::Vector7& start, const geometry::Vector7& goal, int dims, int length,
                              int start_repeats, int goal_repeats) {
  Conditioning c;
  c.values = torch::zeros({1, dims, length});
  c.known = torch::zeros({1, 1, length}, torch::kBool);
  auto kv = c.values.accessor<float, 3>();
  auto kn = c.known.accessor<bool, 3>();
  for (int t = 0; t < length; ++t) {
    const bool is_start = t < start_repeats;
    const bool is_goal = t >= length - goal_repeats;
    if (!is_start && !is_goal) continue;
    kn[0][0][t] = true;
    for (int ch = 0; ch < dims; ++ch) kv[0][ch][t] = static_cast<float>(is_start ? start[ch] : goal[ch]);
  }
  c.mask = c.known.to(torch::kFloat32);
  return c;
}

torch::Tensor straightSegment(const Conditioning& c, int start_repeats, int goal_repeats) {
  const std::int64_t L = c.values.size(2);
  const std::int64_t first = start_repeats - 1, last = L - goal_repeats;
  const torch::Tensor a = c.values.select(2, first).unsqueeze(2);
  const torch::Tensor b = c.values.select(2, last).unsqueeze(2);
  const torch::Tensor s = ((torch::arange(L, torch::kFloat32) - first) / static_cast<double>(last - first)).clamp(0.0, 1.0).view({1, 1, L});
  return a + s * (b - a);
}

torch::Tensor applyConditioning(const torch::Tensor& x, const Conditioning& c) { return torch::where(c.known, c.values, x); }

std::int64_t guidedBatch(std::int64_t n, double w, bool cfg) { return cfg && w != 1.0 ? 2 * n : n; }

torch::Tensor guidedPrediction(model::DenoiserImpl& net, const torch::Device& device, const torch::Tensor& x,
                               const torch::Tensor& mask, int k, double condition, double w, bool cfg, const torch::Tensor& scene,
                               const torch::Tensor& scene_code) {
  const std::int64_t n = x.size(0);
  const std::int64_t L = x.size(2);
  const std::int64_t batch = guidedBatch(n, w, cfg);
  const bool both = batch == 2 * n;  // else one pass: conditioned (w = 1) or not (no guidance)
  // The first n conditioned, the second n (with both passes) not.
  torch::Tensor keep = torch::zeros({batch, 1});
  if (cfg) keep.narrow(0, 0, n).fill_(1.0f);
  const torch::Tensor eps =
      net.forward((both ? torch::cat({x, x}, 0) : x).to(device), mask.expand({batch, 1, L}).contiguous().to(device),
                   torch::full({batch}, k, torch::kLong).to(device), torch::full({batch, 1}, condition).to(device),
                   keep.to(device), scene.defined() ? (both ? torch::cat({scene, scene}, 0) : scene).to(device) : scene,
                   scene_code.defined() ? scene_code.to(device) : scene_code)
          .to(torch::kCPU);
  if (!both) return eps;
  const torch::Tensor eps_c = eps.narrow(0, 0, n);
  const torch::Tensor eps_u = eps.narrow(0, n, n);
  return eps_u + w * (eps_c - eps_u);
}

torch::Tensor predictedClean(const model::NoiseSchedule& schedule, model::Prediction kind, const torch::Tensor& x,
                             const torch::Tensor& prediction, int k) {
  const double ab = schedule.alphaBar(k);
  return model::predictedClean(kind, x, prediction, torch::tensor(std::sqrt(ab)), torch::tensor(std::sqrt(1.0 - ab)));
}

torch::Tensor reverseMean(const model::NoiseSchedule& schedule, model::Prediction kind, const torch::Tensor& x,
                          const torch::Tensor& prediction, int k, int k_prev, double eta, double& sigma) {
  const double ab = schedule.alphaBar(k);
  const torch::Tensor x0 = predictedClean(schedule, kind, x, prediction, k).clamp_(-1.0, 1.0);
  const torch::Tensor eps = (x - std::sqrt(ab) * x0) / std::sqrt(1.0 - ab);  // consistent with the clipped x0
  const auto st = schedule.strided(k, k_prev, eta);
  sigma = st.sigma;
  return st.coef_x0 * x0 + st.coef_eps * eps;
}

torch::Tensor costGuidanceStep(const torch::Tensor& mean, const model::Normalizer& normalizer, const geometry::Pose& goal,
                               const CostWeights& weights, const scene::CollisionWorld& world, double stride) {
  const std::int64_t n = mean.size(0);
  const int D = static_cast<int>(mean.size(1));
  const std::int64_t L = mean.size(2);
  torch::Tensor scale = torch::empty({1, D, 1});
  for (int ch = 0; ch < D; ++ch) scale[0][ch][0] = normalizer.scale[ch];
  const geometry::Vector7 goal_vector = geometry::toVector(goal);
  const torch::Tensor in_world = (mean * scale).to(torch::kFloat64).contiguous();
  torch::Tensor step_world = torch::zeros_like(in_world);
  auto w = in_world.accessor<double, 3>();
  auto sw = step_world.accessor<double, 3>();
  for (std::int64_t b = 0; b < n; ++b) {
    std::vector<geometry::Vector7> states(static_cast<std::size_t>(L), goal_vector);
    for (std::int64_t t = 0; t < L; ++t) {
      for (int ch = 0; ch < D; ++ch) states[static_cast<std::size_t>(t)][ch] = w[b][ch][t] + normalizer.offset[ch];
    }
    const auto grad = guidanceGradient(states, goal, weights, &world);
    for (std::int64_t t = 0; t < L; ++t) {
      for (int ch = 0; ch < D; ++ch) sw[b][ch][t] = -stride * grad[static_cast<std::size_t>(t)][ch];
    }
  }
  return mean + (step_world.to(torch::kFloat32) / scale);
}

std::vector<std::int64_t> systematicResample(const std::vector<double>& weights, double u) {
  const auto n = static_cast<std::int64_t>(weights.size());
  double total = 0;
  for (double w : weights) total += w;
  std::vector<std::int64_t> picks;
  double cumulative = 0;
  std::int64_t b = 0;
  for (std::int64_t j = 0; j < n; ++j) {
    const double point = (static_cast<double>(j) + u) / static_cast<double>(n) * total;
    while (b < n - 1 && cumulative + weights[static_cast<std::size_t>(b)] <= point) {
      cumulative += weights[static_cast<std::size_t>(b++)];
    }
    picks.push_back(b);
  }
  return picks;
}

}  // namespace ompl_ddp::sampling
