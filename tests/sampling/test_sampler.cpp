#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>

#include "../support/tiny_model.h"
#include "model/torch_model.h"
#include "ompl_ddp/sampling/sampler.h"
#include "sampling/reverse_process.h"

using namespace ompl_ddp;
using ompl_ddp::testing::tinyModels;

namespace {

struct Fixture {
  scene::Scene scene = scene::loadScene(tinyModels().scene);
  std::shared_ptr<const scene::CollisionWorld> world = std::make_shared<const scene::CollisionWorld>(scene);
  sampling::ModelSet models = sampling::ModelSet::loadDirectory(tinyModels().dir, scene);
  sampling::DiffusionSampler sampler{world, models};
  geometry::Pose start{Eigen::Vector3d(0.4, -0.2, 0.35), Eigen::Quaterniond::Identity()};
  geometry::Pose goal{Eigen::Vector3d(0.4, 0.2, 0.35), Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()))};
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

sampling::SamplerOptions smallOptions(sampling::Strategy s) {
  sampling::SamplerOptions o;
  o.strategy = s;
  o.horizon = 32;
  o.samples = 3;
  o.steps = 10;
  o.seed = 3;
  return o;
}

}  // namespace

TEST(Sampler, EveryStrategyPinsStartAndGoalExactlyWithUnitQuaternions) {
  auto& f = fixture();
  for (auto s : sampling::allStrategies()) {
    auto o = smallOptions(s);
    o.start_repeats = 2;
    o.goal_repeats = 4;
    const auto r = f.sampler.sample(f.start, f.goal, o);
    ASSERT_EQ(r.paths.size(), 3u) << sampling::toString(s);
    ASSERT_GE(r.best, 0);
    for (const auto& path : r.paths) {
      ASSERT_EQ(path.size(), 33u);
      for (int t = 0; t < 2; ++t) EXPECT_EQ(path[static_cast<std::size_t>(t)].position, f.start.position);
      for (int t = 29; t < 33; ++t) {
        EXPECT_EQ(path[static_cast<std::size_t>(t)].position, f.goal.position);
        EXPECT_NEAR(std::abs(path[static_cast<std::size_t>(t)].orientation.dot(f.goal.orientation)), 1.0, 1e-12);
      }
      for (const auto& pose : path) EXPECT_NEAR(pose.orientation.norm(), 1.0, 1e-9);
      for (std::size_t t = 1; t < path.size(); ++t) EXPECT_GE(path[t].orientation.dot(path[t - 1].orientation), 0.0);
    }
    EXPECT_EQ(r.steps_done, 10);
  }
}

TEST(Sampler, SameSeedSameSamplesOtherSeedOthers) {
  auto& f = fixture();
  const auto o = smallOptions(sampling::Strategy::CfgDenseCg);
  const auto a = f.sampler.sample(f.start, f.goal, o);
  const auto b = f.sampler.sample(f.start, f.goal, o);
  auto o2 = o;
  o2.seed = 4;
  const auto c = f.sampler.sample(f.start, f.goal, o2);
  EXPECT_EQ(a.paths[1][10].position, b.paths[1][10].position);
  EXPECT_NE(a.paths[1][10].position, c.paths[1][10].position);
}

TEST(Sampler, ReloadedCheckpointGivesIdenticalSamples) {
  auto& f = fixture();
  const auto o = smallOptions(sampling::Strategy::CfgSparse);
  const sampling::DiffusionSampler again(f.world, sampling::ModelSet::loadDirectory(tinyModels().dir, f.scene));
  const auto a = f.sampler.sample(f.start, f.goal, o);
  const auto b = again.sample(f.start, f.goal, o);
  for (std::size_t i = 0; i < a.paths.size(); ++i) {
    for (std::size_t t = 0; t < a.paths[i].size(); ++t) ASSERT_EQ(a.paths[i][t].position, b.paths[i][t].position);
  }
}

