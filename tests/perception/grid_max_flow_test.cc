#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "perception/internal_grid_max_flow.h"

namespace tandem::perception::internal {
namespace {

using G = GridMaxFlow;

TEST(GridMaxFlow, TwoNodesHandChecked) {
  // a: source 5, sink 1; b: source 0, sink 3; a->b 2, b->a 0.
  // Direct terminal flow 1 at a; then s->a->b->t carries min(4, 2, 3) = 2: max-flow 3, and the
  // cut separates a (source side) from b.
  G g;
  g.Reset(2, 1);
  g.SetEdge(0, 0, 4, 2.0f, 0.0f);
  g.SetTerminal(0, 0, 5.0f, 1.0f);
  g.SetTerminal(1, 0, 0.0f, 3.0f);
  ASSERT_TRUE(g.Solve({}));
  EXPECT_DOUBLE_EQ(g.flow(), 3.0);
  EXPECT_TRUE(g.IsSource(0, 0));
  EXPECT_FALSE(g.IsSource(1, 0));
}

struct Caps {
  int w = 3, h = 3;
  std::vector<float> src, snk;
  std::vector<float> edge;  // 8 per node, 0 where the neighbour is outside
};

Caps RandomCaps(std::mt19937* rng, int w, int h) {
  std::uniform_real_distribution<float> u(0.0f, 10.0f);
  Caps c;
  c.w = w;
  c.h = h;
  c.src.resize(w * h);
  c.snk.resize(w * h);
  c.edge.assign(8 * w * h, 0.0f);
  for (int i = 0; i < w * h; ++i) {
    c.src[i] = u(*rng) < 5.0f ? u(*rng) : 0.0f;
    c.snk[i] = u(*rng) < 5.0f ? u(*rng) : 0.0f;
    for (int d = 0; d < 8; ++d) {
      const int x = i % w + G::kDx[d], y = i / w + G::kDy[d];
      if (x >= 0 && y >= 0 && x < w && y < h) c.edge[8 * i + d] = u(*rng);
    }
  }
  return c;
}

// Cost of the cut that puts the nodes with bit i of `mask` set on the source side.
double CutCost(const Caps& c, unsigned mask) {
  double cost = 0.0;
  for (int i = 0; i < c.w * c.h; ++i) {
    const bool s = (mask >> i) & 1u;
    cost += s ? c.snk[i] : c.src[i];
    for (int d = 0; d < 8; ++d) {
      const int x = i % c.w + G::kDx[d], y = i / c.w + G::kDy[d];
      if (x < 0 || y < 0 || x >= c.w || y >= c.h) continue;
      if (s && !((mask >> (y * c.w + x)) & 1u)) cost += c.edge[8 * i + d];
    }
  }
  return cost;
}

double BruteForceMinCut(const Caps& c) {
  double best = 1e30;
  for (unsigned m = 0; m < (1u << (c.w * c.h)); ++m) best = std::min(best, CutCost(c, m));
  return best;
}

unsigned SolverCut(const G& g, const Caps& c) {
  unsigned m = 0;
  for (int i = 0; i < c.w * c.h; ++i) m |= g.IsSource(i % c.w, i / c.w) ? (1u << i) : 0u;
  return m;
}

void Load(const Caps& c, G* g, bool edges) {
  if (edges) {
    g->Reset(c.w, c.h);
    for (int i = 0; i < c.w * c.h; ++i) {
      for (int d = 4; d < 8; ++d) {
        const int x = i % c.w + G::kDx[d], y = i / c.w + G::kDy[d];
        if (x < 0 || y < 0 || x >= c.w || y >= c.h) continue;
        g->SetEdge(i % c.w, i / c.w, d, c.edge[8 * i + d], c.edge[8 * (y * c.w + x) + 7 - d]);
      }
    }
  }
  for (int i = 0; i < c.w * c.h; ++i) g->SetTerminal(i % c.w, i / c.w, c.src[i], c.snk[i]);
}

TEST(GridMaxFlow, MinimumCutMatchesBruteForce) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const Caps c = RandomCaps(&rng, trial % 2 ? 4 : 3, 3);
    G g;
    Load(c, &g, true);
    ASSERT_TRUE(g.Solve({}));
    const double best = BruteForceMinCut(c);
    EXPECT_NEAR(CutCost(c, SolverCut(g, c)), best, 1e-3 * (1.0 + best)) << "trial " << trial;
    EXPECT_NEAR(g.flow(), best, 1e-3 * (1.0 + best)) << "max-flow = min-cut, trial " << trial;
  }
}

TEST(GridMaxFlow, ReusedFlowAfterTerminalChangesGivesTheNewMinimumCut) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    Caps c = RandomCaps(&rng, 4, 3);
    G g;
    Load(c, &g, true);
    ASSERT_TRUE(g.Solve({}));
    // New terminal capacities (as a new stroke or new models would give), same n-links.
    const Caps other = RandomCaps(&rng, 4, 3);
    c.src = other.src;
    c.snk = other.snk;
    Load(c, &g, false);
    ASSERT_TRUE(g.Solve({}));
    const double best = BruteForceMinCut(c);
    EXPECT_NEAR(CutCost(c, SolverCut(g, c)), best, 1e-3 * (1.0 + best)) << "trial " << trial;
  }
}

TEST(GridMaxFlow, ReusedTreesAfterAFewTerminalChangesGiveTheNewMinimumCut) {
  // Strokes change a few terminal links at a time; the kept search trees must still give
  // the minimum cut after each of a series of such changes.
  std::mt19937 rng(23);
  std::uniform_int_distribution<int> node(0, 15);
  std::uniform_real_distribution<float> u(0.0f, 10.0f);
  for (int trial = 0; trial < 30; ++trial) {
    Caps c = RandomCaps(&rng, 4, 4);
    G g;
    Load(c, &g, true);
    ASSERT_TRUE(g.Solve({}));
    for (int step = 0; step < 6; ++step) {
      for (int k = 0; k < 3; ++k) {
        const int i = node(rng);
        const int kind = static_cast<int>(u(rng)) % 3;  // source only, sink only, or none
        c.src[i] = kind == 0 ? u(rng) : 0.0f;
        c.snk[i] = kind == 1 ? u(rng) : 0.0f;
        g.SetTerminal(i % c.w, i / c.w, c.src[i], c.snk[i]);
      }
      ASSERT_TRUE(g.Solve({}));
      const double best = BruteForceMinCut(c);
      EXPECT_NEAR(CutCost(c, SolverCut(g, c)), best, 1e-3 * (1.0 + best))
          << "trial " << trial << " step " << step;
    }
  }
}

TEST(GridMaxFlow, CancelledTokenStopsALargeSolve) {
  G g;
  g.Reset(200, 200);
  for (int y = 0; y < 200; ++y) {
    for (int x = 0; x < 200; ++x) {
      if (x + 1 < 200) g.SetEdge(x, y, 4, 1.0f, 1.0f);
      if (y + 1 < 200) g.SetEdge(x, y, 6, 1.0f, 1.0f);
      g.SetTerminal(x, y, x < 100 ? 3.0f : 0.0f, x < 100 ? 0.0f : 3.0f);
    }
  }
  const CancelToken token = CancelToken::Make();
  token.Cancel();
  EXPECT_FALSE(g.Solve(token));
  EXPECT_TRUE(g.Solve({}));  // the residual graph stays consistent: solving again completes
  EXPECT_NEAR(g.flow(), 200.0, 1e-3);  // 200 rows, each cut once between x = 99 and 100
}

}  // namespace
}  // namespace tandem::perception::internal
