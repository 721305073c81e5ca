#include "perception/internal_grid_max_flow.h"

#include <algorithm>
#include <climits>

#include "common/check.h"

namespace tandem::perception::internal {

void GridMaxFlow::Reset(int width, int height) {
  TANDEM_DEMAND(width > 0 && height > 0);
  width_ = width;
  height_ = height;
  stride_ = width + 2;
  const size_t n = static_cast<size_t>(stride_) * (height + 2);
  for (int d = 0; d < 8; ++d) offset_[d] = kDy[d] * stride_ + kDx[d];
  cap_.assign(n * 8, 0.0f);
  tr_.assign(n, 0.0f);
  net_.assign(n, 0.0f);
  direct_.assign(n, 0.0f);
  tree_.assign(n, kFree);
  parent_.assign(n, kNone);
  ts_.assign(n, 0);
  dist_.assign(n, 0);
  active_.assign(n, 0);
  queue_.resize(n);
  orphans_.clear();
  flow_ = 0.0;
  trees_valid_ = false;
  changed_.clear();
  marked_.assign(n, 0);
}

void GridMaxFlow::SetEdge(int x, int y, int d, float cap, float reverse_cap) {
  const int p = Index(x, y);
  cap_[static_cast<size_t>(p) * 8 + d] = cap;
  cap_[static_cast<size_t>(p + offset_[d]) * 8 + 7 - d] = reverse_cap;
  trees_valid_ = false;
}

void GridMaxFlow::SetForwardEdges(const float* weights) {
  for (int y = 0; y < height_; ++y) {
    const float* row = weights + static_cast<size_t>(y) * width_ * 4;
    for (int x = 0; x < width_; ++x) {
      const int p = Index(x, y);
      for (int k = 0; k < 4; ++k) {
        const int d = 4 + k;
        const float w = row[4 * x + k];
        cap_[static_cast<size_t>(p) * 8 + d] = w;
        cap_[static_cast<size_t>(p + offset_[d]) * 8 + 7 - d] = w;
      }
    }
  }
  trees_valid_ = false;
}

void GridMaxFlow::Activate(int p) {
  if (active_[p]) return;
  active_[p] = 1;
  size_t slot = queue_head_ + queue_size_;
  if (slot >= queue_.size()) slot -= queue_.size();
  queue_[slot] = p;
  ++queue_size_;
}

int GridMaxFlow::NextActive() {
  while (queue_size_ > 0) {
    const int p = queue_[queue_head_];
    if (++queue_head_ == queue_.size()) queue_head_ = 0;
    --queue_size_;
    active_[p] = 0;
    if (tree_[p] != kFree) return p;
  }
  return -1;
}

void GridMaxFlow::InitTrees() {
  queue_head_ = queue_size_ = 0;
  orphans_.clear();
  for (int p : changed_) marked_[p] = 0;
  changed_.clear();
  time_ = 0;
  PushShortPaths();
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const int p = Index(x, y);
      active_[p] = 0;
      ts_[p] = 0;
      dist_[p] = 1;
      if (tr_[p] == 0.0f) {
        tree_[p] = kFree;
        parent_[p] = kNone;
        continue;
      }
      tree_[p] = tr_[p] > 0.0f ? kSourceTree : kSinkTree;
      parent_[p] = kTerminal;
    }
  }
  // Only the roots on their tree's frontier grow: one with a residual edge to a node outside
  // its tree. A root surrounded by its own tree has nothing to find, and should a neighbour
  // leave the tree later, adoption activates it then.
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const int p = Index(x, y);
      if (tree_[p] == kFree) continue;
      const bool source = tree_[p] == kSourceTree;
      const size_t p8 = static_cast<size_t>(p) * 8;
      for (int d = 0; d < 8; ++d) {
        const int q = p + offset_[d];
        const float residual = source ? cap_[p8 + d] : cap_[static_cast<size_t>(q) * 8 + 7 - d];
        if (residual > 0.0f && tree_[q] != tree_[p]) {
          Activate(p);
          break;
        }
      }
    }
  }
}

// Augments every path source -> p -> q -> sink of one n-link before the trees are grown: on
// an image most of the flow crosses between neighbours of opposite terminal excess, and
// pushing it here costs one pass instead of a tree search and adoption per path.
void GridMaxFlow::PushShortPaths() {
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const int p = Index(x, y);
      float excess = tr_[p];
      if (excess <= 0.0f) continue;
      const size_t p8 = static_cast<size_t>(p) * 8;
      for (int d = 0; d < 8 && excess > 0.0f; ++d) {
        const int q = p + offset_[d];
        const float cap = cap_[p8 + d];
        if (tr_[q] >= 0.0f || cap <= 0.0f) continue;
        const float b = std::min(excess, std::min(cap, -tr_[q]));
        cap_[p8 + d] = cap - b;
        cap_[static_cast<size_t>(q) * 8 + 7 - d] += b;
        tr_[q] += b;
        excess -= b;
        flow_ += b;
      }
      tr_[p] = excess;
    }
  }
}