TEST(Sampler, GuidanceCombinesTheTwoPassesAsEpsUncondPlusWTimesDifference) {
  const auto& m = *fixture().models.dense;
  auto net = m.impl().net;
  torch::InferenceMode guard;
  torch::manual_seed(1);
  const torch::Tensor x = torch::randn({2, 7, 17});
  const torch::Tensor mask = torch::zeros({1, 1, 17});
  const auto single = [&](double keep) {
    return net->forward(x, mask.expand({2, 1, 17}), torch::full({2}, 7, torch::kLong), torch::full({2, 1}, -0.3),
                        torch::full({2, 1}, keep), {});
  };
  const torch::Tensor eps_c = single(1.0), eps_u = single(0.0);
  for (double w : {0.0, 1.0, 1.2, 3.0}) {
    const torch::Tensor got = sampling::guidedPrediction(*net, torch::kCPU, x, mask, 7, -0.3, w, true);
    EXPECT_TRUE(torch::allclose(got, eps_u + w * (eps_c - eps_u), 1e-4, 1e-5)) << w;
  }
  EXPECT_TRUE(torch::allclose(sampling::guidedPrediction(*net, torch::kCPU, x, mask, 7, -0.3, 1.2, false), eps_u, 1e-4, 1e-5));
}

// x̂_0 from each parameterisation recovers the clean path that made x_k and its prediction.
TEST(Sampler, PredictedCleanPathFromEpsX0AndVIsExact) {
  const auto sch = model::NoiseSchedule::cosine(200);
  torch::manual_seed(2);
  const torch::Tensor x0 = torch::rand({2, 3, 9}) * 2 - 1;
  const torch::Tensor eps = torch::randn({2, 3, 9});
  for (int k : {0, 50, 150, 199}) {
    const double a = std::sqrt(sch.alphaBar(k)), b = std::sqrt(1 - sch.alphaBar(k));
    const torch::Tensor xk = a * x0 + b * eps;
    const double tol = 1e-4 / a;  // eps-prediction divides float32 errors by sqrt(alpha_bar)
    EXPECT_TRUE(torch::allclose(sampling::predictedClean(sch, model::Prediction::Noise, xk, eps, k), x0, 0, tol)) << k;
    EXPECT_TRUE(torch::allclose(sampling::predictedClean(sch, model::Prediction::Data, xk, x0, k), x0)) << k;
    EXPECT_TRUE(torch::allclose(sampling::predictedClean(sch, model::Prediction::Velocity, xk, a * eps - b * x0, k), x0, 0, 1e-5))
        << k;
  }
}

TEST(Sampler, WithoutGuidanceTheConditionHasNoEffect) {
  auto& f = fixture();
  auto o = smallOptions(sampling::Strategy::CfgDense);
  o.guidance_scale = 0.0;
  o.guidance_switch = 0.0;  // w = 0 throughout
  o.return_condition = -0.9;
  const auto a = f.sampler.sample(f.start, f.goal, o);
  o.return_condition = 0.0;
  const auto b = f.sampler.sample(f.start, f.goal, o);
  EXPECT_EQ(a.paths[0][8].position, b.paths[0][8].position);
  o.guidance_scale = 1.2;
  const auto c = f.sampler.sample(f.start, f.goal, o);
  EXPECT_NE(b.paths[0][8].position, c.paths[0][8].position);
}

// The late weight applies to the steps below the switch only: with the switch at 0 no step is
// late, with the late weight equal to the early one nothing changes, and otherwise the paths
// differ from both constant weights.
TEST(Sampler, TheLateGuidanceScaleActsBelowTheSwitchOnly) {
  auto& f = fixture();
  const auto positions = [&](double w, double late, double at) {
    auto o = smallOptions(sampling::Strategy::CfgDense);
    o.guidance_scale = w;
    o.late_guidance_scale = late;
    o.guidance_switch = at;
    std::vector<Eigen::Vector3d> out;
    for (const auto& path : f.sampler.sample(f.start, f.goal, o).paths) {
      for (const auto& pose : path) out.push_back(pose.position);
    }
    return out;
  };
  const auto strong = positions(3.0, 3.0, 0.5), weak = positions(1.2, 1.2, 0.5);
  EXPECT_EQ(positions(3.0, 1.2, 0.0), strong);
  EXPECT_EQ(positions(1.2, 7.0, 0.0), weak);
  const auto both = positions(3.0, 1.2, 0.5);
  EXPECT_NE(both, strong);
  EXPECT_NE(both, weak);
  EXPECT_NE(positions(3.0, 1.2, 0.3), both);  // the switch moved past strided steps
  auto o = smallOptions(sampling::Strategy::CfgDense);
  EXPECT_EQ(sampling::guidanceText(o), "w = 3 above 0.5 of the chain, then 1.2");
  o.guidance_switch = 0;
  EXPECT_EQ(sampling::guidanceText(o), "w = 3");
}

