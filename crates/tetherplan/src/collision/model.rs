//! [`CollisionModel`]: the robot's collision geometry, its self-collision pairs and the static
//! obstacles, with the queries the state validity checker runs.
//!
//! Every query takes `poses`, the world pose of every robot link (from
//! [`Robot::link_poses`]). Each link has a bounding sphere (in its frame) that rejects far
//! pairs before parry's exact intersection test; obstacles reject links by the distance of
//! the link's sphere to the obstacle's box in the obstacle frame. No query allocates.

use super::acm::Acm;
use super::capsules::merge_capsules;
use super::geometry::{spheres_overlap, LinkGeometry, ObstacleGeometry, PlacedShape};
use super::mask::LinkMask;
use super::shape::Obstacle;
use super::sphere_cache::{cached_covers, covers_of};
use crate::error::{Error, Result};
use crate::math::{Iso3, Point3};
use crate::robot::Robot;
use parry3d_f64::shape::{Capsule, SharedShape};

/// A shape that moves with the plan (the tool, an attached object), with its bounding volumes
/// computed once.
#[derive(Debug, Clone)]
pub struct MovingShape {
    placed: PlacedShape,
}

impl MovingShape {
    /// Wraps `shape`, computing its bounding sphere and box in its own frame.
    pub fn new(shape: SharedShape) -> Self {
        MovingShape {
            placed: PlacedShape::new(Iso3::identity(), shape),
        }
    }

    /// The shape.
    pub fn shape(&self) -> &SharedShape {
        self.placed.shape()
    }

    /// Centre (in the shape's frame) and radius of a ball around the shape.
    pub fn bounding_sphere(&self) -> (Point3, f64) {
        (self.placed.centre, self.placed.radius)
    }

    /// The shape with its covering balls and closed forms.
    pub(super) fn placed(&self) -> &PlacedShape {
        &self.placed
    }
}

/// Self-collision link pairs `(a, b)` with `a < b` to test for one moving set.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PairList {
    pairs: Vec<(usize, usize)>,
}

impl PairList {
    /// The pairs.
    pub fn pairs(&self) -> &[(usize, usize)] {
        &self.pairs
    }

    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Whether there is no pair to test.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }
}

/// The robot's collision geometry and the static obstacles, built once per robot and scene.
#[derive(Debug, Clone)]
pub struct CollisionModel {
    link_names: Vec<String>,
    /// Each link's [`crate::robot::Link::geometry_summary`], for failure messages.
    link_geometry: Vec<String>,
    geometry: Vec<Option<LinkGeometry>>,
    self_pairs: Vec<(usize, usize)>,
    obstacles: Vec<ObstacleGeometry>,
}

impl CollisionModel {
    /// Builds the model of `robot`: the links' shapes, bounding spheres and sphere models,
    /// and the self-collision pairs to test (both links have geometry and `acm` does not
    /// allow them).
    pub fn new(robot: &Robot, acm: &Acm, static_obstacles: Vec<Obstacle>) -> Result<Self> {
        Self::build(robot, acm, static_obstacles, false)
    }

    /// [`CollisionModel::new`], with the links' sphere models read from the disk cache
    /// (next to the sampled collision matrix's) when an entry for this robot's geometry is
    /// there, and written to it otherwise. The same model either way.
    pub fn new_cached(robot: &Robot, acm: &Acm, static_obstacles: Vec<Obstacle>) -> Result<Self> {
        Self::build(robot, acm, static_obstacles, true)
    }

    fn build(
        robot: &Robot,
        acm: &Acm,
        static_obstacles: Vec<Obstacle>,
        cached: bool,
    ) -> Result<Self> {
        let links = robot.links();
        if acm.link_count() != links.len() {
            return Err(Error::Robot(format!(
                "allowed-collision matrix over {} links used with robot `{}` of {} links",
                acm.link_count(),
                robot.name,
                links.len()
            )));
        }
        let shapes: Vec<Vec<(Iso3, SharedShape)>> = links
            .iter()
            .map(|l| {
                merge_capsules(
                    l.collision
                        .iter()
                        .map(|s| (s.origin, s.shape.clone()))
                        .collect(),
                )
            })
            .collect();
        let covers = if cached {
            cached_covers(robot, &shapes)
        } else {
            covers_of(&shapes)
        };
        let geometry: Vec<Option<LinkGeometry>> = shapes
            .into_iter()
            .zip(&covers)
            .map(|(shapes, covers)| LinkGeometry::new(shapes, covers))
            .collect();
        let with_geometry: Vec<usize> = (0..links.len())
            .filter(|&l| geometry[l].is_some())
            .collect();
        let mut self_pairs = Vec::new();
        for (i, &a) in with_geometry.iter().enumerate() {
            for &b in &with_geometry[i + 1..] {
                if !acm.is_allowed(a, b) {
                    self_pairs.push((a, b));
                }
            }
        }
        Ok(CollisionModel {
            link_names: links.iter().map(|l| l.name.clone()).collect(),
            link_geometry: links.iter().map(|l| l.geometry_summary()).collect(),
            geometry,
            self_pairs,
            obstacles: static_obstacles
                .into_iter()
                .map(ObstacleGeometry::new)
                .collect(),
        })
    }

    /// Number of robot links.
    pub fn link_count(&self) -> usize {
        self.link_names.len()
    }

    /// Name of link `link`.
    ///
    /// # Panics
    /// If `link` is not below [`CollisionModel::link_count`].
    pub fn link_name(&self, link: usize) -> &str {
        &self.link_names[link]
    }

