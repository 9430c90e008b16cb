#include "tracker/blob_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/check.h"

namespace vidx {
namespace {

// Vertices of the bipartite graph: previous blobs are 0..np-1, current blobs np..np+nc-1.
struct Component {
  std::vector<int> previous;               // Previous-blob indices in the component.
  std::vector<int> current;                // Current-blob indices in the component.
  std::vector<std::pair<int, int>> edges;  // Locality edges (previous, current).
  std::vector<double> overlap;             // Overlap fraction of each edge (for the greedy order).
};

// Depth-first enumeration of the dense valid subgraphs of one component's
// locality graph (§3.2.2): each edge is either kept or eliminated; keeping an
// edge that breaks (3.1) is pruned (adding edges never repairs (3.1)); a leaf is
// scored only if it is dense, i.e. every eliminated edge would break (3.1).
class DenseGraphSearch {
 public:
  DenseGraphSearch(const std::vector<Blob>& previous, const std::vector<Blob>& current, const Component& component,
                   int max_nodes)
      : previous_(previous), current_(current), component_(component), max_nodes_(max_nodes) {
    for (int u : component.previous) previous_degree_[u] = 0;
    for (int v : component.current) current_degree_[v] = 0;
    kept_.assign(component.edges.size(), false);
  }

  // Returns false when the node bound was hit before the search finished.
  bool Run() {
    Visit(0);
    return !bound_hit_;
  }
  const std::vector<std::pair<int, int>>& best_edges() const { return best_edges_; }
  double best_cost() const { return best_cost_; }
  int scored() const { return scored_; }

 private:
  // Whether adding edge (u, v) to the kept edges keeps (3.1).
  bool CanAdd(int u, int v) const {
    const int du = previous_degree_.at(u) + 1;
    const int dv = current_degree_.at(v) + 1;
    if (du > 1 && dv > 1) return false;
    for (size_t e = 0; e < kept_.size(); ++e) {
      if (!kept_[e]) continue;
      const auto& [a, b] = component_.edges[e];
      // u gains degree > 1: all its current neighbours must keep degree 1.
      if (a == u && du > 1 && current_degree_.at(b) > 1) return false;
      // v gains degree > 1: all its previous neighbours must keep degree 1.
      if (b == v && dv > 1 && previous_degree_.at(a) > 1) return false;
    }
    return true;
  }

  void SetKept(size_t e, bool keep) {
    kept_[e] = keep;
    const int delta = keep ? 1 : -1;
    previous_degree_[component_.edges[e].first] += delta;
    current_degree_[component_.edges[e].second] += delta;
  }

  void Visit(size_t e) {
    if (bound_hit_) return;
    if (++nodes_ > max_nodes_) {
      bound_hit_ = true;
      return;
    }
    if (e == component_.edges.size()) {
      ScoreLeaf();
      return;
    }
    const auto& [u, v] = component_.edges[e];
    if (CanAdd(u, v)) {
      SetKept(e, true);
      Visit(e + 1);
      SetKept(e, false);
    }
    Visit(e + 1);
  }

  void ScoreLeaf() {
    for (size_t e = 0; e < kept_.size(); ++e) {
      if (!kept_[e] && CanAdd(component_.edges[e].first, component_.edges[e].second)) return;
    }
    std::vector<std::pair<int, int>> edges;
    for (size_t e = 0; e < kept_.size(); ++e) {
      if (kept_[e]) edges.push_back(component_.edges[e]);
    }
    ++scored_;
    // (3.2) with the component's isolated vertices as degree-0 parents (cost 1 each).
    double cost = BlobGraphCost(previous_, current_, edges);
    for (const auto& [u, degree] : previous_degree_) cost += degree == 0 ? 1.0 : 0.0;
    for (const auto& [v, degree] : current_degree_) cost += degree == 0 ? 1.0 : 0.0;
    if (cost < best_cost_) {
      best_cost_ = cost;
      best_edges_ = std::move(edges);
    }
  }

