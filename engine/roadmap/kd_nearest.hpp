// Exact k-nearest neighbours under an expensive metric, through a k-d tree over an embedding
// that bounds the metric from below.
//
// The roadmap's swept metric on a free base (translation + lever × rotation angle, an atan2 per
// call) is the cost of its nearest-neighbour queries: OMPL's GNAT, a metric tree, evaluates it
// for thousands of nodes per query in SE(3) (70 % of a Twistycool run at 50,000 nodes). Here the
// coordinates of the embedding are split into groups (position, rotation, each joint) and the
// bound is the sum over groups of the Euclidean distance within each — the metric is a sum of
// norms, one per group, each at least its group's Euclidean distance. Cells and points whose
// bound exceeds the k-th best distance are skipped, and the metric is evaluated only for the
// points left, so the answer is the exact k nearest (ties ordered by id), a linear scan's.
//
// Points are non-negative ids (the roadmap's node ids), each added once. Single-threaded, like
// every mutation of a roadmap; nearest_k() uses scratch space and is not const.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace asymov::roadmap {

class KdNearest {
 public:
  /// `group[d]` (0, 1, …, non-decreasing: groups are runs) is the group of coordinate d; a leaf
  /// holding more than `leaf_size` points is split.
  explicit KdNearest(std::vector<int> group, int leaf_size = 12)
      : dims_(static_cast<int>(group.size())), leaf_size_(leaf_size), group_(std::move(group)) {
    groups_ = group_.empty() ? 0 : *std::max_element(group_.begin(), group_.end()) + 1;
    nodes_.emplace_back();
  }

  int dims() const { return dims_; }
  /// (1 + epsilon)-approximate search: a point is skipped when (1 + epsilon) × its bound
  /// exceeds the k-th best distance found so far — each neighbour returned is at most
  /// (1 + epsilon) times farther than the true one of its rank. 0: exact.
  void set_epsilon(double epsilon) { slack_ = (1 + epsilon) * (1 - 1e-9); }
  int size() const { return count_; }

  /// Adds point `id` with embedding `f` (dims() values).
  void add(int id, const double* f) {
    const std::size_t at = static_cast<std::size_t>(id) * static_cast<std::size_t>(dims_);
    if (feats_.size() < at + static_cast<std::size_t>(dims_)) {
      feats_.resize(at + static_cast<std::size_t>(dims_));
      seen_.resize(static_cast<std::size_t>(id) + 1, 0);
    }
    std::copy(f, f + dims_, feats_.begin() + static_cast<std::ptrdiff_t>(at));
    ++count_;
    int ni = 0;
    while (nodes_[ni].dim >= 0) {
      const Node& n = nodes_[ni];
      ni = f[n.dim] < n.split ? n.left : n.right;
    }
    nodes_[ni].items.push_back(id);
    if (static_cast<int>(nodes_[ni].items.size()) > leaf_size_) split(ni);
  }

  /// The k points nearest to the query under `exact(id)` (the metric from the query to point
  /// id), ascending by (distance, id), into `out`. `queries` are embeddings of the query point
  /// (several where the embedding is not unique — a rotation's two quaternions); the bound of a
  /// point from the nearest of them must not exceed exact(id).
  template <class Exact>
  void nearest_k(const std::vector<const double*>& queries, std::size_t k, Exact&& exact,
                 std::vector<int>& out) {
    out.clear();
    heap_.clear();
    if (k == 0 || size() == 0) return;
    if (++stamp_ == 0) {  // wrapped: clear the marks
      std::fill(seen_.begin(), seen_.end(), 0);
      stamp_ = 1;
    }
    k_ = k;
    for (const double* q : queries) {
      off_.assign(static_cast<std::size_t>(dims_), 0.0);
      gsum_.assign(static_cast<std::size_t>(groups_), 0.0);
      search(0, q, exact);
    }
    std::sort_heap(heap_.begin(), heap_.end());
    for (const auto& [d, id] : heap_) out.push_back(id);
  }

  std::size_t memory_bytes() const {
    std::size_t b = feats_.capacity() * sizeof(double) + seen_.capacity() * sizeof(unsigned);
    for (const Node& n : nodes_) b += sizeof(Node) + n.items.capacity() * sizeof(int);
    return b;
  }

 private:
  struct Node {
    int dim = -1;  ///< -1: a leaf
    double split = 0;
    int left = -1, right = -1;
    std::vector<int> items;
  };

