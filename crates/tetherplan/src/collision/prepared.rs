//! [`PreparedCheck`]: the collision check of one motion, with every list it iterates built
//! once, for the state validity checker's hot path.

use super::fixed::{sphere_touches_box, FixedLink};
use super::geometry::{spheres_overlap, LinkGeometry, ObstacleGeometry};
use super::mask::LinkMask;
use super::model::{CollisionModel, PairList};
use crate::math::{Iso3, Point3, Vec3};
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};

/// What a collision check found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Contact {
    /// Two robot links intersect (`a < b`, link indices).
    SelfCollision {
        /// First link.
        a: usize,
        /// Second link.
        b: usize,
    },
    /// A robot link intersects a static obstacle.
    Obstacle {
        /// The link.
        link: usize,
        /// Index of the obstacle in [`CollisionModel::obstacles`].
        obstacle: usize,
    },
}

impl CollisionModel {
    /// The prebuilt check of one motion of `moving`: its self-collision pairs
    /// ([`CollisionModel::pairs_for`]) and its moving links with geometry against every
    /// obstacle. Build it once per motion and call [`PreparedCheck::check`] per state.
    pub fn prepare(&self, moving: &LinkMask) -> PreparedCheck {
        self.prepare_fixed(moving, None)
    }

    /// [`CollisionModel::prepare`] for a motion in which the links outside `moving` stay at
    /// `poses` (world pose of every robot link): those links are placed in the world once,
    /// and [`PreparedCheck::check`] then reads only the moving links' poses. Same verdicts.
    ///
    /// # Panics
    /// If `poses` does not hold a pose for every robot link.
    pub fn prepare_at(&self, moving: &LinkMask, poses: &[Iso3]) -> PreparedCheck {
        self.prepare_fixed(moving, Some(poses))
    }

    /// The check of `moving`, with the other links fixed at `poses` if given.
    fn prepare_fixed(&self, moving: &LinkMask, poses: Option<&[Iso3]>) -> PreparedCheck {
        let env_links: Vec<usize> = moving.iter().filter(|&l| self.has_geometry(l)).collect();
        let fixed = poses.map(|poses| (moving, poses));
        PreparedCheck::new(self, &self.pairs_for(moving), &env_links, fixed)
    }

    /// A readable account of `contact`, for example "left_forearm_link hits table"; two
    /// links that hit each other come with the rule that has the pair checked and what
    /// geometry each link is tested as: "torso hits left_lower_shoulder (checked: not
    /// adjacent, not disabled by the SRDF or by sampling; torso: 9 convex pieces of
    /// torso.dae; left_lower_shoulder: cylinder)".
    ///
    /// # Panics
    /// If `contact` names a link or obstacle this model does not have.
    pub fn describe(&self, contact: &Contact) -> String {
        match *contact {
            Contact::SelfCollision { a, b } => format!(
                "{} hits {} (checked: not adjacent, not disabled by the SRDF or by sampling; {}: {}; {}: {})",
                self.link_name(a),
                self.link_name(b),
                self.link_name(a),
                self.link_geometry(a),
                self.link_name(b),
                self.link_geometry(b)
            ),
            Contact::Obstacle { link, obstacle } => {
                format!(
                    "{} hits {}",
                    self.link_name(link),
                    self.obstacle_geometry()[obstacle].obstacle.name
                )
            }
        }
    }
}

/// Working memory of [`PreparedCheck::check`]: the links' world sphere centres, and the
/// separating axis each shape pair's exact test last found (its next test tries it first).
/// Keep one per thread and reuse it; it grows once to the size a check needs and then never
/// allocates. Axes left by another check only cost a failed try: any axis that separates
/// two shapes proves them apart.
#[derive(Debug, Clone, Default)]
pub struct CheckScratch {
    centres: Vec<Point3>,
    axes: Vec<Vec3>,
}

