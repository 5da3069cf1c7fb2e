//! [`LinkMask`]: a set of robot links as a bitset.

use crate::robot::Robot;

/// A set of link indices (a bitset over [`Robot::links`]).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct LinkMask {
    words: Vec<u64>,
    len: usize,
}

impl LinkMask {
    /// The empty set over `link_count` links.
    pub fn new(link_count: usize) -> Self {
        LinkMask {
            words: vec![0; link_count.div_ceil(64)],
            len: link_count,
        }
    }

    /// The set of every link of `link_count` links.
    pub fn all(link_count: usize) -> Self {
        let mut mask = LinkMask::new(link_count);
        for link in 0..link_count {
            mask.insert(link);
        }
        mask
    }

    /// The set holding `links`, over `link_count` links.
    ///
    /// # Panics
    /// If a link index is not below `link_count`.
    pub fn from_links(link_count: usize, links: &[usize]) -> Self {
        let mut mask = LinkMask::new(link_count);
        for &link in links {
            mask.insert(link);
        }
        mask
    }

    /// The links whose pose depends on any of `joints` (indices in [`Robot::joints`]): the
    /// moving set of a motion of those joints.
    pub fn moved_by(robot: &Robot, joints: &[usize]) -> Self {
        LinkMask::from_links(robot.links().len(), &robot.links_moved_by(joints))
    }

    /// Number of links the mask ranges over (not the number of members).
    pub fn link_count(&self) -> usize {
        self.len
    }

    /// Adds `link` to the set.
    ///
    /// # Panics
    /// If `link` is not below [`LinkMask::link_count`].
    pub fn insert(&mut self, link: usize) {
        assert!(
            link < self.len,
            "link {link} out of range for a mask over {} links",
            self.len
        );
        self.words[link / 64] |= 1 << (link % 64);
    }

    /// Whether `link` is in the set (links out of range are not).
    #[inline]
    pub fn contains(&self, link: usize) -> bool {
        self.words
            .get(link / 64)
            .is_some_and(|w| w & (1 << (link % 64)) != 0)
    }

    /// The members, in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len).filter(|&l| self.contains(l))
    }

    /// Whether the set has no member.
    pub fn is_empty(&self) -> bool {
        self.words.iter().all(|&w| w == 0)
    }
}