// Best of n: a valid path over an invalid one, then among paths of the same validity the highest
// dense return, or with prefer_short the shortest. The same paths either way (selection only).
TEST(Sampler, BestOfNPrefersValidThenDenseReturnOrTheShortest) {
  auto& f = fixture();
  auto o = smallOptions(sampling::Strategy::CfgDense);
  o.samples = 6;
  o.steer = 0;  // six samples of their own, no copies among them
  const auto choose = [&](bool prefer_short, const auto& key) {
    o.prefer_short = prefer_short;
    const auto r = f.sampler.sample(f.start, f.goal, o);
    const auto& best = r.metrics[static_cast<std::size_t>(r.best)];
    for (const auto& m : r.metrics) {
      if (m.valid && !best.valid) {
        ADD_FAILURE() << "an invalid path was chosen over a valid one";
      }
      if (m.valid == best.valid) {
        EXPECT_LE(key(m), key(best) + 1e-12);
      }
    }
    return r;
  };
  const auto by_return = choose(false, [](const sampling::PathMetrics& m) { return m.dense_return; });
  const auto by_length = choose(true, [](const sampling::PathMetrics& m) { return -m.length; });
  ASSERT_EQ(by_length.paths.size(), by_return.paths.size());
  EXPECT_EQ(by_length.paths[0][8].position, by_return.paths[0][8].position);
  EXPECT_NE(by_length.best, by_return.best);  // here the two choices differ
}

TEST(Sampler, RetimingSpreadsTheFreeStatesEvenlyAlongTheSampledPath) {
  auto& f = fixture();
  auto o = smallOptions(sampling::Strategy::CfgDense);
  o.retime = false;
  const auto raw = f.sampler.sample(f.start, f.goal, o);
  o.retime = true;
  const auto timed = f.sampler.sample(f.start, f.goal, o);  // same seed: the same samples, re-timed
  ASSERT_EQ(raw.paths.size(), timed.paths.size());
  const int L = o.horizon + 1;
  const int lo = o.start_repeats - 1, hi = L - o.goal_repeats;  // last start state, first goal state
  for (std::size_t b = 0; b < raw.paths.size(); ++b) {
    const auto& rm = raw.metrics[b];
    const auto& tm = timed.metrics[b];
    EXPECT_FALSE(rm.retimed);
    EXPECT_EQ(rm.model_goal_gap, rm.goal_gap);
    EXPECT_EQ(tm.model_goal_gap, rm.goal_gap);
    EXPECT_EQ(tm.model_start_gap, rm.start_gap);
    if (!tm.retimed) {
      // Only a valid path whose re-timed version would collide keeps its timing.
      EXPECT_TRUE(rm.valid);
      continue;
    }
    const geometry::Path polyline(raw.paths[b].begin() + lo, raw.paths[b].begin() + hi + 1);
    const double length = geometry::pathLength(polyline);
    const geometry::Path& p = timed.paths[b];
    for (int t = 0; t <= lo; ++t) EXPECT_EQ(p[static_cast<std::size_t>(t)].position, f.start.position);
    for (int t = hi; t < L; ++t) EXPECT_EQ(p[static_cast<std::size_t>(t)].position, f.goal.position);
    // Every free state at arc length (t - lo) / (hi - lo) of the raw polyline, measured along it.
    for (int t = lo + 1; t < hi; ++t) {
      const double s = length * (t - lo) / (hi - lo);
      double walked = 0;
      Eigen::Vector3d expected = polyline.back().position;
      for (std::size_t i = 1; i < polyline.size(); ++i) {
        const double seg = (polyline[i].position - polyline[i - 1].position).norm();
        if (walked + seg >= s && seg > 0) {
          expected = polyline[i - 1].position + (s - walked) / seg * (polyline[i].position - polyline[i - 1].position);
          break;
        }
        walked += seg;
      }
      EXPECT_LT((p[static_cast<std::size_t>(t)].position - expected).norm(), 1e-9) << "path " << b << " state " << t;
    }
    EXPECT_NEAR(tm.goal_gap, (p[static_cast<std::size_t>(hi - 1)].position - f.goal.position).norm(), 1e-12);
    EXPECT_LE(tm.goal_gap, length / (hi - lo) + 1e-9);
  }
}

