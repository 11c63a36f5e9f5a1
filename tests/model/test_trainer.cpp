#include <cmath>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include "../support/tiny_model.h"
#include "model/torch_model.h"
#include "model/training_data.h"
#include "ompl_ddp/model/model.h"
#include "ompl_ddp/util/atomic_file.h"
#include "ompl_ddp/util/format.h"

using namespace ompl_ddp;
using ompl_ddp::testing::TempDir;
using ompl_ddp::testing::tinyModels;
using ompl_ddp::testing::tinyTrainOptions;

namespace {

// Flat copy of every weight of a model file.
std::vector<float> weights(const std::string& path) {
  const auto raw = model::readCheckpoint(path, "model");
  std::vector<float> out;
  for (const auto& [name, bytes] : raw.members) {
    if (name.rfind("weights/", 0) != 0) continue;
    const auto a = data::decodeNpy(bytes, name);
    const auto f = data::toFloats(a, name);
    out.insert(out.end(), f.begin(), f.end());
  }
  return out;
}

}  // namespace

TEST(Trainer, LossFallsAndTheCheckpointRecordsIt) {
  TempDir dir("train_loss");
  auto o = tinyTrainOptions(tinyModels().data, dir.file("m.ckpt"), scene::RewardType::Dense, 10);
  const auto early = model::train(o);
  o.out = dir.file("m2.ckpt");
  o.steps = 400;
  const auto late = model::train(o);
  EXPECT_EQ(late.steps, 400);
  EXPECT_LT(late.loss, 0.6 * early.loss) << early.loss << " -> " << late.loss;
  EXPECT_EQ(model::readModelInfo(dir.file("m2.ckpt")).steps, 400);
  EXPECT_NEAR(model::readModelInfo(dir.file("m2.ckpt")).loss, late.loss, 1e-9);
}

TEST(Trainer, ResumedRunEqualsAnUninterruptedOne) {
  TempDir dir("train_resume");
  auto o = tinyTrainOptions(tinyModels().data, dir.file("straight.ckpt"), scene::RewardType::Dense, 60);
  model::train(o);
  o.out = dir.file("resumed.ckpt");
  o.steps = 25;
  model::train(o);
  o.steps = 60;
  o.resume = true;
  const auto r = model::train(o);
  EXPECT_EQ(r.start_step, 25);
  EXPECT_EQ(r.steps, 60);
  EXPECT_EQ(weights(dir.file("straight.ckpt")), weights(dir.file("resumed.ckpt")));
}

TEST(Trainer, ResumeRefusesAnotherDataSetOrReward) {
  TempDir dir("train_resume_bad");
  auto o = tinyTrainOptions(tinyModels().data, dir.file("m.ckpt"), scene::RewardType::Dense, 5);
  model::train(o);
  o.reward = scene::RewardType::Sparse;
  o.resume = true;
  o.steps = 10;
  EXPECT_THROW(model::train(o), std::invalid_argument);
}

TEST(Trainer, BadOptionsAreRefused) {
  TempDir dir("train_bad");
  auto o = tinyTrainOptions(tinyModels().data, dir.file("m.ckpt"), scene::RewardType::Dense, 5);
  o.steps = 0;
  EXPECT_THROW(model::train(o), std::invalid_argument);
  o.steps = 5;
  o.network.base_dim = 10;  // not a multiple of 4 groups
  EXPECT_THROW(model::train(o), std::invalid_argument);
  o.network.base_dim = 8;
  o.device = "tpu";
  EXPECT_THROW(model::train(o), std::invalid_argument);
  o.device = "cpu";
  o.train.pause_both = 1.5;
  try {
    model::train(o);
    ADD_FAILURE() << "--pause-both 1.5 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--pause-both"), std::string::npos) << e.what();
  }
  o.train.pause_both = 0;
  o.data = dir.file("absent.npz");
  EXPECT_THROW(model::train(o), data::FormatError);
}

