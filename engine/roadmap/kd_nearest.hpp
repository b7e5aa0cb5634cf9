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
// points left, so the answer is the exact k nearest (ties ordered by id), a linear scan's — or,
// with set_epsilon(), a (1 + epsilon)-approximate one.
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
    nodes_.emplace_back();
    boxes_.resize(2 * group_.size());
  }

  int dims() const { return dims_; }
  /// (1 + epsilon)-approximate search: a point is skipped when (1 + epsilon) × its bound
  /// exceeds the k-th best distance found so far — each neighbour returned is at most
  /// (1 + epsilon) times farther than the true one of its rank. 0: exact.
  void set_epsilon(double epsilon) { slack_ = (1 + epsilon) * (1 - 1e-9); }
  int size() const { return count_; }

  /// Adds point `id` with embedding `f` (dims() values).
  void add(int id, const double* f) {
    if (seen_.size() <= static_cast<std::size_t>(id))
      seen_.resize(static_cast<std::size_t>(id) + 1, 0);
    ++count_;
    int ni = 0;
    while (true) {
      grow(ni, f, count_ == 1);
      const Node& n = nodes_[ni];
      if (n.dim < 0) break;
      ni = f[n.dim] < n.split ? n.left : n.right;
    }
    nodes_[ni].items.push_back(id);
    nodes_[ni].feats.insert(nodes_[ni].feats.end(), f, f + dims_);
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
      search(0, q, exact);
    }
    std::sort_heap(heap_.begin(), heap_.end());
    for (const auto& [d, id] : heap_) out.push_back(id);
  }

  std::size_t memory_bytes() const {
    std::size_t b = seen_.capacity() * sizeof(unsigned);
    for (const Node& n : nodes_)
      b += sizeof(Node) + n.items.capacity() * sizeof(int) + n.feats.capacity() * sizeof(double);
    return b;
  }

 private:
  struct Node {
    int dim = -1;  ///< -1: a leaf
    double split = 0;
    int left = -1, right = -1;
    std::vector<int> items;
    std::vector<double> feats;  ///< a leaf's points' embeddings, dims_ each (contiguous: cache)
  };

  int dims_, leaf_size_;
  std::vector<int> group_;
  int count_ = 0;
  std::vector<Node> nodes_;
  std::vector<double> boxes_;  ///< per node: box()
  // nearest_k's scratch
  std::vector<unsigned> seen_;  ///< == stamp_: exact distance already taken this query
  unsigned stamp_ = 0;
  std::size_t k_ = 0;
  double slack_ = 1 - 1e-9;
  std::vector<std::pair<double, int>> heap_;  ///< max-heap of the best (distance, id)

  void split(int ni) {
    std::vector<int> items = std::move(nodes_[ni].items);
    std::vector<double> feats = std::move(nodes_[ni].feats);
    const std::size_t m = items.size(), D = static_cast<std::size_t>(dims_);
    auto at = [&](std::size_t i, int d) { return feats[i * D + static_cast<std::size_t>(d)]; };
    int best = -1;
    double spread = 0;
    for (int d = 0; d < dims_; ++d) {
      double lo = at(0, d), hi = lo;
      for (std::size_t i = 0; i < m; ++i) lo = std::min(lo, at(i, d)), hi = std::max(hi, at(i, d));
      if (hi - lo > spread) spread = hi - lo, best = d;
    }
    std::vector<double> v;
    for (std::size_t i = 0; best >= 0 && i < m; ++i) v.push_back(at(i, best));
    double s = 0;
    bool ok = best >= 0;  // all points equal: nothing to split on
    if (ok) {
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m / 2), v.end());
      s = v[m / 2];
      const double lo = *std::min_element(v.begin(), v.end());
      if (s <= lo) {  // the median is the least value: the midpoint instead
        s = 0.5 * (s + *std::max_element(v.begin(), v.end()));
        ok = s > lo;
      }
    }
    if (!ok) {
      nodes_[ni].items = std::move(items);
      nodes_[ni].feats = std::move(feats);
      return;
    }
    Node left, right;
    for (std::size_t i = 0; i < m; ++i) {
      Node& side = at(i, best) < s ? left : right;
      side.items.push_back(items[i]);
      side.feats.insert(side.feats.end(), feats.begin() + static_cast<std::ptrdiff_t>(i * D),
                        feats.begin() + static_cast<std::ptrdiff_t>((i + 1) * D));
    }
    const int l = static_cast<int>(nodes_.size());
    nodes_.push_back(std::move(left));
    nodes_.push_back(std::move(right));
    boxes_.resize(nodes_.size() * 2 * D);
    for (int c : {l, l + 1}) {
      const Node& child = nodes_[c];
      for (std::size_t i = 0; i < child.items.size(); ++i)
        grow(c, child.feats.data() + i * D, i == 0);
    }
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
  /// A node's bounding box of its points: lo (dims_ values), then hi. Tighter than its k-d
  /// cell where the points lie on a curved set (unit quaternions) or a cell is split on few
  /// coordinates (8 of them, 12 levels deep at 40,000 points).
  double* box(int ni) {
    return boxes_.data() + static_cast<std::size_t>(ni) * 2 * static_cast<std::size_t>(dims_);
  }
  const double* box(int ni) const {
    return boxes_.data() + static_cast<std::size_t>(ni) * 2 * static_cast<std::size_t>(dims_);
  }
  void grow(int ni, const double* f, bool first) {
    double* b = box(ni);
    for (int d = 0; d < dims_; ++d) {
      b[d] = first ? f[d] : std::min(b[d], f[d]);
      b[dims_ + d] = first ? f[d] : std::max(b[dims_ + d], f[d]);
    }
  }
  /// The bound from q to any point in node ni's box.
  double box_bound(int ni, const double* q) const {
    const double* b = box(ni);
    double sum = 0, run = 0;
    for (int d = 0; d < dims_; ++d) {
      const double o = q[d] < b[d] ? b[d] - q[d] : q[d] > b[dims_ + d] ? q[d] - b[dims_ + d] : 0.0;
      run += o * o;
      if (d + 1 == dims_ || group_[d + 1] != group_[d]) {
        sum += std::sqrt(run);
        run = 0;
      }
    }
    return sum;
  }

  /// Whether the bound between two embeddings is beyond(): groups are runs of consecutive
  /// coordinates. Their Euclidean distance, never more than the bound, is tried first.
  bool point_beyond(const double* q, const double* f) {
    if (heap_.size() < k_) return false;
    const double w = heap_.front().first;
    double total = 0;
    for (int d = 0; d < dims_; ++d) total += (q[d] - f[d]) * (q[d] - f[d]);
    if (total * slack_ * slack_ > w * w) return true;
    double b = 0, run = 0;
    for (int d = 0; d < dims_; ++d) {
      run += (q[d] - f[d]) * (q[d] - f[d]);
      if (d + 1 == dims_ || group_[d + 1] != group_[d]) {
        b += std::sqrt(run);
        run = 0;
      }
    }
    return b * slack_ > w;
  }

  template <class Exact>
  void search(int ni, const double* q, Exact& exact) {
    const Node& n = nodes_[ni];
    if (n.dim < 0) {
      for (std::size_t i = 0; i < n.items.size(); ++i) {
        const int id = n.items[i];
        if (seen_[static_cast<std::size_t>(id)] == stamp_) continue;
        if (point_beyond(q, n.feats.data() + i * static_cast<std::size_t>(dims_))) continue;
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
    // The child with the nearer box first; each skipped when its box is beyond.
    int a = n.left, b = n.right;
    double ba = box_bound(a, q), bb = box_bound(b, q);
    if (bb < ba) std::swap(a, b), std::swap(ba, bb);
    if (beyond(ba)) return;
    search(a, q, exact);
    if (!beyond(bb)) search(b, q, exact);
  }
};

}  // namespace asymov::roadmap
