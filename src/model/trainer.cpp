#include "ompl_ddp/model/trainer.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <signal.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "ompl_ddp/data/dataset.h"
#include "ompl_ddp/model/model_json.h"
#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/progress.h"
#include "torch_model.h"
#include "scene_features.h"
#include "training_data.h"

namespace ompl_ddp::model {

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

// SIGINT/SIGTERM finish the current step, write a checkpoint and return; the previous
// handlers come back when training ends.
class SignalScope {
public:
  SignalScope() {
    g_stop = false;
    old_int_ = std::signal(SIGINT, onSignal);
    old_term_ = std::signal(SIGTERM, onSignal);
  }
  ~SignalScope() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }

private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

// Adam (Kingma & Ba) written out, so that its state is plain tensors in the checkpoint.
struct Adam {
  double lr, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  std::int64_t step = 0;
  NamedTensors m, v;

  void init(const NamedTensors& params) {
    for (const auto& [name, p] : params) {
      m[name] = torch::zeros_like(p);
      v[name] = torch::zeros_like(p);
    }
  }
  void apply(NamedTensors& params) {
    torch::NoGradGuard no_grad;
    ++step;
    const double c1 = 1.0 - std::pow(beta1, static_cast<double>(step));
    const double c2 = 1.0 - std::pow(beta2, static_cast<double>(step));
    for (auto& [name, p] : params) {
      if (!p.grad().defined()) continue;
      const torch::Tensor g = p.grad();
      m[name].mul_(beta1).add_(g, 1.0 - beta1);
      v[name].mul_(beta2).addcmul_(g, g, 1.0 - beta2);
      const torch::Tensor denom = (v[name] / c2).sqrt_().add_(eps);
      p.addcdiv_(m[name], denom, -lr / c1);
    }
  }
};

// A kill during a checkpoint write leaves "<file>.tmp.<pid>" behind (the rename never
// happened; the previous checkpoint is intact). Remove such leftovers of dead processes.
void removeStaleTemporaries(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string prefix = p.filename().string() + ".tmp.";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid_text = name.substr(prefix.size());
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(pid_text);
    if (pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0) continue;  // a live writer
    fs::remove(entry.path(), ec);
  }
}

ModelInfo baseInfo(const TrainOptions& o, const data::Dataset& ds) {
  ModelInfo info;
  info.network = o.network;
  info.orientation = o.orientation;
  info.network.state_dim = o.orientation == OrientationMode::Progress ? 3 : 7;
  info.train = o.train;
  info.normalizer = Normalizer::fromWorkspace(ds.meta.workspace_min, ds.meta.workspace_max);
  info.reward = o.reward;
  info.return_scale = scene::returnScale(ds.states(), ds.meta.gamma);
  info.train_length = ds.meta.length;
  // A scene without obstacles teaches no scene: such a model is a prior for any scene of the
  // workspace (cost guidance brings the scene in).
  // So does a set of many scenes: that model plans in new ones.
  const bool any_scene = ds.meta.obstacles == 0 || !ds.scenes.empty();
  info.scene = {ds.meta.scene_name, ds.meta.scene_hash, any_scene ? ModelScope::Workspace : ModelScope::Scene};
  info.data_file = std::filesystem::path(o.data).filename().string();
  info.command = o.command;
  return info;
}

