//! The regrasp graph of Wan et al. with the tether constraints: nodes are (arm, grasp, tool
//! pose) that pass IK, collision and θ; edges pick the tool at the start, transfer it to
//! another pose with the same grasp, hand it over between the arms at one pose, and place it
//! at the goal. [`Graph::shortest_path`] searches it without the edges already known to fail.

pub use crate::config::CostModel;
use crate::math::Iso3;
use foldhash::HashMap;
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
    /// Seed of the order that breaks ties between routes of equal cost (default: `None`:
    /// ties go to the nodes' order, arm, then grasp, then place). With a seed, the tie order
    /// is a pseudo-random shuffle of the nodes that depends on the seed alone.
    pub tie_shuffle_seed: Option<u64>,
    /// Weight `a` of the cable-induced joint torque in a transfer's cost (default: 0); see
    /// [`Costs::torque`] for the formula. The search adds it ([`Graph`] itself does not know
    /// the arms' configurations).
    pub per_torque: f64,
    /// Weight `b` of the θ margin in a transfer's cost (default: 0); see [`Costs::torque`].
    pub per_margin: f64,
}

impl Default for Costs {
    /// The [`CostModel::Tetherplan`] costs.
    ///
    /// ```
    /// let c = tetherplan::regrasp::graph::Costs::default();
    /// assert!(c.handover > c.transfer);
    /// assert_eq!(c.tie_shuffle_seed, None);
    /// ```
    fn default() -> Self {
        Costs {
            pick: 1.0,
            transfer: 1.0,
            handover: 2.0,
            per_radian: 0.1,
            tie_shuffle_seed: None,
            per_torque: 0.0,
            per_margin: 0.0,
        }
    }
}

impl Costs {
    /// Wan et al.'s costs: every edge costs 1 (the route with the fewest motions), and ties
    /// between equally short routes are broken by a shuffle seeded with `seed`, not by the
    /// order the nodes are listed in (Wan's planner takes whichever shortest path its graph
    /// library returns first).
    ///
    /// ```
    /// let c = tetherplan::regrasp::graph::Costs::wan(7);
    /// assert_eq!((c.pick, c.transfer, c.handover, c.per_radian), (1.0, 1.0, 1.0, 0.0));
    /// assert_eq!(c.tie_shuffle_seed, Some(7));
    /// ```
    pub fn wan(seed: u64) -> Self {
        Costs {
            pick: 1.0,
            transfer: 1.0,
            handover: 1.0,
            per_radian: 0.0,
            tie_shuffle_seed: Some(seed),
            per_torque: 0.0,
            per_margin: 0.0,
        }
    }

    /// tetherplan's costs ([`Costs::default`]) with the cable's load on the arm: a transfer
    /// of the tool from node `n` to node `m` (one arm, one grasp) costs
    ///
    /// ```text
    /// transfer + per_radian·turn + a·max(τ_n, τ_m)/τ_ref + b·(1 − min(margin_n, margin_m)/θ_max)
    /// ```
    ///
    /// with `a` = [`Costs::per_torque`] = 1 and `b` = [`Costs::per_margin`] = 1, where, with
    /// the arm holding the tool at the node (its IK branch nearest the rest configuration):
    /// - `τ` is the peak cable-induced joint torque `max_j |τ_j|`, `τ = Jᵀ w`, of the wrench
    ///   `w` that the cable's tension and the tool's weight put on the gripper;
    /// - `τ_ref` = `T·|t_b| + m·g·|c|` ([`crate::tether::Tether::reference_torque`]): the
    ///   moment that the tension `T` at the connection point `t_b` and the weight at the
    ///   centre of mass `c` make about the tool frame's origin with the tool lying
    ///   horizontal under a vertical cable. It is the scale of the torque the tool itself
    ///   makes on the wrist joints, which bear the moment (0.313 N·m in the paper's scene:
    ///   3 N × 0.075 m + 0.3 kg × g × 0.03 m); the force, near zero where the balancer
    ///   carries the tool's weight, adds more only where the arm's lever is long;
    /// - `margin = θ_max − θ` with `θ_max` the tether's threshold, so the last term is
    ///   `b·max(θ_n, θ_m)/θ_max`: 0 for a tool hanging straight, `b` at the threshold.
    ///
    /// With `a = b = 1`, a torque of `τ_ref` or a bend at the threshold costs as much as a
    /// transfer: enough to choose among the grasps, arms and handover poses of routes of
    /// equally many motions, not enough to take two motions more (a handover costs two
    /// transfers) for less torque. The torque and θ are those of the two ends of the
    /// transfer, the only holding states known before the motion is planned; a handover's
    /// load is counted in the transfers into and out of it, picking and placing carry no
    /// load (the tool rests). Ties are broken by the nodes' order, as with
    /// [`Costs::default`].
    ///
    /// ```
    /// let c = tetherplan::regrasp::graph::Costs::torque();
    /// assert_eq!((c.per_torque, c.per_margin), (1.0, 1.0));
    /// assert_eq!(c.handover, tetherplan::regrasp::graph::Costs::default().handover);
    /// ```
    pub fn torque() -> Self {
        Costs {
            per_torque: 1.0,
            per_margin: 1.0,
            ..Costs::default()
        }
    }

