// Blob tracking between consecutive frames, thesis §3.2.2: the blob graph.
//
// The graph is bipartite between the previous frame's blobs B_{i-1} and the
// current frame's blobs B_i. It is chosen among the *valid* graphs
//  - locality: an edge (u, v) only if the overlap of u's predicted box (its box
//    moved by V(u) * dt) and v's box is at least `min_overlap_fraction` of the
//    smaller of the two box areas;
//  - parent structure (3.1): for every edge (u, v), |N(u)| > 1 => |N(v)| = 1;
// that are *dense* (no edge can be added keeping the graph valid), with the
// minimum size-change cost (3.2). The search runs per connected component of the
// locality graph; a component whose enumeration exceeds `max_search_nodes`
// falls back to a greedy dense graph (largest overlaps first) and is counted.
#pragma once

#include <utility>
#include <vector>

#include "tracker/blob_extractor.h"
#include "tracker/tracker_options.h"

namespace vidx {

struct BlobGraph {
  // Edges as (index into previous blobs, index into current blobs), sorted.
  std::vector<std::pair<int, int>> edges;
  std::vector<std::vector<int>> previous_neighbors;  // N(u) for u in B_{i-1}: current indices.
  std::vector<std::vector<int>> current_neighbors;   // N(v) for v in B_i: previous indices.
  double cost = 0;                                   // C(G_i) of (3.2), summed over all components.
  int components = 0;                                // Connected components of the locality graph with edges.
  int enumerated_graphs = 0;                         // Dense valid graphs scored.
  int bound_hits = 0;                                // Components that fell back to the greedy graph.
};

// Box of `blob` moved by its velocity over `dt_s` seconds (the locality prediction).
BoxPx PredictedBox(const Blob& blob, double dt_s);

// Whether the overlap of a and b is at least `fraction` of the smaller box area.
bool SatisfiesLocality(const BoxPx& a, const BoxPx& b, double fraction);

// Whether `edges` (previous, current) satisfy the parent-structure constraint (3.1).
bool SatisfiesParentStructure(const std::vector<std::pair<int, int>>& edges);

// Cost (3.2) of a graph: sum over parents u of |A(u) - S(u)| / max(A(u), S(u)),
// where parents are all vertices of degree > 1 or 0 and the current-frame
// vertex of each one-to-one edge; S(u) is the area of u's neighbours.
double BlobGraphCost(const std::vector<Blob>& previous, const std::vector<Blob>& current,
                     const std::vector<std::pair<int, int>>& edges);

// Computes the minimum-cost dense valid blob graph between frames.
BlobGraph ComputeBlobGraph(const std::vector<Blob>& previous, const std::vector<Blob>& current, double dt_s,
                           const BlobGraphOptions& options);

// Sets velocity and age of the current blobs from the graph (§3.2.2, (3.3)):
// one-to-one: V(v) = beta (b_v - b_u) / dt + (1 - beta) V(u) with b the box
// centres; split child: the parent's velocity; merge result: the velocity of
// the largest merging blob; new blob: zero. Age grows by dt along edges (the
// oldest neighbour's age on a merge); a new blob has age 0.
void UpdateBlobMotion(const std::vector<Blob>& previous, const BlobGraph& graph, double dt_s, double beta,
                      std::vector<Blob>& current);

enum class BlobChange { kAppear, kVanish, kSplit, kMerge };

struct BlobGraphEvent {
  BlobChange change = BlobChange::kAppear;
  int previous_index = -1;  // The vanished blob, or the blob that split; -1 otherwise.
  int current_index = -1;   // The appeared blob, or the blob a merge formed; -1 otherwise.
  int parts = 1;            // Children of a split or parents of a merge.
};

// Events read off the graph: degree-0 vertices appear/vanish, degree > 1 split/merge.
std::vector<BlobGraphEvent> BlobGraphEvents(const BlobGraph& graph);

}  // namespace vidx
