//! [`CollisionModel`]: the robot's collision geometry, its self-collision pairs and the static
//! obstacles, with the queries the state validity checker runs.
//!
//! Every query takes `poses`, the world pose of every robot link (from
//! [`Robot::link_poses`]). Each link has a bounding sphere (in its frame) that rejects far
//! pairs before parry's exact intersection test; obstacles reject links by the distance of
//! the link's sphere to the obstacle's box in the obstacle frame. No query allocates.

use super::acm::Acm;
use super::mask::LinkMask;
use super::prepared::PreparedCheck;
use crate::error::{Error, Result};
use crate::math::{Iso3, Point3};
use crate::robot::{Link, Robot};
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::query;
use parry3d_f64::shape::{Capsule, Shape, SharedShape};

/// A static obstacle of the scene (table, wall, fixture), placed in the world.
#[derive(Debug, Clone)]
pub struct Obstacle {
    /// Name used in reports ("left_forearm_link hits table").
    pub name: String,
    /// Pose of the shape in the world.
    pub pose: Iso3,
    /// The shape.
    pub shape: SharedShape,
}

/// A shape that moves with the plan (the tool, an attached object), with its bounding sphere
/// computed once.
#[derive(Debug, Clone)]
pub struct MovingShape {
    shape: SharedShape,
    centre: Point3,
    radius: f64,
}

impl MovingShape {
    /// Wraps `shape`, computing its bounding sphere in its own frame.
    pub fn new(shape: SharedShape) -> Self {
        let sphere = shape.compute_local_bounding_sphere();
        MovingShape {
            shape,
            centre: sphere.center,
            radius: sphere.radius,
        }
    }

    /// The shape.
    pub fn shape(&self) -> &SharedShape {
        &self.shape
    }
}

/// One shape of a link, with its bounding sphere in the link frame.
#[derive(Debug, Clone)]
struct PlacedShape {
    origin: Iso3,
    shape: SharedShape,
    centre: Point3,
    radius: f64,
}

/// The collision geometry of one link: its shapes and a sphere bounding all of them, in the
/// link frame.
#[derive(Debug, Clone)]
pub(super) struct LinkGeometry {
    shapes: Vec<PlacedShape>,
    pub(super) centre: Point3,
    pub(super) radius: f64,
}

impl LinkGeometry {
    /// The geometry of `link`, or `None` if it has no collision shape.
    fn new(link: &Link) -> Option<Self> {
        let shapes: Vec<PlacedShape> = link
            .collision
            .iter()
            .map(|s| {
                let sphere = s.shape.compute_bounding_sphere(&s.origin);
                PlacedShape {
                    origin: s.origin,
                    shape: s.shape.clone(),
                    centre: sphere.center,
                    radius: sphere.radius,
                }
            })
            .collect();
        let first = shapes.first()?;
        let mut sphere =
            parry3d_f64::bounding_volume::BoundingSphere::new(first.centre, first.radius);
        for s in &shapes[1..] {
            sphere.merge(&parry3d_f64::bounding_volume::BoundingSphere::new(
                s.centre, s.radius,
            ));
        }
        Some(LinkGeometry {
            shapes,
            centre: sphere.center,
            radius: sphere.radius,
        })
    }

    /// Whether any shape of this link (at `pose`) intersects any shape of `other` (at
    /// `other_pose`). The link spheres are assumed to overlap already.
    #[inline]
    pub(super) fn intersects(&self, pose: &Iso3, other: &LinkGeometry, other_pose: &Iso3) -> bool {
        let single = self.shapes.len() == 1 && other.shapes.len() == 1;
        self.shapes.iter().any(|sa| {
            let ca = pose * sa.centre;
            other.shapes.iter().any(|sb| {
                (single || spheres_overlap(&ca, sa.radius, &(other_pose * sb.centre), sb.radius))
                    && exact(
                        &(pose * sa.origin),
                        &*sa.shape,
                        &(other_pose * sb.origin),
                        &*sb.shape,
                    )
            })
        })
    }

    /// Whether any shape of this link (at `pose`) intersects `shape` at `shape_pose`, whose
    /// bounding sphere has world centre `centre` and `radius`. The link sphere is assumed to
    /// overlap the shape's already.
    #[inline]
    fn intersects_shape(
        &self,
        pose: &Iso3,
        shape: &dyn Shape,
        shape_pose: &Iso3,
        centre: &Point3,
        radius: f64,
    ) -> bool {
        let single = self.shapes.len() == 1;
        self.shapes.iter().any(|s| {
            (single || spheres_overlap(&(pose * s.centre), s.radius, centre, radius))
                && exact(&(pose * s.origin), &*s.shape, shape_pose, shape)
        })
    }

    /// Whether any shape of this link (at `pose`) intersects the world capsule `capsule`
    /// (whose bounding sphere the link sphere already overlaps).
    #[inline]
    fn intersects_capsule(&self, pose: &Iso3, capsule: &Capsule) -> bool {
        let single = self.shapes.len() == 1;
        self.shapes.iter().any(|s| {
            let near = single
                || segment_distance_squared(
                    &(pose * s.centre),
                    &capsule.segment.a,
                    &capsule.segment.b,
                ) <= (s.radius + capsule.radius).powi(2);
            near && exact(&(pose * s.origin), &*s.shape, &Iso3::identity(), capsule)
        })
    }
}

