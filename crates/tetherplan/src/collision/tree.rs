//! A bounding-sphere tree over the shapes of one link, so that a link cut into hundreds of
//! convex pieces (a concave mesh: `pieces`) is tested against another shape, a capsule or a
//! box through the few pieces near it instead of all of them.
//!
//! Each node's sphere holds the bounding spheres of all the shapes under it (grown against
//! rounding), so a node whose sphere misses a query misses every shape's sphere below it: the
//! traversals only skip shapes whose own sphere test would have rejected them, and give the
//! same verdicts as testing every shape (or every pair of shapes) in turn.

use crate::math::{Iso3, Point3};
use parry3d_f64::bounding_volume::{BoundingSphere, BoundingVolume};

/// Most shapes in one leaf.
const LEAF_SIZE: usize = 2;

/// Room of the traversals' stacks: the median split keeps a tree of n shapes within
/// log2(n) + 1 levels, and a pair traversal holds at most one node pair per level of both
/// trees, so 64 holds trees of up to 2^30 shapes.
const STACK: usize = 64;

/// A tree over the bounding spheres of a link's shapes, in the link frame.
#[derive(Debug, Clone)]
pub(super) struct ShapeTree {
    /// The nodes, root first.
    nodes: Vec<Node>,
    /// Shape indices, each leaf holding a range of them.
    order: Vec<usize>,
}

#[derive(Debug, Clone)]
struct Node {
    centre: Point3,
    radius: f64,
    /// For a leaf, its range in [`ShapeTree::order`]; for an inner node, its two children.
    kind: NodeKind,
}

#[derive(Debug, Clone, Copy)]
enum NodeKind {
    Leaf { start: usize, end: usize },
    Inner { left: usize, right: usize },
}

impl ShapeTree {
    /// The tree over shapes with bounding spheres `spheres` (`(centre, radius)` in the link
    /// frame), shape `i` being `spheres[i]`. Empty when there are no shapes.
    pub(super) fn new(spheres: &[(Point3, f64)]) -> Self {
        let mut tree = ShapeTree {
            nodes: Vec::new(),
            order: (0..spheres.len()).collect(),
        };
        if !spheres.is_empty() {
            tree.build(spheres, 0, spheres.len());
        }
        tree
    }

    /// Builds the node over `order[start..end]` and returns its index.
    fn build(&mut self, spheres: &[(Point3, f64)], start: usize, end: usize) -> usize {
        let items = &mut self.order[start..end];
        let mut bound = BoundingSphere::new(spheres[items[0]].0, spheres[items[0]].1);
        for &i in &items[1..] {
            bound.merge(&BoundingSphere::new(spheres[i].0, spheres[i].1));
        }
        // Grown so that rounding in the merge never leaves a shape's sphere sticking out.
        let radius = bound.radius * (1.0 + 1e-9) + 1e-12;
        let index = self.nodes.len();
        self.nodes.push(Node {
            centre: bound.center,
            radius,
            kind: NodeKind::Leaf { start, end },
        });
        if items.len() <= LEAF_SIZE {
            return index;
        }
        // Split at the median along the axis where the centres spread most.
        let axis = (0..3)
            .max_by(|&a, &b| {
                let spread = |k: usize| {
                    let (lo, hi) = items.iter().fold((f64::MAX, f64::MIN), |(lo, hi), &i| {
                        (lo.min(spheres[i].0[k]), hi.max(spheres[i].0[k]))
                    });
                    hi - lo
                };
                spread(a).total_cmp(&spread(b))
            })
            .unwrap_or(0);
        items.sort_by(|&a, &b| spheres[a].0[axis].total_cmp(&spheres[b].0[axis]));
        let middle = start + items.len() / 2;
        let left = self.build(spheres, start, middle);
        let right = self.build(spheres, middle, end);
        self.nodes[index].kind = NodeKind::Inner { left, right };
        index
    }

