#include <gtest/gtest.h>

#include "model/network.h"

using namespace ompl_ddp::model;

TEST(Network, FastMishEqualsMish) {
  torch::manual_seed(0);
  const torch::Tensor x = torch::randn({1000}) * 8;
  EXPECT_LT((fastMish(x) - torch::mish(x)).abs().max().item<double>(), 1e-5);
  torch::InferenceMode guard;  // the in-place branch
  EXPECT_LT((fastMish(x) - torch::mish(x)).abs().max().item<double>(), 1e-5);
}

TEST(Network, FastMishGradientMatchesMish) {
  const torch::Tensor x = torch::linspace(-6, 6, 101).requires_grad_(true);
  fastMish(x).sum().backward();
  const torch::Tensor g1 = x.grad().clone();
  x.grad().zero_();
  torch::mish(x).sum().backward();
  EXPECT_LT((g1 - x.grad()).abs().max().item<double>(), 1e-5);
}

namespace {

NetworkConfig smallConfig(Architecture a, int state_dim = 7) {
  NetworkConfig c;
  c.architecture = a;
  c.state_dim = state_dim;
  c.base_dim = 8;
  c.groups = 4;
  c.blocks = 2;
  c.kernel = 3;
  return c;
}

torch::Tensor run(DenoiserImpl& net, const torch::Tensor& x, double cond = -0.2, double keep = 1.0) {
  const std::int64_t B = x.size(0), L = x.size(2);
  return net.forward(x, torch::zeros({B, 1, L}), torch::full({B}, 4, torch::kLong), torch::full({B, 1}, cond),
                     torch::full({B, 1}, keep), {});
}

}  // namespace

TEST(Network, FullyConvolutionalOverAnyHorizon) {
  for (auto arch : {Architecture::TemporalUnet, Architecture::EqNet}) {
    for (int dims : {7, 3}) {
      const Denoiser net = makeDenoiser(smallConfig(arch, dims));
      torch::InferenceMode guard;
      for (int L : {9, 17, 33, 65, 129, 257}) {
        const torch::Tensor x = torch::randn({3, dims, L});
        EXPECT_EQ(run(*net, x).sizes(), x.sizes()) << toString(arch) << " " << L;
      }
    }
  }
}

TEST(Network, DroppedConditionIgnoresTheReturn) {
  for (auto arch : {Architecture::TemporalUnet, Architecture::EqNet}) {
    const Denoiser net = makeDenoiser(smallConfig(arch));
    torch::InferenceMode guard;
    const torch::Tensor x = torch::randn({2, 7, 33});
    EXPECT_TRUE(torch::equal(run(*net, x, -0.9, 0.0), run(*net, x, 0.0, 0.0))) << toString(arch);
    EXPECT_FALSE(torch::equal(run(*net, x, -0.9, 1.0), run(*net, x, 0.0, 1.0))) << toString(arch);
  }
}

// The Eq-Net's output at a state depends on the states within its receptive radius only, and
// moving the path along time moves the output with it: what lets it compose pieces of
// training lines anywhere along a longer path.
TEST(Network, EqNetIsLocalWithTheStatedReceptiveRadius) {
  const NetworkConfig c = smallConfig(Architecture::EqNet, 3);
  const int radius = c.receptiveRadius();
  ASSERT_EQ(radius, 6);  // (2 + 1) blocks * (3 - 1)
  const Denoiser net = makeDenoiser(c);
  torch::InferenceMode guard;
  torch::manual_seed(3);
  const int L = 65, t = 40;
  const torch::Tensor x = torch::randn({1, 3, L});
  torch::Tensor far = x.clone();
  far.narrow(2, 0, t - radius).add_(1.0);  // every state more than `radius` before t
  torch::Tensor near = x.clone();
  near.narrow(2, t - radius, 1).add_(1.0);  // the state exactly `radius` before t
  const torch::Tensor out = run(*net, x);
  EXPECT_TRUE(torch::allclose(run(*net, far).narrow(2, t, 1), out.narrow(2, t, 1), 1e-5, 1e-6));
  EXPECT_FALSE(torch::allclose(run(*net, near).narrow(2, t, 1), out.narrow(2, t, 1), 1e-5, 1e-6));
}

