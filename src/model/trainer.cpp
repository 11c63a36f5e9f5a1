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
#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/progress.h"
#include "torch_model.h"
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


}  // namespace

TrainingData prepareTrainingData(const data::Dataset& ds, const Normalizer& norm, scene::RewardType reward, double scale,
                                 int state_dim, double sparse_margin) {
  const std::int64_t n = ds.paths;
  const int L = ds.states();
  torch::Tensor x = torch::from_blob(const_cast<float*>(ds.poses.data()), {n, L, 7}, torch::kFloat32).clone();
  torch::Tensor offset = torch::empty({7});
  torch::Tensor s = torch::empty({7});
  for (int k = 0; k < 7; ++k) {
    offset[k] = norm.offset[k];
    s[k] = norm.scale[k];
  }
  x = ((x - offset) / s).narrow(2, 0, state_dim).permute({0, 2, 1}).contiguous();
  const auto& r = reward == scene::RewardType::Dense ? ds.dense_reward : ds.sparse_reward;
  torch::Tensor rewards = torch::from_blob(const_cast<float*>(r.data()), {n, L}, torch::kFloat32).clone();
  if (reward == scene::RewardType::Sparse && sparse_margin > 0) {
    // d < margin  <=>  -exp(-a d) < -exp(-a margin); a collision's dense reward is -1, below both.
    const torch::Tensor dense = torch::from_blob(const_cast<float*>(ds.dense_reward.data()), {n, L}, torch::kFloat32);
    const double threshold = scene::denseReward(sparse_margin);
    rewards = torch::where(dense < threshold, torch::full_like(rewards, -1.0), torch::zeros_like(rewards));
  }
  torch::Tensor discounts = torch::pow(torch::full({1, L}, ds.meta.gamma, torch::kFloat64), torch::arange(L).view({1, L})).to(torch::kFloat32);
  return {x, rewards, discounts, scale, reward == scene::RewardType::Dense};
}