void checkOptions(const TrainOptions& o) {
  const auto bad = [](const std::string& m) { throw std::invalid_argument(m); };
  if (o.steps < 1) bad("--steps must be >= 1, got " + std::to_string(o.steps));
  if (o.train.batch < 1 || o.train.batch > 65536) bad("--batch must be in [1, 65536], got " + std::to_string(o.train.batch));
  if (!(o.train.learning_rate > 0) || o.train.learning_rate > 1) bad("--lr must be in (0, 1]");
  if (o.train.ema_decay < 0 || o.train.ema_decay >= 1) bad("--ema must be in [0, 1)");
  if (o.train.cond_dropout < 0 || o.train.cond_dropout > 1) bad("--cond-dropout must be in [0, 1]");
  if (o.train.inpaint_prob < 0 || o.train.inpaint_prob > 1) bad("--inpaint-prob must be in [0, 1]");
  if (o.train.max_inpaint < 1) bad("--max-inpaint must be >= 1");
  if (o.train.pause_both < 0 || o.train.pause_both > 1) bad("--pause-both must be in [0, 1]");
  if (o.train.max_free_pause < 0) bad("--free-pause must be >= 0");
  if (o.train.max_free_pause_start < 0) bad("--free-pause-start must be >= 0");
  if (!(o.train.part_prob >= 0) || o.train.part_prob > 1) bad("--part-prob must be in [0, 1], got " + util::format("%g", o.train.part_prob));
  if (!(o.train.min_part > 0) || o.train.min_part > 1) bad("--min-part must be in (0, 1], got " + util::format("%g", o.train.min_part));
  if (!(o.train.sparse_margin >= 0) || o.train.sparse_margin > 0.1) {
    bad("--sparse-margin must be in [0, 0.1] m, got " + util::format("%g", o.train.sparse_margin));
  }
  if (o.train.sparse_margin > 0 && o.reward != scene::RewardType::Sparse) bad("--sparse-margin needs --reward sparse");
  if (o.train.known_ends < 0) bad("--known-ends must be >= 0, got " + std::to_string(o.train.known_ends));
  if (!(o.train.end_weight >= 0) || o.train.end_weight > 100) {
    bad("--end-weight must be in [0, 100], got " + util::format("%g", o.train.end_weight));
  }
  if (o.network.end_input && o.train.known_ends < 1) {
    bad("--end-input needs --known-ends >= 1: the network reads the path's first and last states, which must be known");
  }
  if (o.checkpoint_every < 1) bad("--checkpoint-every must be >= 1");
  if (o.snapshot_every < 0 || (o.snapshot_every > 0 && o.snapshot_every % o.checkpoint_every != 0)) {
    bad("--snapshot-every must be a multiple of --checkpoint-every (" + std::to_string(o.checkpoint_every) + ")");
  }
  if (!(o.train.min_snr_gamma > 0) || !std::isfinite(o.train.min_snr_gamma)) bad("--min-snr-gamma must be > 0");
  NetworkConfig network = o.network;
  network.state_dim = o.orientation == OrientationMode::Progress ? 3 : 7;
  network.validate();
}

torch::Device trainingDevice(const std::string& name) {
  try {
    return torch::Device(name);
  } catch (const c10::Error&) {
    throw std::invalid_argument("unknown --device \"" + name + "\" (use cpu or cuda:N)");
  }
}

void checkPathLength(const TrainOptions& o, const data::Dataset& ds, const TrainConfig& c) {
  if (c.known_ends > 0) {
    if (ds.states() < 2 * c.known_ends + 1) {
      throw std::invalid_argument(o.data + ": paths of " + std::to_string(ds.states()) + " states have no free state between " +
                                  std::to_string(c.known_ends) + " known ones at each end (--known-ends)");
    }
    return;
  }
  if (ds.states() < c.max_inpaint * 2 + c.max_free_pause + c.max_free_pause_start + 2) {
    throw std::invalid_argument(o.data + ": paths of " + std::to_string(ds.states()) + " states are too short for --max-inpaint " +
                                std::to_string(c.max_inpaint) + " and --free-pause " + std::to_string(c.max_free_pause) +
                                " and --free-pause-start " + std::to_string(c.max_free_pause_start));
  }
}

// Everything a run carries from step to step, and all that its training-state file holds.
struct Run {
  ModelInfo info;
  Denoiser net{nullptr};
  Denoiser ema{nullptr};  // the sampling weights
  NamedTensors params, ema_params;
  Adam adam;
  at::Generator gen;
  std::int64_t step{0};
  double loss_mean{0};
  double prior_seconds{0};  // training time of the runs this one resumes
};

void buildNetworks(Run& run) {
  run.net = makeDenoiser(run.info.network);
  run.ema = makeDenoiser(run.info.network);
}

void placeNetworks(Run& run, const torch::Device& device) {
  run.net->to(device);
  run.ema->to(device);
  run.params = namedParameters(*run.net);
  run.ema_params = namedParameters(*run.ema);
  run.adam = Adam();
  run.adam.lr = run.info.train.learning_rate;
  run.adam.init(run.params);
}

Run newRun(ModelInfo info, const torch::Device& device) {
  Run run;
  run.info = std::move(info);
  torch::manual_seed(run.info.train.seed);
  buildNetworks(run);
  placeNetworks(run, device);
  run.gen = at::detail::createCPUGenerator(run.info.train.seed);
  return run;
}

