// Unit tests of the fragment kernel: components of the intact-bond graph, sizes, classes.
#include <gtest/gtest.h>
#include <cmath>
#include <utility>
#include <vector>
#include "fragment_graph_kernel.h"

using namespace SlakingDEM;

typedef std::vector<std::pair<int, int> > Edges;

static std::vector<double> ids(int n, int first_id)
{
  std::vector<double> labels(n);
  for (int i = 0; i < n; i++) labels[i] = first_id + i;
  return labels;
}

TEST(FragmentGraph, ChainIsOneFragmentLabelledByItsLowestId)
{
  Edges chain;
  for (int i = 0; i < 9; i++) chain.push_back(std::make_pair(i, i + 1));
  std::vector<double> labels = ids(10, 1);
  labels[4] = 0.5;  // any label, not only the first node's, may be the lowest
  EXPECT_EQ(lower_to_component_minimum(chain, labels), 9);
  for (int i = 0; i < 10; i++) EXPECT_EQ(labels[i], 0.5);
}

TEST(FragmentGraph, TwoBlocksAreTwoFragments)
{
  // Two 3 x 3 lattices, 4-connected inside, no bond between them.
  Edges edges;
  for (int block = 0; block < 2; block++)
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) {
        const int n = block * 9 + 3 * r + c;
        if (c < 2) edges.push_back(std::make_pair(n, n + 1));
        if (r < 2) edges.push_back(std::make_pair(n, n + 3));
      }
  std::vector<double> labels = ids(18, 1);
  lower_to_component_minimum(edges, labels);
  for (int i = 0; i < 9; i++) EXPECT_EQ(labels[i], 1.);
  for (int i = 9; i < 18; i++) EXPECT_EQ(labels[i], 10.);
}

TEST(FragmentGraph, RingCutOnceStaysWholeCutTwiceSplits)
{
  const int n = 12;
  Edges ring;
  for (int i = 0; i < n; i++) ring.push_back(std::make_pair(i, (i + 1) % n));
  Edges cut_once(ring.begin() + 1, ring.end());  // bond 0-1 broken
  std::vector<double> labels = ids(n, 1);
  lower_to_component_minimum(cut_once, labels);
  for (int i = 0; i < n; i++) EXPECT_EQ(labels[i], 1.);
  Edges cut_twice(ring.begin() + 1, ring.end());
  cut_twice.erase(cut_twice.begin() + 5);  // bond 6-7 broken too: nodes 1..6 and 7..11,0
  labels = ids(n, 1);
  lower_to_component_minimum(cut_twice, labels);
  for (int i = 1; i <= 6; i++) EXPECT_EQ(labels[i], 2.);
  for (int i = 7; i < n; i++) EXPECT_EQ(labels[i], 1.);
  EXPECT_EQ(labels[0], 1.);
}

TEST(FragmentGraph, NodesOutsideTheGroupKeepTheirLabelAndDoNotConnect)
{
  // 0-1-2 bonded, node 1 outside the group: 0 and 2 are two fragments.
  Edges edges;
  edges.push_back(std::make_pair(0, 1));
  edges.push_back(std::make_pair(1, 2));
  std::vector<double> labels;
  labels.push_back(5.);
  labels.push_back(-1.);
  labels.push_back(7.);
  EXPECT_EQ(lower_to_component_minimum(edges, labels), 0);
  EXPECT_EQ(labels[0], 5.);
  EXPECT_EQ(labels[1], -1.);
  EXPECT_EQ(labels[2], 7.);
}

// A chain of 8 atoms (IDs 1..8) split between two ranks: rank A owns IDs 5..8 and holds
// a ghost copy of ID 4, rank B owns 1..4 and a ghost of ID 5; the bond 4-5 is seen by
// both. Exchanging labels (ghost -> owner by minimum, then owner -> ghost) between local
// passes, as compute fragments does over MPI, must give every atom label 1.
TEST(FragmentGraph, TwoRankExchangeConvergesToTheGlobalMinimum)
{
  Edges a_edges, b_edges;
  // rank A: locals 0..3 = IDs 5..8, ghost 4 = ID 4
  for (int i = 0; i < 3; i++) a_edges.push_back(std::make_pair(i, i + 1));
  a_edges.push_back(std::make_pair(0, 4));
  // rank B: locals 0..3 = IDs 1..4, ghost 4 = ID 5
  for (int i = 0; i < 3; i++) b_edges.push_back(std::make_pair(i, i + 1));
  b_edges.push_back(std::make_pair(3, 4));
  std::vector<double> a = ids(4, 5), b = ids(4, 1);
  a.push_back(4.);
  b.push_back(5.);
  int passes = 0;
  for (;;) {
    const std::vector<double> a_before(a.begin(), a.begin() + 4), b_before(b.begin(), b.begin() + 4);
    lower_to_component_minimum(a_edges, a);
    lower_to_component_minimum(b_edges, b);
    // reverse: ghost ID 4 on A -> owner on B (local 3); ghost ID 5 on B -> owner on A (local 0)
    b[3] = std::min(b[3], a[4]);
    a[0] = std::min(a[0], b[4]);
    // forward: owners -> ghosts
    a[4] = b[3];
    b[4] = a[0];
    passes++;
    const bool changed = std::vector<double>(a.begin(), a.begin() + 4) != a_before ||
                         std::vector<double>(b.begin(), b.begin() + 4) != b_before;
    if (!changed) break;
    ASSERT_LT(passes, 10);
  }
  for (int i = 0; i < 5; i++) {
    EXPECT_EQ(a[i], 1.);
    EXPECT_EQ(b[i], 1.);
  }
}