    /// Whether the costs weigh the cable's load ([`Costs::per_torque`] or
    /// [`Costs::per_margin`] not 0): the search then needs each node's load.
    pub fn weighs_load(&self) -> bool {
        self.per_torque != 0.0 || self.per_margin != 0.0
    }

    /// The load part of a transfer's cost ([`Costs::torque`]) between two holding states of
    /// peak torque `torque` (the larger of the two, N·m) and θ `theta` (the larger, rad),
    /// with the reference torque `reference_torque` (N·m) and the threshold `threshold`
    /// (rad). Never negative; a reference or threshold of 0 leaves its term out.
    ///
    /// ```
    /// let c = tetherplan::regrasp::graph::Costs::torque();
    /// // τ = τ_ref and θ = half the threshold: 1 + 0.5.
    /// assert!((c.load(0.3, 0.5, 0.3, 1.0) - 1.5).abs() < 1e-12);
    /// assert_eq!(tetherplan::regrasp::graph::Costs::default().load(0.3, 0.5, 0.3, 1.0), 0.0);
    /// ```
    pub fn load(&self, torque: f64, theta: f64, reference_torque: f64, threshold: f64) -> f64 {
        let ratio = |x: f64, reference: f64| {
            if reference > 0.0 && x.is_finite() {
                (x / reference).max(0.0)
            } else {
                0.0
            }
        };
        self.per_torque * ratio(torque, reference_torque)
            + self.per_margin * ratio(theta, threshold)
    }

    /// The rank among routes of equal cost (smaller first) of search vertex `vertex`, which
    /// is `node` (`None` for the virtual start and goal). Without a seed, the vertex order,
    /// which is the nodes' order; with one, a hash of the seed and the node, so that every
    /// search over the same nodes breaks ties alike.
    fn tie_rank(&self, vertex: usize, node: Option<&Node>) -> u64 {
        match (self.tie_shuffle_seed, node) {
            (None, _) | (Some(_), None) => vertex as u64,
            (Some(seed), Some(node)) => {
                let place = match node.place {
                    Place::Start => 0,
                    Place::Handover(k) => k as u64 + 1,
                    Place::Goal => u64::MAX,
                };
                let key =
                    splitmix64(node.arm as u64) ^ splitmix64(splitmix64(node.grasp as u64) ^ place);
                splitmix64(seed ^ key)
            }
        }
    }
}

impl Costs {
    /// A lower bound on the cost from search vertex `vertex` (which is `node`; `None` for the
    /// virtual start, 0, and goal, 1) to the virtual goal, for the search's A*. The tool still
    /// has to be picked (from the virtual start) and carried to the goal from every node not
    /// at the goal: a transfer, which turns it at least by `turn_to_goal` (rad; the angle
    /// between the node's tool pose and the goal's, as transfers' turns add up along a
    /// route). An arm that `cannot_end` (it holds the tool at the goal with none of its
    /// grasps) must hand the tool over before that, at a handover pose: from the start, it
    /// carries it there first. It holds while the search's cost hook only raises the graph's
    /// costs.
    fn remaining(
        &self,
        vertex: usize,
        node: Option<&Node>,
        turn_to_goal: impl Fn(&Node) -> f64,
        cannot_end: impl Fn(usize) -> bool,
    ) -> f64 {
        match (vertex, node) {
            (0, None) => self.pick + self.transfer,
            (_, None) => 0.0,
            (_, Some(n)) if n.place == Place::Goal => 0.0,
            (_, Some(n)) => {
                let relay = match (cannot_end(n.arm), n.place) {
                    (false, _) => 0.0,
                    (true, Place::Start) => self.handover + self.transfer,
                    (true, _) => self.handover,
                };
                self.transfer + self.per_radian * turn_to_goal(n) + relay
            }
        }
    }
}

