#include "tracker/blob_graph.h"

#include <gtest/gtest.h>

namespace vidx {
namespace {

Blob MakeBlob(double x, double y, double w, double h, double area) {
  Blob b;
  b.box = {x, y, w, h};
  b.area_px = area;
  b.density = area / (w * h);
  return b;
}

using Edges = std::vector<std::pair<int, int>>;

TEST(BlobGraphTest, OneToOneMatchAndVelocity) {
  std::vector<Blob> previous = {MakeBlob(10, 10, 10, 20, 200)};
  previous[0].velocity_x = 20;  // px/s; predicted box moves 2 px in 0.1 s.
  std::vector<Blob> current = {MakeBlob(14, 10, 10, 20, 180)};
  const BlobGraph g = ComputeBlobGraph(previous, current, 0.1, BlobGraphOptions{});
  EXPECT_EQ(g.edges, (Edges{{0, 0}}));
  // Parent is the current blob: |180 - 200| / 200 = 0.1.
  EXPECT_NEAR(g.cost, 0.1, 1e-12);
  UpdateBlobMotion(previous, g, 0.1, 0.5, current);
  // (3.3): 0.5 * (4 px / 0.1 s) + 0.5 * 20 = 30 px/s.
  EXPECT_NEAR(current[0].velocity_x, 30, 1e-9);
  EXPECT_NEAR(current[0].velocity_y, 0, 1e-9);
  EXPECT_NEAR(current[0].age_ms, 100, 1e-9);
  EXPECT_EQ(current[0].age_frames, 1);
  EXPECT_TRUE(BlobGraphEvents(g).empty());
}

TEST(BlobGraphTest, LocalityUsesThePredictedBox) {
  std::vector<Blob> previous = {MakeBlob(0, 0, 10, 10, 100)};
  std::vector<Blob> current = {MakeBlob(8, 0, 10, 10, 100)};
  // Without motion the overlap is 2 x 10 = 20 < 50: no edge; appear + vanish, cost 2.
  BlobGraph g = ComputeBlobGraph(previous, current, 0.1, BlobGraphOptions{});
  EXPECT_TRUE(g.edges.empty());
  EXPECT_DOUBLE_EQ(g.cost, 2.0);
  ASSERT_EQ(BlobGraphEvents(g).size(), 2u);
  EXPECT_EQ(BlobGraphEvents(g)[0].change, BlobChange::kVanish);
  EXPECT_EQ(BlobGraphEvents(g)[1].change, BlobChange::kAppear);
  // Moving at 80 px/s the predicted box lands on it.
  previous[0].velocity_x = 80;
  g = ComputeBlobGraph(previous, current, 0.1, BlobGraphOptions{});
  EXPECT_EQ(g.edges, (Edges{{0, 0}}));
}

TEST(BlobGraphTest, SplitGivesParentVelocityToChildren) {
  std::vector<Blob> previous = {MakeBlob(0, 0, 30, 20, 500)};
  previous[0].velocity_x = 5;
  previous[0].age_ms = 300;
  std::vector<Blob> current = {MakeBlob(0, 0, 12, 20, 220), MakeBlob(18, 0, 12, 20, 230)};
  const BlobGraph g = ComputeBlobGraph(previous, current, 0.1, BlobGraphOptions{});
  EXPECT_EQ(g.edges, (Edges{{0, 0}, {0, 1}}));
  // Parent is the previous blob: |500 - 450| / 500 = 0.1.
  EXPECT_NEAR(g.cost, 0.1, 1e-12);
  UpdateBlobMotion(previous, g, 0.1, 0.5, current);
  EXPECT_DOUBLE_EQ(current[0].velocity_x, 5);
  EXPECT_DOUBLE_EQ(current[1].velocity_x, 5);
  EXPECT_DOUBLE_EQ(current[1].age_ms, 400);
  const auto events = BlobGraphEvents(g);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].change, BlobChange::kSplit);
  EXPECT_EQ(events[0].previous_index, 0);
  EXPECT_EQ(events[0].parts, 2);
}

