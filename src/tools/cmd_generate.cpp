#include <cstdio>
#include <string>

#include "cli.h"
#include "ompl_ddp/data/dataset.h"
#include "ompl_ddp/scene/random_scenes.h"
#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/progress.h"

namespace ompl_ddp::cli {

void addGenerateCommand(CLI::App& app) {
  struct Options {
    std::string scene;
    std::string scenes;
    std::uint64_t scene_seed = 0;
    scene::RandomSceneOptions random;
    std::string out;
    data::GenerateOptions gen;
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("generate", "Generate the straight-line data set for a scene, or for many random scenes");
  auto* one = cmd->add_option("--scene", opt->scene, "Scene file (YAML)");
  auto* many = cmd->add_option("--scenes", opt->scenes, "random:N: N random scenes of the shipped workspace (the general model's data)");
  one->excludes(many);
  cmd->add_option("--scene-seed", opt->scene_seed, "With --scenes: seed of the random scenes")->capture_default_str();
  cmd->add_option("--wall-share", opt->random.wall_share,
                  "With --scenes: the share of scenes that are a wall with a gap at one side (other scenes of the seed than the default's)")
      ->check(CLI::Range(0.0, 0.6))
      ->capture_default_str();
  cmd->add_option("--paths", opt->gen.paths, "Number of straight paths")->capture_default_str();
  cmd->add_option("--length", opt->gen.length, "T: segments per path (T+1 states)")->capture_default_str();
  cmd->add_option("--seed", opt->gen.seed, "Random seed")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output file (.npz)")->required();
  cmd->add_flag("--quiet", opt->quiet, "No progress bar");
  cmd->callback([opt]() {
    if (opt->scene.empty() && opt->scenes.empty()) throw UsageError("generate: give --scene FILE or --scenes random:N");
    opt->gen.progress = !opt->quiet;
    util::ProgressBar timer("", 1, "", false);
    data::Dataset ds;
    if (!opt->scene.empty()) {
      ds = data::generateDataset(scene::loadScene(opt->scene), opt->gen);
    } else {
      int count = 0;
      try {
        count = scene::randomSceneCount(opt->scenes);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--scenes: ") + e.what());
      }
      if (count == 0) throw UsageError("--scenes: \"" + opt->scenes + "\": expected random:N");
      std::string name = opt->scenes + "@" + std::to_string(opt->scene_seed);
      if (opt->random.wall_share != scene::RandomSceneOptions{}.wall_share) name += util::format(",walls %g", opt->random.wall_share);
      ds = data::generateDataset(scene::randomScenes(count, opt->scene_seed, opt->random), name, opt->gen);
    }
    const double gen_s = timer.elapsedSeconds();
    data::writeDataset(ds, opt->out);
    const double total_s = timer.elapsedSeconds();
    const data::DatasetStats st = data::computeStats(ds);
    std::printf("data set %s: %s '%s' (%s), %lld paths of %d states, seed %llu\n", opt->out.c_str(),
                ds.scenes.empty() ? "scene" : (std::to_string(ds.scenes.size()) + " scenes").c_str(), ds.meta.scene_name.c_str(),
                scene::formatHash(ds.meta.scene_hash).c_str(), static_cast<long long>(ds.paths), ds.states(),
                static_cast<unsigned long long>(opt->gen.seed));
    std::printf("  generated in %.2f s (%.0f paths/s), written in %.2f s\n", gen_s,
                static_cast<double>(ds.paths) / gen_s, total_s - gen_s);
    std::printf("  paths hitting an obstacle: %.1f %%  (states in collision: %.1f %%)\n", 100 * st.collision_fraction,
                100 * st.state_collision_fraction);
    std::printf("  dense return:  min %.3f  median %.3f  max %.4f\n", st.dense_return_min, st.dense_return_median,
                st.dense_return_max);
    std::printf("  sparse return: min %.3f  max %.3f\n", st.sparse_return_min, st.sparse_return_max);
    std::printf("  mean straight-line length: %.3f m\n", st.mean_length);
  });
}

void addOctomapCommand(CLI::App& app) {
  struct Options {
    std::string scene;
    std::string out;
    double resolution = 0.01;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("octomap", "Write a scene's obstacles as an octomap (.bt), e.g. to test a map-based scene");
  cmd->add_option("--scene", opt->scene, "Scene file (YAML)")->required();
  cmd->add_option("--resolution", opt->resolution, "Cell size (m)")->capture_default_str()->check(CLI::Range(1e-4, 1.0));
  cmd->add_option("--out", opt->out, "Output file (.bt)")->required();
  cmd->callback([opt]() {
    const scene::Scene scene = scene::loadScene(opt->scene);
    const std::size_t cells = scene::writeSceneOctomap(scene, opt->resolution, opt->out);
    std::printf("octomap %s: %zu occupied cells of %g m from scene '%s'\n", opt->out.c_str(), cells, opt->resolution,
                scene.name.c_str());
  });
}

}  // namespace ompl_ddp::cli