/// The angle (rad) between the tool's orientations at `place` and at the goal.
fn turn_to_goal(pose: &impl Fn(Place) -> Iso3, place: Place) -> f64 {
    pose(place).rotation.angle_to(&pose(Place::Goal).rotation)
}

/// One step of the SplitMix64 generator: a well-mixed 64-bit function of `x`.
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl CostModel {
    /// The model's costs; `seed` shuffles the ties of [`CostModel::Wan`].
    pub fn costs(self, seed: u64) -> Costs {
        match self {
            CostModel::Tetherplan => Costs::default(),
            CostModel::Wan => Costs::wan(seed),
            CostModel::Torque => Costs::torque(),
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
    /// The costs it was built with (their tie order serves its searches).
    pub costs: Costs,
    /// The angle (rad) between each node's tool pose and the goal's, in the order of
    /// `nodes` (for the searches' bound on the cost left).
    turns_to_goal: Vec<f64>,
}

/// The nodes of a graph (sorted, no duplicates) indexed for [`out_edges`]: the nodes of one
/// hold (arm and grasp) are contiguous, and the nodes at handover pose `k` are
/// `at_pose[starts[k]..starts[k + 1]]` (in their order among the nodes: one table for all
/// the poses, as a graph has hundreds of them).
struct Neighbours<'a> {
    nodes: &'a [Node],
    at_pose: Vec<usize>,
    starts: Vec<usize>,
}

impl<'a> Neighbours<'a> {
    fn new(nodes: &'a [Node]) -> Self {
        let pose = |n: &Node| match n.place {
            Place::Handover(k) => Some(k),
            Place::Start | Place::Goal => None,
        };
        let poses = nodes.iter().filter_map(pose).max().map_or(0, |k| k + 1);
        // A counting sort: the nodes per pose, then each node into its pose's next slot.
        let mut starts = vec![0; poses + 1];
        for k in nodes.iter().filter_map(pose) {
            starts[k + 1] += 1;
        }
        for k in 0..poses {
            starts[k + 1] += starts[k];
        }
        let mut next = starts.clone();
        let mut at_pose = vec![0; starts[poses]];
        for (i, n) in nodes.iter().enumerate() {
            if let Some(k) = pose(n) {
                at_pose[next[k]] = i;
                next[k] += 1;
            }
        }
        Neighbours {
            nodes,
            at_pose,
            starts,
        }
    }

    /// Number of handover poses (one more than the largest of the nodes' poses).
    fn poses(&self) -> usize {
        self.starts.len() - 1
    }

    /// The nodes with `n`'s arm and grasp, and the index of the first of them.
    fn same_hold(&self, n: &Node) -> (usize, &'a [Node]) {
        let key = |m: &Node| (m.arm, m.grasp);
        let from = self.nodes.partition_point(|m| key(m) < key(n));
        let to = self.nodes.partition_point(|m| key(m) <= key(n));
        (from, &self.nodes[from..to])
    }

    /// The nodes at handover place `place` (none at the start or the goal), with their
    /// indices.
    fn at(&self, place: Place) -> impl Iterator<Item = (usize, &'a Node)> + '_ {
        let at = match place {
            Place::Handover(k) if k < self.poses() => {
                &self.at_pose[self.starts[k]..self.starts[k + 1]]
            }
            Place::Handover(_) | Place::Start | Place::Goal => &[],
        };
        at.iter().map(|&i| (i, &self.nodes[i]))
    }
}

/// The edges out of node `n` to the nodes of `neighbours`, with their costs and the index of
/// their target among the neighbours' nodes (`None` for [`Edge::Place`]), in the graph's
/// order: [`Edge::Place`] first (at the goal), then a transfer to each other node of the
/// same arm and grasp (none from one handover pose to another: the arm could have carried
/// the tool to the second one directly, and those edges would grow with the square of the
/// number of handover poses), then a handover candidate to each node of another arm at the same
/// handover pose. Whether a handover can happen is decided by the caller.
fn out_edges<'a>(
    n: Node,
    neighbours: &'a Neighbours<'a>,
    pose: &'a impl Fn(Place) -> Iso3,
    costs: &'a Costs,
) -> impl Iterator<Item = (Edge, f64, Option<usize>)> + 'a {
    let place = (n.place == Place::Goal).then_some((Edge::Place(n), 0.0, None));
    let (first, same_hold) = neighbours.same_hold(&n);
    let rotation = pose(n.place).rotation;
    let transfers = same_hold
        .iter()
        .enumerate()
        .filter(move |(_, m)| {
            let between_handovers =
                matches!(n.place, Place::Handover(_)) && matches!(m.place, Place::Handover(_));
            **m != n && m.place != Place::Start && n.place != Place::Goal && !between_handovers
        })
        .map(move |(i, &m)| {
            let turn = rotation.angle_to(&pose(m.place).rotation);
            (
                Edge::Transfer(n, m),
                costs.transfer + costs.per_radian * turn,
                Some(first + i),
            )
        });
    let handovers = neighbours
        .at(n.place)
        .filter(move |(_, m)| m.arm != n.arm)
        .map(move |(i, &m)| (Edge::Handover(n, m), costs.handover, Some(i)));
    place.into_iter().chain(transfers).chain(handovers)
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
        let neighbours = Neighbours::new(&nodes);
        for &n in &nodes {
            if n.place == Place::Start {
                edges.push((Edge::Pick(n), costs.pick));
            }
            edges.extend(
                out_edges(n, &neighbours, &pose, costs)
                    .filter(|(edge, _, _)| match edge {
                        Edge::Handover(a, b) => can_hand_over(a, b),
                        _ => true,
                    })
                    .map(|(edge, cost, _)| (edge, cost)),
            );
        }
        let turns_to_goal = nodes.iter().map(|n| turn_to_goal(&pose, n.place)).collect();
        Graph {
            nodes,
            edges,
            costs: *costs,
            turns_to_goal,
        }
    }

    /// The cheapest edge sequence from the virtual start (a [`Edge::Pick`]) to the virtual
    /// goal (a [`Edge::Place`]) that uses none of `removed`; `None` when there is none.
    /// Ties are broken by the nodes' order, so the search is deterministic.
    pub fn shortest_path(&self, removed: &HashSet<Edge>) -> Option<Vec<Edge>> {
        self.shortest_path_with(|edge, cost| (!removed.contains(edge)).then_some(cost))
    }

    /// As [`Graph::shortest_path`], with each edge's cost given by `cost(edge, its cost in
    /// the graph)`: `None` leaves the edge out. The hook may raise costs, not lower them
    /// (the search's bound on the cost left assumes the graph's costs at least).
    pub fn shortest_path_with(
        &self,
        cost: impl Fn(&Edge, f64) -> Option<f64>,
    ) -> Option<Vec<Edge>> {
        // Vertex 0 is the virtual start, 1 the virtual goal, 2 + i node i.
        let index = |n: &Node| self.nodes.binary_search(n).ok().map(|i| i + 2);
        let ending_arms: HashSet<usize> = self
            .nodes
            .iter()
            .filter(|n| n.place == Place::Goal)
            .map(|n| n.arm)
            .collect();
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
        dijkstra(
            out.len(),
            |v, edges| edges.extend_from_slice(&out[v]),
            |_| true,
            |v| {
                self.costs
                    .tie_rank(v, v.checked_sub(2).map(|i| &self.nodes[i]))
            },
            |v| {
                let i = v.checked_sub(2);
                self.costs.remaining(
                    v,
                    i.map(|i| &self.nodes[i]),
                    |_| i.map_or(0.0, |i| self.turns_to_goal[i]),
                    |arm| !ending_arms.contains(&arm),
                )
            },
        )
    }
}