  const std::vector<Blob>& previous_;
  const std::vector<Blob>& current_;
  const Component& component_;
  const int max_nodes_;
  std::map<int, int> previous_degree_;
  std::map<int, int> current_degree_;
  std::vector<bool> kept_;
  int nodes_ = 0;
  bool bound_hit_ = false;
  int scored_ = 0;
  double best_cost_ = std::numeric_limits<double>::infinity();
  std::vector<std::pair<int, int>> best_edges_;
};

// Greedy dense valid graph: edges by decreasing overlap, kept when (3.1) holds.
// It is dense because adding edges never makes a rejected edge acceptable.
std::vector<std::pair<int, int>> GreedyGraph(const Component& component) {
  std::vector<size_t> order(component.edges.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return component.overlap[a] > component.overlap[b]; });
  std::vector<std::pair<int, int>> kept;
  for (size_t i : order) {
    kept.push_back(component.edges[i]);
    if (!SatisfiesParentStructure(kept)) kept.pop_back();
  }
  return kept;
}

}  // namespace

BoxPx PredictedBox(const Blob& blob, double dt_s) {
  BoxPx box = blob.box;
  box.x += blob.velocity_x * dt_s;
  box.y += blob.velocity_y * dt_s;
  return box;
}

bool SatisfiesLocality(const BoxPx& a, const BoxPx& b, double fraction) {
  const double smaller = std::min(a.Area(), b.Area());
  const double overlap = IntersectionArea(a, b);
  return overlap > 0 && overlap >= fraction * smaller;
}

bool SatisfiesParentStructure(const std::vector<std::pair<int, int>>& edges) {
  std::map<int, int> previous_degree, current_degree;
  for (const auto& [u, v] : edges) {
    ++previous_degree[u];
    ++current_degree[v];
  }
  // (3.1): for all (u, v) in E, |N(u)| > 1 => |N(v)| = 1 (and symmetrically).
  for (const auto& [u, v] : edges) {
    if (previous_degree[u] > 1 && current_degree[v] > 1) return false;
  }
  return true;
}

double BlobGraphCost(const std::vector<Blob>& previous, const std::vector<Blob>& current,
                     const std::vector<std::pair<int, int>>& edges) {
  std::map<int, std::vector<int>> previous_neighbors, current_neighbors;
  for (const auto& [u, v] : edges) {
    previous_neighbors[u].push_back(v);
    current_neighbors[v].push_back(u);
  }
  // Term of (3.2) for parent area A and neighbour area S.
  auto term = [](double a, double s) {
    const double m = std::max(a, s);
    return m > 0 ? std::abs(a - s) / m : 0.0;
  };
  double cost = 0;
  // Only vertices touched by `edges` or isolated ones contribute; isolated vertices
  // are parents with S = 0 and cost 1 each, which callers add per component.
  for (const auto& [u, neighbors] : previous_neighbors) {
    if (neighbors.size() > 1) {  // u split: parent is u.
      double s = 0;
      for (int v : neighbors) s += current[static_cast<size_t>(v)].area_px;
      cost += term(previous[static_cast<size_t>(u)].area_px, s);
    }
  }
  for (const auto& [v, neighbors] : current_neighbors) {
    // v merged (degree > 1) or matched one-to-one (its neighbour has degree 1):
    // parent is v. A degree-1 v whose neighbour split is a descendant.
    if (neighbors.size() > 1 || previous_neighbors[neighbors.front()].size() == 1) {
      double s = 0;
      for (int u : neighbors) s += previous[static_cast<size_t>(u)].area_px;
      cost += term(current[static_cast<size_t>(v)].area_px, s);
    }
  }
  return cost;
}