/// A static obstacle with what its prefilter needs: the inverse pose and the local box.
#[derive(Debug, Clone)]
pub(super) struct ObstacleGeometry {
    pub(super) obstacle: Obstacle,
    inverse: Iso3,
    aabb: Aabb,
}

impl ObstacleGeometry {
    fn new(obstacle: Obstacle) -> Self {
        let inverse = obstacle.pose.inverse();
        let aabb = obstacle.shape.compute_local_aabb();
        ObstacleGeometry {
            obstacle,
            inverse,
            aabb,
        }
    }

    /// Whether the sphere (world `centre`, `radius`) comes within reach of the obstacle's box.
    #[inline]
    fn sphere_may_touch(&self, centre: &Point3, radius: f64) -> bool {
        let p = self.inverse * centre;
        let mut d2 = 0.0;
        for i in 0..3 {
            let excess = (self.aabb.mins[i] - p[i])
                .max(p[i] - self.aabb.maxs[i])
                .max(0.0);
            d2 += excess * excess;
        }
        d2 <= radius * radius
    }

    /// Whether `link` at `pose`, whose world sphere centre is `centre`, intersects the obstacle.
    #[inline]
    pub(super) fn hits_link(&self, link: &LinkGeometry, pose: &Iso3, centre: &Point3) -> bool {
        if !self.sphere_may_touch(centre, link.radius) {
            return false;
        }
        let single = link.shapes.len() == 1;
        link.shapes.iter().any(|s| {
            (single || self.sphere_may_touch(&(pose * s.centre), s.radius))
                && exact(
                    &(pose * s.origin),
                    &*s.shape,
                    &self.obstacle.pose,
                    &*self.obstacle.shape,
                )
        })
    }
}

/// Whether two spheres overlap (touching counts).
#[inline]
pub(super) fn spheres_overlap(a: &Point3, ra: f64, b: &Point3, rb: f64) -> bool {
    (a - b).norm_squared() <= (ra + rb) * (ra + rb)
}

/// Squared distance from `p` to the segment `[a, b]`.
#[inline]
fn segment_distance_squared(p: &Point3, a: &Point3, b: &Point3) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm_squared()
}

/// parry's exact intersection test; shape pairs parry cannot test count as colliding, to stay
/// on the safe side (convex shapes, meshes and compounds are all supported).
#[inline]
fn exact(pa: &Iso3, a: &dyn Shape, pb: &Iso3, b: &dyn Shape) -> bool {
    query::intersection_test(pa, a, pb, b).unwrap_or(true)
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
    geometry: Vec<Option<LinkGeometry>>,
    self_pairs: Vec<(usize, usize)>,
    obstacles: Vec<ObstacleGeometry>,
}

impl CollisionModel {
    /// Builds the model of `robot`: the links' shapes and bounding spheres, and the
    /// self-collision pairs to test (both links have geometry and `acm` does not allow them).
    pub fn new(robot: &Robot, acm: &Acm, static_obstacles: Vec<Obstacle>) -> Result<Self> {
        let links = robot.links();
        if acm.link_count() != links.len() {
            return Err(Error::Robot(format!(
                "allowed-collision matrix over {} links used with robot `{}` of {} links",
                acm.link_count(),
                robot.name,
                links.len()
            )));
        }
        let geometry: Vec<Option<LinkGeometry>> = links.iter().map(LinkGeometry::new).collect();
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

    /// The prebuilt check of one motion of `moving`: its self-collision pairs
    /// ([`CollisionModel::pairs_for`]) and its moving links with geometry against every
    /// obstacle. Build it once per motion and call [`PreparedCheck::check`] per state.
    pub fn prepare(&self, moving: &LinkMask) -> PreparedCheck {
        let env_links: Vec<usize> = moving.iter().filter(|&l| self.has_geometry(l)).collect();
        PreparedCheck::new(self, &self.pairs_for(moving), &env_links)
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
                spheres_overlap(
                    &(poses[a] * ga.centre),
                    ga.radius,
                    &(poses[b] * gb.centre),
                    gb.radius,
                ) && ga.intersects(&poses[a], gb, &poses[b])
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
                .position(|o| o.hits_link(g, &poses[l], &centre))?;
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
        let centre = shape_pose * shape.centre;
        links.iter().copied().find(|&l| {
            self.geometry(l).is_some_and(|g| {
                spheres_overlap(&(poses[l] * g.centre), g.radius, &centre, shape.radius)
                    && g.intersects_shape(
                        &poses[l],
                        &*shape.shape,
                        shape_pose,
                        &centre,
                        shape.radius,
                    )
            })
        })
    }

    /// First link of `links` (those without geometry are skipped) that intersects the capsule
    /// of `radius` around the world segment `[a, b]` (the cable).
    ///
    /// Links are rejected by the distance from their bounding sphere's centre to the segment
    /// before parry's exact test.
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
            self.geometry(l).is_some_and(|g| {
                segment_distance_squared(&(poses[l] * g.centre), &a, &b)
                    <= (g.radius + radius).powi(2)
                    && g.intersects_capsule(&poses[l], &capsule)
            })
        })
    }
}