TEST(Sampler, StopCallbackEndsTheReverseProcess) {
  auto& f = fixture();
  int calls = 0;
  const auto r = f.sampler.sample(f.start, f.goal, smallOptions(sampling::Strategy::CfgDense), [&] { return ++calls > 3; });
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.steps_done, 3);
  EXPECT_TRUE(r.paths.empty());
}

TEST(Sampler, FullChainRunsEveryStep) {
  auto& f = fixture();
  auto o = smallOptions(sampling::Strategy::CfgDense);
  o.steps = 1000;  // more than K = 50: the full DDPM
  EXPECT_EQ(f.sampler.sample(f.start, f.goal, o).steps_done, 50);
}

TEST(Sampler, TrainedModelDrawsStraighterLinesThanAnUntrainedOne) {
  // The data set holds straight lines only: with start and goal pinned and no guidance, a
  // trained model's paths stay near the segment; an untrained one's do not.
  auto& f = fixture();
  ompl_ddp::testing::TempDir dir("untrained");
  auto t = ompl_ddp::testing::tinyTrainOptions(tinyModels().data, dir.file("dense.ckpt"), scene::RewardType::Dense, 1);
  model::train(t);
  const sampling::DiffusionSampler untrained(f.world, sampling::ModelSet::loadDirectory(dir.path().string(), f.scene));
  const geometry::Pose a(Eigen::Vector3d(0.32, -0.22, 0.5), Eigen::Quaterniond::Identity());
  const geometry::Pose b(Eigen::Vector3d(0.48, 0.2, 0.58), Eigen::Quaterniond::Identity());
  auto o = smallOptions(sampling::Strategy::Cg);
  o.horizon = 16;
  o.samples = 16;
  o.steps = 50;
  o.cost_weight_ee = 0;
  o.cost_weight_collision = 0.0;
  const auto deviation = [&](const sampling::DiffusionSampler& s) {
    const auto r = s.sample(a, b, o);
    double sum = 0;
    int count = 0;
    const Eigen::Vector3d dir_ab = (b.position - a.position).normalized();
    for (const auto& path : r.paths) {
      for (const auto& pose : path) {
        const Eigen::Vector3d d = pose.position - a.position;
        sum += (d - d.dot(dir_ab) * dir_ab).norm();
        ++count;
      }
    }
    return sum / count;
  };
  const double trained = deviation(f.sampler);
  const double random = deviation(untrained);
  EXPECT_LT(trained, 0.5 * random) << "trained " << trained << " m, untrained " << random << " m";
  EXPECT_LT(trained, 0.05);
}

TEST(Sampler, HarmonizingRedrawsTheFreeStatesAndKeepsThePinnedOnes) {
  auto& f = fixture();
  auto o = smallOptions(sampling::Strategy::CfgDense);
  o.harmonize = 0;
  const auto plain = f.sampler.sample(f.start, f.goal, o);
  o.harmonize = 2;
  const auto harmonized = f.sampler.sample(f.start, f.goal, o);
  ASSERT_EQ(plain.paths.size(), harmonized.paths.size());
  const auto& a = plain.paths[0];
  const auto& b = harmonized.paths[0];
  ASSERT_EQ(a.size(), b.size());
  EXPECT_LT((b.front().position - f.start.position).norm(), 1e-6);
  EXPECT_LT((b.back().position - f.goal.position).norm(), 1e-6);
  double moved = 0;
  for (std::size_t i = 0; i < a.size(); ++i) moved = std::max(moved, (a[i].position - b[i].position).norm());
  EXPECT_GT(moved, 1e-4) << "the extra passes drew no new noise";
}

