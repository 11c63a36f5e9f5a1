// Choosing a model's training length by validation: every snapshot a training kept
// (OUT.stepNNNNNN, `ddp train --snapshot-every`) planned on crossing queries of a validation
// seed, and the rule that picks one (`ddp select`, scripts/train_models.sh). Why this rule:
// models/README.md, "The recipe".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ompl_ddp/sampling/quality.h"

namespace ompl_ddp::bench {

/// What a snapshot did on the validation queries.
struct SnapshotScore {
  std::string snapshot;  ///< the file
  int queries{0};
  int valid{0};
  /// Mean model goal gap + mean model start gap of the chosen paths (m): the jumps into the
  /// pinned states.
  double gap_sum{0};
  bool reused{false};  ///< read from the result kept beside the snapshot, not planned again
};

/// The rule: of the snapshots with at least (most valid - tolerance x queries) valid queries,
/// the one with the smallest gap sum; the earliest of equals. Validity alone ranks snapshots by
/// noise (a query or two of 100) and would trade a centimetre of jump for it. Returns the index;
/// throws std::invalid_argument for no scores or scores of different query counts.
std::size_t chooseSnapshot(const std::vector<SnapshotScore>& scores, double tolerance = 0.02);
/// The fewest valid queries the rule accepts: most valid - tolerance x queries.
double validFloor(const std::vector<SnapshotScore>& scores, double tolerance = 0.02);

struct SnapshotSelectionOptions {
  std::string scene_file;
  std::vector<std::string> snapshots;  ///< model checkpoints, in training order
  /// The strategy planned; the snapshots stand in for its model (dense or sparse).
  sampling::SamplerOptions sampler;
  int queries{100};
  std::uint64_t query_seed{1000};  ///< the validation seed (reports use 1)
  double tolerance{0.02};
  /// Where the chosen snapshot is copied (atomically, byte for byte); empty = nowhere.
  std::string out;
  std::string device{"cpu"};
  bool progress{false};
};

struct SnapshotSelection {
  std::vector<SnapshotScore> scores;  ///< in the order of the snapshots
  std::size_t chosen{0};
  double floor{0};  ///< validFloor of the scores
};

/// Plans the validation queries with every snapshot and chooses one. Each snapshot's result is
/// kept beside it as SNAPSHOT.valN (JSON: the sampler options, the query seed and the `ddp
/// eval` row); a later call reuses it when it is newer than the snapshot and than the running
/// program and was made with the same options, and plans again otherwise. Throws
/// model::CheckpointError for a snapshot that does not load or was not trained for the scene.
SnapshotSelection selectSnapshot(const SnapshotSelectionOptions& options);

}  // namespace ompl_ddp::bench