/// The cheapest route, as [`Graph::shortest_path_with`], over the graph whose nodes are the
/// valid ones of `candidates` (sorted, no duplicates), found without testing them all:
/// `exists(edge)` (a pick, transfer or handover into a candidate node) says whether the
/// edge's target node is valid and, for a handover, whether the handover can happen. It is
/// called only for the edges the search reaches, cheapest first, so that costly node tests
/// run only where the route might go. The route is the one [`Graph::new`] of the valid nodes
/// followed by [`Graph::shortest_path_with`] would give, when `ending_arms` are the arms
/// with a valid goal node (an arm without one hands the tool over first: the search's bound
/// on the cost left counts that handover, so it reaches far fewer nodes on a task that
/// needs one).
pub fn lazy_shortest_path(
    candidates: &[Node],
    pose: impl Fn(Place) -> Iso3,
    costs: &Costs,
    ending_arms: &HashSet<usize>,
    cost: impl Fn(&Edge, f64) -> Option<f64>,
    exists: impl FnMut(&Edge) -> bool,
) -> Option<Vec<Edge>> {
    // Vertex 0 is the virtual start, 1 the virtual goal, 2 + i candidate i (the edges give
    // their targets' indices, which needs the candidates sorted and distinct).
    debug_assert!(candidates.windows(2).all(|w| w[0] < w[1]));
    let neighbours = Neighbours::new(candidates);
    let out = |v: usize, edges: &mut Vec<(usize, f64, Edge)>| {
        let mut add = |edge: Edge, base: f64, target: Option<usize>| {
            if let Some(c) = cost(&edge, base) {
                edges.push((target.map_or(1, |i| i + 2), c, edge));
            }
        };
        match v {
            0 => {
                for (i, &n) in candidates.iter().enumerate() {
                    if n.place == Place::Start {
                        add(Edge::Pick(n), costs.pick, Some(i));
                    }
                }
            }
            1 => {}
            _ => {
                for (edge, base, target) in out_edges(candidates[v - 2], &neighbours, &pose, costs)
                {
                    add(edge, base, target);
                }
            }
        }
    };
    // The bound's terms that depend on a node's place or arm alone, computed once.
    let turns_to_goal: Vec<f64> = std::iter::once(Place::Start)
        .chain((0..neighbours.poses()).map(Place::Handover))
        .map(|place| turn_to_goal(&pose, place))
        .collect();
    let turn_of = |n: &Node| match n.place {
        Place::Start => turns_to_goal[0],
        Place::Handover(k) => turns_to_goal[k + 1],
        Place::Goal => 0.0,
    };
    let arms = candidates.iter().map(|n| n.arm + 1).max().unwrap_or(0);
    let can_end: Vec<bool> = (0..arms).map(|arm| ending_arms.contains(&arm)).collect();
    let mut exists = exists;
    dijkstra(
        candidates.len() + 2,
        out,
        |edge| matches!(edge, Edge::Place(_)) || exists(edge),
        |v| costs.tie_rank(v, v.checked_sub(2).map(|i| &candidates[i])),
        |v| {
            costs.remaining(
                v,
                v.checked_sub(2).map(|i| &candidates[i]),
                turn_of,
                |arm| !can_end[arm],
            )
        },
    )
}

