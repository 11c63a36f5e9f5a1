#include <gtest/gtest.h>

#include <cmath>

#include "../support/run.h"
#include "ompl_ddp/sampling/quality.h"

using namespace ompl_ddp;

TEST(Quality, CrossingQueriesAreFreeAndBlockedStraight) {
  const scene::Scene s = scene::loadScene(ompl_ddp::testing::sourcePath("config/scenes/scn2.yaml"));
  const scene::CollisionWorld w(s);
  const auto qs = sampling::crossingQueries(w, 30, 7);
  ASSERT_EQ(qs.size(), 30u);
  for (const auto& q : qs) {
    EXPECT_TRUE(w.isValid(q.start.position));
    EXPECT_TRUE(w.isValid(q.goal.position));
    EXPECT_LT(q.start.position.y(), -0.1);
    EXPECT_GT(q.goal.position.y(), 0.1);
    EXPECT_FALSE(w.segmentFree(q.start.position, q.goal.position));
  }
  EXPECT_EQ(sampling::crossingQueries(w, 3, 7)[2].goal.position, qs[2].goal.position);  // seeded
}

TEST(Quality, EverySecondQueryGetsOtherOrientationsWithoutMovingThePositions) {
  const scene::Scene s = scene::loadScene(ompl_ddp::testing::sourcePath("config/scenes/scn1.yaml"));
  const scene::CollisionWorld w(s);
  const auto same = sampling::crossingQueries(w, 6, 3);
  const auto varied = sampling::crossingQueries(w, 6, 3, true);
  for (std::size_t i = 0; i < same.size(); ++i) {
    EXPECT_EQ(same[i].start.position, varied[i].start.position);
    EXPECT_EQ(same[i].goal.position, varied[i].goal.position);
    const double angle = geometry::rotationAngle(varied[i].start.orientation, varied[i].goal.orientation);
    if (i % 2 == 0) {
      EXPECT_LT(angle, 1e-12) << i;
    } else {
      EXPECT_GT(angle, 1e-3) << i;
    }
  }
}

// A wall that spans the workspace along x and z but leaves free space on both sides in y
// splits it; an obstacle that touches every side along each axis leaves pairs drawn anywhere.
TEST(Quality, CrossingQueriesForAnyScene) {
  scene::Scene s;
  s.name = "wall";
  s.workspace_min = Eigen::Vector3d(0.3, -0.25, 0.3);
  s.workspace_max = Eigen::Vector3d(0.5, 0.25, 0.6);
  s.obstacles.emplace_back(scene::Box{Eigen::Vector3d(0.3, -0.02, 0.3), Eigen::Vector3d(0.44, 0.02, 0.6)});
  const scene::CollisionWorld wall(s);
  for (const auto& q : sampling::crossingQueries(wall, 10, 1)) {
    EXPECT_LT(q.start.position.y(), -0.02);
    EXPECT_GT(q.goal.position.y(), 0.02);
    EXPECT_FALSE(wall.segmentFree(q.start.position, q.goal.position));
  }
  s.obstacles[0] = scene::Box{Eigen::Vector3d(0.3, -0.25, 0.3), Eigen::Vector3d(0.42, 0.25, 0.45)};  // no free side
  const scene::CollisionWorld shelf(s);
  for (const auto& q : sampling::crossingQueries(shelf, 10, 1)) {
    EXPECT_TRUE(shelf.isValid(q.start.position));
    EXPECT_TRUE(shelf.isValid(q.goal.position));
    EXPECT_FALSE(shelf.segmentFree(q.start.position, q.goal.position));
  }
}

TEST(Quality, RotationFiguresOfAPathThatTurnsAndTurnsBack) {
  const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond turned(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  const geometry::Path path = {geometry::Pose(Eigen::Vector3d::Zero(), id), geometry::Pose(Eigen::Vector3d::Zero(), turned),
                               geometry::Pose(Eigen::Vector3d::Zero(), id)};
  const auto f = sampling::rotationFigures(path);
  EXPECT_NEAR(f.max_from_start, 0.5, 1e-12);
  EXPECT_NEAR(f.total, 1.0, 1e-12);
}

// Rows of several scenes merged: counts summed, means weighted by the queries they are over
// (the length ratio by the queries with a reference, the turns by their own counts), the
// largest gap kept, the median time of all queries, the queries renumbered.
TEST(Quality, RowsOfSeveralScenesMergeAsOneEvaluation) {
  const auto row = [](int queries, int valid, double gap, double ratio, int references, double time) {
    sampling::EvalRow r;
    r.strategy = sampling::Strategy::CfgDense;
    r.queries = queries;
    r.valid = valid;
    r.valid_fraction = static_cast<double>(valid) / queries;
    r.mean_model_goal_gap = gap;
    r.max_goal_gap = 2 * gap;
    r.mean_length_ratio = ratio;
    r.equal_orientation_queries = queries;
    r.mean_max_rotation_equal = 0.0;
    for (int q = 0; q < queries; ++q) {
      sampling::EvalQuery e;
      e.query = q;
      e.shortest = q < references ? 0.4 : std::nan("");
      e.time_ms = time + q;
      r.per_query.push_back(e);
    }
    return r;
  };
  const auto merged = sampling::mergeEvalRows({{row(2, 1, 0.01, 1.2, 2, 10)}, {row(3, 3, 0.02, 1.5, 1, 100)}});
  ASSERT_EQ(merged.size(), 1u);
  const auto& m = merged.front();
  EXPECT_EQ(m.queries, 5);
  EXPECT_EQ(m.valid, 4);
  EXPECT_DOUBLE_EQ(m.valid_fraction, 0.8);
  EXPECT_DOUBLE_EQ(m.mean_model_goal_gap, (2 * 0.01 + 3 * 0.02) / 5);
  EXPECT_DOUBLE_EQ(m.max_goal_gap, 0.04);
  EXPECT_DOUBLE_EQ(m.mean_length_ratio, (2 * 1.2 + 1 * 1.5) / 3);
  EXPECT_EQ(m.equal_orientation_queries, 5);
  EXPECT_TRUE(std::isnan(m.mean_extra_rotation));
  ASSERT_EQ(m.per_query.size(), 5u);
  EXPECT_EQ(m.per_query[3].query, 3);
  EXPECT_DOUBLE_EQ(m.median_time_ms, 100);  // of 10, 11, 100, 101, 102
  sampling::EvalRow cg = row(1, 1, 0, 1, 1, 1);
  cg.strategy = sampling::Strategy::Cg;
  EXPECT_THROW(sampling::mergeEvalRows({{row(1, 1, 0, 1, 1, 1)}, {cg}}), std::invalid_argument);
}
