#pragma once
/**
 * @file Boykov-Kolmogorov max-flow specialised to an 8-connected pixel grid, with flow reuse
 * when terminal capacities change (Kohli and Torr's dynamic graph cuts).
 */

#include <algorithm>
#include <cstdint>
#include <vector>

#include "common/cancel.h"

namespace tandem::perception::internal {

/**
 * Max-flow / min-cut on a width x height grid whose nodes are pixels, each linked to its 8
 * neighbours and to the two terminals (source = foreground, sink = background).
 *
 * Edges live in fixed arrays (8 residual capacities per node on a grid padded by one dead
 * node on every side), so building a graph allocates nothing after the first time and the
 * solver never follows pointers. Solve() can be called again after SetTerminal() changes:
 * the residual graph and the search trees are kept (Kohli-Torr; Kolmogorov's tree reuse),
 * only the nodes whose terminal capacity changed are re-attached, and only the new flow is
 * pushed, so a re-solve after a stroke costs about the work near the changed pixels.
 * Not thread-safe; one instance per graph.
 */
class GridMaxFlow {
 public:
  /** Neighbour directions 0..7: (-1,-1) (0,-1) (1,-1) (-1,0) (1,0) (-1,1) (0,1) (1,1). The
   * reverse of d is 7 - d. */
  static constexpr int kDx[8] = {-1, 0, 1, -1, 1, -1, 0, 1};
  static constexpr int kDy[8] = {-1, -1, -1, 0, 0, 1, 1, 1};

  /** Sets the grid size and clears every capacity and all flow. Reuses the buffers. */
  void Reset(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }

  /**
   * Capacity of the edge from (x, y) to its neighbour in direction d, and of the edge back.
   * Only before the first Solve() after Reset(). The neighbour must be inside the grid.
   */
  void SetEdge(int x, int y, int d, float cap, float reverse_cap);
  /**
   * Every n-link at once, symmetric: `weights` holds 4 per node in row-major order, the
   * capacity both ways to its neighbours in directions 4..7; those leaving the grid must be 0.
   * Only before the first Solve() after Reset().
   */
  void SetForwardEdges(const float* weights);
  /**
   * Sets the terminal capacities of (x, y): source->node and node->sink, both >= 0. May be
   * called between Solve() calls; the residual is adjusted (Kohli-Torr), the flow kept.
   */
  void SetTerminal(int x, int y, float source_cap, float sink_cap) {
    const int p = Index(x, y);
    const float net = source_cap - sink_cap;
    const float direct = std::min(source_cap, sink_cap);
    // Kohli-Torr: changing both terminal capacities by the same amount shifts the energy by a
    // constant, so only the net change touches the residual and the pushed flow stays valid.
    tr_[p] += net - net_[p];
    flow_ += direct - direct_[p];
    if (trees_valid_ && net != net_[p] && !marked_[p]) {
      marked_[p] = 1;
      changed_.push_back(p);
    }
    net_[p] = net;
    direct_[p] = direct;
  }

  /** Pushes the max-flow. Returns false if `cancel` fired (the residual stays consistent). */
  bool Solve(const CancelToken& cancel);
  /** After Solve(): true if (x, y) is on the source (foreground) side of the minimum cut. */
  bool IsSource(int x, int y) const { return tree_[Index(x, y)] == kSourceTree; }
  /** Total flow pushed, including terminal flow cancelled directly at the nodes. */
  double flow() const { return flow_; }

  /** Read access for benchmarks comparing solvers on the same graph. */
  float edge_cap(int x, int y, int d) const { return cap_[Index(x, y) * 8 + d]; }
  float terminal_net(int x, int y) const { return net_[Index(x, y)]; }

 private:
  static constexpr uint8_t kFree = 0, kSourceTree = 1, kSinkTree = 2;
  static constexpr int8_t kNone = -1, kTerminal = 8, kOrphan = 9;

  int Index(int x, int y) const { return (y + 1) * stride_ + x + 1; }
  void InitTrees();
  void PushShortPaths();
  void ReuseTrees();
  void AttachToTerminal(int p, uint8_t tree);
  void Activate(int p);
  int NextActive();
  bool Grow(int p, int* s, int* d_out);
  template <bool kSource>
  bool GrowTree(int p, int* s, int* d_out);
  void Augment(int s, int d);
  double Bottleneck(int s, int d) const;
  void Adopt();
  template <bool kSource>
  void AdoptOrphan(int p);
  int OriginDistance(int p);

  int width_ = 0, height_ = 0, stride_ = 0;
  int offset_[8] = {};
  std::vector<float> cap_;     // residual n-link capacities, 8 per padded node
  std::vector<float> tr_;      // residual terminal capacity: > 0 from source, < 0 to sink
  std::vector<float> net_;     // source_cap - sink_cap as last set
  std::vector<float> direct_;  // min(source_cap, sink_cap) as last set
  std::vector<uint8_t> tree_;
  std::vector<int8_t> parent_;  // direction to the parent, or kNone/kTerminal/kOrphan
  std::vector<int> ts_, dist_;
  std::vector<uint8_t> active_;
  std::vector<int> queue_;  // ring buffer of active nodes
  size_t queue_head_ = 0, queue_size_ = 0;
  std::vector<int> orphans_;
  int time_ = 0;
  double flow_ = 0.0;
  // After a completed Solve(): the trees are valid for the residual graph, and the nodes whose
  // terminal residual changed since are listed in changed_ (marked_ keeps the list unique).
  bool trees_valid_ = false;
  std::vector<int> changed_;
  std::vector<uint8_t> marked_;
};

}  // namespace tandem::perception::internal