TEST(Sampler, LittleStartNoiseKeepsTheStraightSegment) {
  // SDEdit from the segment between start and goal: one step from its end the chain can only
  // nudge the evenly spaced states; from pure noise the tiny model wanders much farther.
  auto& f = fixture();
  auto o = smallOptions(sampling::Strategy::CfgDense);
  o.guidance_scale = 1.0;
  const Eigen::Vector3d dir = (f.goal.position - f.start.position).normalized();
  const auto farthest = [&](double start_noise) {
    o.start_noise = start_noise;
    double worst = 0;
    for (const auto& path : f.sampler.sample(f.start, f.goal, o).paths) {
      for (const auto& pose : path) {
        const Eigen::Vector3d d = pose.position - f.start.position;
        worst = std::max(worst, (d - d.dot(dir) * dir).norm());
      }
    }
    return worst;
  };
  const double little = farthest(0.02);  // step 1 of the tiny model's 50
  const double full = farthest(1.0);
  EXPECT_LT(little, 0.03);
  EXPECT_LT(little, 0.5 * full) << "from the segment " << little << " m, from noise " << full << " m";
}

TEST(Sampler, LittleStartNoiseFromTheRouteGoesAroundTheObstacle) {
  // route_start: the warm start is the scene's shortest route, which keeps route_clearance (here
  // over scn1's cuboid, top at z 0.45); at the chain's last step it stays. From the straight
  // segment (route_start off) every path runs through the cuboid.
  auto& f = fixture();
  auto o = smallOptions(sampling::Strategy::CfgDense);
  o.start_noise = 0.001;  // step 0 of the tiny model's 50
  o.harmonize = 0;
  const auto straight = f.sampler.sample(f.start, f.goal, o);
  for (const auto& m : straight.metrics) EXPECT_FALSE(m.valid);
  o.route_start = true;
  const auto routed = f.sampler.sample(f.start, f.goal, o);
  ASSERT_EQ(routed.paths.size(), 3u);
  for (std::size_t b = 0; b < routed.paths.size(); ++b) {
    const auto& m = routed.metrics[b];
    EXPECT_TRUE(m.valid) << "sample " << b;
    EXPECT_GT(m.min_clearance, 0.01) << "sample " << b;  // the route's 2.5 cm, nudged by the last step
    double highest = 0;
    for (const auto& pose : routed.paths[b]) highest = std::max(highest, pose.position.z());
    EXPECT_GT(highest, 0.45 + 0.02) << "sample " << b;
    EXPECT_LT((routed.paths[b].back().position - f.goal.position).norm(), 1e-9);
  }
  // Without the clearance the route touches the cuboid's edges.
  o.route_clearance = 0.0;
  const auto touching = f.sampler.sample(f.start, f.goal, o);
  double nearest = 1.0;
  for (const auto& m : touching.metrics) nearest = std::min(nearest, m.min_clearance);
  EXPECT_LT(nearest, 0.005);
}

TEST(Sampler, EveryStateLiesInTheWorkspace) {
  // A state beyond a face of the workspace is invalid whatever its clearance: the decoded paths
  // keep to the workspace box, where an untrained network's paths from a corner would leave it.
  auto& f = fixture();
  auto o = smallOptions(sampling::Strategy::CfgDense);
  o.samples = 8;
  const geometry::Pose corner{Eigen::Vector3d(0.3, -0.25, 0.6), Eigen::Quaterniond::Identity()};
  const geometry::Pose edge{Eigen::Vector3d(0.5, 0.25, 0.46), Eigen::Quaterniond::Identity()};
  ompl_ddp::testing::TempDir dir("outside");
  model::train(ompl_ddp::testing::tinyTrainOptions(tinyModels().data, dir.file("dense.ckpt"), scene::RewardType::Dense, 1));
  const sampling::DiffusionSampler sampler(f.world, sampling::ModelSet::loadDirectory(dir.path().string(), f.scene));
  for (const auto& path : sampler.sample(corner, edge, o).paths) {
    for (const auto& pose : path) {
      EXPECT_TRUE(f.world->inWorkspace(pose.position)) << pose.position.transpose();
    }
  }
}

