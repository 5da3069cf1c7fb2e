//! Which arm can pick the tool at a task's start and which can place it at its goal: the
//! test behind the handover layout's rule (`assets/scenes/paper_handover.toml`).
//!
//! An arm can pick at the start when a node (arm, grasp, start) of the regrasp graph is
//! valid: some grasp has an IK branch reached by a valid straight approach. It can place at
//! the goal when some grasp holds the tool there validly and retreats straight. No motion is
//! planned.

use super::{cell_task, GOAL_PITCHES_DEG, START_ROLLS_DEG};
use tetherplan::error::Result;
use tetherplan::regrasp::graph::Place;
use tetherplan::regrasp::handover::{HandoverSettings, Orientations};
use tetherplan::regrasp::{arms_with_a_node, RegraspSettings};
use tetherplan::scene::Scene;

/// The arms that can pick and place in each row and column of the experiment on a layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Reach {
    /// Per start roll of [`START_ROLLS_DEG`]: the names of the arms that can pick there.
    pub pick: Vec<Vec<String>>,
    /// Per goal pitch of [`GOAL_PITCHES_DEG`]: the names of the arms that can place there.
    pub place: Vec<Vec<String>>,
}

/// The [`Reach`] of the experiment's rows and columns on `scene` (constrained mode).
pub fn reach(scene: &Scene) -> Result<Reach> {
    let pick = START_ROLLS_DEG
        .iter()
        .map(|&roll| arms_at(scene, roll, 0.0, Place::Start))
        .collect::<Result<_>>()?;
    let place = GOAL_PITCHES_DEG
        .iter()
        .map(|&pitch| arms_at(scene, 0.0, pitch, Place::Goal))
        .collect::<Result<_>>()?;
    Ok(Reach { pick, place })
}

/// The names of the arms with a valid node at `place` in the cell (`roll`, `pitch`).
fn arms_at(scene: &Scene, roll: f64, pitch: f64, place: Place) -> Result<Vec<String>> {
    let task = cell_task(scene, true, roll, pitch);
    let settings = RegraspSettings {
        handover: HandoverSettings {
            positions: Some(Vec::new()),
            orientations: Orientations::RpyDeg(Vec::new()),
        },
        ..RegraspSettings::default()
    };
    let arms = arms_with_a_node(&scene.world, &task, &scene.settings, &settings, place)?;
    let arms = arms
        .into_iter()
        .map(|arm| scene.world.groups()[arm].name().to_string())
        .collect();
    Ok(arms)
}

impl Reach {
    /// The rows and columns as text, one line each.
    pub fn render(&self) -> String {
        let mut out = String::from("start roll: arms that can pick\n");
        for (roll, arms) in START_ROLLS_DEG.iter().zip(&self.pick) {
            out.push_str(&format!("  {roll:>4}°: {}\n", arms.join(", ")));
        }
        out.push_str("goal pitch: arms that can place\n");
        for (pitch, arms) in GOAL_PITCHES_DEG.iter().zip(&self.place) {
            out.push_str(&format!("  {pitch:>4}°: {}\n", arms.join(", ")));
        }
        out
    }
}