namespace {

// The locality graph (§3.2.2): the one graph to which no edge can be added
// without breaking locality, with each edge's overlap fraction.
void LocalityEdges(const std::vector<Blob>& previous, const std::vector<Blob>& current, double dt_s,
                   const BlobGraphOptions& options, std::vector<std::pair<int, int>>* edges,
                   std::vector<double>* overlap) {
  const int np = static_cast<int>(previous.size());
  const int nc = static_cast<int>(current.size());
  for (int u = 0; u < np; ++u) {
    const BoxPx predicted = PredictedBox(previous[static_cast<size_t>(u)], dt_s);
    for (int v = 0; v < nc; ++v) {
      const BoxPx& box = current[static_cast<size_t>(v)].box;
      if (SatisfiesLocality(predicted, box, options.min_overlap_fraction)) {
        edges->emplace_back(u, v);
        overlap->push_back(IntersectionArea(predicted, box) / std::max(1e-9, std::min(predicted.Area(), box.Area())));
      }
    }
  }
}

// Connected components of the locality graph by union-find over vertices
// (previous u -> u, current v -> np + v), keyed by their root.
std::map<int, Component> ConnectedComponents(int np, int nc, const std::vector<std::pair<int, int>>& edges,
                                             const std::vector<double>& overlap) {
  std::vector<int> parent(static_cast<size_t>(np + nc));
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  auto find = [&](int x) {
    while (parent[static_cast<size_t>(x)] != x) {
      parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
      x = parent[static_cast<size_t>(x)];
    }
    return x;
  };
  for (const auto& [u, v] : edges) {
    parent[static_cast<size_t>(find(u))] = find(np + v);
  }
  std::map<int, Component> components;
  for (size_t e = 0; e < edges.size(); ++e) {
    Component& c = components[find(edges[e].first)];
    c.edges.push_back(edges[e]);
    c.overlap.push_back(overlap[e]);
  }
  for (auto& [root, c] : components) {
    for (const auto& [u, v] : c.edges) {
      c.previous.push_back(u);
      c.current.push_back(v);
    }
    std::sort(c.previous.begin(), c.previous.end());
    c.previous.erase(std::unique(c.previous.begin(), c.previous.end()), c.previous.end());
    std::sort(c.current.begin(), c.current.end());
    c.current.erase(std::unique(c.current.begin(), c.current.end()), c.current.end());
  }
  return components;
}

// The edges kept in one component: the locality edges when they already
// satisfy (3.1), else the best dense valid graph, else (search bound hit) the
// greedy one. Counts the graphs scored and the bound hits into `graph`.
std::vector<std::pair<int, int>> ChooseComponentEdges(const std::vector<Blob>& previous,
                                                      const std::vector<Blob>& current, const Component& c,
                                                      const BlobGraphOptions& options, BlobGraph* graph) {
  if (SatisfiesParentStructure(c.edges)) {
    ++graph->enumerated_graphs;
    return c.edges;  // Already valid and dense: O(1), the common case.
  }
  DenseGraphSearch search(previous, current, c, options.max_search_nodes);
  if (search.Run()) {
    graph->enumerated_graphs += search.scored();
    return search.best_edges();
  }
  ++graph->bound_hits;
  ++graph->enumerated_graphs;
  return GreedyGraph(c);
}

}  // namespace

BlobGraph ComputeBlobGraph(const std::vector<Blob>& previous, const std::vector<Blob>& current, double dt_s,
                           const BlobGraphOptions& options) {
  const int np = static_cast<int>(previous.size());
  const int nc = static_cast<int>(current.size());
  BlobGraph graph;
  graph.previous_neighbors.assign(previous.size(), {});
  graph.current_neighbors.assign(current.size(), {});

  std::vector<std::pair<int, int>> locality_edges;
  std::vector<double> locality_overlap;
  LocalityEdges(previous, current, dt_s, options, &locality_edges, &locality_overlap);
  const std::map<int, Component> components = ConnectedComponents(np, nc, locality_edges, locality_overlap);

  // Isolated vertices are parents of degree 0: cost 1 each in (3.2).
  std::vector<bool> touched(static_cast<size_t>(np + nc), false);
  for (const auto& [u, v] : locality_edges) {
    touched[static_cast<size_t>(u)] = true;
    touched[static_cast<size_t>(np + v)] = true;
  }
  for (bool t : touched) graph.cost += t ? 0.0 : 1.0;

  for (const auto& [root, c] : components) {
    ++graph.components;
    const std::vector<std::pair<int, int>> chosen = ChooseComponentEdges(previous, current, c, options, &graph);
    graph.cost += BlobGraphCost(previous, current, chosen);
    // Vertices of the component left without an edge are isolated parents.
    std::map<int, int> pd, cd;
    for (const auto& [u, v] : chosen) {
      ++pd[u];
      ++cd[v];
    }
    for (int u : c.previous) graph.cost += pd.count(u) ? 0.0 : 1.0;
    for (int v : c.current) graph.cost += cd.count(v) ? 0.0 : 1.0;
    graph.edges.insert(graph.edges.end(), chosen.begin(), chosen.end());
  }
  std::sort(graph.edges.begin(), graph.edges.end());
  for (const auto& [u, v] : graph.edges) {
    graph.previous_neighbors[static_cast<size_t>(u)].push_back(v);
    graph.current_neighbors[static_cast<size_t>(v)].push_back(u);
  }
  return graph;
}

