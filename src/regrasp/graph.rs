//! The regrasp graph of Wan et al. with the tether constraints: nodes are (arm, grasp, tool
//! pose) that pass IK, collision and θ; edges pick the tool at the start, transfer it to
//! another pose with the same grasp, hand it over between the arms at one pose, and place it
//! at the goal. [`Graph::shortest_path`] searches it without the edges already known to fail.

use crate::math::Iso3;
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashSet};

/// Where the tool is at a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Place {
    /// The start pose, hanging from the balancer.
    Start,
    /// Handover pose `k`.
    Handover(usize),
    /// The goal pose.
    Goal,
}

/// A node: `arm` holds (or will grasp) the tool with `grasp` at `place`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Node {
    /// Index of the arm in the world's groups.
    pub arm: usize,
    /// Index of the grasp.
    pub grasp: usize,
    /// Where the tool is.
    pub place: Place,
}

/// An edge of the graph; `Pick` and `Place` join the virtual start and goal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Edge {
    /// Reach and grasp the hanging tool.
    Pick(Node),
    /// Carry the tool to another pose with the same arm and grasp.
    Transfer(Node, Node),
    /// Hand the tool over to the other arm at one pose.
    Handover(Node, Node),
    /// Release the tool at the goal.
    Place(Node),
}

/// Edge costs (a plan with fewer motions is cheaper; handovers cost more than transfers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Costs {
    /// Cost of picking the tool (default: 1).
    pub pick: f64,
    /// Cost of a transfer, plus [`Costs::per_radian`] times the tool's rotation (default: 1).
    pub transfer: f64,
    /// Cost of a handover (default: 2).
    pub handover: f64,
    /// Cost per radian that the tool turns in a transfer (default: 0.1).
    pub per_radian: f64,
}

impl Default for Costs {
    /// ```
    /// let c = tetherplan::regrasp::graph::Costs::default();
    /// assert!(c.handover > c.transfer);
    /// ```
    fn default() -> Self {
        Costs {
            pick: 1.0,
            transfer: 1.0,
            handover: 2.0,
            per_radian: 0.1,
        }
    }
}

/// The regrasp graph.
#[derive(Debug, Clone, Default)]
pub struct Graph {
    /// Every node, sorted.
    pub nodes: Vec<Node>,
    /// Every edge with its cost.
    pub edges: Vec<(Edge, f64)>,
}

impl Graph {
    /// Builds the graph from its valid `nodes`, the tool pose of each place (`pose(place)`),
    /// and `can_hand_over(giver, receiver)` for two nodes of different arms at one handover
    /// pose.
    pub fn new(
        mut nodes: Vec<Node>,
        pose: impl Fn(Place) -> Iso3,
        can_hand_over: impl Fn(&Node, &Node) -> bool,
        costs: &Costs,
    ) -> Self {
        nodes.sort();
        nodes.dedup();
        let mut edges = Vec::new();
        for &n in &nodes {
            match n.place {
                Place::Start => edges.push((Edge::Pick(n), costs.pick)),
                Place::Goal => edges.push((Edge::Place(n), 0.0)),
                Place::Handover(_) => {}
            }
            for &m in &nodes {
                if n == m {
                    continue;
                }
                let same_hold = n.arm == m.arm && n.grasp == m.grasp;
                if same_hold && m.place != Place::Start && n.place != Place::Goal {
                    let turn = pose(n.place).rotation.angle_to(&pose(m.place).rotation);
                    edges.push((
                        Edge::Transfer(n, m),
                        costs.transfer + costs.per_radian * turn,
                    ));
                }
                if n.arm != m.arm
                    && n.place == m.place
                    && matches!(n.place, Place::Handover(_))
                    && can_hand_over(&n, &m)
                {
                    edges.push((Edge::Handover(n, m), costs.handover));
                }
            }
        }
        Graph { nodes, edges }
    }

    /// The cheapest edge sequence from the virtual start (a [`Edge::Pick`]) to the virtual
    /// goal (a [`Edge::Place`]) that uses none of `removed`; `None` when there is none.
    /// Ties are broken by the nodes' order, so the search is deterministic.
    pub fn shortest_path(&self, removed: &HashSet<Edge>) -> Option<Vec<Edge>> {
        self.shortest_path_with(|edge, cost| (!removed.contains(edge)).then_some(cost))
    }