// Paths of the batch, some with a pause at one end or both. The line runs from state a (the
// last start state: s - 1 with a start pause, else 0) to state e (the first goal state: L - g - p
// with a goal pause of g known and p free states, else L - 1): source state index along the
// stored line u(t) = (from + clamp((t - a) / (e - a), 0, 1) (to - from)) (L - 1), where [from, to]
// is the part of the line taken (all of it: [0, 1]). States between stored ones are interpolated
// (positions exactly, quaternions by normalised lerp of neighbours a few degrees apart), and so
// are the rewards (dense linearly, sparse by the worse neighbour), from which the condition
// (the scaled discounted return of the paused path) is recomputed.
std::tuple<torch::Tensor, torch::Tensor, torch::Tensor> pausedBatch(const TrainingData& td, const torch::Tensor& idx,
                                                                  const torch::Tensor& start_pause,
                                                                  const torch::Tensor& goal_pause, const torch::Tensor& s,
                                                                  const torch::Tensor& g, const torch::Tensor& free_pause,
                                                                  const torch::Tensor& free_pause_start,
                                                                  const torch::Tensor& part_from,
                                                                  const torch::Tensor& part_to) {
  const std::int64_t B = idx.size(0);
  const std::int64_t L = td.x0.size(2);
  const torch::Tensor x0 = td.x0.index_select(0, idx);
  const torch::Tensor r0 = td.rewards.index_select(0, idx);
  const torch::Tensor t = torch::arange(L, torch::kFloat32).view({1, L}).expand({B, L});
  const double last = static_cast<double>(L - 1);
  const torch::Tensor q = free_pause_start.defined() ? free_pause_start : torch::zeros_like(s);
  const torch::Tensor first = torch::where(start_pause, s - 1 + q, torch::zeros_like(s)).to(torch::kFloat32);
  const torch::Tensor p = free_pause.defined() ? free_pause : torch::zeros_like(g);
  const torch::Tensor end = torch::where(goal_pause, L - g - p, torch::full_like(g, L - 1)).to(torch::kFloat32);
  const torch::Tensor from = part_from.defined() ? part_from.to(torch::kFloat32) : torch::zeros({B, 1});
  const torch::Tensor to = part_to.defined() ? part_to.to(torch::kFloat32) : torch::ones({B, 1});
  const torch::Tensor u = ((from + ((t - first) / (end - first)).clamp(0.0, 1.0) * (to - from)) * last).clamp(0.0, last);
  const torch::Tensor i0 = u.floor().to(torch::kLong).clamp(0, L - 1);
  const torch::Tensor i1 = (i0 + 1).clamp_max(L - 1);
  const torch::Tensor f = u - i0.to(torch::kFloat32);
  const std::int64_t D = x0.size(1);
  const auto e = [&](const torch::Tensor& i) { return i.unsqueeze(1).expand({B, D, L}); };
  torch::Tensor x = x0.gather(2, e(i0)) * (1 - f).unsqueeze(1) + x0.gather(2, e(i1)) * f.unsqueeze(1);
  if (D == 7) {
    const torch::Tensor q = x.narrow(1, 3, 4);
    x = torch::cat({x.narrow(1, 0, 3), q / q.norm(2, 1, true).clamp_min(1e-8)}, 1);
  }
  const torch::Tensor ra = r0.gather(1, i0);
  const torch::Tensor rb = r0.gather(1, i1);
  const torch::Tensor r = td.dense ? ra * (1 - f) + rb * f : torch::where(f > 0, torch::minimum(ra, rb), ra);
  const torch::Tensor cond = (r * td.discounts).sum(1, true) / td.return_scale;
  const torch::Tensor pos = torch::arange(L).view({1, 1, L});
  const torch::Tensor known = (start_pause.unsqueeze(2) & (pos < s.unsqueeze(2))) | (goal_pause.unsqueeze(2) & (pos >= L - g.unsqueeze(2)));
  return {x, cond, known};
}

namespace {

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
  info.scene_name = ds.meta.scene_name;
  info.scene_hash = ds.meta.scene_hash;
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
  if (o.checkpoint_every < 1) bad("--checkpoint-every must be >= 1");
  if (o.snapshot_every < 0 || (o.snapshot_every > 0 && o.snapshot_every % o.checkpoint_every != 0)) {
    bad("--snapshot-every must be a multiple of --checkpoint-every (" + std::to_string(o.checkpoint_every) + ")");
  }
  if (o.network.base_dim < 2) bad("--dim must be >= 2");
  if (o.network.architecture == Architecture::TemporalUnet &&
      o.network.base_dim % std::min(o.network.groups, o.network.base_dim) != 0) {
    bad("--dim must be a multiple of the GroupNorm groups (" + std::to_string(o.network.groups) + ")");
  }
  if (o.network.blocks < 0 || o.network.blocks > 64) bad("--blocks must be in [0, 64]");
  if (o.network.kernel < 1 || o.network.kernel > 31 || o.network.kernel % 2 == 0) bad("--kernel must be odd, in [1, 31]");
  if (!(o.train.min_snr_gamma > 0) || !std::isfinite(o.train.min_snr_gamma)) bad("--min-snr-gamma must be > 0");
  if (o.network.dim_mults.empty()) bad("--mults needs at least one level");
}

}  // namespace