// p gets a terminal parent in `tree`. Leaving its old tree orphans its children there. A
// node new to `tree` is activated, and so are its neighbours in either tree: a passive
// neighbour may now have a residual edge into the other tree (or, should p be freed later,
// into a free node) that only its own growth would find.
void GridMaxFlow::AttachToTerminal(int p, uint8_t tree) {
  if (tree_[p] != tree) {
    for (int d = 0; d < 8; ++d) {
      const int q = p + offset_[d];
      if (tree_[q] == kFree) continue;
      if (tree_[q] == tree_[p] && parent_[q] == 7 - d) {
        parent_[q] = kOrphan;
        orphans_.push_back(q);
      }
      Activate(q);
    }
    tree_[p] = tree;
    Activate(p);
  }
  parent_[p] = kTerminal;
  ts_[p] = time_;
  dist_[p] = 1;
}

// Re-attaches the nodes whose terminal residual changed since the last completed Solve():
// a source (sink) residual makes the node a child of the source (sink); a node whose terminal
// link was its tree's root and has no residual left becomes an orphan. The rest of the trees
// stay valid, so growth starts only from the re-attached nodes and the adopted orphans.
void GridMaxFlow::ReuseTrees() {
  queue_head_ = queue_size_ = 0;
  ++time_;
  for (int p : changed_) {
    marked_[p] = 0;
    if (tr_[p] > 0.0f) {
      AttachToTerminal(p, kSourceTree);
    } else if (tr_[p] < 0.0f) {
      AttachToTerminal(p, kSinkTree);
    } else if (parent_[p] == kTerminal) {
      parent_[p] = kOrphan;
      orphans_.push_back(p);
    }
  }
  changed_.clear();
  Adopt();
}

bool GridMaxFlow::Solve(const CancelToken& cancel) {
  // A token already cancelled stops before any work (the residual is left as it was).
  if (cancel.cancelled()) return false;
  if (trees_valid_) {
    ReuseTrees();
  } else {
    InitTrees();
  }
  trees_valid_ = false;
  int p = -1;
  unsigned steps = 0;
  while (true) {
    if (p < 0 || tree_[p] == kFree) {
      p = NextActive();
      if (p < 0) break;
    }
    if ((++steps & 1023u) == 0 && cancel.cancelled()) return false;
    int s = 0, d = 0;
    if (!Grow(p, &s, &d)) {
      p = -1;
      continue;
    }
    ++time_;
    Augment(s, d);
    Adopt();
  }
  trees_valid_ = true;
  return true;
}

// The hot loops below read the arrays through local pointers: their uint8_t stores may alias
// anything, so through the members every store would reload every vector's data pointer.

// Grows the tree of p by one layer; on meeting the other tree returns the joining edge as
// (source-tree node s, direction d from s to the sink-tree node).
bool GridMaxFlow::Grow(int p, int* s, int* d_out) {
  return tree_[p] == kSourceTree ? GrowTree<true>(p, s, d_out) : GrowTree<false>(p, s, d_out);
}

template <bool kSource>
bool GridMaxFlow::GrowTree(int p, int* s, int* d_out) {
  const float* const cap = cap_.data();
  uint8_t* const tree = tree_.data();
  int8_t* const parent = parent_.data();
  int* const ts = ts_.data();
  int* const dist = dist_.data();
  const uint8_t mine = kSource ? kSourceTree : kSinkTree;
  const size_t p8 = static_cast<size_t>(p) * 8;
  for (int d = 0; d < 8; ++d) {
    const int q = p + offset_[d];
    const float residual = kSource ? cap[p8 + d] : cap[static_cast<size_t>(q) * 8 + 7 - d];
    if (residual <= 0.0f) continue;
    const uint8_t tq = tree[q];
    if (tq == kFree) {
      tree[q] = mine;
      parent[q] = static_cast<int8_t>(7 - d);
      ts[q] = ts[p];
      dist[q] = dist[p] + 1;
      Activate(q);
    } else if (tq != mine) {
      *s = kSource ? p : q;
      *d_out = kSource ? d : 7 - d;
      return true;
    } else if (ts[q] <= ts[p] && dist[q] > dist[p]) {
      parent[q] = static_cast<int8_t>(7 - d);
      ts[q] = ts[p];
      dist[q] = dist[p] + 1;
    }
  }
  return false;
}

double GridMaxFlow::Bottleneck(int s, int d) const {
  const float* const cap = cap_.data();
  const int8_t* const parent = parent_.data();
  float b = cap[static_cast<size_t>(s) * 8 + d];
  int p = s;
  for (int pd = parent[p]; pd != kTerminal; pd = parent[p]) {
    const int q = p + offset_[pd];
    b = std::min(b, cap[static_cast<size_t>(q) * 8 + 7 - pd]);
    p = q;
  }
  b = std::min(b, tr_[p]);
  p = s + offset_[d];
  for (int pd = parent[p]; pd != kTerminal; pd = parent[p]) {
    b = std::min(b, cap[static_cast<size_t>(p) * 8 + pd]);
    p += offset_[pd];
  }
  return std::min(b, -tr_[p]);
}