    /// As [`Graph::shortest_path`], with each edge's cost given by `cost(edge, its cost in
    /// the graph)`: `None` leaves the edge out.
    pub fn shortest_path_with(
        &self,
        cost: impl Fn(&Edge, f64) -> Option<f64>,
    ) -> Option<Vec<Edge>> {
        // Vertex 0 is the virtual start, 1 the virtual goal, 2 + i node i.
        let index = |n: &Node| self.nodes.binary_search(n).ok().map(|i| i + 2);
        let mut out: Vec<Vec<(usize, f64, Edge)>> = vec![Vec::new(); self.nodes.len() + 2];
        for &(edge, base) in &self.edges {
            let Some(cost) = cost(&edge, base) else {
                continue;
            };
            let (from, to) = match edge {
                Edge::Pick(n) => (Some(0), index(&n)),
                Edge::Place(n) => (index(&n), Some(1)),
                Edge::Transfer(a, b) | Edge::Handover(a, b) => (index(&a), index(&b)),
            };
            if let (Some(from), Some(to)) = (from, to) {
                out[from].push((to, cost, edge));
            }
        }
        let mut best = vec![f64::INFINITY; out.len()];
        let mut via: Vec<Option<(usize, Edge)>> = vec![None; out.len()];
        let mut queue = BinaryHeap::new();
        best[0] = 0.0;
        queue.push(Entry {
            cost: 0.0,
            vertex: 0,
        });
        while let Some(Entry { cost, vertex }) = queue.pop() {
            if cost > best[vertex] {
                continue;
            }
            if vertex == 1 {
                break;
            }
            for &(to, step, edge) in &out[vertex] {
                let next = cost + step;
                if next < best[to] {
                    best[to] = next;
                    via[to] = Some((vertex, edge));
                    queue.push(Entry {
                        cost: next,
                        vertex: to,
                    });
                }
            }
        }
        let mut path = Vec::new();
        let mut vertex = 1;
        while vertex != 0 {
            let (previous, edge) = via[vertex]?;
            path.push(edge);
            vertex = previous;
        }
        path.reverse();
        Some(path)
    }
}

/// A queue entry of the search, smallest cost first, then smallest vertex.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    cost: f64,
    vertex: usize,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .cost
            .total_cmp(&self.cost)
            .then_with(|| other.vertex.cmp(&self.vertex))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node(arm: usize, grasp: usize, place: Place) -> Node {
        Node { arm, grasp, place }
    }

    /// Arm 0 can pick but not reach the goal; arm 1 can reach the goal but not pick; they
    /// meet at handover pose 0.
    fn handover_case() -> Graph {
        let nodes = vec![
            node(0, 0, Place::Start),
            node(0, 0, Place::Handover(0)),
            node(1, 1, Place::Handover(0)),
            node(1, 1, Place::Goal),
        ];
        Graph::new(nodes, |_| Iso3::identity(), |_, _| true, &Costs::default())
    }

    #[test]
    fn the_only_route_has_one_handover() {
        let graph = handover_case();
        let path = graph.shortest_path(&HashSet::new()).expect("a route");
        assert_eq!(
            path,
            vec![
                Edge::Pick(node(0, 0, Place::Start)),
                Edge::Transfer(node(0, 0, Place::Start), node(0, 0, Place::Handover(0))),
                Edge::Handover(
                    node(0, 0, Place::Handover(0)),
                    node(1, 1, Place::Handover(0))
                ),
                Edge::Transfer(node(1, 1, Place::Handover(0)), node(1, 1, Place::Goal)),
                Edge::Place(node(1, 1, Place::Goal)),
            ]
        );
    }

    #[test]
    fn a_direct_transfer_is_preferred_and_removing_it_falls_back() {
        let mut nodes = handover_case().nodes;
        nodes.push(node(0, 0, Place::Goal));
        let graph = Graph::new(nodes, |_| Iso3::identity(), |_, _| true, &Costs::default());
        let direct = Edge::Transfer(node(0, 0, Place::Start), node(0, 0, Place::Goal));
        let path = graph.shortest_path(&HashSet::new()).expect("a route");
        assert_eq!(path.len(), 3);
        assert_eq!(path[1], direct);
        // Without it, arm 0 carries the tool through the handover pose and on to the goal
        // itself (two transfers are cheaper than a handover).
        let mut removed = HashSet::from([direct]);
        let detour = graph.shortest_path(&removed).expect("a detour");
        assert_eq!(
            detour[1],
            Edge::Transfer(node(0, 0, Place::Start), node(0, 0, Place::Handover(0)))
        );
        assert_eq!(
            detour[2],
            Edge::Transfer(node(0, 0, Place::Handover(0)), node(0, 0, Place::Goal))
        );
        // Without that too, the handover; without the handover, nothing.
        removed.insert(detour[2]);
        let handover = graph.shortest_path(&removed).expect("the handover route");
        assert!(handover.iter().any(|e| matches!(e, Edge::Handover(..))));
        removed.insert(Edge::Handover(
            node(0, 0, Place::Handover(0)),
            node(1, 1, Place::Handover(0)),
        ));
        assert!(graph.shortest_path(&removed).is_none());
    }

    #[test]
    fn no_handover_between_nodes_that_cannot_meet() {
        let nodes = handover_case().nodes;
        let graph = Graph::new(nodes, |_| Iso3::identity(), |_, _| false, &Costs::default());
        assert!(graph.shortest_path(&HashSet::new()).is_none());
        assert!(!graph
            .edges
            .iter()
            .any(|(e, _)| matches!(e, Edge::Handover(..))));
    }
}
