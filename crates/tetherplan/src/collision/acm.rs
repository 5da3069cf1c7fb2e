//! The allowed-collision matrix: link pairs that are never tested against each other.
//!
//! Built from the kinematic tree ([`Acm::adjacent`]), from an SRDF file's
//! `<disable_collisions>` entries ([`Acm::from_srdf_file`]) and by sampling random
//! configurations ([`Acm::sample_never_colliding`], in [`super::sampling`]).
//!
//! **One policy, as MoveIt has it.** Every pair the matrix allows for a reason of the robot's
//! own set-up (the tree, or the SRDF for any reason: `Adjacent`, `Never`, `Default`,
//! `Always`, `User`) is trusted ([`Acm::is_trusted`]): the planner's checker, the independent
//! certifier and the soak's oracle all skip it. Pairs that tetherplan itself found by
//! sampling, without an SRDF, are a reason of their own, [`AllowReason::Sampled`]: the
//! planner skips them, the certifier and the oracle keep checking them (sampling can miss a
//! rare contact).

use crate::error::{Error, Result};
use crate::robot::{JointKind, Robot};
use std::fmt::Write as _;
use std::path::Path;

/// Why a pair of links is allowed to collide (the SRDF `reason` attribute).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AllowReason {
    /// The links are joined by a joint, by a chain of fixed joints, or through links without
    /// geometry (SRDF `Adjacent`).
    Adjacent,
    /// The robot's SRDF says the links were never in collision in any sampled
    /// configuration (SRDF `Never`, sampled by MoveIt's setup assistant on the real meshes).
    Never,
    /// The robot's SRDF says the links are in contact at the default pose (SRDF `Default`).
    Default,
    /// tetherplan found the links never in collision in its own sampled configurations
    /// (no SRDF given; spelled `Sampled` in its cache): skipped by the planner, checked by
    /// the certifier and the oracle.
    Sampled,
    /// The links were in collision in every sampled configuration (SRDF `Always`).
    Always,
    /// Allowed by the user (SRDF `User`, and any reason tetherplan does not know).
    User,
}

impl AllowReason {
    /// The SRDF spelling of the reason.
    pub fn as_str(self) -> &'static str {
        match self {
            AllowReason::Adjacent => "Adjacent",
            AllowReason::Never => "Never",
            AllowReason::Default => "Default",
            AllowReason::Sampled => "Sampled",
            AllowReason::Always => "Always",
            AllowReason::User => "User",
        }
    }

    /// Whether the certifier and the oracle trust the pair without checking it: every
    /// reason but [`AllowReason::Sampled`].
    pub fn is_trusted(self) -> bool {
        self != AllowReason::Sampled
    }

    /// The rule a pair allowed for this reason falls under, for messages: `adjacent links`,
    /// `SRDF <reason>`, `sampled pairs` or `user`.
    pub fn rule(self) -> String {
        match self {
            AllowReason::Adjacent => "adjacent links".to_string(),
            AllowReason::Sampled => "sampled pairs".to_string(),
            other => format!("SRDF {}", other.as_str()),
        }
    }

    /// Parses an SRDF reason; unknown or missing reasons are [`AllowReason::User`].
    pub fn from_srdf(reason: Option<&str>) -> Self {
        match reason {
            Some("Adjacent") => AllowReason::Adjacent,
            Some("Never") => AllowReason::Never,
            Some("Default") => AllowReason::Default,
            Some("Sampled") => AllowReason::Sampled,
            Some("Always") => AllowReason::Always,
            _ => AllowReason::User,
        }
    }
}

/// A symmetric matrix over link indices: which link pairs are allowed to collide (and so are
/// never tested), each with the reason it was allowed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Acm {
    n: usize,
    entries: Vec<Option<AllowReason>>,
}

impl Acm {
    /// The matrix over `link_count` links with no pair allowed.
    pub fn empty(link_count: usize) -> Self {
        Acm {
            n: link_count,
            entries: vec![None; link_count * link_count],
        }
    }