TEST(Sampler, SystematicResamplingTakesEachSampleInProportionToItsWeight) {
  using V = std::vector<std::int64_t>;
  EXPECT_EQ(sampling::systematicResample({1, 0, 3, 0, 1}, 0.5), (V{0, 2, 2, 2, 4}));  // n w / sum copies each
  EXPECT_EQ(sampling::systematicResample({2, 2, 2, 2}, 0.0), (V{0, 1, 2, 3}));        // equal weights keep all
  EXPECT_EQ(sampling::systematicResample({2, 2, 2, 2}, 0.999), (V{0, 1, 2, 3}));
  EXPECT_EQ(sampling::systematicResample({0, 0, 7}, 0.3), (V{2, 2, 2}));
  EXPECT_EQ(sampling::systematicResample({0, 1}, 0.0), (V{1, 1}));  // a zero weight is never drawn
  // 1.5 and 0.5 expected copies: the first sample once or twice, the second at most once.
  for (double u : {0.0, 0.25, 0.5, 0.75, 0.99}) {
    const V picks = sampling::systematicResample({3, 1}, u);
    EXPECT_GE(std::count(picks.begin(), picks.end(), 0), 1) << u;
  }
}

namespace {

int collidingStates(const sampling::SampleResult& r, const scene::CollisionWorld& world) {
  int colliding = 0;
  for (const auto& path : r.paths) {
    for (const auto& pose : path) colliding += world.inCollision(pose.position) ? 1 : 0;
  }
  return colliding;
}

int distinctPaths(const sampling::SampleResult& r) {
  std::vector<std::vector<Eigen::Vector3d>> seen;
  for (const auto& path : r.paths) {
    std::vector<Eigen::Vector3d> positions;
    for (const auto& pose : path) positions.push_back(pose.position);
    if (std::find(seen.begin(), seen.end(), positions) == seen.end()) seen.push_back(positions);
  }
  return static_cast<int>(seen.size());
}

}  // namespace

// SamplerOptions::steer: the samples whose predicted paths run through the box are replaced by
// copies of the others after each step, so fewer states of the final samples collide.
TEST(Sampler, SteeringReplacesSamplesHeadingIntoTheObstacle) {
  auto& f = fixture();
  auto o = smallOptions(sampling::Strategy::CfgDense);
  o.samples = 8;
  int plain = 0, steered = 0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    o.seed = seed;
    o.steer = 0;
    plain += collidingStates(f.sampler.sample(f.start, f.goal, o), *f.world);
    o.steer = 1000;
    steered += collidingStates(f.sampler.sample(f.start, f.goal, o), *f.world);
  }
  EXPECT_GT(plain, 0) << "the query does not test the steering";
  EXPECT_LT(steered, plain);

  // Without noise after the first draw (DDIM, no harmonizing), the copies stay copies.
  o.eta = 0;
  o.harmonize = 0;
  o.seed = 1;
  o.steer = 0;
  EXPECT_EQ(distinctPaths(f.sampler.sample(f.start, f.goal, o)), 8);
  o.steer = 1e6;
  const auto copies = f.sampler.sample(f.start, f.goal, o);
  EXPECT_LT(distinctPaths(copies), 8);
  EXPECT_EQ(copies.paths.size(), 8u);
}

TEST(SamplerOptions, EndEffectorWeightDefaultsByStrategyUnlessSet) {
  sampling::SamplerOptions o;
  const auto weight = [&](sampling::Strategy s) {
    o.strategy = s;
    return sampling::endEffectorWeight(o);
  };
  EXPECT_DOUBLE_EQ(weight(sampling::Strategy::Cg), 1e-3);
  EXPECT_DOUBLE_EQ(weight(sampling::Strategy::CfgDenseCg), 3e-5);
  EXPECT_DOUBLE_EQ(weight(sampling::Strategy::CfgSparseCg), 3e-5);
  EXPECT_DOUBLE_EQ(weight(sampling::Strategy::CfgDense), 0.0);
  EXPECT_DOUBLE_EQ(weight(sampling::Strategy::CfgSparse), 0.0);
  o.cost_weight_ee = 0.02;
  EXPECT_DOUBLE_EQ(weight(sampling::Strategy::Cg), 0.02);
  EXPECT_DOUBLE_EQ(weight(sampling::Strategy::CfgSparseCg), 0.02);
  EXPECT_DOUBLE_EQ(weight(sampling::Strategy::CfgDense), 0.0);  // no end-effector cost at all
}

