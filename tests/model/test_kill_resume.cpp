// Crash-safe training: `ddp train` killed with SIGKILL at random moments (checkpoints are written
// every step, so many kills land inside a write), then resumed, must end with loadable files,
// no half-written file, and weights bit-identical to an uninterrupted run: nothing is lost but
// the steps since the last checkpoint, which are recomputed exactly.
#include <gtest/gtest.h>

#include <signal.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include "../support/tiny_model.h"
#include "model/torch_model.h"
#include "ompl_ddp/model/model.h"

using namespace ompl_ddp;
using ompl_ddp::testing::TempDir;
using ompl_ddp::testing::tinyModels;

namespace {

std::vector<std::string> trainArgs(const std::string& out, int steps, bool resume) {
  std::vector<std::string> a = {DDP_EXE, "train", "--quiet", "--data", tinyModels().data, "--out", out,
                                "--steps", std::to_string(steps), "--arch", "unet", "--orientation", "model", "--prediction", "eps",
                                "--loss-weighting", "uniform", "--pause-both", "0", "--free-pause", "0", "--free-pause-start", "0",
                                "--dim", "8", "--mults", "1,2",
                                "--diffusion-steps", "50", "--batch", "16", "--max-inpaint", "4",
                                "--threads", "1", "--checkpoint-every", "1", "--seed", "3"};
  if (resume) a.push_back("--resume");
  return a;
}

pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int waitFor(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::vector<float> weights(const std::string& path) {
  const auto raw = model::readCheckpoint(path, "model");
  std::vector<float> out;
  for (const auto& [name, bytes] : raw.members) {
    if (name.rfind("weights/", 0) != 0) continue;
    const auto f = data::toFloats(data::decodeNpy(bytes, name), name);
    out.insert(out.end(), f.begin(), f.end());
  }
  return out;
}

}  // namespace

TEST(KillResume, SigkillAtRandomMomentsLosesNothingButRecomputableSteps) {
  TempDir dir("kill_resume");
  constexpr int kSteps = 120;
  ASSERT_EQ(waitFor(spawn(trainArgs(dir.file("straight.ckpt"), kSteps, false))), 0);
  const std::string out = dir.file("killed.ckpt");
  std::mt19937 rng(12345);
  // Kill points: rising target steps, so every round kills a run in the middle of its training
  // whatever the machine's speed; a random delay after the target is seen lands some kills inside
  // a checkpoint write (one is written every step).
  std::vector<int> targets;
  for (int i = 0; i < 6; ++i) targets.push_back(std::uniform_int_distribution<int>(5, kSteps - 40)(rng));
  std::sort(targets.begin(), targets.end());
  std::int64_t last_state_step = 0;
  int kills = 0;
  for (std::size_t round = 0; round < targets.size(); ++round) {
    const pid_t pid = spawn(trainArgs(out, kSteps, round > 0));
    bool exited = false;
    int code = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      std::int64_t steps = -1;
      try {
        if (std::filesystem::exists(out)) steps = model::readModelInfo(out).steps;
      } catch (const std::exception&) {
        // a reader never sees a half-written file; a failure here is only a race with rename
      }
      if (steps >= targets[round]) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_FALSE(exited) << "training ended (code " << code << ") before step " << targets[round];
    std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, 15000)(rng)));
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    code = waitFor(pid);
    if (code == 0) break;  // finished in the last moments before the kill
    ASSERT_EQ(code, 128 + SIGKILL);
    ++kills;
    ASSERT_TRUE(std::filesystem::exists(out + ".train"));
    // Whatever the moment of the kill, both files are complete and load.
    const auto state = model::readCheckpoint(out + ".train", "training-state");
    const auto info = model::readModelInfo(out);
    EXPECT_GE(state.info.steps, last_state_step);        // checkpoints never go back
    EXPECT_LE(info.steps, state.info.steps);             // the model file lags the state by at most one write
    EXPECT_GE(info.steps, state.info.steps - 1);
    last_state_step = state.info.steps;
  }
  EXPECT_GE(kills, 5);
  ASSERT_EQ(waitFor(spawn(trainArgs(out, kSteps, true))), 0);
  EXPECT_EQ(model::readModelInfo(out).steps, kSteps);
  EXPECT_EQ(weights(out), weights(dir.file("straight.ckpt")));
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "left behind: " << e.path();
  }
}
