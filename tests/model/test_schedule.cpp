#include <gtest/gtest.h>

#include <cmath>

#include "ompl_ddp/model/schedule.h"

using ompl_ddp::model::NoiseSchedule;

TEST(Schedule, CosineAlphaBarMatchesTheFormula) {
  const int K = 200;
  const NoiseSchedule s = NoiseSchedule::cosine(K);
  ASSERT_EQ(s.steps(), K);
  const auto f = [&](double t) { return std::pow(std::cos((t / K + 0.008) / 1.008 * M_PI / 2), 2); };
  for (int k = 0; k < K - 1; ++k) {
    // Betas are clipped at 0.999 only at the very last step.
    EXPECT_NEAR(s.alphaBar(k), f(k + 1) / f(0), 1e-12) << k;
    EXPECT_NEAR(s.alphaBar(k), s.alphaBarPrev(k) * (1 - s.beta(k)), 1e-15);
  }
  EXPECT_DOUBLE_EQ(s.alphaBarPrev(0), 1.0);
  EXPECT_GT(s.alphaBar(0), 0.999);
  EXPECT_LT(s.alphaBar(K - 1), 1e-4);
  for (int k = 1; k < K; ++k) EXPECT_LT(s.alphaBar(k), s.alphaBar(k - 1));
}

TEST(Schedule, PosteriorMatchesTheClosedForm) {
  const NoiseSchedule s = NoiseSchedule::cosine(100);
  for (int k : {1, 10, 50, 99}) {
    const double ab = s.alphaBar(k), abp = s.alphaBar(k - 1), b = s.beta(k);
    const auto p = s.posterior(k);
    EXPECT_NEAR(p.coef_x0, std::sqrt(abp) * b / (1 - ab), 1e-15);
    EXPECT_NEAR(p.coef_xk, std::sqrt(1 - b) * (1 - abp) / (1 - ab), 1e-15);
    EXPECT_NEAR(p.variance, (1 - abp) / (1 - ab) * b, 1e-15);
    // The posterior mean of the true x0 and its noised x_k is unbiased: with x_k = sqrt(ab) x0
    // + sqrt(1 - ab) eps, E[x_{k-1}] = sqrt(abp) x0 when eps is averaged out, i.e.
    // c0 + ck sqrt(ab) = sqrt(abp).
    EXPECT_NEAR(p.coef_x0 + p.coef_xk * std::sqrt(ab), std::sqrt(abp), 1e-12);
    // Total variance check: Var[x_{k-1}] = ck^2 (1 - ab) + var = 1 - abp.
    EXPECT_NEAR(p.coef_xk * p.coef_xk * (1 - ab) + p.variance, 1 - abp, 1e-12);
  }
  EXPECT_NEAR(s.posterior(0).variance, 0.0, 1e-15);
  EXPECT_NEAR(s.posterior(0).coef_x0, 1.0, 1e-12);
}

TEST(Schedule, StridedStepWithEtaOneAndStrideOneIsTheDdpmPosterior) {
  const NoiseSchedule s = NoiseSchedule::cosine(200);
  for (int k : {1, 7, 100, 199}) {
    const auto st = s.strided(k, k - 1, 1.0);
    const auto p = s.posterior(k);
    EXPECT_NEAR(st.sigma * st.sigma, p.variance, 1e-12);
    // x_k = sqrt(ab) x0 + sqrt(1 - ab) eps, so the DDPM mean c0 x0 + ck x_k equals
    // (c0 + ck sqrt(ab)) x0 + ck sqrt(1 - ab) eps.
    const double ab = s.alphaBar(k);
    EXPECT_NEAR(st.coef_x0, p.coef_x0 + p.coef_xk * std::sqrt(ab), 1e-12);
    EXPECT_NEAR(st.coef_eps, p.coef_xk * std::sqrt(1 - ab), 1e-12);
  }
}

TEST(Schedule, DeterministicDdimAndLastStep) {
  const NoiseSchedule s = NoiseSchedule::cosine(200);
  const auto ddim = s.strided(150, 100, 0.0);
  EXPECT_DOUBLE_EQ(ddim.sigma, 0.0);
  EXPECT_NEAR(ddim.coef_x0, std::sqrt(s.alphaBar(100)), 1e-15);
  EXPECT_NEAR(ddim.coef_eps, std::sqrt(1 - s.alphaBar(100)), 1e-15);
  const auto last = s.strided(20, -1, 1.0);  // straight to clean data
  EXPECT_DOUBLE_EQ(last.coef_x0, 1.0);
  EXPECT_DOUBLE_EQ(last.sigma, 0.0);
  EXPECT_THROW(s.strided(5, 5, 1.0), std::invalid_argument);
}

TEST(Schedule, StridedStepsSpanTheChain) {
  const NoiseSchedule s = NoiseSchedule::cosine(200);
  const auto st = s.stridedSteps(25);
  ASSERT_EQ(st.size(), 25u);
  EXPECT_EQ(st.front(), 199);
  EXPECT_EQ(st.back(), 0);
  for (std::size_t i = 1; i < st.size(); ++i) EXPECT_LT(st[i], st[i - 1]);
  EXPECT_EQ(s.stridedSteps(200).size(), 200u);
  EXPECT_EQ(s.stridedSteps(1000).size(), 200u);  // clamped to K
  EXPECT_EQ(s.stridedSteps(1), std::vector<int>{199});
  EXPECT_THROW(NoiseSchedule::cosine(0), std::invalid_argument);
}

TEST(Schedule, MinSnrWeightsMatchTheirFormulasForEachPrediction) {
  using namespace ompl_ddp::model;
  const NoiseSchedule s = NoiseSchedule::cosine(200);
  TrainConfig t;
  t.loss_weighting = LossWeighting::Uniform;
  EXPECT_DOUBLE_EQ(s.lossWeight(10, t), 1.0);
  t.loss_weighting = LossWeighting::MinSnr;
  t.min_snr_gamma = 5.0;
  for (int k : {0, 20, 60, 120, 199}) {
    const double ab = s.alphaBar(k), snr = ab / (1 - ab);
    EXPECT_NEAR(s.snr(k), snr, 1e-9 * snr);
    t.prediction = Prediction::Noise;
    EXPECT_NEAR(s.lossWeight(k, t), std::min(snr, 5.0) / snr, 1e-12) << k;
    t.prediction = Prediction::Data;
    EXPECT_NEAR(s.lossWeight(k, t), std::min(snr, 5.0), 1e-12) << k;
    t.prediction = Prediction::Velocity;
    EXPECT_NEAR(s.lossWeight(k, t), std::min(snr, 5.0) / (snr + 1), 1e-12) << k;
  }
  // Low noise: eps weight gamma / SNR < 1; high noise: 1.
  t.prediction = Prediction::Noise;
  EXPECT_LT(s.lossWeight(0, t), 0.01);
  EXPECT_DOUBLE_EQ(s.lossWeight(199, t), 1.0);
}
