// ddp report: reruns the paper's open-loop studies on the shipped models and writes the
// results document (tables, verdicts, figures) from scratch.
#include <algorithm>
#include <cstdio>
#include <limits>
#include <optional>
#include <type_traits>

#include "cli.h"
#include "ompl_ddp/bench/report.h"
#include "ompl_ddp/util/package_data.h"
#include "ompl_ddp/util/parse.h"
#include "ompl_ddp/util/progress.h"
#include "ompl_ddp/util/shell.h"
#include "sampler_flags.h"

namespace ompl_ddp::cli {

namespace {

// "32,64,128" -> {32, 64, 128}; "" -> {} (the study then says its list is empty).
template <typename T>
std::vector<T> parseList(const std::string& text, const std::string& flag) {
  std::vector<T> out;
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    std::optional<T> value;
    if constexpr (std::is_same_v<T, int>) {
      const std::optional<std::int64_t> v = util::parseInteger(item);
      if (v && *v >= std::numeric_limits<int>::min() && *v <= std::numeric_limits<int>::max()) value = static_cast<int>(*v);
    } else {
      value = util::parseReal(item);
    }
    if (!value) throw UsageError(flag + ": \"" + item + "\" in \"" + text + "\" is not a number");
    out.push_back(*value);
    begin = end + 1;
  }
  return out;
}

}  // namespace

void addStudyCommands(CLI::App& app) {
  struct Options {
    bench::ReportOptions report;
    std::string python{"/usr/bin/python3"};
    std::string plot_script{util::packageDataFile("plot_studies.py")};
    bool no_figures{false};
    bool quiet{false};
    SamplerFlags flags;
    std::string horizons{"32,64,128,256"};
    std::string returns{"-0.1,-0.01,-0.001"};
    std::string repeat_counts{"1,2,5,10"};
  };
  auto opt = std::make_shared<Options>();
  auto& r = opt->report;
  auto* cmd = app.add_subcommand("report", "Rerun the paper's open-loop studies and write RESULTS.md with tables and figures");
  cmd->add_option("--scene-dir", r.scene_dir, "Directory of scene files <scene>.yaml")->capture_default_str();
  cmd->add_option("--models", r.models_dir, "Directory with <scene>/dense.ckpt and <scene>/sparse.ckpt")->capture_default_str();
  cmd->add_option("--out", r.out_dir, "Output directory: RESULTS.md, figures/, data/")->capture_default_str();
  cmd->add_option("--scenes", r.scenes, "Scenes to study (default: every scene with a model directory)")->delimiter(',');
  cmd->add_option("--queries", r.run.queries, "Named queries of each scene (default: all of them)")->delimiter(',');
  cmd->add_option("--paths", r.run.paths_per_cell, "Individual paths sampled per cell and query")->capture_default_str();
  cmd->add_option("--batch", r.run.batch, "Paths per sampler call")->capture_default_str();
  // The sampler options every cell shares, from the preset "paper" (each cell sets the strategy,
  // horizon, return condition, goal repeats and samples).
  opt->flags.options = r.run.sampler;
  opt->flags.add(*cmd, false, {"steps", "eta", "guidance_scale", "late_guidance_scale", "guidance_switch", "start_repeats",
                               "cost_weight_ee", "cost_weight_collision", "collision_margin", "harmonize", "steer", "seed"});
  cmd->add_option("--horizons", opt->horizons, "Study 1 and 2: horizons, comma-separated")->capture_default_str();
  cmd->add_option("--returns", opt->returns, "Study 1: dense return conditions, comma-separated")->capture_default_str();
  cmd->add_option("--goal-repeats", r.horizon_return.goal_repeats, "Study 1 and 2: goal states pinned")->capture_default_str();
  cmd->add_option("--sparse-return", r.sparse_horizon.return_condition, "Study 2: return condition of the sparse model")
      ->capture_default_str();
  cmd->add_option("--repeat-horizon", r.goal_repeat.horizon, "Study 3: horizon")->capture_default_str();
  cmd->add_option("--repeat-return", r.goal_repeat.return_condition, "Study 3: dense return condition")->capture_default_str();
  cmd->add_option("--repeat-counts", opt->repeat_counts, "Study 3: numbers of goal states pinned, comma-separated")
      ->capture_default_str();
  cmd->add_option("--reference-return", r.rules.dense_reference_return,
                  "Verdicts: the dense return condition compared with the sparse model")
      ->capture_default_str();
  cmd->add_option("--valid-threshold", r.rules.valid_fraction, "Verdicts: fraction of valid paths that counts as collision-free")
      ->capture_default_str();
  cmd->add_option("--python", opt->python, "Python with matplotlib (Debian's is /usr/bin/python3)")->capture_default_str();
  cmd->add_option("--plot-script", opt->plot_script, "The plotting script")->capture_default_str();
  cmd->add_flag("--no-figures", opt->no_figures, "Write tables and data only");
  cmd->add_option("--three", r.three_dir, "Folder of three.js for the 3-D pages (empty: no pages)")->capture_default_str();
  cmd->add_flag("--reuse-data", r.reuse_data, "Do not sample: rebuild document and figures from OUT/data of an earlier run");
  cmd->add_flag("--quiet", opt->quiet, "No progress bars");
  cmd->callback([opt, cmd]() {
    auto& r = opt->report;
    r.run.progress = !opt->quiet;
    r.horizon_return.horizons = parseList<int>(opt->horizons, "--horizons");
    r.horizon_return.return_conditions = parseList<double>(opt->returns, "--returns");
    r.goal_repeat.goal_repeats = parseList<int>(opt->repeat_counts, "--repeat-counts");
    r.sparse_horizon.horizons = r.horizon_return.horizons;
    r.sparse_horizon.goal_repeats = r.horizon_return.goal_repeats;
    r.plot_command = opt->no_figures ? std::string() : util::quoteIfNeeded(opt->python) + " " + util::quoteIfNeeded(opt->plot_script);
    r.command = commandLine(*cmd);
    r.run.sampler = opt->flags.resolve();
    r.device = opt->flags.device;
    try {
      const bench::ReportSummary s = bench::writeReport(r);
      std::printf("wrote %s (%zu scene(s): ", s.document.c_str(), s.scenes.size());
      for (std::size_t i = 0; i < s.scenes.size(); ++i) std::printf("%s%s", i ? ", " : "", s.scenes[i].c_str());
      std::printf("), %zu figure(s), %zu 3-D page(s), in %s\n", s.figures.size(), s.pages.size(), util::formatDuration(s.seconds).c_str());
      if (s.pages.empty() && !r.three_dir.empty()) {
        std::fprintf(stderr, "no 3-D page: three.js not found in %s (install Debian's libjs-three, or --three DIR)\n", r.three_dir.c_str());
      }
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  });
}

}  // namespace ompl_ddp::cli
