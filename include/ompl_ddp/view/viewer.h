// The 3-D viewer page: one self-contained HTML file (three.js inlined, no server, no network)
// that draws a scene's workspace and obstacles, `ddp plan --json` results (the chosen path and
// all n samples, valid and invalid told apart), OMPL planners' solution paths from
// `ddp bench --paths`, the sampled paths of `ddp report`'s study cells, and `ddp run --json`
// results (the executed TCP path, contact points, and the arm at a time slider with play/pause),
// each toggled on and off, with orbit, zoom, and the hand's orientation as small frames along a
// path. `ddp view` (tools), `ddp report` (bench) and `ddp experiment` (run) write it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ompl_ddp/geometry/path.h"
#include "ompl_ddp/scene/scene.h"

namespace ompl_ddp::view {

struct ViewerRun {
  std::string label;
  nlohmann::json result;  ///< `ddp run --json`
  /// The arm along the run, as run::armFrames makes it from the run's CSV log; null = no arm.
  nlohmann::json frames;
};

/// Paths drawn as one toggle, valid ones green and invalid ones red, positions only (rounded to
/// 0.1 mm: a set may hold hundreds of paths).
struct PathSet {
  std::string label;
  std::vector<geometry::Path> paths;
  std::vector<bool> valid;  ///< one per path
  bool shown{false};        ///< drawn when the page opens
};

struct ViewerContent {
  scene::Scene scene;
  std::vector<std::pair<std::string, nlohmann::json>> plans;  ///< label, `ddp plan --json`
  std::vector<ViewerRun> runs;
  std::vector<std::pair<std::string, nlohmann::json>> benches;  ///< label, `ddp bench --paths`
  std::vector<PathSet> sets;
};

/// What the page draws, as JSON. Throws std::invalid_argument naming the file and field of a
/// plan or run result that lacks what the page needs.
nlohmann::json viewerData(const ViewerContent& content);

/// Counts the page reports when it has drawn (its `data-ready` attribute): obstacles, paths
/// (chosen paths, samples, solved benchmark runs, the paths of the sets and executed paths), runs.
struct ViewerCounts {
  int obstacles{0};
  int paths{0};
  int runs{0};
};
ViewerCounts viewerCounts(const nlohmann::json& data);

/// A run's executed path is drawn from at most this many of its poses (every k-th and the last).
inline constexpr std::size_t kMaxExecutedPoints = 600;

/// Debian's libjs-three.
inline constexpr const char* kThreeDir = "/usr/share/javascript/three";
/// Whether `three_dir` holds the two scripts the page inlines.
bool haveThree(const std::string& three_dir = kThreeDir);

/// Writes the page (atomically). `three_dir` holds three.min.js and
/// examples/js/controls/OrbitControls.js. Throws std::invalid_argument when they are missing.
void writeViewer(const std::string& path, const nlohmann::json& data, const std::string& three_dir = kThreeDir);

}  // namespace ompl_ddp::view