void GridMaxFlow::Augment(int s, int d) {
  float* const cap = cap_.data();
  float* const tr = tr_.data();
  int8_t* const parent = parent_.data();
  const float b = static_cast<float>(Bottleneck(s, d));
  const int t = s + offset_[d];
  cap[static_cast<size_t>(s) * 8 + d] -= b;
  cap[static_cast<size_t>(t) * 8 + 7 - d] += b;
  int p = s;
  for (int pd = parent[p]; pd != kTerminal; pd = parent[p]) {
    const int q = p + offset_[pd];
    float& forward = cap[static_cast<size_t>(q) * 8 + 7 - pd];
    forward -= b;
    cap[static_cast<size_t>(p) * 8 + pd] += b;
    if (forward == 0.0f) {
      parent[p] = kOrphan;
      orphans_.push_back(p);
    }
    p = q;
  }
  tr[p] -= b;
  if (tr[p] == 0.0f) {
    parent[p] = kOrphan;
    orphans_.push_back(p);
  }
  p = t;
  for (int pd = parent[p]; pd != kTerminal; pd = parent[p]) {
    const int q = p + offset_[pd];
    float& forward = cap[static_cast<size_t>(p) * 8 + pd];
    forward -= b;
    cap[static_cast<size_t>(q) * 8 + 7 - pd] += b;
    if (forward == 0.0f) {
      parent[p] = kOrphan;
      orphans_.push_back(p);
    }
    p = q;
  }
  tr[p] += b;
  if (tr[p] == 0.0f) {
    parent[p] = kOrphan;
    orphans_.push_back(p);
  }
  flow_ += b;
}

void GridMaxFlow::Adopt() {
  for (size_t k = 0; k < orphans_.size(); ++k) {
    const int p = orphans_[k];
    if (parent_[p] != kOrphan) continue;  // re-attached to a terminal meanwhile
    if (tree_[p] == kSourceTree) {
      AdoptOrphan<true>(p);
    } else {
      AdoptOrphan<false>(p);
    }
  }
  orphans_.clear();
}

// Length of q's path to its terminal, or INT_MAX if it runs through an orphan. Caches the
// distances found on the path under the current time stamp (BK's heuristic).
int GridMaxFlow::OriginDistance(int q) {
  const int8_t* const parent = parent_.data();
  int* const ts = ts_.data();
  int* const dist = dist_.data();
  const int now = time_;
  int d = 0;
  for (int r = q;;) {
    if (ts[r] == now) {
      d += dist[r];
      break;
    }
    const int pd = parent[r];
    if (pd == kTerminal) {
      ts[r] = now;
      dist[r] = 1;
      d += 1;
      break;
    }
    if (pd == kOrphan || pd == kNone) return INT_MAX;
    ++d;
    r += offset_[pd];
  }
  int dd = d;
  for (int r = q; ts[r] != now; r += offset_[parent[r]]) {
    ts[r] = now;
    dist[r] = dd--;
  }
  return d;
}

// An orphan of the source (kSource) or sink tree: the neighbour in its tree, joined by a
// residual edge towards p's side, nearest its terminal becomes its parent; without one, p is
// freed, its children orphaned and its tree's neighbours that could reach it activated.
template <bool kSource>
void GridMaxFlow::AdoptOrphan(int p) {
  const float* const cap = cap_.data();
  uint8_t* const tree = tree_.data();
  int8_t* const parent = parent_.data();
  const uint8_t mine = kSource ? kSourceTree : kSinkTree;
  const size_t p8 = static_cast<size_t>(p) * 8;
  int best_d = kNone;
  int best = INT_MAX;
  for (int d = 0; d < 8; ++d) {
    const int q = p + offset_[d];
    const float residual = kSource ? cap[static_cast<size_t>(q) * 8 + 7 - d] : cap[p8 + d];
    if (tree[q] != mine || residual <= 0.0f) continue;
    const int dist = OriginDistance(q);
    if (dist < best) {
      best = dist;
      best_d = d;
    }
  }
  if (best_d != kNone) {
    parent[p] = static_cast<int8_t>(best_d);
    ts_[p] = time_;
    dist_[p] = best + 1;
    return;
  }
  for (int d = 0; d < 8; ++d) {
    const int q = p + offset_[d];
    if (tree[q] != mine) continue;
    const float residual = kSource ? cap[static_cast<size_t>(q) * 8 + 7 - d] : cap[p8 + d];
    if (residual > 0.0f) Activate(q);
    if (parent[q] == 7 - d) {
      parent[q] = kOrphan;
      orphans_.push_back(q);
    }
  }
  tree[p] = kFree;
  parent[p] = kNone;
}

}  // namespace tandem::perception::internal