// A network with end input trained from the same network without it (--init, the distilled
// model): the new input channels start at zero, so before training moves them the student
// computes what its teacher does. The end input is refused without known ends, which it reads.
TEST(Trainer, EndInputStartsFromTheNetworkWithoutItAndNeedsKnownEnds) {
  TempDir dir("train_end_input");
  const std::string teacher = tinyModels().dir + "/dense.ckpt";
  auto o = tinyTrainOptions(tinyModels().data, dir.file("student.ckpt"), scene::RewardType::Dense, 1);
  o.network.end_input = true;
  try {
    model::train(o);
    ADD_FAILURE() << "end input without known ends accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--end-input needs --known-ends >= 1"), std::string::npos) << e.what();
  }
  o.train.known_ends = 2;
  o.init = teacher;
  o.train.learning_rate = 1e-12;  // one step that leaves the weights where --init put them
  model::train(o);
  const auto t = model::DiffusionModel::load(teacher);
  const auto s = model::DiffusionModel::load(dir.file("student.ckpt"));
  ASSERT_TRUE(s->info().network.end_input);
  ASSERT_FALSE(t->info().network.end_input);
  torch::InferenceMode guard;
  torch::manual_seed(8);
  const torch::Tensor x = torch::randn({2, 7, 17});
  const auto forward = [&](const model::DiffusionModel& m) {
    return m.impl().net->forward(x, torch::zeros({2, 1, 17}), torch::full({2}, 10, torch::kLong), torch::full({2, 1}, -0.3),
                                 torch::ones({2, 1}), {});
  };
  EXPECT_TRUE(torch::allclose(forward(*s), forward(*t), 1e-4, 1e-5));

  o.out = dir.file("other.ckpt");  // another network than the teacher's, beyond the end input, is refused
  o.network.base_dim = 8;
  EXPECT_THROW(model::train(o), std::invalid_argument);
}

// The sparse margin relabels every state closer than the margin to an obstacle as a collision
// (read from the dense reward, -exp(-a d)); states in collision stay -1, the others 0.
TEST(TrainingData, SparseMarginLabelsNearStatesAsCollisions) {
  const auto ds = data::readDataset(tinyModels().data);
  const auto norm = model::Normalizer::fromWorkspace(ds.meta.workspace_min, ds.meta.workspace_max);
  const double scale = scene::returnScale(ds.states());
  const double margin = 0.02;
  const auto plain = model::prepareTrainingData(ds, norm, scene::RewardType::Sparse, scale, 3);
  const auto wide = model::prepareTrainingData(ds, norm, scene::RewardType::Sparse, scale, 3, margin);
  int near = 0;
  for (std::size_t i = 0; i < ds.dense_reward.size(); ++i) {
    const double dense = ds.dense_reward[i];
    const double clearance = dense <= -1.0 ? -1.0 : -std::log(-dense) / scene::kDenseRewardRate;
    const float expected = clearance < margin ? -1.0f : 0.0f;
    const float got = wide.rewards.view({-1})[static_cast<std::int64_t>(i)].item<float>();
    const float paper = plain.rewards.view({-1})[static_cast<std::int64_t>(i)].item<float>();
    // 1e-4 m of float rounding around the margin is allowed either way.
    if (std::abs(clearance - margin) > 1e-4) {
      ASSERT_EQ(got, expected) << "state " << i << " clearance " << clearance;
    }
    ASSERT_EQ(paper, ds.sparse_reward[i]);
    if (paper == 0.0f && got == -1.0f) ++near;
  }
  EXPECT_GT(near, 0) << "the tiny data set has no state within " << margin << " m of the box";
}