    /// Pairs that are adjacent in the kinematic tree, as MoveIt's setup assistant finds them.
    ///
    /// Allowed (reason [`AllowReason::Adjacent`]), among links that have collision geometry:
    /// the parent and child of each joint; links joined through links without geometry (such
    /// links are transparent: their neighbours become neighbours of each other); and every
    /// pair of links joined by a chain of fixed joints only, since they never move relative
    /// to each other. Pairs involving a link without geometry are irrelevant and left out.
    pub fn adjacent(robot: &Robot) -> Self {
        let links = robot.links();
        let n = links.len();
        let has_geometry = |l: usize| !links[l].collision.is_empty();
        let mut neighbours: Vec<Vec<(usize, bool)>> = vec![Vec::new(); n];
        for joint in robot.joints() {
            let fixed = joint.kind == JointKind::Fixed;
            neighbours[joint.parent_link].push((joint.child_link, fixed));
            neighbours[joint.child_link].push((joint.parent_link, fixed));
        }
        let mut acm = Acm::empty(n);
        let mut seen = vec![false; n];
        let mut stack = Vec::new();
        for start in (0..n).filter(|&l| has_geometry(l)) {
            // Neighbours through geometry-less links: walk on, stop at links with geometry.
            seen.fill(false);
            seen[start] = true;
            stack.push(start);
            while let Some(link) = stack.pop() {
                for &(next, _) in &neighbours[link] {
                    if !seen[next] {
                        seen[next] = true;
                        if has_geometry(next) {
                            acm.allow_because(start, next, AllowReason::Adjacent);
                        } else {
                            stack.push(next);
                        }
                    }
                }
            }
            // Links rigidly attached through fixed joints, whatever their geometry.
            seen.fill(false);
            seen[start] = true;
            stack.push(start);
            while let Some(link) = stack.pop() {
                for &(next, fixed) in &neighbours[link] {
                    if fixed && !seen[next] {
                        seen[next] = true;
                        if has_geometry(next) {
                            acm.allow_because(start, next, AllowReason::Adjacent);
                        }
                        stack.push(next);
                    }
                }
            }
        }
        acm
    }

    /// Number of links the matrix ranges over.
    pub fn link_count(&self) -> usize {
        self.n
    }

    /// Allows the pair `(a, b)` for reason [`AllowReason::User`].
    ///
    /// # Panics
    /// If `a` or `b` is not below [`Acm::link_count`].
    pub fn allow(&mut self, a: usize, b: usize) {
        self.allow_because(a, b, AllowReason::User);
    }

    /// Allows the pair `(a, b)`, recording `reason` (replacing an earlier reason).
    ///
    /// # Panics
    /// If `a` or `b` is not below [`Acm::link_count`].
    pub fn allow_because(&mut self, a: usize, b: usize, reason: AllowReason) {
        assert!(
            a < self.n && b < self.n,
            "link pair ({a}, {b}) out of range for {} links",
            self.n
        );
        self.entries[a * self.n + b] = Some(reason);
        self.entries[b * self.n + a] = Some(reason);
    }

    /// Whether the pair `(a, b)` is allowed to collide (pairs out of range are not).
    #[inline]
    pub fn is_allowed(&self, a: usize, b: usize) -> bool {
        self.reason(a, b).is_some()
    }

    /// Why the pair `(a, b)` is allowed, or `None` if it is not (or is out of range).
    pub fn reason(&self, a: usize, b: usize) -> Option<AllowReason> {
        if a < self.n && b < self.n {
            self.entries[a * self.n + b]
        } else {
            None
        }
    }

    /// Whether the pair `(a, b)` is allowed for a reason the certifier and the oracle trust
    /// ([`AllowReason::is_trusted`]): they do not check it.
    #[inline]
    pub fn is_trusted(&self, a: usize, b: usize) -> bool {
        self.reason(a, b).is_some_and(AllowReason::is_trusted)
    }