/// The collision check of one motion: self-collision pairs with at least one moving link,
/// and the moving links against the static obstacles, each list prebuilt. Owns copies of the
/// geometry it needs (shapes are shared, not copied), so it does not borrow the model.
///
/// Built with [`CollisionModel::prepare_at`], the links that do not move are placed in the
/// world once: a state check then transforms only the moving links, and
/// rejects a moving link against all its fixed partners at once by their common world box.
#[derive(Debug, Clone)]
pub struct PreparedCheck {
    /// Every self-collision pair tested, as link indices.
    pairs: PairList,
    /// Link index of each slot (a moving link taking part in some test, or any link when
    /// nothing is fixed).
    slot_link: Vec<usize>,
    /// Geometry of each slot.
    slot_geometry: Vec<LinkGeometry>,
    /// Self-collision pairs between slots, with the index of their first shape pair's axis
    /// in [`CheckScratch`].
    slot_pairs: Vec<(usize, usize, usize)>,
    /// Slots tested against every obstacle, with the index of their first shape's axis
    /// against the first obstacle (then one per shape and obstacle, obstacle-major).
    env_slots: Vec<(usize, usize)>,
    obstacles: Vec<ObstacleGeometry>,
    /// The links that do not move, placed in the world.
    fixed: Vec<FixedLink>,
    /// For each slot with fixed partners, those partners.
    fixed_groups: Vec<FixedGroup>,
    /// Number of shape-pair axes in [`CheckScratch`].
    axis_count: usize,
    /// Number of tests of moving links against fixed ones.
    fixed_tests: usize,
}

/// The fixed links one moving slot is tested against.
#[derive(Debug, Clone)]
struct FixedGroup {
    slot: usize,
    /// Index in [`PreparedCheck::tests`] of the first partner's test.
    first_test: usize,
    /// World box of all the partners: a slot sphere missing it misses all of them.
    bound: Aabb,
    /// `(index in PreparedCheck::fixed, link index, index of its first shape pair's axis)`
    /// of each partner.
    partners: Vec<(usize, usize, usize)>,
}

impl PreparedCheck {
    /// The check of `pairs` and of `env_links` (links with geometry) against the obstacles.
    /// With `fixed` `(moving, poses)`, the links outside `moving` stay at their `poses`.
    pub(super) fn new(
        model: &CollisionModel,
        pairs: &PairList,
        env_links: &[usize],
        fixed: Option<(&LinkMask, &[Iso3])>,
    ) -> Self {
        let mut slot_of = vec![usize::MAX; model.link_count()];
        let mut fixed_of = vec![usize::MAX; model.link_count()];
        let mut group_of = vec![usize::MAX; model.link_count()];
        let mut check = PreparedCheck {
            pairs: pairs.clone(),
            slot_link: Vec::new(),
            slot_geometry: Vec::new(),
            slot_pairs: Vec::with_capacity(pairs.len()),
            env_slots: Vec::with_capacity(env_links.len()),
            obstacles: model.obstacle_geometry().to_vec(),
            fixed: Vec::new(),
            fixed_groups: Vec::new(),
            axis_count: 0,
            fixed_tests: 0,
        };
        let mut slot = |link: usize, check: &mut PreparedCheck| -> Option<usize> {
            if slot_of[link] == usize::MAX {
                let geometry = model.geometry(link)?.clone();
                slot_of[link] = check.slot_link.len();
                check.slot_link.push(link);
                check.slot_geometry.push(geometry);
            }
            Some(slot_of[link])
        };
        let is_fixed = |link: usize| fixed.is_some_and(|(moving, _)| !moving.contains(link));
        for &(a, b) in pairs.pairs() {
            let (Some(ga), Some(gb)) = (model.geometry(a), model.geometry(b)) else {
                continue;
            };
            let (mover, still, still_geometry) = match (is_fixed(a), is_fixed(b)) {
                (false, true) => (a, b, gb),
                (true, false) => (b, a, ga),
                _ => {
                    if let (Some(sa), Some(sb)) = (slot(a, &mut check), slot(b, &mut check)) {
                        let axes = ga.pair_axes(gb.shapes.len());
                        check.slot_pairs.push((sa, sb, check.axis_count));
                        check.axis_count += axes;
                    }
                    continue;
                }
            };
            let Some((_, poses)) = fixed else { continue };
            if fixed_of[still] == usize::MAX {
                fixed_of[still] = check.fixed.len();
                check
                    .fixed
                    .push(FixedLink::new(still_geometry, &poses[still]));
            }
            let f = fixed_of[still];
            let Some(s) = slot(mover, &mut check) else {
                continue;
            };
            if group_of[mover] == usize::MAX {
                group_of[mover] = check.fixed_groups.len();
                check.fixed_groups.push(FixedGroup {
                    slot: s,
                    first_test: 0,
                    bound: check.fixed[f].aabb,
                    partners: Vec::new(),
                });
            }
            let axes = ga.pair_axes(gb.shapes.len());
            let group = &mut check.fixed_groups[group_of[mover]];
            group.bound.merge(&check.fixed[f].aabb);
            group.partners.push((f, still, check.axis_count));
            check.axis_count += axes;
        }
        for group in &mut check.fixed_groups {
            group.first_test = check.fixed_tests;
            check.fixed_tests += group.partners.len();
        }
        if !check.obstacles.is_empty() {
            for &link in env_links {
                if let Some(s) = slot(link, &mut check) {
                    let axes = check.slot_geometry[s].shapes.len() * check.obstacles.len();
                    check.env_slots.push((s, check.axis_count));
                    check.axis_count += axes;
                }
            }
        }
        check
    }