// Continues the run saved in `state_path`: its sizes win over the command line's, so that a
// resumed run continues the same model.
void resumeRun(Run& run, const std::string& state_path, const torch::Device& device) {
  const RawCheckpoint ck = readCheckpoint(state_path, "training-state");
  if (ck.info.scene.geometry_hash != run.info.scene.geometry_hash || ck.info.reward != run.info.reward) {
    throw std::invalid_argument(state_path + ": was trained on another data set or reward (scene '" + ck.info.scene.name +
                                "', " + scene::toString(ck.info.reward) + ")");
  }
  run.info.network = ck.info.network;
  run.info.train = ck.info.train;
  run.info.orientation = ck.info.orientation;
  buildNetworks(run);
  loadParameters(ck, state_path, "params/", *run.net);
  loadParameters(ck, state_path, "weights/", *run.ema);
  placeNetworks(run, device);
  torch::NoGradGuard no_grad;
  for (auto& [name, p] : run.params) {
    const auto sizes = p.sizes();
    const std::vector<std::int64_t> shape(sizes.begin(), sizes.end());
    run.adam.m[name].copy_(loadTensor(ck, state_path, "adam_m/" + name, shape));
    run.adam.v[name].copy_(loadTensor(ck, state_path, "adam_v/" + name, shape));
  }
  run.adam.step = nlohmann::json::parse(ck.extra_json).at("adam_step").get<std::int64_t>();
  run.step = ck.info.steps;
  run.loss_mean = ck.info.loss;
  run.prior_seconds = ck.info.train_seconds;
  if (ck.members.find("rng_state.npy") == ck.members.end()) throw std::invalid_argument(state_path + ": missing rng_state");
  run.gen.set_state(loadTensor(ck, state_path, "rng_state", {static_cast<std::int64_t>(run.gen.get_state().numel())}));
}

// The weights of `ck` in `module`, a parameter whose shape differs taking the stored one in its
// leading part and zeros elsewhere: the input convolutions of a network with end input, started
// from one without, compute what the stored network did until training moves the new weights.
void loadWidened(const RawCheckpoint& ck, const std::string& path, torch::nn::Module& module, const NetworkConfig& stored) {
  torch::NoGradGuard no_grad;
  const auto stored_net = makeDenoiser(stored);
  loadParameters(ck, path, "weights/", *stored_net);
  const auto source = stored_net->named_parameters(true);
  for (auto& item : module.named_parameters(true)) {
    const torch::Tensor* from = source.find(item.key());
    torch::Tensor to = item.value();
    if (from == nullptr) throw std::invalid_argument("--init " + path + ": holds no weights " + item.key());
    if (from->sizes() == to.sizes()) {
      to.copy_(*from);
      continue;
    }
    to.zero_();
    torch::Tensor part = to;
    for (std::int64_t d = 0; d < to.dim(); ++d) part = part.narrow(d, 0, from->size(d));
    part.copy_(*from);
  }
}

// The weights of another model of the same network, in the network and its EMA.
void initialiseFrom(Run& run, const std::string& path, const torch::Device& device) {
  const RawCheckpoint ck = readCheckpoint(path, "model");
  // A network with end input may start from the same network without it (the distilled model).
  NetworkConfig without_ends = run.info.network;
  without_ends.end_input = false;
  const bool widen = run.info.network.end_input && nlohmann::json(ck.info.network) == nlohmann::json(without_ends);
  if ((!widen && nlohmann::json(ck.info.network) != nlohmann::json(run.info.network)) || ck.info.orientation != run.info.orientation) {
    throw std::invalid_argument("--init " + path + ": its network (" + nlohmann::json(ck.info.network).dump() +
                                ") is not the one trained here (" + nlohmann::json(run.info.network).dump() + ")");
  }
  if (widen) {
    loadWidened(ck, path, *run.net, ck.info.network);
    loadWidened(ck, path, *run.ema, ck.info.network);
  } else {
    loadParameters(ck, path, "weights/", *run.net);
    loadParameters(ck, path, "weights/", *run.ema);
  }
  placeNetworks(run, device);
}