TEST(Network, EqNetIsShiftEquivariantAwayFromTheEnds) {
  const NetworkConfig c = smallConfig(Architecture::EqNet, 3);
  const Denoiser net = makeDenoiser(c);
  torch::InferenceMode guard;
  torch::manual_seed(4);
  const int L = 80, shift = 11, r = c.receptiveRadius();
  const torch::Tensor x = torch::randn({2, 3, L + shift});
  const torch::Tensor a = run(*net, x.narrow(2, 0, L).contiguous());
  const torch::Tensor b = run(*net, x.narrow(2, shift, L).contiguous());
  // State t of the shifted input is state t + shift of the first; compare where neither sees an end.
  EXPECT_TRUE(torch::allclose(b.narrow(2, r, L - shift - 2 * r), a.narrow(2, shift + r, L - shift - 2 * r), 1e-5, 1e-6));
}

// With end input every state reads the path's first and last states and its progress: the
// local Eq-Net's output far from both ends then changes with the goal state, and still not with
// the states between that lie outside its receptive radius.
TEST(Network, EndInputShowsBothEndsAndTheProgressToEveryState) {
  NetworkConfig c = smallConfig(Architecture::EqNet, 3);
  c.end_input = true;
  ASSERT_EQ(c.endChannels(), 7);
  const Denoiser net = makeDenoiser(c);
  torch::InferenceMode guard;
  torch::manual_seed(6);
  const int L = 65, t = 20, radius = c.receptiveRadius();
  const torch::Tensor x = torch::randn({2, 3, L});
  const torch::Tensor mask = torch::zeros({2, 1, L});
  const torch::Tensor in = networkInput(c, x, mask, {});
  ASSERT_EQ(in.sizes(), (std::vector<std::int64_t>{2, 11, L}));
  EXPECT_TRUE(torch::equal(in.narrow(1, 4, 3), x.narrow(2, 0, 1).expand({2, 3, L})));
  EXPECT_TRUE(torch::equal(in.narrow(1, 7, 3), x.narrow(2, L - 1, 1).expand({2, 3, L})));
  EXPECT_FLOAT_EQ(in[1][10][0].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(in[1][10][16].item<float>(), 0.25f);
  EXPECT_FLOAT_EQ(in[1][10][L - 1].item<float>(), 1.0f);

  const torch::Tensor out = run(*net, x);
  torch::Tensor goal_moved = x.clone();
  goal_moved.narrow(2, L - 1, 1).add_(1.0);
  EXPECT_FALSE(torch::allclose(run(*net, goal_moved).narrow(2, t, 1), out.narrow(2, t, 1), 1e-5, 1e-6));
  torch::Tensor between_moved = x.clone();
  between_moved.narrow(2, t + radius + 1, L - 2 - (t + radius + 1)).add_(1.0);
  EXPECT_TRUE(torch::allclose(run(*net, between_moved).narrow(2, t, 1), out.narrow(2, t, 1), 1e-5, 1e-6));
  c.end_input = false;
  const Denoiser local = makeDenoiser(c);
  EXPECT_TRUE(torch::allclose(run(*local, goal_moved).narrow(2, t, 1), run(*local, x).narrow(2, t, 1), 1e-5, 1e-6));
}

TEST(Network, TheUnetIsNotLocal) {
  const Denoiser net = makeDenoiser(smallConfig(Architecture::TemporalUnet));
  torch::InferenceMode guard;
  torch::manual_seed(5);
  const torch::Tensor x = torch::randn({1, 7, 33});
  torch::Tensor changed = x.clone();
  changed.narrow(2, 0, 1).add_(1.0);
  EXPECT_FALSE(torch::allclose(run(*net, changed).narrow(2, 32, 1), run(*net, x).narrow(2, 32, 1), 1e-6, 1e-7));
}