TEST(SamplerOptions, ImpossibleValuesAreRefusedWithTheirName) {
  const auto message = [](const std::function<void(sampling::SamplerOptions&)>& edit) {
    sampling::SamplerOptions o;
    edit(o);
    try {
      sampling::validate(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([](auto& o) { o.horizon = 1; }).find("horizon must be in [2, 4096], got 1"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.samples = 0; }).find("samples must be"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.samples = 1000; o.horizon = 4000; }).find("exceeds the limit"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.steps = 0; }).find("steps must be in [1, 100000], got 0"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.goal_repeats = 129; }).find("leaves no free state"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.guidance_scale = NAN; }).find("guidance_scale must be finite"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.return_condition = 3.0; }).find("return_condition must be in"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.cost_weight_ee = -1; }).find("cost_weight_ee must be in [0, 1e+06], got -1"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.eta = 2; }).find("eta must be in [0, 1]"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.harmonize = 21; }).find("harmonize must be in [0, 20], got 21"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.start_noise = 0; }).find("start_noise must be in [0.001, 1], got 0"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.route_start = true; }).find("route_start needs start_noise < 1"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.route_clearance = -0.01; }).find("route_clearance must be in [0, 0.2], got -0.01"),
            std::string::npos);
  EXPECT_EQ(message([](auto& o) { o.route_start = true; o.start_noise = 0.3; }), "no error");
  EXPECT_EQ(message([](auto&) {}), "no error");
}

TEST(ModelSet, MissingModelsAreNamed) {
  auto& f = fixture();
  ompl_ddp::testing::TempDir dir("modelset");
  try {
    sampling::ModelSet::loadDirectory(dir.path().string(), f.scene);
    FAIL();
  } catch (const model::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("holds neither dense.ckpt nor sparse.ckpt"), std::string::npos);
  }
  EXPECT_THROW(sampling::ModelSet::loadDirectory(dir.file("absent"), f.scene), model::CheckpointError);
  sampling::ModelSet only_dense;
  only_dense.dense = f.models.dense;
  try {
    only_dense.forStrategy(sampling::Strategy::CfgSparseCg);
    FAIL();
  } catch (const model::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("cfg-sparse+cg needs sparse.ckpt"), std::string::npos);
  }
  try {
    only_dense.forStrategy(sampling::Strategy::CfgDense, true);
    FAIL();
  } catch (const model::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("with distilled needs fast.ckpt"), std::string::npos) << e.what();
  }
  EXPECT_EQ(&only_dense.forStrategy(sampling::Strategy::CfgDense), f.models.dense.get());
  sampling::ModelSet with_fast = only_dense;
  with_fast.fast = f.models.dense;  // any dense model stands in for the distilled one here
  EXPECT_EQ(&with_fast.forStrategy(sampling::Strategy::Cg, true), with_fast.fast.get());
  const scene::Scene scn2 = scene::loadScene(ompl_ddp::testing::sourcePath("config/scenes/scn2.yaml"));
  EXPECT_THROW(sampling::ModelSet::loadDirectory(tinyModels().dir, scn2), model::CheckpointError);
}

TEST(Strategy, NamesRoundTrip) {
  for (auto s : sampling::allStrategies()) EXPECT_EQ(sampling::strategyFromString(sampling::toString(s)), s);
  EXPECT_EQ(sampling::allStrategies().size(), 5u);
  try {
    sampling::strategyFromString("rrt");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("known: cfg-dense, cfg-sparse, cg, cfg-dense+cg, cfg-sparse+cg"), std::string::npos);
  }
}
