#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

#include <nlohmann/json.hpp>

#include "../support/tiny_model.h"
#include "ompl_ddp/data/npz.h"
#include "ompl_ddp/model/model.h"
#include "ompl_ddp/sampling/sampler.h"
#include "ompl_ddp/util/atomic_file.h"

using namespace ompl_ddp;
using ompl_ddp::testing::TempDir;
using ompl_ddp::testing::tinyModels;

namespace {

std::string errorOf(const std::string& path) {
  try {
    model::DiffusionModel::load(path);
  } catch (const model::CheckpointError& e) {
    return e.what();
  }
  return "no error";
}

// Rewrites one member of a checkpoint archive.
void editMember(const std::string& from, const std::string& to, const std::string& member,
                const std::function<void(std::string&)>& edit) {
  auto members = data::decodeNpz(util::readFile(from), from);
  edit(members.at(member));
  util::writeFileAtomically(to, data::encodeNpz(members));
}

// The error loading a copy of `from` whose meta.json was edited by `f`, written to `to`.
std::string errorWithEditedMeta(const std::string& from, const std::string& to,
                                const std::function<void(nlohmann::json&)>& f) {
  editMember(from, to, "meta.json", [&](std::string& text) {
    auto j = nlohmann::json::parse(text);
    f(j);
    text = j.dump();
  });
  return errorOf(to);
}

}  // namespace

TEST(Checkpoint, LoadsWithEverythingNeededToSample) {
  const auto& files = tinyModels();
  const auto m = model::DiffusionModel::load(files.dir + "/dense.ckpt");
  const auto& i = m->info();
  EXPECT_EQ(i.scene.name, "scn1");
  EXPECT_EQ(i.reward, scene::RewardType::Dense);
  EXPECT_EQ(i.train_length, 16);
  EXPECT_EQ(i.steps, 800);
  EXPECT_EQ(i.network.base_dim, 16);
  EXPECT_EQ(i.train.diffusion_steps, 50);
  EXPECT_EQ(m->schedule().steps(), 50);
  EXPECT_NEAR(i.return_scale, scene::returnScale(17), 1e-12);
  EXPECT_NEAR(i.normalizer.offset[1], 0.0, 1e-12);   // y in [-0.25, 0.25]
  EXPECT_NEAR(i.normalizer.scale[1], 0.25, 1e-12);
  EXPECT_NEAR(i.normalizer.scale[6], 1.0, 1e-12);    // quaternions unscaled
  EXPECT_GT(i.parameters, 1000);
  EXPECT_NO_THROW(m->checkScene(scene::loadScene(files.scene)));
}

TEST(Checkpoint, OtherSceneIsRefused) {
  const auto m = model::DiffusionModel::load(tinyModels().dir + "/dense.ckpt");
  const scene::Scene scn2 = scene::loadScene(ompl_ddp::testing::sourcePath("config/scenes/scn2.yaml"));
  try {
    m->checkScene(scn2);
    FAIL();
  } catch (const model::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("trained for scene 'scn1'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not for scene 'scn2'"), std::string::npos);
  }
}

TEST(Checkpoint, MissingTruncatedAndForeignFilesAreRefused) {
  TempDir dir("ckpt_bad");
  const std::string good = tinyModels().dir + "/dense.ckpt";
  EXPECT_NE(errorOf(dir.file("none.ckpt")).find("cannot open checkpoint"), std::string::npos);
  const std::string bytes = util::readFile(good);
  for (double frac : {0.0, 0.1, 0.5, 0.99}) {
    util::writeFileAtomically(dir.file("trunc.ckpt"), bytes.substr(0, static_cast<std::size_t>(bytes.size() * frac)));
    const std::string e = errorOf(dir.file("trunc.ckpt"));
    EXPECT_NE(e.find("trunc.ckpt"), std::string::npos) << frac << ": " << e;
    EXPECT_EQ(e.find("no error"), std::string::npos);
  }
  util::writeFileAtomically(dir.file("yaml.ckpt"), "name: scn1\n");
  EXPECT_NE(errorOf(dir.file("yaml.ckpt")).find("not an ompl_ddp checkpoint"), std::string::npos);
  EXPECT_NE(errorOf(tinyModels().dir + "/dense.ckpt.train").find("expected a model file"), std::string::npos);
  EXPECT_NE(errorOf(tinyModels().data).find("not an ompl_ddp checkpoint"), std::string::npos);
}

