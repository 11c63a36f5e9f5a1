// The rule that chooses a model's snapshot by validation (bench/snapshot_selection.h): within the
// tolerance of the most valid, the smallest jumps into the pinned states.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "ompl_ddp/bench/snapshot_selection.h"

using ompl_ddp::bench::chooseSnapshot;
using ompl_ddp::bench::SnapshotScore;
using ompl_ddp::bench::validFloor;

namespace {

std::vector<SnapshotScore> scores(const std::vector<std::pair<int, double>>& valid_and_gaps, int queries = 100) {
  std::vector<SnapshotScore> out;
  for (const auto& [valid, gaps] : valid_and_gaps) out.push_back({"s" + std::to_string(out.size()), queries, valid, gaps, false});
  return out;
}

}  // namespace

TEST(SnapshotChoice, SmallestGapsWithinTwoPercentOfTheMostValid) {
  // 97 < 100 - 2 is out although its gaps are the smallest; 98 is in and has the next smallest.
  const auto dense = scores({{100, 0.0569}, {100, 0.0263}, {99, 0.0178}, {97, 0.0100}, {98, 0.0145}});
  EXPECT_EQ(chooseSnapshot(dense), 4u);
  EXPECT_DOUBLE_EQ(validFloor(dense), 98.0);
  const auto sparse = scores({{100, 0.05}, {99, 0.04}, {95, 0.01}, {97, 0.03}});
  EXPECT_EQ(chooseSnapshot(sparse), 1u);
  // The tolerance scales with the queries: 2 % of 50 is one query.
  EXPECT_EQ(chooseSnapshot(scores({{50, 0.03}, {49, 0.02}, {48, 0.01}}, 50)), 1u);
  // Tolerance 0: the most valid outright, and of those the smallest gaps.
  EXPECT_EQ(chooseSnapshot(dense, 0.0), 1u);
}

TEST(SnapshotChoice, TheEarliestOfEqualsAndBadInputRefused) {
  EXPECT_EQ(chooseSnapshot(scores({{90, 0.02}, {90, 0.02}, {90, 0.03}})), 0u);
  EXPECT_EQ(chooseSnapshot(scores({{7, 0.5}})), 0u);
  EXPECT_THROW(chooseSnapshot({}), std::invalid_argument);
  auto mixed = scores({{90, 0.02}, {90, 0.01}});
  mixed[1].queries = 20;
  EXPECT_THROW(chooseSnapshot(mixed), std::invalid_argument);
}
