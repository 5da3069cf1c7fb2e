//! The paper scene's motions shared by the benches: the library's
//! [`tetherplan_cli::bench::problems::paper_motions`].

use tetherplan::scene::Scene;
use tetherplan_cli::bench::problems::{self, TaskMotions};

/// The transit and transfer of the first usable grasp of the paper scene's task arm.
pub fn paper_motions(scene: &Scene) -> TaskMotions<'_> {
    problems::paper_motions(scene).expect("the paper scene's task has a transit and a transfer")
}