TEST(Checkpoint, MismatchedHeaderOrTensorsAreRefused) {
  TempDir dir("ckpt_mismatch");
  const std::string good = tinyModels().dir + "/dense.ckpt";
  const auto editJson = [&](const std::string& out, const std::function<void(nlohmann::json&)>& f) {
    return errorWithEditedMeta(good, dir.file(out), f);
  };
  EXPECT_NE(editJson("layout.ckpt", [](auto& j) { j["info"]["state_layout"] = {"x", "y", "z", "qw", "qx", "qy", "qz"}; })
                .find("state layout"),
            std::string::npos);
  EXPECT_NE(editJson("version.ckpt", [](auto& j) { j["format_version"] = 99; }).find("format version 99"), std::string::npos);
  EXPECT_NE(editJson("dim.ckpt", [](auto& j) { j["info"]["network"]["base_dim"] = 8; }).find("has shape"), std::string::npos);
  EXPECT_NE(editJson("statedim.ckpt", [](auto& j) { j["info"]["network"]["state_dim"] = 3; }).find("state_dim 3"), std::string::npos);
  EXPECT_NE(editJson("nokey.ckpt", [](auto& j) { j["info"].erase("normalizer"); }).find("normalizer"), std::string::npos);
  EXPECT_NE(editJson("reward.ckpt", [](auto& j) { j["info"]["reward"] = "shaped"; }).find("reward type \"shaped\""), std::string::npos);
  // A NaN weight.
  auto members = data::decodeNpz(util::readFile(good), good);
  const std::string name = "weights/final_conv.bias.npy";
  auto a = data::decodeNpy(members.at(name), name);
  const float nan = std::nanf("");
  std::memcpy(a.bytes.data(), &nan, sizeof nan);
  members[name] = data::encodeNpy(a);
  util::writeFileAtomically(dir.file("nan.ckpt"), data::encodeNpz(members));
  EXPECT_NE(errorOf(dir.file("nan.ckpt")).find("NaN"), std::string::npos);
  members.erase(name);
  util::writeFileAtomically(dir.file("missing.ckpt"), data::encodeNpz(members));
  EXPECT_NE(errorOf(dir.file("missing.ckpt")).find("missing tensor 'weights/final_conv.bias'"), std::string::npos);
}

// The local network over positions only (OrientationMode::Progress): its checkpoint records
// the architecture, the state layout and the parameterisation, loads and samples, and is
// refused when any of them does not fit.
TEST(Checkpoint, EqNetPositionModelLoadsSamplesAndIsRefusedWhenMismatched) {
  TempDir dir("ckpt_eqnet");
  auto t = ompl_ddp::testing::tinyTrainOptions(tinyModels().data, dir.file("eq.ckpt"), scene::RewardType::Dense, 20);
  t.network.architecture = model::Architecture::EqNet;
  t.network.blocks = 2;
  t.network.kernel = 3;
  t.orientation = model::OrientationMode::Progress;
  t.train.prediction = model::Prediction::Data;
  t.train.loss_weighting = model::LossWeighting::MinSnr;
  model::train(t);
  const auto m = model::DiffusionModel::load(dir.file("eq.ckpt"));
  EXPECT_EQ(m->info().network.architecture, model::Architecture::EqNet);
  EXPECT_EQ(m->info().network.state_dim, 3);
  EXPECT_EQ(m->info().network.blocks, 2);
  EXPECT_EQ(m->info().orientation, model::OrientationMode::Progress);
  EXPECT_EQ(m->info().train.prediction, model::Prediction::Data);
  EXPECT_EQ(m->info().train.loss_weighting, model::LossWeighting::MinSnr);

  const scene::Scene scene = scene::loadScene(ompl_ddp::testing::sourcePath("config/scenes/scn1.yaml"));
  sampling::ModelSet set;
  set.dense = m;
  const sampling::DiffusionSampler sampler(std::make_shared<const scene::CollisionWorld>(scene), set);
  sampling::SamplerOptions o;
  o.strategy = sampling::Strategy::CfgDense;
  o.horizon = 40;
  o.samples = 2;
  o.steps = 5;
  const geometry::Pose start(Eigen::Vector3d(0.4, -0.2, 0.35), Eigen::Quaterniond::Identity());
  const geometry::Pose goal(Eigen::Vector3d(0.4, 0.2, 0.35), Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitY())));
  const auto r = sampler.sample(start, goal, o);
  ASSERT_EQ(r.paths.size(), 2u);
  for (const auto& p : r.paths) {
    ASSERT_EQ(p.size(), 41u);
    EXPECT_EQ(p.front().position, start.position);
    EXPECT_EQ(p.back().position, goal.position);
    // Orientations by progress: they only turn from the start's towards the goal's.
    double turned = 0;
    for (std::size_t i = 1; i < p.size(); ++i) turned += geometry::rotationAngle(p[i].orientation, p[i - 1].orientation);
    EXPECT_NEAR(turned, 1.0, 1e-6);
  }

  const std::string good = dir.file("eq.ckpt");
  const auto editJson = [&](const std::string& out, const std::function<void(nlohmann::json&)>& f) {
    return errorWithEditedMeta(good, dir.file(out), f);
  };
  EXPECT_NE(editJson("layout.ckpt", [](auto& j) { j["info"]["state_layout"] = {"x", "y", "z", "qx", "qy", "qz", "qw"}; })
                .find("state layout"),
            std::string::npos);
  EXPECT_NE(editJson("statedim.ckpt", [](auto& j) { j["info"]["network"]["state_dim"] = 7; }).find("state_dim 7"), std::string::npos);
  EXPECT_NE(editJson("arch.ckpt", [](auto& j) { j["info"]["network"]["architecture"] = "unet"; }).find("missing tensor"),
            std::string::npos);
  EXPECT_NE(editJson("archname.ckpt", [](auto& j) { j["info"]["network"]["architecture"] = "transformer"; })
                .find("unknown architecture \"transformer\""),
            std::string::npos);
  EXPECT_NE(editJson("blocks.ckpt", [](auto& j) { j["info"]["network"]["blocks"] = 3; }).find("missing tensor"), std::string::npos);
  EXPECT_NE(editJson("pred.ckpt", [](auto& j) { j["info"]["train"]["prediction"] = "score"; }).find("unknown prediction"),
            std::string::npos);
}