  int dims_, leaf_size_;
  std::vector<int> group_;
  int groups_ = 0;
  int count_ = 0;
  std::vector<double> feats_;  ///< dims_ per id
  std::vector<Node> nodes_;
  // nearest_k's scratch
  std::vector<unsigned> seen_;  ///< == stamp_: exact distance already taken this query
  unsigned stamp_ = 0;
  std::size_t k_ = 0;
  double slack_ = 1 - 1e-9;
  std::vector<double> off_;                   ///< per coordinate: the query's distance to the cell
  std::vector<double> gsum_;                  ///< per group: the sum of off_² over its coordinates
  std::vector<std::pair<double, int>> heap_;  ///< max-heap of the best (distance, id)

  const double* feat(int id) const {
    return feats_.data() + static_cast<std::size_t>(id) * static_cast<std::size_t>(dims_);
  }

  void split(int ni) {
    std::vector<int> items = std::move(nodes_[ni].items);
    int best = -1;
    double spread = 0;
    for (int d = 0; d < dims_; ++d) {
      double lo = feat(items[0])[d], hi = lo;
      for (int id : items) lo = std::min(lo, feat(id)[d]), hi = std::max(hi, feat(id)[d]);
      if (hi - lo > spread) spread = hi - lo, best = d;
    }
    if (best < 0) {  // all points equal: nothing to split on
      nodes_[ni].items = std::move(items);
      return;
    }
    std::vector<double> v;
    for (int id : items) v.push_back(feat(id)[best]);
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    double s = v[v.size() / 2];
    if (s <= *std::min_element(v.begin(), v.end())) {  // the median is the least value
      s = 0.5 * (s + *std::max_element(v.begin(), v.end()));
      if (s <= *std::min_element(v.begin(), v.end())) {
        nodes_[ni].items = std::move(items);
        return;
      }
    }
    Node left, right;
    for (int id : items) (feat(id)[best] < s ? left : right).items.push_back(id);
    const int l = static_cast<int>(nodes_.size());
    nodes_.push_back(std::move(left));
    nodes_.push_back(std::move(right));
    Node& n = nodes_[ni];
    n.dim = best;
    n.split = s;
    n.left = l;
    n.right = l + 1;
  }

  /// A bound beyond the k-th best distance cannot hold a better point; the factor keeps rounding
  /// in the embedding from pruning a point the metric puts at a tie.
  bool beyond(double bound) const {
    return heap_.size() >= k_ && bound * slack_ > heap_.front().first;
  }
  /// The bound between two embeddings: groups are runs of consecutive coordinates.
  double point_bound(const double* q, const double* f) const {
    double b = 0, run = 0;
    for (int d = 0; d < dims_; ++d) {
      run += (q[d] - f[d]) * (q[d] - f[d]);
      if (d + 1 == dims_ || group_[d + 1] != group_[d]) {
        b += std::sqrt(run);
        run = 0;
      }
    }
    return b;
  }
  double bound_of(const std::vector<double>& sums) const {
    double b = 0;
    for (double v : sums) b += std::sqrt(v);
    return b;
  }

  template <class Exact>
  void search(int ni, const double* q, Exact& exact) {
    const Node& n = nodes_[ni];
    if (n.dim < 0) {
      for (int id : n.items) {
        if (seen_[static_cast<std::size_t>(id)] == stamp_) continue;
        if (beyond(point_bound(q, feat(id)))) continue;
        seen_[static_cast<std::size_t>(id)] = stamp_;
        const std::pair<double, int> item{exact(id), id};
        if (heap_.size() < k_) {
          heap_.push_back(item);
          std::push_heap(heap_.begin(), heap_.end());
        } else if (item < heap_.front()) {
          std::pop_heap(heap_.begin(), heap_.end());
          heap_.back() = item;
          std::push_heap(heap_.begin(), heap_.end());
        }
      }
      return;
    }
    const double diff = q[n.dim] - n.split;
    const int near = diff < 0 ? n.left : n.right, far = diff < 0 ? n.right : n.left;
    const int dim = n.dim;
    search(near, q, exact);
    double& o = off_[static_cast<std::size_t>(dim)];
    double& g = gsum_[static_cast<std::size_t>(group_[dim])];
    const double old = o, old_g = g;
    g += diff * diff - old * old;
    if (!beyond(bound_of(gsum_))) {
      o = diff;
      search(far, q, exact);
      o = old;
    }
    g = old_g;
  }
};

}  // namespace asymov::roadmap