    /// Whether `hit(i)` holds for some shape `i` under a node whose world sphere (the tree
    /// placed at `pose`) passes `near(centre, radius)`; stops at the first hit. `near` must
    /// hold for a node whenever it holds for a sphere inside the node's. The root is not
    /// tested: callers test the link's own bounding sphere first.
    #[inline]
    pub(super) fn any_near(
        &self,
        pose: &Iso3,
        near: impl Fn(&Point3, f64) -> bool,
        mut hit: impl FnMut(usize) -> bool,
    ) -> bool {
        match self.nodes.first().map(|root| root.kind) {
            None => return false,
            Some(NodeKind::Leaf { start, end }) => {
                return self.order[start..end].iter().any(|&i| hit(i))
            }
            Some(NodeKind::Inner { .. }) => {}
        }
        let mut stack = [0usize; STACK];
        let mut top = usize::from(!self.nodes.is_empty());
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top]];
            if stack[top] != 0 && !near(&(pose * node.centre), node.radius) {
                continue;
            }
            match node.kind {
                NodeKind::Leaf { start, end } => {
                    if self.order[start..end].iter().any(|&i| hit(i)) {
                        return true;
                    }
                }
                NodeKind::Inner { left, right } => {
                    stack[top] = right;
                    stack[top + 1] = left;
                    top += 2;
                }
            }
        }
        false
    }

    /// Whether `hit(i, j)` holds for some shape `i` of this tree at `pose` and `j` of `other`
    /// at `other_pose` under two nodes whose world spheres overlap; stops at the first hit.
    /// The roots' pair is not tested: callers test the links' own bounding spheres first.
    #[inline]
    pub(super) fn any_pair(
        &self,
        pose: &Iso3,
        other: &ShapeTree,
        other_pose: &Iso3,
        hit: impl FnMut(usize, usize) -> bool,
    ) -> bool {
        self.any_pair_placed(
            |n| pose * self.centre(n),
            other,
            |n| other_pose * other.centre(n),
            hit,
        )
    }

    /// The centre of node `n`'s sphere, in the link frame.
    #[inline]
    pub(super) fn centre(&self, n: usize) -> Point3 {
        self.nodes[n].centre
    }

    /// The world centres of the nodes' spheres, the tree placed at `pose`, by node index (for
    /// [`ShapeTree::any_pair_placed`]).
    pub(super) fn node_centres(&self, pose: &Iso3) -> Vec<Point3> {
        self.nodes.iter().map(|n| pose * n.centre).collect()
    }

    /// [`ShapeTree::any_pair`] with the world centre of each node given by `centre` (and
    /// `other_centre` for `other`'s nodes): a still tree's centres placed once.
    #[inline]
    pub(super) fn any_pair_placed(
        &self,
        centre: impl Fn(usize) -> Point3,
        other: &ShapeTree,
        other_centre: impl Fn(usize) -> Point3,
        mut hit: impl FnMut(usize, usize) -> bool,
    ) -> bool {
        let (Some(ra), Some(rb)) = (self.nodes.first(), other.nodes.first()) else {
            return false;
        };
        if let (NodeKind::Leaf { start, end }, NodeKind::Leaf { start: s, end: e }) =
            (ra.kind, rb.kind)
        {
            return self.order[start..end]
                .iter()
                .any(|&i| other.order[s..e].iter().any(|&j| hit(i, j)));
        }
        let mut stack = [(0usize, 0usize); STACK];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (a, b) = stack[top];
            let (na, nb) = (&self.nodes[a], &other.nodes[b]);
            let reach = na.radius + nb.radius;
            if (a, b) != (0, 0) && (centre(a) - other_centre(b)).norm_squared() > reach * reach {
                continue;
            }
            // Descend into the larger node (or the only inner one).
            let split_self = match (na.kind, nb.kind) {
                (NodeKind::Leaf { start, end }, NodeKind::Leaf { start: s, end: e }) => {
                    for &i in &self.order[start..end] {
                        if other.order[s..e].iter().any(|&j| hit(i, j)) {
                            return true;
                        }
                    }
                    continue;
                }
                (NodeKind::Inner { .. }, NodeKind::Leaf { .. }) => true,
                (NodeKind::Leaf { .. }, NodeKind::Inner { .. }) => false,
                (NodeKind::Inner { .. }, NodeKind::Inner { .. }) => na.radius >= nb.radius,
            };
            match (split_self, na.kind, nb.kind) {
                (true, NodeKind::Inner { left, right }, _) => {
                    stack[top] = (right, b);
                    stack[top + 1] = (left, b);
                }
                (_, _, NodeKind::Inner { left, right }) => {
                    stack[top] = (a, right);
                    stack[top + 1] = (a, left);
                }
                // Not reached: a node to split is an inner one.
                _ => continue,
            }
            top += 2;
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{UnitQuat, Vec3};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_spheres(rng: &mut ChaCha8Rng, n: usize) -> Vec<(Point3, f64)> {
        (0..n)
            .map(|_| {
                let c = Point3::new(
                    rng.random_range(-0.2..0.2),
                    rng.random_range(-0.1..0.1),
                    rng.random_range(-0.3..0.3),
                );
                (c, rng.random_range(0.001..0.05))
            })
            .collect()
    }

    fn random_pose(rng: &mut ChaCha8Rng) -> Iso3 {
        let t = Vec3::new(rng.random(), rng.random(), rng.random()) * 0.4;
        let axis = Vec3::new(rng.random(), rng.random(), rng.random()) * 3.0;
        Iso3::from_parts(t.into(), UnitQuat::from_scaled_axis(axis))
    }

    /// Every shape (and pair of shapes) whose own spheres meet the query is visited, for trees
    /// of 1 to 400 shapes, while most of the others are skipped.
    #[test]
    fn the_traversals_visit_every_shape_that_meets_the_query() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (mut skipped, mut total) = (0usize, 0usize);
        for n in [1, 2, 3, 7, 64, 400] {
            let (sa, sb) = (random_spheres(&mut rng, n), random_spheres(&mut rng, 30));
            let (ta, tb) = (ShapeTree::new(&sa), ShapeTree::new(&sb));
            for _ in 0..50 {
                let (pa, pb) = (random_pose(&mut rng), random_pose(&mut rng));
                let (q, r) = (pb * Point3::origin(), rng.random_range(0.01..0.1));
                let meets = |c: &Point3, radius: f64| (c - q).norm() <= radius + r;
                let mut visited = vec![false; n];
                assert!(!ta.any_near(&pa, meets, |i| {
                    visited[i] = true;
                    false
                }));
                for (i, (c, radius)) in sa.iter().enumerate() {
                    assert!(visited[i] || !meets(&(pa * c), *radius), "shape {i} of {n}");
                }
                let mut pairs = vec![false; n * sb.len()];
                assert!(!ta.any_pair(&pa, &tb, &pb, |i, j| {
                    pairs[i * sb.len() + j] = true;
                    false
                }));
                for (i, (ca, ra)) in sa.iter().enumerate() {
                    for (j, (cb, rb)) in sb.iter().enumerate() {
                        let overlap = (pa * ca - pb * cb).norm() <= ra + rb;
                        assert!(pairs[i * sb.len() + j] || !overlap, "pair {i}, {j} of {n}");
                        skipped += usize::from(!pairs[i * sb.len() + j]);
                        total += 1;
                    }
                }
                // The first hit stops the traversal.
                if let Some(first) = visited.iter().position(|&v| v) {
                    let mut calls = 0;
                    assert!(ta.any_near(&pa, meets, |i| {
                        calls += 1;
                        i == first
                    }));
                    assert!(calls <= visited.iter().filter(|&&v| v).count());
                }
            }
        }
        assert!(skipped * 2 > total, "{skipped} of {total} pairs skipped");
    }
}
