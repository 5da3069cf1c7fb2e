//! The soak command's core on a few random tasks: every returned plan re-checks clean.

use std::path::Path;
use tetherplan::error::NoPlanCause;
use tetherplan::scene::Scene;
use tetherplan_cli::experiment::soak::{soak, Region, RegionChoice};

#[test]
fn random_tasks_return_only_safe_plans_and_are_reproducible() {
    let scene = paper();
    let region = Region::for_scene(&scene, RegionChoice::Auto).expect("a region");
    assert_eq!(
        region,
        Region::Paper,
        "the paper's robot keeps the paper's draws"
    );
    let counts = soak(&scene, &region, 4, 11).expect("runs");
    assert_eq!(counts.tasks, 4);
    assert_eq!(counts.violations, 0, "{counts:?}");
    assert!(counts.plans <= counts.tasks);
    assert_eq!(counts.times_s.len(), 4);
    // The same seed gives the same outcomes (the times vary with the machine).
    let outcomes = |c: &tetherplan_cli::experiment::soak::SoakCounts| {
        (c.plans, c.violating.clone(), c.failures.clone())
    };
    let again = soak(&scene, &region, 4, 11).expect("runs");
    assert_eq!(outcomes(&again), outcomes(&counts));
    // The report ends with the plans and violations, after the causes and the times.
    let report = counts.report();
    let lines: Vec<&str> = report.lines().collect();
    let last = format!("plans: {}/4, violations: 0", counts.plans);
    assert_eq!(lines.last().copied(), Some(last.as_str()));
    let causes = lines
        .iter()
        .find(|l| l.starts_with("failures by cause: "))
        .unwrap_or_else(|| panic!("no causes line in {report}"));
    for cause in NoPlanCause::ALL {
        assert!(
            causes.contains(&format!("{} ", cause.describe())),
            "{causes}"
        );
    }
    assert!(lines
        .iter()
        .any(|l| l.starts_with("time per task: median ")));
    let handovers = format!(
        "handovers: {} of {} plans",
        counts.handover_plans, counts.plans
    );
    assert_eq!(lines[lines.len() - 2], handovers);
}

fn paper() -> Scene {
    Scene::load(
        &Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("assets/scenes/paper.toml"),
    )
    .expect("paper scene")
}

/// On another robot than the paper's (here the paper's scene with its region asked for),
/// the region is where the arms hold the tool: start cells low enough under the balancer,
/// goal cells held by one arm or both, and its description names them.
#[test]
fn the_reach_region_lies_where_the_arms_hold_the_tool() {
    let scene = paper();
    let region = Region::for_scene(&scene, RegionChoice::Reach).expect("a region");
    let Region::Reach { starts, goals } = &region else {
        panic!("not a reach region: {region:?}");
    };
    assert!(!starts.is_empty() && !goals.is_empty(), "{region:?}");
    let anchor = scene.world.tether().anchor.z;
    assert!(starts.iter().all(|c| c.centre[2] <= anchor - 0.25));
    // Both arms hold the tool somewhere, and some cells only one arm reaches.
    for arm in 0..2 {
        assert!(goals.iter().any(|c| c.arms.contains(&arm)), "arm {arm}");
    }
    assert!(goals.iter().any(|c| c.arms.len() == 1));
    let text = region.describe(&["left_arm", "right_arm"]);
    assert!(
        text.starts_with(
            "region: where the arms hold the tool (0.10 m cells, tilt ≤ 30°): starts in "
        ),
        "{text}"
    );
    assert!(text.contains("left_arm and right_arm "), "{text}");
    // The same scene gives the same region.
    assert_eq!(
        Region::for_scene(&scene, RegionChoice::Reach).expect("a region"),
        region
    );
}