/// A* from vertex 0 to vertex 1 over `vertices` vertices, with the edges out of a vertex
/// added by `out(vertex, edges)` as (target, cost, edge) and each edge tested by `exists`
/// only when the search would take it (the cheapest way yet to its target). `remaining(v)`
/// is a lower bound on the cost from `v` to vertex 1 that no edge overestimates (consistent),
/// so the route is a cheapest one and vertices that cannot beat it are never reached (0
/// everywhere would make it Dijkstra's search). Ties go to the vertex of smaller
/// `tie_rank`, then to the edge found first.
fn dijkstra(
    vertices: usize,
    mut out: impl FnMut(usize, &mut Vec<(usize, f64, Edge)>),
    mut exists: impl FnMut(&Edge) -> bool,
    tie_rank: impl Fn(usize) -> u64,
    remaining: impl Fn(usize) -> f64,
) -> Option<Vec<Edge>> {
    let mut settled = vec![false; vertices];
    // The way into each settled vertex but the start: a map, as the search settles few of
    // the graph's vertices (a table of them all was megabytes to clear at every search).
    let mut via: HashMap<usize, (usize, Edge)> = HashMap::default();
    // The way of each queue entry (previous vertex and edge), by the entry's `order`: the
    // queue holds only small entries, as it moves them at every push and pop.
    let mut ways: Vec<(usize, Edge)> = Vec::new();
    let mut queue = BinaryHeap::new();
    let mut edges = Vec::new();
    queue.push(Entry {
        priority: remaining(0),
        cost: 0.0,
        rank: tie_rank(0),
        vertex: 0,
        order: usize::MAX,
    });
    while let Some(entry) = queue.pop() {
        let vertex = entry.vertex;
        if settled[vertex] {
            continue;
        }
        let way = ways.get(entry.order).copied();
        if let Some((_, edge)) = &way {
            if !exists(edge) {
                continue;
            }
        }
        settled[vertex] = true;
        if let Some(way) = way {
            via.insert(vertex, way);
        }
        if vertex == 1 {
            break;
        }
        edges.clear();
        out(vertex, &mut edges);
        for &(to, step, edge) in &edges {
            if !settled[to] {
                queue.push(Entry {
                    priority: entry.cost + step + remaining(to),
                    cost: entry.cost + step,
                    rank: tie_rank(to),
                    vertex: to,
                    order: ways.len(),
                });
                ways.push((vertex, edge));
            }
        }
    }
    let mut path = Vec::new();
    let mut vertex = 1;
    while vertex != 0 {
        let &(previous, edge) = via.get(&vertex)?;
        path.push(edge);
        vertex = previous;
    }
    path.reverse();
    Some(path)
}

