//! Which whole-turn variant of a goal configuration a motion's start can reach.
//!
//! A revolute joint with a range wider than 2π reaches the same angle at values 2π apart,
//! and IK returns the variant nearest the arm's current value. But a joint cannot always
//! turn through every angle: a UR elbow at ±180° folds the forearm into the upper arm
//! whatever the wrist does, so an elbow at 264° is a different connected component of the
//! free space from an elbow at 120°, even though −96° (the same angle) is reachable. No
//! planner connects such a goal, whatever its budget.
//!
//! A *wall* of joint `i` is an angle bin in which every sampled state with joint `i` there
//! (the joints before it at the start's values, the joints after it random) collides, with
//! the tool as carried and without θ or the cable (whose limits the other joints can
//! usually work around). [`into_reach`] moves every goal path by whole turns so that each
//! joint reaches its goal value without crossing a wall, and drops goals that a wall
//! separates from the start on both ways round. It is a heuristic for *which* goals to
//! plan to; every planned motion is still checked and certified.

use crate::motion::checker::ArmChecker;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::cell::RefCell;
use std::collections::HashMap;
use std::f64::consts::{PI, TAU};

/// Width (rad) of the angle bins tested for walls.
const BIN: f64 = TAU / 36.0;
/// Random states tried per bin: a bin is a wall when all of them collide.
const SAMPLES: usize = 24;

/// The walls of one motion's joints, found lazily (each bin tested at most once).
pub struct Walls<'a> {
    checker: &'a ArmChecker<'a>,
    start: &'a [f64],
    lower: &'a [f64],
    upper: &'a [f64],
    known: RefCell<HashMap<(usize, i64), bool>>,
}

impl<'a> Walls<'a> {
    /// The walls of joints moving from `start` within `lower`..`upper`, tested with
    /// `checker` (collisions only).
    pub fn new(
        checker: &'a ArmChecker<'a>,
        start: &'a [f64],
        lower: &'a [f64],
        upper: &'a [f64],
    ) -> Self {
        Walls {
            checker,
            start,
            lower,
            upper,
            known: RefCell::new(HashMap::new()),
        }
    }

    /// Whether bin `bin` (angles `[bin·BIN, (bin+1)·BIN)`, taken modulo 2π) of joint `joint`
    /// is a wall.
    fn wall(&self, joint: usize, bin: i64) -> bool {
        let bin = bin.rem_euclid((TAU / BIN).round() as i64);
        if let Some(&known) = self.known.borrow().get(&(joint, bin)) {
            return known;
        }
        let mut rng = ChaCha8Rng::seed_from_u64(((joint as u64) << 32) | bin as u64);
        let mut q = self.start.to_vec();
        let blocked = (0..SAMPLES).all(|_| {
            q[joint] = (bin as f64 + rng.random_range(0.0..1.0)) * BIN;
            for value in q.iter_mut().skip(joint + 1) {
                *value = rng.random_range(-PI..PI);
            }
            !self.checker.check(&q)
        });
        self.known.borrow_mut().insert((joint, bin), blocked);
        blocked
    }

    fn within_limits(&self, q: &[f64]) -> bool {
        q.iter()
            .zip(self.lower.iter().zip(self.upper))
            .all(|(v, (lo, hi))| v >= lo && v <= hi)
    }

    /// Whether joint `joint` turning from `from` to `to` passes a whole wall bin.
    fn crosses_wall(&self, joint: usize, from: f64, to: f64) -> bool {
        let (lo, hi) = if from < to { (from, to) } else { (to, from) };
        // The bins lying entirely within (lo, hi).
        let first = (lo / BIN).floor() as i64 + 1;
        let last = (hi / BIN).floor() as i64 - 1;
        (first..=last).any(|bin| self.wall(joint, bin))
    }

    /// The whole turns (one per joint, in multiples of 2π) that bring `goal` to a variant
    /// the start reaches without crossing a wall, nearest first; `None` when a joint's goal
    /// angle is walled off both ways round.
    pub fn turns(&self, goal: &[f64]) -> Option<Vec<f64>> {
        goal.iter()
            .enumerate()
            .map(|(i, &g)| {
                let mut variants: Vec<f64> = (-2..=2)
                    .map(|k| g + TAU * k as f64)
                    .filter(|v| *v >= self.lower[i] - 1e-9 && *v <= self.upper[i] + 1e-9)
                    .collect();
                let s = self.start[i];
                variants.sort_by(|a, b| (a - s).abs().total_cmp(&(b - s).abs()));
                variants
                    .into_iter()
                    .find(|&v| !self.crosses_wall(i, s, v))
                    .map(|v| v - g)
            })
            .collect()
    }
}

/// `paths` (each starting at a goal of the motion) moved by whole joint turns so that the
/// start reaches each goal without crossing a wall ([`Walls::turns`]); the paths whose goal
/// is walled off are dropped.
pub fn into_reach(walls: &Walls, paths: Vec<Vec<Vec<f64>>>) -> Vec<Vec<Vec<f64>>> {
    paths
        .into_iter()
        .filter_map(|path| {
            let turns = walls.turns(path.first()?)?;
            let moved: Vec<Vec<f64>> = path
                .into_iter()
                .map(|q| q.iter().zip(&turns).map(|(v, t)| v + t).collect())
                .collect();
            moved
                .iter()
                .all(|q| walls.within_limits(q))
                .then_some(moved)
        })
        .collect()
}