// The training state first, then the model: a kill between the two leaves a model one
// checkpoint older than the state, which resumption simply overwrites. Every snapshot_every
// steps the model is also kept as OUT.stepNNNNNN.
void saveRun(Run& run, const TrainOptions& o, double seconds_now) {
  run.info.steps = run.step;
  run.info.loss = run.loss_mean;
  run.info.train_seconds = run.prior_seconds + seconds_now;
  std::map<std::string, torch::Tensor> state;
  for (const auto& [name, p] : run.params) {
    state["params/" + name] = p;
    state["adam_m/" + name] = run.adam.m.at(name);
    state["adam_v/" + name] = run.adam.v.at(name);
  }
  for (const auto& [name, p] : run.ema_params) state["weights/" + name] = p;
  state["rng_state"] = run.gen.get_state();
  writeCheckpoint(o.out + ".train", "training-state", run.info, state, nlohmann::json{{"adam_step", run.adam.step}}.dump());
  std::map<std::string, torch::Tensor> weights;
  for (const auto& [name, p] : run.ema_params) weights["weights/" + name] = p;
  writeCheckpoint(o.out, "model", run.info, weights);
  if (o.snapshot_every > 0 && run.step % o.snapshot_every == 0) {
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, ".step%06lld", static_cast<long long>(run.step));
    writeCheckpoint(o.out + suffix, "model", run.info, weights);
  }
}

// sqrt(alpha_bar), sqrt(1 - alpha_bar) and the loss weight of every noise level k.
struct NoiseLevels {
  torch::Tensor sqrt_ab, sqrt_1mab, weight;
};

NoiseLevels noiseLevels(const TrainConfig& c) {
  const NoiseSchedule schedule = NoiseSchedule::cosine(c.diffusion_steps);
  NoiseLevels l{torch::empty({schedule.steps()}), torch::empty({schedule.steps()}), torch::ones({schedule.steps()})};
  for (int k = 0; k < schedule.steps(); ++k) {
    const double ab = schedule.alphaBar(k);
    l.sqrt_ab[k] = std::sqrt(ab);
    l.sqrt_1mab[k] = std::sqrt(1.0 - ab);
    l.weight[k] = schedule.lossWeight(k, c);
  }
  return l;
}

// The scene codes of a batch's paths (SceneInput::DistanceGlobal), undefined without.
torch::Tensor batchSceneCode(const TrainingData& td, const TrainingBatch& b, const torch::Device& device) {
  return td.codes.defined() ? td.codes.index_select(0, b.scene).to(device) : torch::Tensor();
}

// The scene features of a batch (self-conditioning, Chen et al. 2022): a first pass without
// features, whose estimate of the clean paths the features are then read at, for the paths
// drawn to use one; zeros for the others, as the sampler's first step has no estimate.
torch::Tensor batchSceneFeatures(Run& run, const TrainingData& td, const TrainingBatch& b, const torch::Tensor& xk,
                                 const torch::Tensor& mask, const torch::Tensor& a, const torch::Tensor& s, const torch::Device& device) {
  const std::int64_t B = b.x0.size(0), L = b.x0.size(2);
  const torch::Tensor none = torch::zeros({B, run.info.network.sceneChannels(), L});
  torch::Tensor estimate;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor out = run.net->forward(xk.to(device), mask.to(device), b.level.to(device), b.condition.to(device),
                                               b.keep_condition.to(device), none.to(device), batchSceneCode(td, b, device));
    estimate = predictedClean(run.info.train.prediction, xk, out.to(torch::kCPU), a, s).clamp(-1.0, 1.0);
    estimate = torch::where(b.known, b.x0, estimate);
  }
  return sceneFeatures(td.grids.index_select(0, b.scene), estimate, b.use_estimate, run.info.network.scene_distance_scale);
}

// The batch noised to its levels (the forward process; known states stay clean), the network's
// prediction and its weighted squared error over the free states (a weighted mean, the states
// weighted by stateWeights).
torch::Tensor diffusionLoss(Run& run, const TrainingData& td, const TrainingBatch& b, const NoiseLevels& levels,
                            const torch::Device& device) {
  const std::int64_t B = b.x0.size(0);
  const torch::Tensor a = levels.sqrt_ab.index_select(0, b.level).view({B, 1, 1});
  const torch::Tensor s = levels.sqrt_1mab.index_select(0, b.level).view({B, 1, 1});
  const torch::Tensor mask = b.known.to(torch::kFloat32);
  const torch::Tensor xk = torch::where(b.known, b.x0, a * b.x0 + s * b.noise);
  const Prediction prediction = run.info.train.prediction;
  const torch::Tensor target = prediction == Prediction::Noise ? b.noise : prediction == Prediction::Data ? b.x0 : a * b.noise - s * b.x0;
  const torch::Tensor scene = td.grids.defined() ? batchSceneFeatures(run, td, b, xk, mask, a, s, device).to(device) : torch::Tensor();
  const torch::Tensor out = run.net->forward(xk.to(device), mask.to(device), b.level.to(device), b.condition.to(device),
                                             b.keep_condition.to(device), scene, batchSceneCode(td, b, device));
  const torch::Tensor states = stateWeights(b.known, run.info.train.end_weight);
  const torch::Tensor w = levels.weight.index_select(0, b.level).view({B, 1, 1}).to(device);
  const torch::Tensor err = (out - target.to(device)).square() * states.to(device) * w;
  return err.sum() / (states.sum().to(device) * run.info.network.state_dim).clamp_min(1.0);
}