    /// Link `link`'s collision geometry in a few words (hull, convex pieces, primitives).
    ///
    /// # Panics
    /// If `link` is not below [`CollisionModel::link_count`].
    pub fn link_geometry(&self, link: usize) -> &str {
        &self.link_geometry[link]
    }

    /// Whether link `link` has collision geometry (links out of range have none).
    pub fn has_geometry(&self, link: usize) -> bool {
        self.geometry.get(link).is_some_and(Option::is_some)
    }

    /// Bounding sphere `(centre in the link frame, radius)` of link `link`'s shapes, or `None`
    /// if it has no geometry (or is out of range).
    pub fn bounding_sphere(&self, link: usize) -> Option<(Point3, f64)> {
        self.geometry
            .get(link)?
            .as_ref()
            .map(|g| (g.centre, g.radius))
    }

    /// The conservative sphere model of link `link` ([`super::spheres`]), in the link frame:
    /// balls that cover all its shapes, with inner balls inside them; `None` if it has no
    /// geometry (or is out of range).
    pub fn sphere_model(&self, link: usize) -> Option<&super::spheres::SphereSet> {
        self.geometry(link).map(|g| &*g.spheres)
    }

    /// The static obstacles, in the order they were given (their indices in query results).
    pub fn obstacles(&self) -> impl ExactSizeIterator<Item = &Obstacle> + '_ {
        self.obstacles.iter().map(|o| &o.obstacle)
    }

    /// Every self-collision pair `(a, b)`, `a < b`, that is tested when both may move.
    pub fn self_pairs(&self) -> &[(usize, usize)] {
        &self.self_pairs
    }

    /// The self-collision pairs with at least one link in `moving`: the only pairs whose
    /// collision state a motion of `moving` can change.
    pub fn pairs_for(&self, moving: &LinkMask) -> PairList {
        let pairs = self
            .self_pairs
            .iter()
            .copied()
            .filter(|&(a, b)| moving.contains(a) || moving.contains(b))
            .collect();
        PairList { pairs }
    }

    /// Geometry of `link`, if it has any.
    #[inline]
    pub(super) fn geometry(&self, link: usize) -> Option<&LinkGeometry> {
        self.geometry.get(link)?.as_ref()
    }

    /// The obstacles with their prefilter data.
    pub(super) fn obstacle_geometry(&self) -> &[ObstacleGeometry] {
        &self.obstacles
    }

    /// First self-collision among the pairs with at least one link in `moving`, as
    /// `(a, b)` with `a < b`. For repeated checks of one moving set use
    /// [`CollisionModel::prepare`], which does not scan the pairs it skips.
    pub fn self_collision(&self, poses: &[Iso3], moving: &LinkMask) -> Option<(usize, usize)> {
        self.self_pairs
            .iter()
            .copied()
            .filter(|&(a, b)| moving.contains(a) || moving.contains(b))
            .find(|&(a, b)| self.links_collide(poses, a, b))
    }

    /// Whether links `a` and `b` (both with geometry) intersect, sphere prefilter first.
    #[inline]
    pub(super) fn links_collide(&self, poses: &[Iso3], a: usize, b: usize) -> bool {
        match (self.geometry(a), self.geometry(b)) {
            (Some(ga), Some(gb)) => {
                let (ca, cb) = (poses[a] * ga.centre, poses[b] * gb.centre);
                spheres_overlap(&ca, ga.radius, &cb, gb.radius)
                    && ga.intersects(&poses[a], &ca, gb, &poses[b], &cb, &mut [])
            }
            _ => false,
        }
    }

    /// First `(link, obstacle)` collision of the links `links` (those without geometry are
    /// skipped) with the static obstacles.
    ///
    /// # Panics
    /// If `poses` does not hold a pose for every link in `links`.
    pub fn env_collision(&self, poses: &[Iso3], links: &[usize]) -> Option<(usize, usize)> {
        links.iter().find_map(|&l| {
            let g = self.geometry(l)?;
            let centre = poses[l] * g.centre;
            let obstacle = self
                .obstacles
                .iter()
                .position(|o| o.hits_link(g, &poses[l], &centre, &mut []))?;
            Some((l, obstacle))
        })
    }

    /// First link of `links` (those without geometry are skipped) that intersects `shape`
    /// placed at `shape_pose` in the world.
    ///
    /// # Panics
    /// If `poses` does not hold a pose for every link in `links`.
    pub fn shape_collision(
        &self,
        poses: &[Iso3],
        links: &[usize],
        shape: &MovingShape,
        shape_pose: &Iso3,
    ) -> Option<usize> {
        let centre = shape_pose * shape.placed.centre;
        links.iter().copied().find(|&l| {
            self.geometry(l).is_some_and(|g| {
                let link_centre = poses[l] * g.centre;
                g.intersects_shape(&poses[l], &link_centre, &shape.placed, shape_pose, &centre)
            })
        })
    }

    /// First link of `links` (those without geometry are skipped) that intersects the capsule
    /// of `radius` around the world segment `[a, b]` (the cable).
    ///
    /// Links are rejected by the distance from their bounding sphere's centre to the segment;
    /// capsule links are then tested exactly by segment distance, other shapes by parry.
    ///
    /// # Panics
    /// If `poses` does not hold a pose for every link in `links`.
    pub fn capsule_collision(
        &self,
        poses: &[Iso3],
        links: &[usize],
        a: Point3,
        b: Point3,
        radius: f64,
    ) -> Option<usize> {
        let capsule = Capsule::new(a, b, radius);
        links.iter().copied().find(|&l| {
            self.geometry(l)
                .is_some_and(|g| g.intersects_capsule(&poses[l], &(poses[l] * g.centre), &capsule))
        })
    }
}
