//! [`PreparedCheck`]: the collision check of one motion, with every list it iterates built
//! once, for the state validity checker's hot path.

use super::geometry::{spheres_overlap, LinkGeometry, ObstacleGeometry};
use super::world::{CollisionModel, PairList};
use crate::math::{Iso3, Point3};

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
    /// A readable account of `contact`, for example "left_forearm_link hits table".
    ///
    /// # Panics
    /// If `contact` names a link or obstacle this model does not have.
    pub fn describe(&self, contact: &Contact) -> String {
        match *contact {
            Contact::SelfCollision { a, b } => {
                format!("{} hits {}", self.link_name(a), self.link_name(b))
            }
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

/// Working memory of [`PreparedCheck::check`]: the links' world sphere centres. Keep one per
/// thread and reuse it; it grows once to the size a check needs and then never allocates.
#[derive(Debug, Clone, Default)]
pub struct CheckScratch {
    centres: Vec<Point3>,
}

/// The collision check of one motion: self-collision pairs with at least one moving link,
/// and the moving links against the static obstacles, each list prebuilt. Owns copies of the
/// geometry it needs (shapes are shared, not copied), so it does not borrow the model.
#[derive(Debug, Clone)]
pub struct PreparedCheck {
    /// Link index of each slot (a link taking part in some test).
    slot_link: Vec<usize>,
    /// Geometry of each slot.
    slot_geometry: Vec<LinkGeometry>,
    /// Self-collision pairs, as slots.
    self_pairs: Vec<(usize, usize)>,
    /// Slots tested against every obstacle.
    env_slots: Vec<usize>,
    obstacles: Vec<ObstacleGeometry>,
}

impl PreparedCheck {
    /// The check of `pairs` and of `env_links` (links with geometry) against the obstacles.
    pub(super) fn new(model: &CollisionModel, pairs: &PairList, env_links: &[usize]) -> Self {
        let mut slot_of = vec![usize::MAX; model.link_count()];
        let mut check = PreparedCheck {
            slot_link: Vec::new(),
            slot_geometry: Vec::new(),
            self_pairs: Vec::with_capacity(pairs.len()),
            env_slots: Vec::with_capacity(env_links.len()),
            obstacles: model.obstacle_geometry().to_vec(),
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
        for &(a, b) in pairs.pairs() {
            if let (Some(sa), Some(sb)) = (slot(a, &mut check), slot(b, &mut check)) {
                check.self_pairs.push((sa, sb));
            }
        }
        if !check.obstacles.is_empty() {
            for &link in env_links {
                if let Some(s) = slot(link, &mut check) {
                    check.env_slots.push(s);
                }
            }
        }
        check
    }

    /// A scratch already sized for this check.
    pub fn scratch(&self) -> CheckScratch {
        CheckScratch {
            centres: vec![Point3::origin(); self.slot_link.len()],
        }
    }

    /// The self-collision pairs this check tests, as link indices `(a, b)`, `a < b`.
    pub fn self_pairs(&self) -> impl ExactSizeIterator<Item = (usize, usize)> + '_ {
        self.self_pairs
            .iter()
            .map(|&(a, b)| (self.slot_link[a], self.slot_link[b]))
    }

    /// The links this check tests against the static obstacles.
    pub fn env_links(&self) -> impl ExactSizeIterator<Item = usize> + '_ {
        self.env_slots.iter().map(|&s| self.slot_link[s])
    }

    /// The first collision at link poses `poses` (world pose of every robot link): moving
    /// links against obstacles first, then the self-collision pairs; `None` if collision-free.
    ///
    /// Does not allocate once `scratch` has grown to this check's size.
    ///
    /// # Panics
    /// If `poses` does not hold a pose for every robot link.
    #[inline]
    pub fn check(&self, poses: &[Iso3], scratch: &mut CheckScratch) -> Option<Contact> {
        if scratch.centres.len() < self.slot_link.len() {
            scratch
                .centres
                .resize(self.slot_link.len(), Point3::origin());
        }
        let centres = &mut scratch.centres[..self.slot_link.len()];
        for ((centre, &link), geometry) in centres
            .iter_mut()
            .zip(&self.slot_link)
            .zip(&self.slot_geometry)
        {
            *centre = poses[link] * geometry.centre;
        }
        for &s in &self.env_slots {
            let (link, geometry) = (self.slot_link[s], &self.slot_geometry[s]);
            if let Some(obstacle) = self
                .obstacles
                .iter()
                .position(|o| o.hits_link(geometry, &poses[link], &centres[s]))
            {
                return Some(Contact::Obstacle { link, obstacle });
            }
        }
        for &(sa, sb) in &self.self_pairs {
            let (ga, gb) = (&self.slot_geometry[sa], &self.slot_geometry[sb]);
            if spheres_overlap(&centres[sa], ga.radius, &centres[sb], gb.radius) {
                let (la, lb) = (self.slot_link[sa], self.slot_link[sb]);
                if ga.intersects(&poses[la], &centres[sa], gb, &poses[lb], &centres[sb]) {
                    return Some(Contact::SelfCollision { a: la, b: lb });
                }
            }
        }
        None
    }
}