void UpdateBlobMotion(const std::vector<Blob>& previous, const BlobGraph& graph, double dt_s, double beta,
                      std::vector<Blob>& current) {
  VIDX_CHECK(graph.current_neighbors.size() == current.size());
  for (size_t v = 0; v < current.size(); ++v) {
    Blob& blob = current[v];
    const std::vector<int>& parents = graph.current_neighbors[v];
    if (parents.empty()) {  // New blob: zero velocity, age 0.
      blob.velocity_x = blob.velocity_y = 0;
      blob.age_ms = 0;
      blob.age_frames = 0;
      continue;
    }
    if (parents.size() == 1) {
      const Blob& u = previous[static_cast<size_t>(parents.front())];
      blob.age_ms = u.age_ms + dt_s * 1000.0;
      blob.age_frames = u.age_frames + 1;
      if (graph.previous_neighbors[static_cast<size_t>(parents.front())].size() > 1) {
        // Outcome of a split: the parent's velocity.
        blob.velocity_x = u.velocity_x;
        blob.velocity_y = u.velocity_y;
      } else {
        // (3.3): V(v) = beta (b_v - b_u) / dt + (1 - beta) V(u).
        const double inv_dt = dt_s > 0 ? 1.0 / dt_s : 0.0;
        blob.velocity_x = beta * (blob.box.CenterX() - u.box.CenterX()) * inv_dt + (1 - beta) * u.velocity_x;
        blob.velocity_y = beta * (blob.box.CenterY() - u.box.CenterY()) * inv_dt + (1 - beta) * u.velocity_y;
      }
      continue;
    }
    // Outcome of a merge: the velocity of the largest merging blob, the oldest age.
    const Blob* largest = nullptr;
    double age_ms = 0;
    int age_frames = 0;
    for (int p : parents) {
      const Blob& u = previous[static_cast<size_t>(p)];
      if (largest == nullptr || u.area_px > largest->area_px) largest = &u;
      age_ms = std::max(age_ms, u.age_ms);
      age_frames = std::max(age_frames, u.age_frames);
    }
    blob.velocity_x = largest->velocity_x;
    blob.velocity_y = largest->velocity_y;
    blob.age_ms = age_ms + dt_s * 1000.0;
    blob.age_frames = age_frames + 1;
  }
}

std::vector<BlobGraphEvent> BlobGraphEvents(const BlobGraph& graph) {
  std::vector<BlobGraphEvent> events;
  for (size_t u = 0; u < graph.previous_neighbors.size(); ++u) {
    const size_t degree = graph.previous_neighbors[u].size();
    if (degree == 0) {
      events.push_back({BlobChange::kVanish, static_cast<int>(u), -1, 1});
    } else if (degree > 1) {
      events.push_back({BlobChange::kSplit, static_cast<int>(u), -1, static_cast<int>(degree)});
    }
  }
  for (size_t v = 0; v < graph.current_neighbors.size(); ++v) {
    const size_t degree = graph.current_neighbors[v].size();
    if (degree == 0) {
      events.push_back({BlobChange::kAppear, -1, static_cast<int>(v), 1});
    } else if (degree > 1) {
      events.push_back({BlobChange::kMerge, -1, static_cast<int>(v), static_cast<int>(degree)});
    }
  }
  return events;
}

}  // namespace vidx