    /// A scratch already sized for this check.
    pub fn scratch(&self) -> CheckScratch {
        CheckScratch {
            centres: vec![Point3::origin(); self.slot_link.len()],
            axes: vec![Vec3::zeros(); self.axis_count],
        }
    }

    /// The self-collision pairs this check tests, as link indices `(a, b)`, `a < b`.
    pub fn self_pairs(&self) -> impl ExactSizeIterator<Item = (usize, usize)> + '_ {
        self.pairs.pairs().iter().copied()
    }

    /// The links this check tests against the static obstacles.
    pub fn env_links(&self) -> impl ExactSizeIterator<Item = usize> + '_ {
        self.env_slots.iter().map(|&(s, _)| self.slot_link[s])
    }

    /// The first collision at link poses `poses` (world pose of every robot link): moving
    /// links against obstacles first, then the self-collision pairs (those with a fixed link
    /// first); `None` if collision-free. For a check from [`CollisionModel::prepare_at`],
    /// the poses of the links that do not move are not read: they are the ones it was built
    /// with.
    ///
    /// Does not allocate once `scratch` has grown to this check's size.
    ///
    /// # Panics
    /// If `poses` does not hold a pose for every robot link.
    #[inline]
    pub fn check(&self, poses: &[Iso3], scratch: &mut CheckScratch) -> Option<Contact> {
        self.check_where(poses, scratch, |_| false)
    }

    /// The tests [`PreparedCheck::check`] runs, in its order (moving links against obstacles,
    /// then against fixed links, then the other self-collision pairs), each named by the
    /// contact it looks for: the indices [`PreparedCheck::check_where`] skips tests by.
    pub fn tests(&self) -> Vec<Contact> {
        let mut tests = Vec::with_capacity(self.test_count());
        for &(s, _) in &self.env_slots {
            let link = self.slot_link[s];
            tests.extend(
                (0..self.obstacles.len()).map(|obstacle| Contact::Obstacle { link, obstacle }),
            );
        }
        for group in &self.fixed_groups {
            let link = self.slot_link[group.slot];
            tests.extend(
                group
                    .partners
                    .iter()
                    .map(|&(_, other, _)| Contact::SelfCollision {
                        a: link.min(other),
                        b: link.max(other),
                    }),
            );
        }
        tests.extend(
            self.slot_pairs
                .iter()
                .map(|&(sa, sb, _)| Contact::SelfCollision {
                    a: self.slot_link[sa],
                    b: self.slot_link[sb],
                }),
        );
        tests
    }

    /// Number of tests ([`PreparedCheck::tests`]).
    pub fn test_count(&self) -> usize {
        self.env_slots.len() * self.obstacles.len() + self.fixed_tests + self.slot_pairs.len()
    }

    /// [`PreparedCheck::check`] without the tests for which `skip` (given the test's index in
    /// [`PreparedCheck::tests`]) is true: the same verdict whenever every skipped test would
    /// have found no contact (as a proof by spheres shows).
    ///
    /// # Panics
    /// If `poses` does not hold a pose for every robot link.
    #[inline]
    pub fn check_where(
        &self,
        poses: &[Iso3],
        scratch: &mut CheckScratch,
        skip: impl Fn(usize) -> bool,
    ) -> Option<Contact> {
        if scratch.centres.len() < self.slot_link.len() {
            scratch
                .centres
                .resize(self.slot_link.len(), Point3::origin());
        }
        if scratch.axes.len() < self.axis_count {
            scratch.axes.resize(self.axis_count, Vec3::zeros());
        }
        let axes = &mut scratch.axes[..];
        let centres = &mut scratch.centres[..self.slot_link.len()];
        for ((centre, &link), geometry) in centres
            .iter_mut()
            .zip(&self.slot_link)
            .zip(&self.slot_geometry)
        {
            *centre = poses[link] * geometry.centre;
        }
        let obstacles = self.obstacles.len();
        for (e, &(s, first_axis)) in self.env_slots.iter().enumerate() {
            let (link, geometry) = (self.slot_link[s], &self.slot_geometry[s]);
            let shapes = geometry.shapes.len();
            if let Some(obstacle) = self.obstacles.iter().enumerate().position(|(o, obstacle)| {
                let first = first_axis + o * shapes;
                !skip(e * obstacles + o)
                    && obstacle.hits_link(
                        geometry,
                        &poses[link],
                        &centres[s],
                        &mut axes[first..first + shapes],
                    )
            }) {
                return Some(Contact::Obstacle { link, obstacle });
            }
        }
        let env_tests = self.env_slots.len() * obstacles;
        for group in &self.fixed_groups {
            let (link, geometry) = (self.slot_link[group.slot], &self.slot_geometry[group.slot]);
            let centre = &centres[group.slot];
            if !sphere_touches_box(centre, geometry.radius, &group.bound) {
                continue;
            }
            let pose = &poses[link];
            for (k, &(f, other, first)) in group.partners.iter().enumerate() {
                if skip(env_tests + group.first_test + k) {
                    continue;
                }
                let count = geometry.pair_axes(self.fixed[f].shape_count());
                let axes = &mut axes[first..first + count];
                if self.fixed[f].hit_by(geometry, pose, centre, link < other, axes) {
                    let (a, b) = (link.min(other), link.max(other));
                    return Some(Contact::SelfCollision { a, b });
                }
            }
        }
        let pair_tests = env_tests + self.fixed_tests;
        for (k, &(sa, sb, first)) in self.slot_pairs.iter().enumerate() {
            let (ga, gb) = (&self.slot_geometry[sa], &self.slot_geometry[sb]);
            if !skip(pair_tests + k)
                && spheres_overlap(&centres[sa], ga.radius, &centres[sb], gb.radius)
            {
                let (la, lb) = (self.slot_link[sa], self.slot_link[sb]);
                let axes = &mut axes[first..first + ga.pair_axes(gb.shapes.len())];
                if ga.intersects(&poses[la], &centres[sa], gb, &poses[lb], &centres[sb], axes) {
                    return Some(Contact::SelfCollision { a: la, b: lb });
                }
            }
        }
        None
    }
}