TrainReport train(const TrainOptions& o) {
  checkOptions(o);
  tuneAllocator();
  if (o.threads > 0) torch::set_num_threads(o.threads);
  torch::Device device(torch::kCPU);
  try {
    device = torch::Device(o.device);
  } catch (const c10::Error&) {
    throw std::invalid_argument("unknown --device \"" + o.device + "\" (use cpu or cuda:N)");
  }

  const data::Dataset ds = data::readDataset(o.data);
  ModelInfo info = baseInfo(o, ds);
  if (ds.states() < info.train.max_inpaint * 2 + info.train.max_free_pause + info.train.max_free_pause_start + 2) {
    throw std::invalid_argument(o.data + ": paths of " + std::to_string(ds.states()) + " states are too short for --max-inpaint " +
                                std::to_string(info.train.max_inpaint) + " and --free-pause " +
                                std::to_string(info.train.max_free_pause) + " and --free-pause-start " +
                                std::to_string(info.train.max_free_pause_start));
  }
  torch::manual_seed(info.train.seed);
  Denoiser net = makeDenoiser(info.network);
  Denoiser ema = makeDenoiser(info.network);
  net->to(device);
  ema->to(device);
  NamedTensors params = namedParameters(*net);
  NamedTensors ema_params = namedParameters(*ema);
  info.parameters = parameterCount(*net);
  Adam adam;
  adam.lr = info.train.learning_rate;
  adam.init(params);
  auto gen = at::detail::createCPUGenerator(info.train.seed);
  double loss_mean = 0;
  double prior_seconds = 0;
  std::int64_t step = 0;

  const std::string state_path = o.out + ".train";
  removeStaleTemporaries(o.out);
  removeStaleTemporaries(state_path);
  if (o.resume && std::filesystem::exists(state_path)) {
    const RawCheckpoint ck = readCheckpoint(state_path, "training-state");
    if (ck.info.scene_hash != info.scene_hash || ck.info.reward != info.reward) {
      throw std::invalid_argument(state_path + ": was trained on another data set or reward (scene '" + ck.info.scene_name +
                                  "', " + scene::toString(ck.info.reward) + ")");
    }
    // The saved run's sizes win over the command line: a resumed run continues the same model.
    info.network = ck.info.network;
    info.train = ck.info.train;
    info.orientation = ck.info.orientation;
    net = makeDenoiser(info.network);
    ema = makeDenoiser(info.network);
    loadParameters(ck, state_path, "params/", *net);
    loadParameters(ck, state_path, "weights/", *ema);
    net->to(device);
    ema->to(device);
    params = namedParameters(*net);
    ema_params = namedParameters(*ema);
    adam = Adam();
    adam.lr = info.train.learning_rate;
    adam.init(params);
    torch::NoGradGuard no_grad;
    for (auto& [name, p] : params) {
      const auto sizes = p.sizes();
      const std::vector<std::int64_t> shape(sizes.begin(), sizes.end());
      adam.m[name].copy_(loadTensor(ck, state_path, "adam_m/" + name, shape));
      adam.v[name].copy_(loadTensor(ck, state_path, "adam_v/" + name, shape));
    }
    const auto extra = nlohmann::json::parse(ck.extra_json);
    adam.step = extra.at("adam_step").get<std::int64_t>();
    step = ck.info.steps;
    loss_mean = ck.info.loss;
    prior_seconds = ck.info.train_seconds;
    const auto rng = ck.members.find("rng_state.npy");
    if (rng == ck.members.end()) throw std::invalid_argument(state_path + ": missing rng_state");
    gen.set_state(loadTensor(ck, state_path, "rng_state", {static_cast<std::int64_t>(gen.get_state().numel())}));
  } else if (o.resume) {
    std::fprintf(stderr, "train: no training state %s; starting from step 0\n", state_path.c_str());
  }
  info.parameters = parameterCount(*net);
  net->train();
  // After a resume: the saved run's state channels and reward labels, not the command line's.
  const TrainingData td = prepareTrainingData(ds, info.normalizer, o.reward, info.return_scale, info.network.state_dim,
                                              info.train.sparse_margin);
  const std::int64_t n = ds.paths;
  const std::int64_t L = ds.states();

  const NoiseSchedule schedule = NoiseSchedule::cosine(info.train.diffusion_steps);
  torch::Tensor sqrt_ab = torch::empty({schedule.steps()});
  torch::Tensor sqrt_1mab = torch::empty({schedule.steps()});
  torch::Tensor weight = torch::ones({schedule.steps()});  // per noise level, see LossWeighting
  for (int k = 0; k < schedule.steps(); ++k) {
    const double ab = schedule.alphaBar(k);
    sqrt_ab[k] = std::sqrt(ab);
    sqrt_1mab[k] = std::sqrt(1.0 - ab);
    weight[k] = schedule.lossWeight(k, info.train);
  }
  const std::int64_t D = info.network.state_dim;

  const auto save = [&](double seconds_now) {
    info.steps = step;
    info.loss = loss_mean;
    info.train_seconds = prior_seconds + seconds_now;
    std::map<std::string, torch::Tensor> state;
    for (const auto& [name, p] : params) {
      state["params/" + name] = p;
      state["adam_m/" + name] = adam.m.at(name);
      state["adam_v/" + name] = adam.v.at(name);
    }
    for (const auto& [name, p] : ema_params) state["weights/" + name] = p;
    state["rng_state"] = gen.get_state();
    // The state first, then the model: a kill between the two leaves a model one checkpoint
    // older than the state, which resumption simply overwrites.
    writeCheckpoint(state_path, "training-state", info, state, nlohmann::json{{"adam_step", adam.step}}.dump());
    std::map<std::string, torch::Tensor> weights;
    for (const auto& [name, p] : ema_params) weights["weights/" + name] = p;
    writeCheckpoint(o.out, "model", info, weights);
    if (o.snapshot_every > 0 && step % o.snapshot_every == 0) {
      char suffix[32];
      std::snprintf(suffix, sizeof suffix, ".step%06lld", static_cast<long long>(step));
      writeCheckpoint(o.out + suffix, "model", info, weights);
    }
  };

  TrainReport report;
  report.start_step = step;
  report.parameters = info.parameters;
  SignalScope signals;
  util::ProgressBar bar("train " + std::string(scene::toString(o.reward)), o.steps, "steps", o.progress);
  const auto t0 = std::chrono::steady_clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const int B = info.train.batch;
  while (step < o.steps) {
    const torch::Tensor idx = torch::randint(n, {B}, gen, torch::kLong);
    const torch::Tensor k = torch::randint(schedule.steps(), {B}, gen, torch::kLong);
    const torch::Tensor noise = torch::randn({B, D, L}, gen, torch::kFloat32);
    const torch::Tensor keep = (torch::rand({B, 1}, gen) >= info.train.cond_dropout).to(torch::kFloat32);
    // A fraction of the batch is trained with a known end: the path pauses at its start for s
    // states or at its goal for g states (the line re-spaced over the other states), as the
    // sampler pins repeated start and goal states; the paused states are marked known. Of
    // those, the fraction pause_both pauses at both ends.
    const torch::Tensor use = torch::rand({B, 1}, gen) < info.train.inpaint_prob;
    const torch::Tensor at_start = torch::rand({B, 1}, gen) < 0.5;
    const torch::Tensor s = torch::randint(1, info.train.max_inpaint + 1, {B, 1}, gen, torch::kLong);
    const torch::Tensor g = torch::randint(1, info.train.max_inpaint + 1, {B, 1}, gen, torch::kLong);
    // Drawn only when used, so a run with pause_both = 0 keeps the random stream it always had.
    const torch::Tensor both = info.train.pause_both > 0 ? torch::rand({B, 1}, gen) < info.train.pause_both
                                                         : torch::zeros({B, 1}, torch::kBool);
    // Drawn only when used, as above.
    const torch::Tensor free_pause = info.train.max_free_pause > 0
                                         ? torch::randint(0, info.train.max_free_pause + 1, {B, 1}, gen, torch::kLong)
                                         : torch::zeros({B, 1}, torch::kLong);
    const torch::Tensor free_pause_start =
        info.train.max_free_pause_start > 0
            ? torch::randint(0, info.train.max_free_pause_start + 1, {B, 1}, gen, torch::kLong)
            : torch::zeros({B, 1}, torch::kLong);
    // Drawn only when used, as above: a fraction of the paths are a random part of their line
    // (at least min_part of it), a shorter line at a slower pace.
    torch::Tensor part_from, part_to;
    if (info.train.part_prob > 0) {
      const torch::Tensor cut = torch::rand({B, 1}, gen) < info.train.part_prob;
      const torch::Tensor span = torch::where(cut, info.train.min_part + (1.0 - info.train.min_part) * torch::rand({B, 1}, gen),
                                              torch::ones({B, 1}));
      part_from = torch::rand({B, 1}, gen) * (1.0 - span);
      part_to = part_from + span;
    }
    const auto [x0, cond, known] = pausedBatch(td, idx, use & (at_start | both), use & (~at_start | both), s, g, free_pause,
                                               free_pause_start, part_from, part_to);
    const torch::Tensor mask = known.to(torch::kFloat32);

    const torch::Tensor a = sqrt_ab.index_select(0, k).view({B, 1, 1});
    const torch::Tensor b = sqrt_1mab.index_select(0, k).view({B, 1, 1});
    torch::Tensor xk = a * x0 + b * noise;
    xk = torch::where(known, x0, xk);
    const torch::Tensor free = 1.0 - mask;
    const torch::Tensor target = info.train.prediction == Prediction::Noise  ? noise
                                 : info.train.prediction == Prediction::Data ? x0
                                                                             : a * noise - b * x0;
    const torch::Tensor out = net->forward(xk.to(device), mask.to(device), k.to(device), cond.to(device), keep.to(device));
    const torch::Tensor w = weight.index_select(0, k).view({B, 1, 1}).to(device);
    const torch::Tensor err = (out - target.to(device)).square() * free.to(device) * w;
    const torch::Tensor loss = err.sum() / (free.sum().to(device) * info.network.state_dim).clamp_min(1.0);
    for (auto& [name, p] : params) {
      if (p.grad().defined()) p.grad().zero_();
    }
    loss.backward();
    if (info.train.cosine_lr) {
      adam.lr = info.train.learning_rate * 0.5 * (1.0 + std::cos(M_PI * static_cast<double>(step) / static_cast<double>(o.steps)));
    }
    adam.apply(params);
    {
      // EMA with a warm-up so early checkpoints are not dominated by the random initialisation.
      torch::NoGradGuard no_grad;
      const double decay = std::min(info.train.ema_decay, (1.0 + static_cast<double>(step)) / (10.0 + static_cast<double>(step)));
      for (auto& [name, e] : ema_params) e.mul_(decay).add_(params.at(name).detach(), 1.0 - decay);
    }
    const double l = loss.item<double>();
    if (!std::isfinite(l)) throw std::runtime_error("training diverged at step " + std::to_string(step) + " (loss " + std::to_string(l) + ")");
    loss_mean = step == 0 ? l : 0.99 * loss_mean + 0.01 * l;
    ++step;
    char extra[64];
    std::snprintf(extra, sizeof extra, "loss %.4f", loss_mean);
    bar.update(step, extra);
    const bool stopping = g_stop.load();
    if (step % o.checkpoint_every == 0 || step == o.steps || stopping) save(seconds());
    if (stopping) {
      report.interrupted = true;
      break;
    }
  }
  if (step == report.start_step) save(seconds());  // nothing to do: still write a consistent pair
  char extra[64];
  std::snprintf(extra, sizeof extra, "loss %.4f", loss_mean);
  bar.finish(extra);
  report.steps = step;
  report.seconds = seconds();
  report.steps_per_second = report.seconds > 0 ? static_cast<double>(step - report.start_step) / report.seconds : 0;
  report.loss = loss_mean;
  return report;
}

}  // namespace ompl_ddp::model