TEST(Trainer, SparseMarginIsRecordedAndRefusedOutOfRange) {
  TempDir dir("train_margin");
  auto o = tinyTrainOptions(tinyModels().data, dir.file("m.ckpt"), scene::RewardType::Sparse, 3);
  o.train.sparse_margin = 0.015;
  model::train(o);
  EXPECT_DOUBLE_EQ(model::readModelInfo(dir.file("m.ckpt")).train.sparse_margin, 0.015);
  const auto refused = [&](double margin, scene::RewardType reward, const std::string& text) {
    o.train.sparse_margin = margin;
    o.reward = reward;
    try {
      model::train(o);
      ADD_FAILURE() << "margin " << margin << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  refused(-0.01, scene::RewardType::Sparse, "--sparse-margin must be in [0, 0.1] m, got -0.01");
  refused(0.5, scene::RewardType::Sparse, "--sparse-margin must be in [0, 0.1] m, got 0.5");
  refused(0.01, scene::RewardType::Dense, "--sparse-margin needs --reward sparse");
}

// The loss weights beside known states (TrainConfig::end_weight), in closed form: a path known
// at states 0-1 and 8-9 of 10, one known only at state 5, one with none.
TEST(TrainingBatch, EndWeightFallsWithTheDistanceToTheNearestKnownState) {
  torch::Tensor known = torch::zeros({3, 1, 10}, torch::kBool);
  for (const int t : {0, 1, 8, 9}) known[0][0][t] = true;
  known[1][0][5] = true;
  const torch::Tensor w = model::stateWeights(known, 2.0);
  const auto weight = [](int d) { return 1.0 + 2.0 * std::exp(-(d - 1) / 4.0); };
  const std::vector<int> d0{0, 0, 1, 2, 3, 3, 2, 1, 0, 0};  // states from the nearest known one
  for (int t = 0; t < 10; ++t) {
    EXPECT_NEAR(w[0][0][t].item<double>(), d0[static_cast<std::size_t>(t)] == 0 ? 0.0 : weight(d0[static_cast<std::size_t>(t)]), 1e-6) << t;
    EXPECT_NEAR(w[1][0][t].item<double>(), t == 5 ? 0.0 : weight(std::abs(t - 5)), 1e-6) << t;
    EXPECT_FLOAT_EQ(w[2][0][t].item<float>(), 1.0F) << t;
  }
  EXPECT_TRUE(torch::equal(model::stateWeights(known, 0.0), 1.0 - known.to(torch::kFloat32)));
}

// The weight enters the loss, is recorded in the checkpoint and refused out of range.
TEST(Trainer, EndWeightChangesTheLossIsRecordedAndRefusedOutOfRange) {
  TempDir dir("train_end_weight");
  auto o = tinyTrainOptions(tinyModels().data, dir.file("plain.ckpt"), scene::RewardType::Dense, 3);
  const double plain = model::train(o).loss;
  o.out = dir.file("weighted.ckpt");
  o.train.end_weight = 8.0;
  const double weighted = model::train(o).loss;
  EXPECT_NE(plain, weighted);
  EXPECT_DOUBLE_EQ(model::readModelInfo(o.out).train.end_weight, 8.0);
  EXPECT_DOUBLE_EQ(model::readModelInfo(dir.file("plain.ckpt")).train.end_weight, 0.0);
  for (const double bad : {-1.0, 200.0}) {
    o.train.end_weight = bad;
    try {
      model::train(o);
      ADD_FAILURE() << "end weight " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--end-weight must be in [0, 100], got " + util::format("%g", bad)), std::string::npos)
          << e.what();
    }
  }
}

TEST(TrainingBatch, PausedPathsStayAtTheirEndThenFollowTheLine) {
  const auto ds = data::readDataset(tinyModels().data);
  const auto norm = model::Normalizer::fromWorkspace(ds.meta.workspace_min, ds.meta.workspace_max);
  const double scale = scene::returnScale(ds.states());
  const auto td = model::prepareTrainingData(ds, norm, scene::RewardType::Dense, scale);
  const torch::Tensor idx = torch::arange(4);
  const torch::Tensor start = torch::tensor({false, true, false, true}).view({4, 1});
  const torch::Tensor goal = torch::tensor({false, false, true, true}).view({4, 1});
  const torch::Tensor s = torch::full({4, 1}, 4, torch::kLong);
  const torch::Tensor g = torch::full({4, 1}, 6, torch::kLong);
  const auto [x, cond, known] = model::pausedBatch(td, idx, start, goal, s, g);
  const std::int64_t L = ds.states();
  // Path 0 is the stored line, its condition the stored return.
  EXPECT_TRUE(torch::allclose(x[0], td.x0[0], 1e-5, 1e-6));
  EXPECT_NEAR(cond[0][0].item<double>(), ds.dense_return[0] / scale, 1e-4);
  EXPECT_FALSE(known[0].any().item<bool>());
  // Path 1 pauses 4 states at its start, then covers the whole line at equal spacing.
  for (int t = 0; t < 4; ++t) EXPECT_TRUE(torch::allclose(x[1].select(1, t), td.x0[1].select(1, 0), 1e-5, 1e-6)) << t;
  EXPECT_TRUE(torch::allclose(x[1].select(1, L - 1), td.x0[1].select(1, L - 1), 1e-5, 1e-6));
  const torch::Tensor steps = (x[1].narrow(0, 0, 3).narrow(1, 4, L - 4) - x[1].narrow(0, 0, 3).narrow(1, 3, L - 4)).norm(2, 0);
  EXPECT_LT((steps - steps.mean()).abs().max().item<double>(), 1e-4);
  EXPECT_TRUE(known[1][0].narrow(0, 0, 4).all().item<bool>());
  EXPECT_FALSE(known[1][0].narrow(0, 4, L - 4).any().item<bool>());
  // Path 2 reaches its goal 6 states early and stays there.
  for (std::int64_t t = L - 6; t < L; ++t) EXPECT_TRUE(torch::allclose(x[2].select(1, t), td.x0[2].select(1, L - 1), 1e-5, 1e-6));
  EXPECT_TRUE(known[2][0].narrow(0, L - 6, 6).all().item<bool>());
  // Path 3 pauses at both ends and covers its whole line at equal spacing in between.
  for (int t = 0; t < 4; ++t) EXPECT_TRUE(torch::allclose(x[3].select(1, t), td.x0[3].select(1, 0), 1e-5, 1e-6)) << t;
  for (std::int64_t t = L - 6; t < L; ++t) EXPECT_TRUE(torch::allclose(x[3].select(1, t), td.x0[3].select(1, L - 1), 1e-5, 1e-6)) << t;
  const torch::Tensor both_steps = (x[3].narrow(0, 0, 3).narrow(1, 4, L - 9) - x[3].narrow(0, 0, 3).narrow(1, 3, L - 9)).norm(2, 0);
  EXPECT_LT((both_steps - both_steps.mean()).abs().max().item<double>(), 1e-4);
  EXPECT_NEAR(both_steps.sum().item<double>(), (td.x0[3].narrow(0, 0, 3).select(1, L - 1) - td.x0[3].narrow(0, 0, 3).select(1, 0)).norm().item<double>(), 1e-4);
  EXPECT_TRUE(known[3][0].narrow(0, 0, 4).all().item<bool>());
  EXPECT_FALSE(known[3][0].narrow(0, 4, L - 10).any().item<bool>());
  EXPECT_TRUE(known[3][0].narrow(0, L - 6, 6).all().item<bool>());
  // Unit quaternions throughout.
  EXPECT_LT((x.narrow(1, 3, 4).norm(2, 1) - 1).abs().max().item<double>(), 1e-5);
}

// known_ends: the data's paths enter the batch as they are (no pause, no part of a line), their
// first and last N states marked known, as the sampler pins them.
TEST(TrainingBatch, KnownEndsTakeThePathsAsTheyAreWithTheirEndsKnown) {
  const auto ds = data::readDataset(tinyModels().data);
  const auto norm = model::Normalizer::fromWorkspace(ds.meta.workspace_min, ds.meta.workspace_max);
  const double scale = scene::returnScale(ds.states());
  const auto td = model::prepareTrainingData(ds, norm, scene::RewardType::Dense, scale);
  model::TrainConfig c;
  c.batch = 8;
  c.known_ends = 3;
  c.inpaint_prob = 1.0;  // ignored with known_ends
  at::Generator gen = at::detail::createCPUGenerator(5);
  const model::TrainingBatch b = model::drawBatch(td, c, gen);
  const std::int64_t L = ds.states();
  ASSERT_EQ(b.x0.size(0), 8);
  ASSERT_EQ(b.x0.size(2), L);
  for (std::int64_t i = 0; i < 8; ++i) {
    // Row i is one stored path exactly.
    const torch::Tensor d = (td.x0 - b.x0[i].unsqueeze(0)).abs().amax({1, 2});
    EXPECT_LT(d.min().item<double>(), 1e-6) << i;
    EXPECT_TRUE(b.known[i][0].narrow(0, 0, 3).all().item<bool>()) << i;
    EXPECT_TRUE(b.known[i][0].narrow(0, L - 3, 3).all().item<bool>()) << i;
    EXPECT_FALSE(b.known[i][0].narrow(0, 3, L - 6).any().item<bool>()) << i;
  }
}

// A free wait at the goal: the line arrives p states before the g known goal states, and the
// states between stay at the goal without being marked known.
TEST(Trainer, FreePauseArrivesEarlyAndWaitsUnmarked) {
  const auto& ds = data::readDataset(tinyModels().data);
  const auto norm = model::Normalizer::fromWorkspace(ds.meta.workspace_min, ds.meta.workspace_max);
  const auto td = model::prepareTrainingData(ds, norm, scene::RewardType::Dense, scene::returnScale(ds.states()), 3);
  ASSERT_EQ(td.x0.size(1), 3);
  const torch::Tensor idx = torch::arange(2);
  const torch::Tensor yes = torch::ones({2, 1}, torch::kBool);
  const torch::Tensor s = torch::full({2, 1}, 2, torch::kLong);
  const torch::Tensor g = torch::full({2, 1}, 3, torch::kLong);
  const torch::Tensor p = torch::tensor({0L, 4L}).view({2, 1});
  const auto [x, cond, known] = model::pausedBatch(td, idx, yes, yes, s, g, p);
  const std::int64_t L = ds.states();
  // Path 1 reaches the goal at state L - 3 - 4 and stays; only the last 3 are known.
  for (std::int64_t t = L - 7; t < L; ++t) EXPECT_TRUE(torch::allclose(x[1].select(1, t), td.x0[1].select(1, L - 1), 1e-5, 1e-6)) << t;
  EXPECT_FALSE(torch::allclose(x[1].select(1, L - 8), td.x0[1].select(1, L - 1), 1e-5, 1e-6));
  EXPECT_FALSE(known[1][0].narrow(0, 2, L - 5).any().item<bool>());
  EXPECT_TRUE(known[1][0].narrow(0, L - 3, 3).all().item<bool>());
  // Evenly spaced between its last start state and its first goal state.
  const torch::Tensor steps = (x[1].narrow(1, 2, L - 8) - x[1].narrow(1, 1, L - 8)).norm(2, 0);
  EXPECT_LT((steps - steps.mean()).abs().max().item<double>(), 1e-4);
  // Path 0 has no free wait: it reaches the goal at its first known goal state.
  EXPECT_FALSE(torch::allclose(x[0].select(1, L - 4), td.x0[0].select(1, L - 1), 1e-5, 1e-6));
}

TEST(Trainer, PartsOfLinesAreRecordedAndRefusedOutOfRange) {
  TempDir dir("train_part");
  auto o = tinyTrainOptions(tinyModels().data, dir.file("m.ckpt"), scene::RewardType::Dense, 3);
  o.train.part_prob = 0.5;
  o.train.min_part = 0.3;
  model::train(o);
  const auto info = model::readModelInfo(dir.file("m.ckpt"));
  EXPECT_DOUBLE_EQ(info.train.part_prob, 0.5);
  EXPECT_DOUBLE_EQ(info.train.min_part, 0.3);
  const auto refused = [&](double prob, double min_part, const std::string& text) {
    o.train.part_prob = prob;
    o.train.min_part = min_part;
    try {
      model::train(o);
      ADD_FAILURE() << "part " << prob << ", " << min_part << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  refused(1.5, 0.2, "--part-prob must be in [0, 1], got 1.5");
  refused(0.5, 0.0, "--min-part must be in (0, 1], got 0");
}

// A part of the line: the path runs from the stored line's point at `from` to its point at `to`
// (fractions of it) at an even, slower pace, and its condition is the return of that part.
TEST(Trainer, APartOfTheLineIsAShorterLineAtASlowerPace) {
  const auto& ds = data::readDataset(tinyModels().data);
  const auto norm = model::Normalizer::fromWorkspace(ds.meta.workspace_min, ds.meta.workspace_max);
  const double scale = scene::returnScale(ds.states());
  const auto td = model::prepareTrainingData(ds, norm, scene::RewardType::Dense, scale, 3);
  const std::int64_t L = ds.states();
  const torch::Tensor idx = torch::arange(2);
  const torch::Tensor no = torch::zeros({2, 1}, torch::kBool);
  const torch::Tensor one = torch::ones({2, 1}, torch::kLong);
  const torch::Tensor from = torch::tensor({0.0F, 0.25F}).view({2, 1});
  const torch::Tensor to = torch::tensor({1.0F, 0.75F}).view({2, 1});
  const auto [x, cond, known] = model::pausedBatch(td, idx, no, no, one, one, {}, {}, from, to);
  // Path 0 takes all of its line: the stored path and its stored return.
  EXPECT_TRUE(torch::allclose(x[0], td.x0[0], 1e-5, 1e-6));
  EXPECT_NEAR(cond[0][0].item<double>(), ds.dense_return[0] / scale, 1e-4);
  // Path 1 runs from a quarter to three quarters of its line, evenly spaced, half as long.
  const torch::Tensor line = td.x0[1];
  const auto at = [&](double fraction) {
    const double u = fraction * static_cast<double>(L - 1);
    const auto i = static_cast<std::int64_t>(std::floor(u));
    const double f = u - static_cast<double>(i);
    return line.select(1, i) * (1 - f) + line.select(1, std::min(i + 1, L - 1)) * f;
  };
  EXPECT_TRUE(torch::allclose(x[1].select(1, 0), at(0.25), 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(x[1].select(1, L - 1), at(0.75), 1e-5, 1e-6));
  const torch::Tensor steps = (x[1].narrow(1, 1, L - 1) - x[1].narrow(1, 0, L - 1)).norm(2, 0);
  const torch::Tensor stored = (line.narrow(1, 1, L - 1) - line.narrow(1, 0, L - 1)).norm(2, 0);
  EXPECT_LT((steps - steps.mean()).abs().max().item<double>(), 1e-4);
  EXPECT_NEAR(steps.sum().item<double>(), 0.5 * stored.sum().item<double>(), 1e-4);
  // Its condition is the discounted return of the interpolated rewards along that part.
  double expected = 0;
  const auto r = td.rewards[1];
  for (std::int64_t t = 0; t < L; ++t) {
    const double u = (0.25 + 0.5 * static_cast<double>(t) / static_cast<double>(L - 1)) * static_cast<double>(L - 1);
    const auto i = static_cast<std::int64_t>(std::floor(u));
    const double f = u - static_cast<double>(i);
    const double reward = r[i].item<double>() * (1 - f) + r[std::min(i + 1, L - 1)].item<double>() * f;
    expected += std::pow(ds.meta.gamma, static_cast<double>(t)) * reward;
  }
  EXPECT_NEAR(cond[1][0].item<double>(), expected / scale, 1e-4);
  EXPECT_GT(std::abs(cond[1][0].item<double>() - ds.dense_return[1] / scale), 1e-4);
  EXPECT_FALSE(known.any().item<bool>());
}

TEST(Trainer, FreePauseAtTheStartLeavesLateUnmarked) {
  const auto& ds = data::readDataset(tinyModels().data);
  const auto norm = model::Normalizer::fromWorkspace(ds.meta.workspace_min, ds.meta.workspace_max);
  const auto td = model::prepareTrainingData(ds, norm, scene::RewardType::Dense, scene::returnScale(ds.states()), 3);
  const torch::Tensor idx = torch::arange(1);
  const torch::Tensor yes = torch::ones({1, 1}, torch::kBool);
  const torch::Tensor no = torch::zeros({1, 1}, torch::kBool);
  const torch::Tensor s = torch::full({1, 1}, 2, torch::kLong);
  const torch::Tensor q = torch::full({1, 1}, 3, torch::kLong);
  const auto [x, cond, known] = model::pausedBatch(td, idx, yes, no, s, s, {}, q);
  const std::int64_t L = ds.states();
  for (int t = 0; t < 5; ++t) EXPECT_TRUE(torch::allclose(x[0].select(1, t), td.x0[0].select(1, 0), 1e-5, 1e-6)) << t;
  EXPECT_FALSE(torch::allclose(x[0].select(1, 5), td.x0[0].select(1, 0), 1e-5, 1e-6));
  EXPECT_TRUE(known[0][0].narrow(0, 0, 2).all().item<bool>());
  EXPECT_FALSE(known[0][0].narrow(0, 2, L - 2).any().item<bool>());
  EXPECT_TRUE(torch::allclose(x[0].select(1, L - 1), td.x0[0].select(1, L - 1), 1e-5, 1e-6));
}

// The FLOP count of a pass: each convolution weight is one multiply-add per state of the path,
// each linear weight one per path, so the count is 2 x (3-D weights x states + 2-D weights).
TEST(Network, FlopsPerPathCountTheMultiplyAddsOfEveryWeight) {
  const auto m = model::DiffusionModel::load(tinyModels().dir + "/dense.ckpt");
  double conv = 0, linear = 0;
  for (const auto& p : m->impl().net->named_parameters()) {
    if (p.value().dim() == 3) conv += static_cast<double>(p.value().numel());
    if (p.value().dim() == 2) linear += static_cast<double>(p.value().numel());
  }
  ASSERT_GT(conv, 0);
  for (int states : {1, 33, 129}) EXPECT_DOUBLE_EQ(m->flopsPerPath(states), 2 * (conv * states + linear)) << states;
  EXPECT_THROW(m->flopsPerPath(0), std::invalid_argument);
}