/// A queue entry of the search: a way to reach `vertex` (of tie rank `rank`) at `cost`, the
/// `order`-th found (its previous vertex and edge are the search's `ways[order]`; none for
/// the start); smallest `priority` (the cost plus the bound on the cost left) first, then
/// smallest rank, then the way found first.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    priority: f64,
    cost: f64,
    rank: u64,
    vertex: usize,
    order: usize,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .priority
            .total_cmp(&self.priority)
            .then_with(|| other.rank.cmp(&self.rank))
            .then_with(|| other.vertex.cmp(&self.vertex))
            .then_with(|| other.order.cmp(&self.order))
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

    /// The lazy search finds the route of the whole graph: random node sets, handover
    /// predicates and removed edges, with ties (equal costs) everywhere.
    #[test]
    fn the_lazy_search_gives_the_whole_graphs_route() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let pose = |p: Place| match p {
            Place::Handover(k) => Iso3::rotation(nalgebra::Vector3::z() * (k % 3) as f64),
            _ => Iso3::identity(),
        };
        let mut routes = 0;
        for case in 0..300 {
            let costs = if case % 2 == 0 {
                Costs::default()
            } else {
                Costs::wan(case)
            };
            let mut candidates = Vec::new();
            for arm in 0..2 {
                for grasp in 0..3 {
                    candidates.push(node(arm, grasp, Place::Start));
                    candidates.extend((0..4).map(|k| node(arm, grasp, Place::Handover(k))));
                    candidates.push(node(arm, grasp, Place::Goal));
                }
            }
            candidates.sort();
            let valid: HashSet<Node> = candidates
                .iter()
                .copied()
                .filter(|_| rng.random_bool(0.5))
                .collect();
            let meet: HashSet<(Node, Node)> = candidates
                .iter()
                .flat_map(|&a| candidates.iter().map(move |&b| (a, b)))
                .filter(|_| rng.random_bool(0.5))
                .collect();
            let can_hand_over = |a: &Node, b: &Node| meet.contains(&(*a, *b));
            let graph = Graph::new(valid.iter().copied().collect(), pose, can_hand_over, &costs);
            let removed: HashSet<Edge> = graph
                .edges
                .iter()
                .map(|(e, _)| *e)
                .filter(|_| rng.random_bool(0.2))
                .collect();
            let cost = |e: &Edge, base: f64| (!removed.contains(e)).then_some(base);
            let ending_arms: HashSet<usize> = valid
                .iter()
                .filter(|n| n.place == Place::Goal)
                .map(|n| n.arm)
                .collect();
            let lazy =
                lazy_shortest_path(&candidates, pose, &costs, &ending_arms, cost, |e| match e {
                    Edge::Pick(n) | Edge::Transfer(_, n) => valid.contains(n),
                    Edge::Handover(a, b) => valid.contains(b) && can_hand_over(a, b),
                    Edge::Place(_) => true,
                });
            let whole = graph.shortest_path(&removed);
            assert_eq!(lazy, whole);
            routes += usize::from(whole.is_some());
        }
        // Both outcomes occur.
        assert!(routes > 30 && routes < 270, "{routes} routes");
    }

    /// Wan's costs break ties by the seed's shuffle, not by the nodes' order: two arms that
    /// can each do the task alone, with three grasps each, give six routes of equal length;
    /// different seeds pick different ones, and one seed always the same.
    #[test]
    fn wan_costs_break_ties_by_the_seed() {
        let mut nodes = Vec::new();
        for arm in 0..2 {
            for grasp in 0..3 {
                nodes.push(node(arm, grasp, Place::Start));
                nodes.push(node(arm, grasp, Place::Goal));
            }
        }
        let route = |seed: u64| {
            let costs = Costs::wan(seed);
            let graph = Graph::new(nodes.clone(), |_| Iso3::identity(), |_, _| true, &costs);
            graph.shortest_path(&HashSet::new()).expect("a route")
        };
        let chosen: HashSet<Vec<Edge>> = (0..32).map(route).collect();
        assert!(chosen.len() >= 3, "{} distinct routes", chosen.len());
        assert!(chosen.iter().all(|r| r.len() == 3));
        assert_eq!(route(5), route(5));
        // Without a seed, the first node in order: arm 0, grasp 0.
        let graph = Graph::new(
            nodes.clone(),
            |_| Iso3::identity(),
            |_, _| true,
            &Costs::default(),
        );
        let first = graph.shortest_path(&HashSet::new()).expect("a route");
        assert_eq!(first[0], Edge::Pick(node(0, 0, Place::Start)));
    }

    #[test]
    fn cost_models_are_named() {
        for model in CostModel::ALL {
            assert_eq!(CostModel::from_name(model.name()), Some(model));
            assert!(CostModel::names().contains(model.name()));
        }
        assert_eq!(CostModel::from_name("fewest"), None);
        assert_eq!(CostModel::Wan.costs(3), Costs::wan(3));
        assert_eq!(CostModel::Torque.costs(3), Costs::torque());
        assert!(Costs::torque().weighs_load());
        assert!(!Costs::default().weighs_load() && !Costs::wan(3).weighs_load());
    }

    /// With a direct route, the search tests no handover and no node beyond its cost.
    #[test]
    fn the_lazy_search_stops_testing_at_the_routes_cost() {
        let mut candidates = handover_case().nodes;
        candidates.push(node(0, 0, Place::Goal));
        candidates.sort();
        let mut tested = Vec::new();
        let route = lazy_shortest_path(
            &candidates,
            |_| Iso3::identity(),
            &Costs::default(),
            &HashSet::from([0]),
            |_, c| Some(c),
            |e| {
                tested.push(*e);
                true
            },
        )
        .expect("a route");
        assert_eq!(route.len(), 3);
        assert!(
            !tested.iter().any(|e| matches!(e, Edge::Handover(..))),
            "{tested:?}"
        );
    }

    /// When the arm that picks the tool cannot end a route, the search's bound counts the
    /// handover it needs, and the turn to the goal: of 50 handover poses, turned more and
    /// more away from the start's and the goal's orientation, it tests only the one on the
    /// way (without the bound it would test every pose, each cheaper than the route).
    #[test]
    fn a_task_that_needs_a_handover_tests_only_the_handover_poses_that_can_beat_the_route() {
        let poses = 50;
        let mut candidates = vec![node(0, 0, Place::Start), node(1, 0, Place::Goal)];
        for k in 0..poses {
            candidates.push(node(0, 0, Place::Handover(k)));
            candidates.push(node(1, 0, Place::Handover(k)));
        }
        candidates.sort();
        let pose = |p: Place| match p {
            Place::Handover(k) => Iso3::rotation(crate::math::Vec3::z() * (k as f64 * 0.05)),
            _ => Iso3::identity(),
        };
        let mut tested = HashSet::new();
        let route = lazy_shortest_path(
            &candidates,
            pose,
            &Costs::default(),
            &HashSet::from([1]),
            |_, c| Some(c),
            |e| {
                if let Edge::Transfer(_, n) = e {
                    tested.insert(n.place);
                }
                true
            },
        )
        .expect("a route");
        assert_eq!(
            route[1],
            Edge::Transfer(node(0, 0, Place::Start), node(0, 0, Place::Handover(0)))
        );
        assert!(
            tested.len() <= 3,
            "{} places tested: {tested:?}",
            tested.len()
        );
    }
}