TEST(BlobGraphTest, MergeTakesTheLargestParentsVelocity) {
  std::vector<Blob> previous = {MakeBlob(0, 0, 12, 20, 200), MakeBlob(18, 0, 12, 20, 240)};
  previous[0].velocity_x = -7;
  previous[1].velocity_x = 9;
  std::vector<Blob> current = {MakeBlob(0, 0, 30, 20, 400)};
  const BlobGraph g = ComputeBlobGraph(previous, current, 0.1, BlobGraphOptions{});
  EXPECT_EQ(g.edges, (Edges{{0, 0}, {1, 0}}));
  // Parent is the merged blob: |400 - 440| / 440.
  EXPECT_NEAR(g.cost, 40.0 / 440.0, 1e-12);
  UpdateBlobMotion(previous, g, 0.1, 0.5, current);
  EXPECT_DOUBLE_EQ(current[0].velocity_x, 9);
  const auto events = BlobGraphEvents(g);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].change, BlobChange::kMerge);
  EXPECT_EQ(events[0].current_index, 0);
  EXPECT_EQ(events[0].parts, 2);
}

TEST(BlobGraphTest, AppearAndVanish) {
  std::vector<Blob> previous = {MakeBlob(0, 0, 10, 10, 100)};
  std::vector<Blob> current = {MakeBlob(0, 0, 10, 10, 100), MakeBlob(50, 50, 10, 10, 80)};
  BlobGraph g = ComputeBlobGraph(previous, current, 0.1, BlobGraphOptions{});
  EXPECT_EQ(g.edges, (Edges{{0, 0}}));
  EXPECT_DOUBLE_EQ(g.cost, 1.0);  // 0 for the match + 1 for the new blob.
  UpdateBlobMotion(previous, g, 0.1, 0.5, current);
  EXPECT_DOUBLE_EQ(current[1].velocity_x, 0);
  EXPECT_DOUBLE_EQ(current[1].age_ms, 0);
  auto events = BlobGraphEvents(g);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].change, BlobChange::kAppear);
  EXPECT_EQ(events[0].current_index, 1);

  g = ComputeBlobGraph(current, previous, 0.1, BlobGraphOptions{});
  events = BlobGraphEvents(g);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].change, BlobChange::kVanish);
  EXPECT_EQ(events[0].previous_index, 1);
}

TEST(BlobGraphTest, ParentStructureViolationResolvedAtMinimumCost) {
  // Previous A (0) and B (1); current C (0) overlaps both, D (1) overlaps A.
  // Locality graph {A-C, B-C, A-D} breaks (3.1): A and C both have degree 2.
  std::vector<Blob> previous = {MakeBlob(0, 0, 10, 10, 100), MakeBlob(20, 0, 10, 10, 100)};
  std::vector<Blob> current = {MakeBlob(5, 0, 25, 10, 150), MakeBlob(0, 0, 6, 10, 50)};
  EXPECT_FALSE(SatisfiesParentStructure({{0, 0}, {1, 0}, {0, 1}}));
  // The three dense valid graphs and their costs (3.2):
  //  {B-C, A-D}: C 1-1 |150-100|/150 = 1/3, D 1-1 |50-100|/100 = 1/2 -> 5/6;
  //  {A-C, A-D}: A splits |100-200|/200 = 1/2, B vanishes 1     -> 3/2;
  //  {A-C, B-C}: C merges |150-200|/200 = 1/4, D appears 1     -> 5/4.
  EXPECT_NEAR(BlobGraphCost(previous, current, {{1, 0}, {0, 1}}), 5.0 / 6.0, 1e-12);
  EXPECT_NEAR(BlobGraphCost(previous, current, {{0, 0}, {0, 1}}), 0.5, 1e-12);
  const BlobGraph g = ComputeBlobGraph(previous, current, 0.1, BlobGraphOptions{});
  EXPECT_EQ(g.edges, (Edges{{0, 1}, {1, 0}}));
  EXPECT_NEAR(g.cost, 5.0 / 6.0, 1e-12);
  EXPECT_EQ(g.enumerated_graphs, 3);
  EXPECT_EQ(g.bound_hits, 0);
}

TEST(BlobGraphTest, BoundHitFallsBackToGreedyAndIsCounted) {
  std::vector<Blob> previous = {MakeBlob(0, 0, 10, 10, 100), MakeBlob(20, 0, 10, 10, 100)};
  std::vector<Blob> current = {MakeBlob(5, 0, 25, 10, 150), MakeBlob(0, 0, 6, 10, 50)};
  BlobGraphOptions options;
  options.max_search_nodes = 2;
  const BlobGraph g = ComputeBlobGraph(previous, current, 0.1, options);
  EXPECT_EQ(g.bound_hits, 1);
  EXPECT_TRUE(SatisfiesParentStructure(g.edges));
  // Greedy by overlap fraction: A-D (1.0) and B-C (1.0) first, then A-C is rejected.
  EXPECT_EQ(g.edges, (Edges{{0, 1}, {1, 0}}));
}

}  // namespace
}  // namespace vidx