    /// The rule under which the pair `(a, b)` is or is not checked, for failure messages:
    /// for a pair the matrix does not allow, "checked: not adjacent, not disabled by the
    /// SRDF or by sampling"; for a sampled pair, that the certifier checks it; for any other,
    /// the rule that disables it.
    pub fn pair_rule(&self, a: usize, b: usize) -> String {
        match self.reason(a, b) {
            None => "checked: not adjacent, not disabled by the SRDF or by sampling".to_string(),
            Some(AllowReason::Sampled) => {
                "sampled pairs: skipped by the planner, checked by the certifier".to_string()
            }
            Some(reason) => format!("disabled: {}", reason.rule()),
        }
    }

    /// Every allowed pair `(a, b, reason)` with `a < b`, in increasing order.
    pub fn allowed_pairs(&self) -> impl Iterator<Item = (usize, usize, AllowReason)> + '_ {
        (0..self.n).flat_map(move |a| {
            (a + 1..self.n).filter_map(move |b| self.entries[a * self.n + b].map(|r| (a, b, r)))
        })
    }

    /// Adds every pair allowed in `other` that is not yet allowed here (keeping this matrix's
    /// reasons where both allow a pair).
    ///
    /// # Panics
    /// If `other` ranges over a different number of links.
    pub fn union_with(&mut self, other: &Acm) {
        assert_eq!(
            self.n, other.n,
            "allowed-collision matrices over different link counts"
        );
        for (mine, theirs) in self.entries.iter_mut().zip(&other.entries) {
            if mine.is_none() {
                *mine = *theirs;
            }
        }
    }

    /// The pairs of an SRDF document's `<disable_collisions link1=".." link2=".." reason=".."/>`
    /// elements (anything else in the document is ignored).
    pub fn from_srdf_str(robot: &Robot, xml: &str) -> Result<Self> {
        Acm::parse_srdf(robot, xml, Path::new("<string>"))
    }

    /// Reads the `<disable_collisions>` pairs of the SRDF file at `path`, see
    /// [`Acm::from_srdf_str`].
    pub fn from_srdf_file(robot: &Robot, path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let xml = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Acm::parse_srdf(robot, &xml, path)
    }

    fn parse_srdf(robot: &Robot, xml: &str, path: &Path) -> Result<Self> {
        let srdf_error = |message: String| Error::Srdf {
            path: path.to_path_buf(),
            message,
        };
        let doc = roxmltree::Document::parse(xml).map_err(|e| srdf_error(e.to_string()))?;
        let mut acm = Acm::empty(robot.links().len());
        for node in doc
            .descendants()
            .filter(|n| n.has_tag_name("disable_collisions"))
        {
            let line = doc.text_pos_at(node.range().start).row;
            let link = |attribute: &str| -> Result<usize> {
                let name = node.attribute(attribute).ok_or_else(|| {
                    srdf_error(format!(
                        "line {line}: <disable_collisions> has no `{attribute}`"
                    ))
                })?;
                robot.link_index(name).ok_or_else(|| {
                    srdf_error(format!(
                        "line {line}: {attribute} `{name}` is not a link of robot `{}`",
                        robot.name
                    ))
                })
            };
            let (a, b) = (link("link1")?, link("link2")?);
            acm.allow_because(a, b, AllowReason::from_srdf(node.attribute("reason")));
        }
        Ok(acm)
    }

    /// An SRDF document holding one `<disable_collisions>` element per allowed pair, with its
    /// reason; [`Acm::from_srdf_str`] reads it back to an equal matrix.
    ///
    /// # Panics
    /// If the matrix was not built for `robot` (different link count).
    pub fn to_srdf(&self, robot: &Robot) -> String {
        assert_eq!(
            self.n,
            robot.links().len(),
            "allowed-collision matrix built for another robot"
        );
        let links = robot.links();
        let mut out = String::from("<?xml version=\"1.0\"?>\n");
        // Writing to a String cannot fail.
        let _ = writeln!(
            out,
            "<robot name=\"{}\">",
            crate::markup::escape(&robot.name)
        );
        for (a, b, reason) in self.allowed_pairs() {
            let _ = writeln!(
                out,
                "  <disable_collisions link1=\"{}\" link2=\"{}\" reason=\"{}\"/>",
                crate::markup::escape(&links[a].name),
                crate::markup::escape(&links[b].name),
                reason.as_str()
            );
        }
        out.push_str("</robot>\n");
        out
    }
}