// One optimiser step on the loss, then the EMA of the weights (with a warm-up, so that early
// checkpoints are not dominated by the random initialisation).
void optimiserStep(Run& run, const torch::Tensor& loss, std::int64_t total_steps) {
  for (auto& [name, p] : run.params) {
    if (p.grad().defined()) p.grad().zero_();
  }
  loss.backward();
  const TrainConfig& c = run.info.train;
  if (c.cosine_lr) {
    run.adam.lr = c.learning_rate * 0.5 * (1.0 + std::cos(M_PI * static_cast<double>(run.step) / static_cast<double>(total_steps)));
  }
  run.adam.apply(run.params);
  torch::NoGradGuard no_grad;
  const double step = static_cast<double>(run.step);
  const double decay = std::min(c.ema_decay, (1.0 + step) / (10.0 + step));
  for (auto& [name, e] : run.ema_params) e.mul_(decay).add_(run.params.at(name).detach(), 1.0 - decay);
}

}  // namespace

TrainReport train(const TrainOptions& o) {
  checkOptions(o);
  tuneAllocator();
  if (o.threads > 0) torch::set_num_threads(o.threads);
  const torch::Device device = trainingDevice(o.device);
  const data::Dataset ds = data::readDataset(o.data);
  const ModelInfo info = baseInfo(o, ds);
  checkPathLength(o, ds, info.train);
  Run run = newRun(info, device);
  const std::string state_path = o.out + ".train";
  removeStaleTemporaries(o.out);
  removeStaleTemporaries(state_path);
  if (o.resume && std::filesystem::exists(state_path)) {
    resumeRun(run, state_path, device);
  } else {
    if (o.resume) std::fprintf(stderr, "train: no training state %s; starting from step 0\n", state_path.c_str());
    if (!o.init.empty()) initialiseFrom(run, o.init, device);
  }
  run.info.parameters = parameterCount(*run.net);
  run.net->train();
  // After a resume: the saved run's state channels and reward labels, not the command line's.
  TrainingData td = prepareTrainingData(ds, run.info.normalizer, o.reward, run.info.return_scale, run.info.network.state_dim,
                                        run.info.train.sparse_margin);
  if (run.info.network.scene_input != SceneInput::None) attachSceneGrids(td, ds, run.info.network, run.info.normalizer);
  const NoiseLevels levels = noiseLevels(run.info.train);

  TrainReport report;
  report.start_step = run.step;
  report.parameters = run.info.parameters;
  SignalScope signals;
  util::ProgressBar bar("train " + std::string(scene::toString(o.reward)), o.steps, "steps", o.progress);
  const auto t0 = std::chrono::steady_clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const auto loss_text = [&] { return util::format("loss %.4f", run.loss_mean); };
  while (run.step < o.steps) {
    const torch::Tensor loss = diffusionLoss(run, td, drawBatch(td, run.info.train, run.gen), levels, device);
    optimiserStep(run, loss, o.steps);
    const double l = loss.item<double>();
    if (!std::isfinite(l)) throw std::runtime_error("training diverged at step " + std::to_string(run.step) + " (loss " + std::to_string(l) + ")");
    run.loss_mean = run.step == 0 ? l : 0.99 * run.loss_mean + 0.01 * l;
    ++run.step;
    bar.update(run.step, loss_text());
    const bool stopping = g_stop.load();
    if (run.step % o.checkpoint_every == 0 || run.step == o.steps || stopping) saveRun(run, o, seconds());
    if (stopping) {
      report.interrupted = true;
      break;
    }
  }
  if (run.step == report.start_step) saveRun(run, o, seconds());  // nothing to do: still write a consistent pair
  bar.finish(loss_text());
  report.steps = run.step;
  report.seconds = seconds();
  report.steps_per_second = report.seconds > 0 ? static_cast<double>(run.step - report.start_step) / report.seconds : 0;
  report.loss = run.loss_mean;
  return report;
}

}  // namespace ompl_ddp::model
