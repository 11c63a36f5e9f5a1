// ddp train / info: the model stage's front end.
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "cli.h"
#include "ompl_ddp/model/compute.h"
#include "ompl_ddp/model/model.h"
#include "ompl_ddp/model/model_json.h"
#include "ompl_ddp/model/trainer.h"
#include "ompl_ddp/planner/sampler_parameters.h"
#include "ompl_ddp/sampling/distill.h"
#include "sampler_flags.h"
#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/progress.h"

namespace ompl_ddp::cli {

namespace {

std::vector<int> parseMults(const std::string& text) {
  std::vector<int> out;
  std::string t = text;
  for (char& c : t) {
    if (c == ',' || c == '-') c = ' ';
  }
  std::istringstream in(t);
  int v;
  while (in >> v) out.push_back(v);
  if (out.empty() || !in.eof()) throw UsageError("--mults \"" + text + "\": expected numbers such as 1,2,4");
  return out;
}

std::string joinMults(const std::vector<int>& mults) {
  std::string text;
  for (int m : mults) text += (text.empty() ? "" : ",") + std::to_string(m);
  return text;
}

// The flags' defaults are TrainOptions' own: the shipped recipe.
struct TrainFlags {
  model::TrainOptions t;
  std::string reward{scene::toString(t.reward)};
  std::string mults{joinMults(t.network.dim_mults)};
  std::string architecture{model::toString(t.network.architecture)};
  std::string prediction{model::toString(t.train.prediction)};
  std::string weighting{model::toString(t.train.loss_weighting)};
  std::string orientation{model::toString(t.orientation)};
  std::string scene_input{model::toString(t.network.scene_input)};
  bool quiet = false;
};

// The network's sizes, its states and its scene input.
void addNetworkFlags(CLI::App* cmd, TrainFlags& f) {
  cmd->add_option("--arch", f.architecture, "Network: unet (temporal U-Net) or eqnet (local, shift-equivariant)")
      ->check(CLI::IsMember({"unet", "eqnet"}))
      ->capture_default_str();
  cmd->add_option("--dim", f.t.network.base_dim, "Base channels (unet: finest level; eqnet: every block)")->capture_default_str();
  cmd->add_option("--mults", f.mults, "unet: channel multipliers per level")->capture_default_str();
  cmd->add_option("--blocks", f.t.network.blocks, "eqnet: residual blocks after the input block")->capture_default_str();
  cmd->add_option("--kernel", f.t.network.kernel, "Temporal convolution width (odd)")->capture_default_str();
  cmd->add_option("--orientation", f.orientation,
                  "model: the network denoises x y z and the quaternion; progress: x y z only, orientations slerped "
                  "by arc-length progress")
      ->check(CLI::IsMember({"model", "progress"}))
      ->capture_default_str();
  cmd->add_option("--scene-input", f.scene_input,
                  "none; distance: the scene's distance field read at the model's estimate of the path (needs a data set "
                  "of many scenes; the general model); distance-global: the same and a coarse code of the whole scene "
                  "(eqnet)")
      ->check(CLI::IsMember({"none", "distance", "distance-global"}))
      ->capture_default_str();
  cmd->add_option("--scene-resolution", f.t.network.scene_resolution, "With --scene-input distance(-global): grid spacing (m)")
      ->capture_default_str();
  cmd->add_option("--scene-distance-scale", f.t.network.scene_distance_scale,
                  "With --scene-input distance(-global): the feature is tanh(distance / this) (m)")
      ->capture_default_str();
  cmd->add_flag("--end-input", f.t.network.end_input,
                "The path's first and last states and each state's progress as input channels (needs --known-ends)");
}

// The diffusion process and its loss.
void addDiffusionFlags(CLI::App* cmd, TrainFlags& f) {
  cmd->add_option("--prediction", f.prediction, "What the network predicts: eps (noise), x0 (clean path) or v")
      ->check(CLI::IsMember({"eps", "x0", "v"}))
      ->capture_default_str();
  cmd->add_option("--loss-weighting", f.weighting, "uniform, or min-snr (Hang et al. 2023)")
      ->check(CLI::IsMember({"uniform", "min-snr"}))
      ->capture_default_str();
  cmd->add_option("--min-snr-gamma", f.t.train.min_snr_gamma, "gamma of min-snr weighting")->capture_default_str();
  cmd->add_option("--diffusion-steps", f.t.train.diffusion_steps, "K, steps of the cosine noise schedule")->capture_default_str();
  cmd->add_option("--cond-dropout", f.t.train.cond_dropout, "Probability of dropping the return condition")->capture_default_str();
  cmd->add_option("--end-weight", f.t.train.end_weight,
                  "Extra loss weight on the free states beside known ones: 1 + W exp(-(d - 1) / 4) at d states from them")
      ->capture_default_str();
}

// How the training paths are drawn from the data: pauses, waits, parts, labels.
void addPathFlags(CLI::App* cmd, TrainFlags& f) {
  cmd->add_option("--known-ends", f.t.train.known_ends,
                  "N > 0: take the data's paths as they are, their first and last N states known (sampled paths; 0 = pauses)")
      ->capture_default_str();
  cmd->add_option("--inpaint-prob", f.t.train.inpaint_prob, "Probability of training a path with a pause at one end")->capture_default_str();
  cmd->add_option("--max-inpaint", f.t.train.max_inpaint, "Longest pause (states) in training")->capture_default_str();
  cmd->add_option("--pause-both", f.t.train.pause_both, "Fraction of the paused paths that pause at both ends")->capture_default_str();
  cmd->add_option("--free-pause", f.t.train.max_free_pause,
                  "Longest unmarked wait at the goal before its known states (states; 0 = none)")
      ->capture_default_str();
  cmd->add_option("--free-pause-start", f.t.train.max_free_pause_start,
                  "Longest unmarked wait at the start after its known states (states; 0 = none)")
      ->capture_default_str();
  cmd->add_option("--part-prob", f.t.train.part_prob,
                  "Probability of training on a random part of a line (a shorter line at a slower pace)")
      ->capture_default_str();
  cmd->add_option("--min-part", f.t.train.min_part, "Shortest part of the line taken with --part-prob (fraction)")
      ->capture_default_str();
  cmd->add_option("--sparse-margin", f.t.train.sparse_margin,
                  "With --reward sparse: label states closer than this (m) to an obstacle as collisions")
      ->capture_default_str();
}

// The run: data, output, optimiser, checkpoints, device.
void addRunFlags(CLI::App* cmd, TrainFlags& f) {
  cmd->add_option("--init", f.t.init, "Start from this model's weights (the same network; not on --resume)");
  cmd->add_option("--data", f.t.data, "Data set (.npz) from ddp generate")->required();
  cmd->add_option("--reward", f.reward, "Return used as the condition: dense or sparse")->capture_default_str();
  cmd->add_option("--out", f.t.out, "Model checkpoint to write (the training state goes to OUT.train)")->required();
  cmd->add_option("--steps", f.t.steps, "Total training steps")->capture_default_str();
  cmd->add_flag("--resume", f.t.resume, "Continue from OUT.train if it exists");
  cmd->add_flag("--cosine-lr", f.t.train.cosine_lr, "Decay the learning rate to 0 along a half cosine over --steps");
  cmd->add_option("--batch", f.t.train.batch, "Batch size")->capture_default_str();
  cmd->add_option("--lr", f.t.train.learning_rate, "Adam learning rate")->capture_default_str();
  cmd->add_option("--ema", f.t.train.ema_decay, "EMA decay of the sampling weights")->capture_default_str();
  cmd->add_option("--seed", f.t.train.seed, "Random seed")->capture_default_str();
  cmd->add_option("--checkpoint-every", f.t.checkpoint_every, "Steps between checkpoints")->capture_default_str();
  cmd->add_option("--snapshot-every", f.t.snapshot_every, "Keep a copy of the model every N steps as OUT.stepN (0 = none)")->capture_default_str();
  cmd->add_option("--device", f.t.device, "torch device: cpu, cuda, cuda:1")->capture_default_str();
  cmd->add_option("--threads", f.t.threads, "torch threads (1 trains as fast as 2 here, docs/SPEED.md; 0 = libtorch's default)")->capture_default_str();
  cmd->add_flag("--quiet", f.quiet, "No progress bar");
}

void addTrain(CLI::App& app, const std::string& command_line) {
  auto opt = std::make_shared<TrainFlags>();
  auto* cmd = app.add_subcommand("train", "Train a diffusion model on a data set");
  addRunFlags(cmd, *opt);
  addNetworkFlags(cmd, *opt);
  addDiffusionFlags(cmd, *opt);
  addPathFlags(cmd, *opt);
  cmd->callback([opt, command_line]() {
    try {
      opt->t.reward = scene::rewardTypeFromString(opt->reward);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--reward: ") + e.what());
    }
    opt->t.network.dim_mults = parseMults(opt->mults);
    opt->t.network.architecture = model::architectureFromString(opt->architecture);
    opt->t.train.prediction = model::predictionFromString(opt->prediction);
    opt->t.train.loss_weighting = model::lossWeightingFromString(opt->weighting);
    opt->t.orientation = model::orientationModeFromString(opt->orientation);
    opt->t.network.scene_input = model::sceneInputFromString(opt->scene_input);
    opt->t.progress = !opt->quiet;
    opt->t.command = command_line;
    const model::TrainReport r = model::train(opt->t);
    std::printf("%s %s: %lld parameters, steps %lld -> %lld in %s (%.1f steps/s), loss %.4f\n",
                r.interrupted ? "interrupted, checkpoint written:" : "trained", opt->t.out.c_str(),
                static_cast<long long>(r.parameters), static_cast<long long>(r.start_step), static_cast<long long>(r.steps),
                util::formatDuration(r.seconds).c_str(), r.steps_per_second, r.loss);
  });
}

void addDistill(CLI::App& app, const std::string& command_line) {
  struct Options {
    sampling::DistillOptions d;
    bool quiet = false;
    SamplerFlags flags;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("distill", "Train a dense model of a scene on its dense model's sampled paths (with --end-input --keep-within 0.01 --end-weight 16 --retime: the shipped fast.ckpt, models/README.md; the sampler's flags are the teacher's)");
  auto* scene = cmd->add_option("--scene", opt->d.scene_file, "Scene file (YAML)");
  cmd->add_option("--scenes", opt->d.scenes, "Instead of --scene: random:N, N random scenes of --scene-seed, for a teacher of any scene (models/general)")
      ->excludes(scene);
  cmd->add_option("--scene-seed", opt->d.scene_seed, "Seed of the random scenes of --scenes")->capture_default_str();
  cmd->add_option("--teacher", opt->d.teacher, "The scene's dense model (dense.ckpt), or the general model with --scenes")->required();
  cmd->add_option("--out", opt->d.out, "The distilled model to write (fast.ckpt beside dense.ckpt); its paths go to OUT.paths.npz")
      ->required();
  cmd->add_option("--queries", opt->d.queries, "Queries the teacher plans (half crossing, half any)")->check(numberIn(2, 1000000))
      ->capture_default_str();
  cmd->add_option("--query-seed", opt->d.query_seed, "Seed of the queries")->capture_default_str();
  cmd->add_option("--train-steps", opt->d.steps, "Training steps of the distilled model")->check(positiveNumber())->capture_default_str();
  cmd->add_option("--checkpoint-every", opt->d.checkpoint_every, "Steps between checkpoints")->check(positiveNumber())
      ->capture_default_str();
  cmd->add_option("--keep-within", opt->d.keep_within,
                  "Keep of each teacher batch the valid paths within this fraction of its shortest valid one (default: every "
                  "valid path)");
  cmd->add_flag("--end-input", opt->d.end_input,
                "The student also reads both ends and its progress along the path (NetworkConfig::end_input): one pass "
                "sees what the harmonizing passes carry");
  cmd->add_option("--end-weight", opt->d.end_weight,
                  "Extra loss weight on the states beside the pinned ends (ddp train --end-weight)")
      ->capture_default_str();
  cmd->add_flag("--resume", opt->d.resume, "Continue from OUT.train, and from OUT.paths.npz without sampling again");
  cmd->add_flag("--quiet", opt->quiet, "No progress bars");
  opt->flags.add(*cmd, false);
  cmd->callback([opt, command_line]() {
    opt->d.teacher_options = opt->flags.resolve();
    opt->d.progress = !opt->quiet;
    opt->d.command = command_line;
    const sampling::DistillReport r = sampling::distill(opt->d);
    std::printf("distilled %s: %d paths of %d teacher queries%s, steps %lld -> %lld in %s (%.1f steps/s), loss %.4f\n",
                opt->d.out.c_str(), r.paths, r.queries,
                r.reused_paths ? " (kept)" : (" sampled in " + util::formatDuration(r.teacher_seconds)).c_str(),
                static_cast<long long>(r.train.start_step), static_cast<long long>(r.train.steps),
                util::formatDuration(r.train.seconds).c_str(), r.train.steps_per_second, r.train.loss);
  });
}

void printModelInfo(const std::string& path) {
  const model::ModelInfo i = model::readModelInfo(path);
  const std::string mults = joinMults(i.network.dim_mults);
  std::printf("%s\n  scene '%s' (geometry %s; plans in %s), reward %s, return scale %.4f, trained on T = %d\n", path.c_str(),
              i.scene.name.c_str(), scene::formatHash(i.scene.geometry_hash).c_str(),
              i.scene.scope == model::ModelScope::Workspace ? "any scene of its workspace" : "this scene only",
              scene::toString(i.reward), i.return_scale, i.train_length);
  if (i.network.architecture == model::Architecture::EqNet) {
    std::printf("  network: eqnet, dim %d, %d blocks, kernel %d (receptive field %d states), %lld parameters; K = %d cosine\n",
                i.network.base_dim, i.network.blocks, i.network.kernel, 2 * i.network.receptiveRadius() + 1,
                static_cast<long long>(i.parameters), i.train.diffusion_steps);
  } else {
    std::printf("  network: unet, dim %d, mults %s, kernel %d, %lld parameters; K = %d cosine\n", i.network.base_dim,
                mults.c_str(), i.network.kernel, static_cast<long long>(i.parameters), i.train.diffusion_steps);
  }
  const std::string gamma = i.train.loss_weighting == model::LossWeighting::MinSnr ? util::format(" gamma %g", i.train.min_snr_gamma) : "";
  std::printf("  states: %s (orientation: %s); predicts %s, loss weighting %s%s\n",
              i.orientation == model::OrientationMode::Progress ? "x y z" : "x y z qx qy qz qw", model::toString(i.orientation),
              model::toString(i.train.prediction), model::toString(i.train.loss_weighting), gamma.c_str());
  std::printf("  training: %lld steps in %s, loss %.4f, batch %d, lr %g%s, EMA %g, condition dropout %g, pause %g (<= %d states, both ends %g, free wait <= %d at the goal, <= %d at the start)\n",
              static_cast<long long>(i.steps), util::formatDuration(i.train_seconds).c_str(), i.loss, i.train.batch,
              i.train.learning_rate, i.train.cosine_lr ? " (cosine decay)" : "", i.train.ema_decay, i.train.cond_dropout, i.train.inpaint_prob, i.train.max_inpaint, i.train.pause_both,
              i.train.max_free_pause, i.train.max_free_pause_start);
  if (i.train.part_prob > 0) std::printf("  parts of lines: %g of the paths, >= %g of their line\n", i.train.part_prob, i.train.min_part);
  if (i.train.sparse_margin > 0) std::printf("  sparse reward margin: %g m\n", i.train.sparse_margin);
  const std::vector<std::string> differences = model::differencesFromRecipe(i);
  std::string recipe = differences.empty() ? "the shipped recipe (the defaults of ddp train)" : "the shipped recipe except";
  for (std::size_t k = 0; k < differences.size(); ++k) recipe += (k == 0 ? " " : ", ") + differences[k];
  std::printf("  recipe: %s\n", recipe.c_str());
  std::printf("  data: %s\n  command: %s\n", i.data_file.c_str(), i.command.c_str());
}

void printSystemInfo(int threads, bool measure) {
  if (threads > 0) model::setComputeThreads(threads);
  const model::ComputeInfo c = model::computeInfo();
  const auto yes = [](bool b) { return b ? "yes" : "no"; };
  std::printf("compute\n  libtorch %s: %d intra-op threads, %d inter-op, OpenMP %s, oneDNN %s, MKL %s\n",
              c.torch_version.c_str(), c.torch_threads, c.torch_interop_threads, yes(c.openmp), yes(c.mkldnn), yes(c.mkl));
  std::printf("  BLAS: %s", model::toString(c.blas));
  if (!c.blas_threading.empty()) std::printf(" (%s, %d thread%s)", c.blas_threading.c_str(), c.blas_threads, c.blas_threads == 1 ? "" : "s");
  std::printf(", %s\n", c.blas_library.empty() ? "no library provides sgemm_" : c.blas_library.c_str());
  if (!c.blas_config.empty()) std::printf("  BLAS build: %s\n", c.blas_config.c_str());
  const char* env = std::getenv("OPENBLAS_NUM_THREADS");
  std::printf("  OPENBLAS_NUM_THREADS=%s, OMP_NUM_THREADS=%s\n", env ? env : "(unset)",
              std::getenv("OMP_NUM_THREADS") ? std::getenv("OMP_NUM_THREADS") : "(unset)");
  if (measure) {
    std::printf("  float32 matrix product 1024 x 1024 (torch::mm, median of 5): %.1f GFLOP/s on %d thread%s\n",
                model::measureMatmulGflops(1024, 5), c.torch_threads, c.torch_threads == 1 ? "" : "s");
  }
  const std::string warning = model::slowBlasWarning(c);
  if (!warning.empty()) std::fprintf(stderr, "ddp: warning: %s\n", warning.c_str());
}

void addInfo(CLI::App& app) {
  struct Options {
    std::string path;
    bool system = false;
    bool no_measure = false;
    bool parameters = false;
    bool yaml = false;
    int threads = 0;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("info", "Print what a model checkpoint holds, or (--system) what libtorch computes with");
  cmd->add_option("checkpoint", opt->path, "Model checkpoint");
  cmd->add_flag("--system", opt->system, "Print libtorch's BLAS, threads and oneDNN, and time a matrix product");
  cmd->add_flag("--no-measure", opt->no_measure, "With --system: skip the matrix-product timing");
  cmd->add_flag("--parameters", opt->parameters,
                "Print the table of the sampler's and DdpPlanner's parameters (Markdown, as in docs/SAMPLING.md)");
  cmd->add_flag("--yaml", opt->yaml, "With --parameters: print them as a planner parameter file (config/ompl_planning.yaml)");
  cmd->add_option("--threads", opt->threads, "With --system: torch threads for the timing (0 = library default)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->callback([opt]() {
    if (opt->yaml && !opt->parameters) throw UsageError("info: --yaml goes with --parameters");
    if (opt->parameters) {
      if (opt->yaml) {
        std::printf("planner_configs:\n%s", planner::parameterFileEntry("DDP", "models/scn1", "config/scenes/scn1.yaml").c_str());
      } else {
        std::printf("%s", planner::parametersMarkdown().c_str());
      }
      return;
    }
    if (opt->path.empty() && !opt->system) throw UsageError("info: give a checkpoint, --system, --parameters, or both");
    if (!opt->path.empty()) printModelInfo(opt->path);
    if (opt->system) printSystemInfo(opt->threads, !opt->no_measure);
  });
}

}  // namespace

void warnIfSlowBlas() {
  const std::string warning = model::slowBlasWarning(model::computeInfo());
  if (!warning.empty()) std::fprintf(stderr, "ddp: warning: %s\n", warning.c_str());
}

void addModelCommands(CLI::App& app, const std::string& command_line) {
  addTrain(app, command_line);
  addDistill(app, command_line);
  addInfo(app);
}

}  // namespace ompl_ddp::cli