TEST(FragmentGraph, EquivalentDiameterOfDisksAndSpheres)
{
  // Four 1 mm disks have the area of one 2 mm disk; eight 1 mm spheres the volume of a 2 mm one.
  const double r = 0.5e-3;
  EXPECT_NEAR(equivalent_diameter(4 * particle_volume(r, 2), 2), 2e-3, 1e-15);
  EXPECT_NEAR(equivalent_diameter(8 * particle_volume(r, 3), 3), 2e-3, 1e-15);
  EXPECT_NEAR(equivalent_diameter(particle_volume(r, 3), 3), 1e-3, 1e-15);
}

TEST(FragmentGraph, ClassEdgesMustBePositiveAndStrictlyIncreasing)
{
  std::vector<double> edges;
  EXPECT_EQ(first_invalid_class_edge(edges), -1);
  edges.push_back(1e-3);
  edges.push_back(2e-3);
  edges.push_back(5e-3);
  EXPECT_EQ(first_invalid_class_edge(edges), -1);
  edges[2] = 2e-3;
  EXPECT_EQ(first_invalid_class_edge(edges), 2);
  edges[2] = 1.5e-3;
  EXPECT_EQ(first_invalid_class_edge(edges), 2);
  edges[0] = 0.;
  EXPECT_EQ(first_invalid_class_edge(edges), 0);
}

TEST(FragmentGraph, SizeClassesIncludeTheLowerEdge)
{
  std::vector<double> edges;
  edges.push_back(1.);
  edges.push_back(2.);
  EXPECT_EQ(size_class(0.5, edges), 0);
  EXPECT_EQ(size_class(1.0, edges), 1);
  EXPECT_EQ(size_class(1.9, edges), 1);
  EXPECT_EQ(size_class(2.0, edges), 2);
  EXPECT_EQ(size_class(9.0, edges), 2);
}

TEST(FragmentGraph, StatisticsMergeRankPiecesAndSplitMassByClass)
{
  // Fragment 1: 4 unit disks (2 ranks hold 3 + 1), fragment 7: 1 disk, fragment 9: 1 disk.
  const double r = 0.5e-3, v = particle_volume(r, 2), m = 2600. * v;
  std::vector<FragmentPiece> pieces;
  FragmentPiece p1 = {1., 3 * m, 3 * v, 3.}, p1b = {1., m, v, 1.};
  FragmentPiece p7 = {7., m, v, 1.}, p9 = {9., m, v, 1.};
  pieces.push_back(p7);
  pieces.push_back(p1);
  pieces.push_back(p9);
  pieces.push_back(p1b);
  const std::vector<FragmentPiece> frags = merge_pieces(pieces);
  ASSERT_EQ(frags.size(), 3u);
  EXPECT_EQ(frags[0].label, 1.);
  EXPECT_EQ(frags[0].atoms, 4.);
  std::vector<double> edges;
  edges.push_back(1.5e-3);  // the 2 mm fragment is above, the lone disks below
  const FragmentStatistics s = fragment_statistics(frags, edges, 2);
  EXPECT_EQ(s.count, 3.);
  EXPECT_EQ(s.atoms, 6.);
  EXPECT_NEAR(s.largest_mass_fraction, 4. / 6., 1e-14);
  EXPECT_NEAR(s.largest_diameter, 2e-3, 1e-15);
  ASSERT_EQ(s.class_mass_fraction.size(), 2u);
  EXPECT_NEAR(s.class_mass_fraction[0], 2. / 6., 1e-14);
  EXPECT_NEAR(s.class_mass_fraction[1], 4. / 6., 1e-14);
  ASSERT_TRUE(find_fragment(frags, 7.) != NULL);
  EXPECT_EQ(find_fragment(frags, 7.)->atoms, 1.);
  EXPECT_TRUE(find_fragment(frags, 8.) == NULL);
}
