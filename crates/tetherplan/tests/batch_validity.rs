//! `ArmChecker`'s batched check (the sphere screen in SIMD lanes, then the exact tests it
//! leaves) and its single check (the same screen on one state) against the exact check alone
//! (`ArmChecker::explain`, which runs every test): the same answer on every state, for every
//! kind of carry and cable rule, in batches of 1, 3, 4, 8 and 17, on random states and on
//! states next to a contact found by bisection; and the screen alone decides most valid
//! states in free space, also for a robot whose links are many convex pieces (the fetched
//! mesh UR3).

mod support;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tetherplan::math::Iso3;
use tetherplan::motion::checker::{ArmChecker, CableRule, Carry, MotionSpec};
use tetherplan::motion::planner::StateValidity;
use tetherplan::scene::Scene;
use tetherplan::world::Group;

const BATCHES: [usize; 5] = [1, 3, 4, 8, 17];

fn random_q(rng: &mut ChaCha8Rng, group: &Group) -> Vec<f64> {
    let chain = group.chain();
    chain
        .lower()
        .iter()
        .zip(chain.upper())
        .map(|(&l, &u)| rng.random_range(l..u))
        .collect()
}

/// Every motion spec worth telling apart for `group` of `scene`: each carry (the tool at
/// the task's start, resting or held by the other arm; held with the task's first grasp;
/// absent) with each cable rule, θ checked when the tool is held.
fn specs(scene: &Scene, group: usize) -> Vec<(String, MotionSpec)> {
    let (world, task) = (&scene.world, &scene.task);
    let other = (0..world.groups().len()).find(|&g| g != group);
    let grasp: Iso3 = task.grasps[0].pose;
    let mut carries = vec![
        ("resting", Carry::Resting(task.start)),
        ("held", Carry::Held(grasp)),
        ("absent", Carry::Absent),
    ];
    if let Some(holder) = other {
        carries.push((
            "held by the other arm",
            Carry::HeldByOther {
                pose: task.start,
                holder,
            },
        ));
    }
    let mut specs = Vec::new();
    for (name, carry) in carries {
        for cable in [CableRule::Ignore, CableRule::Whole, CableRule::AfterGrasp] {
            specs.push((
                format!("{name}, cable {cable:?}"),
                MotionSpec {
                    carry,
                    cable,
                    check_theta: matches!(carry, Carry::Held(_)),
                },
            ));
        }
    }
    specs
}

/// The last valid and first invalid states of a bisection from `valid` to `invalid` (by
/// the exact check) along the segment between them, and states a little either side.
///
/// The two ends are within 1e-12 of the segment's length of a contact (or of θ's bound, or
/// of the clearance's length on the cable): there the exact check's own answer depends on
/// the separating axes the thread's earlier checks left (`collision::hull`), so they are
/// only checked to be left to the exact tests. The others, from 1e-6 of the length, are
/// compared.
fn boundary(
    checker: &ArmChecker,
    valid: &[f64],
    invalid: &[f64],
) -> ([Vec<f64>; 2], Vec<Vec<f64>>) {
    let at = |t: f64| -> Vec<f64> {
        valid
            .iter()
            .zip(invalid)
            .map(|(a, b)| a + (b - a) * t)
            .collect()
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..40 {
        let mid = (lo + hi) / 2.0;
        if checker.explain(&at(mid)).is_none() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mut near = Vec::new();
    for step in [1e-6, 1e-5, 1e-4, 1e-3] {
        near.push(at(lo - step));
        near.push(at(hi + step));
    }
    ([at(lo), at(hi)], near)
}

/// Checks `states` every way; returns how many the exact check finds valid.
fn assert_agree(label: &str, checker: &ArmChecker, states: &[Vec<f64>]) -> usize {
    let truth: Vec<bool> = states
        .iter()
        .map(|q| checker.explain(q).is_none())
        .collect();
    for (q, &expected) in states.iter().zip(&truth) {
        assert_eq!(checker.is_valid(q), expected, "{label}: is_valid at {q:?}");
    }
    let flat: Vec<f64> = states.iter().flatten().copied().collect();
    let dof = states.first().map_or(0, Vec::len);
    for batch in BATCHES {
        for (start, chunk) in (0..states.len()).step_by(batch).zip(truth.chunks(batch)) {
            let values = &flat[start * dof..(start + chunk.len()) * dof];
            let mut valid = vec![!chunk[0]; chunk.len()];
            checker.check_batch(values, &mut valid);
            for (i, (&got, &expected)) in valid.iter().zip(chunk).enumerate() {
                assert_eq!(
                    got,
                    expected,
                    "{label}: batch of {batch}, state {} at {:?}",
                    start + i,
                    states[start + i]
                );
            }
        }
    }
    truth.iter().filter(|&&v| v).count()
}

/// Random states and states near contacts of every spec of every group of `scene`.
fn agree_on(scene: &Scene, random: usize, boundaries: usize, seed: u64) {
    let world = &scene.world;
    let home = world.home_configuration();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for (g, group) in world.groups().iter().enumerate() {
        for (name, spec) in specs(scene, g) {
            let label = format!("{} {name}", group.name());
            let checker = ArmChecker::new(world, group, &home, spec).expect("a checker");
            let states: Vec<Vec<f64>> = (0..random).map(|_| random_q(&mut rng, group)).collect();
            let valid = assert_agree(&label, &checker, &states);
            if checker.static_contact().is_some() {
                continue;
            }
            assert!(
                valid > 0 && valid < states.len(),
                "{label}: {valid} of {} random states valid",
                states.len()
            );
            let (free, hit): (Vec<&Vec<f64>>, Vec<&Vec<f64>>) =
                states.iter().partition(|q| checker.explain(q).is_none());
            let mut near = Vec::new();
            for k in 0..boundaries {
                let (edge, around) = boundary(&checker, free[k % free.len()], hit[k % hit.len()]);
                for q in &edge {
                    assert!(
                        !checker.screened(q),
                        "{label}: the screen decides {q:?}, next to a contact"
                    );
                }
                near.extend(around);
            }
            assert_agree(&format!("{label}, near contacts"), &checker, &near);
        }
    }
}

#[test]
fn batches_agree_with_the_exact_check_on_the_paper_scene() {
    agree_on(&support::paper(), 1000, 40, 1);
}

#[test]
fn batches_agree_with_the_exact_check_on_the_dual_panda() {
    if support::fetched("dual_panda").is_none() {
        return;
    }
    agree_on(&support::bundled_scene("dual_panda.toml"), 600, 25, 2);
}

/// A scene of the fetched UR3 with its STL collision meshes (concave ones cut into 22 to
/// 420 convex pieces a link), written to `dir`: with `near`, a box beside it and the tool
/// resting within its reach; without, nothing but the tool 3 m away. `None` when the robot
/// is not fetched.
fn mesh_ur3(dir: &std::path::Path, near: bool) -> Option<Scene> {
    let urdf = support::fetched("example-robot-data/robots/ur_description/urdf/ur3_robot.urdf")?;
    let (x, block) = if near {
        (
            0.3,
            "[[environment]]\nname = \"block\"\ntype = \"box\"\nsize = [0.1, 0.3, 0.2]\n\
             pose = { xyz = [-0.3, 0.0, 0.1] }\n",
        )
    } else {
        (3.0, "")
    };
    let toml = format!(
        r#"
[robot]
urdf = "{urdf}"

[[robot.groups]]
name = "arm"
base_link = "base_link"
tip_link = "tool0"
ik = "ur"
home_deg = [0.0, -90.0, 90.0, -90.0, -90.0, 0.0]

[tool]
name = "screwdriver"
mass_kg = 0.3
center_of_mass = [0.0, 0.0, -0.03]
connection_point = [0.0, 0.0, 0.075]

[[tool.shapes]]
type = "cylinder"
radius = 0.016
length = 0.15
pose = {{ xyz = [0.0, 0.0, 0.0] }}

[tool.start]
xyz = [{x}, 0.1, 0.2]

[balancer]
anchor = [{x}, 0.1, 0.9]
reference = "world_z"
threshold_deg = 95.0
tension_n = 3.0
cable_radius = 0.004
grasp_clearance = 0.04

{block}
[task]
arm = "arm"
mode = "constrained"
approach_distance = 0.08

[task.goal]
xyz = [{x}, -0.1, 0.2]

[[task.grasps]]
name = "front"
pose = {{ xyz = [0.0, 0.0, 0.0], rpy_deg = [90.0, 0.0, 90.0] }}
"#,
        urdf = urdf.display()
    );
    let file = dir.join(format!("ur3_mesh_{near}.toml"));
    std::fs::write(&file, toml).expect("write the mesh UR3 scene");
    Some(Scene::load(&file).expect("the mesh UR3 scene loads"))
}

/// A robot of many-piece links: the screen tests two such links by the balls of the hulls
/// of all their pieces (and leaves them to the exact tests against the box, the tool and
/// the cable), with the same answers; and, with nothing else near, it decides most valid
/// states alone (59 % when measured).
#[test]
fn batches_agree_with_the_exact_check_on_the_mesh_ur3() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let Some(scene) = mesh_ur3(dir.path(), true) else {
        return;
    };
    agree_on(&scene, 120, 8, 5);
    let Some(scene) = mesh_ur3(dir.path(), false) else {
        return;
    };
    agree_on(&scene, 120, 8, 6);
    let world = &scene.world;
    let group = &world.groups()[0];
    let spec = MotionSpec {
        carry: Carry::Resting(scene.task.start),
        cable: CableRule::Whole,
        check_theta: false,
    };
    let checker =
        ArmChecker::new(world, group, &world.home_configuration(), spec).expect("a checker");
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let valid: Vec<Vec<f64>> = std::iter::repeat_with(|| random_q(&mut rng, group))
        .take(5_000)
        .filter(|q| checker.explain(q).is_none())
        .take(300)
        .collect();
    assert!(valid.len() > 100, "{} valid states", valid.len());
    let decided = valid.iter().filter(|q| checker.screened(q)).count();
    assert!(
        decided * 2 >= valid.len(),
        "the screen decides {decided} of {} valid states",
        valid.len()
    );
}

/// States the screen cannot take (not finite, far beyond any limit) and batches whose
/// values do not divide evenly: the answers of one state at a time.
#[test]
fn odd_values_and_layouts_agree() {
    let scene = support::paper();
    let world = &scene.world;
    let group = &world.groups()[0];
    let home = world.home_configuration();
    let spec = MotionSpec {
        carry: Carry::Held(scene.task.grasps[0].pose),
        cable: CableRule::AfterGrasp,
        check_theta: true,
    };
    let checker = ArmChecker::new(world, group, &home, spec).expect("a checker");
    let dof = group.chain().dof();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut states = Vec::new();
    for bad in [f64::NAN, f64::INFINITY, -f64::INFINITY, 1e300, 2e4, -2e4] {
        let mut q = random_q(&mut rng, group);
        q[rng.random_range(0..dof)] = bad;
        states.push(q);
    }
    states.extend((0..10).map(|_| random_q(&mut rng, group)));
    assert_agree("odd values", &checker, &states);
    // One value short of two states, and extra values: the default's layout.
    let flat: Vec<f64> = states.iter().flatten().copied().collect();
    let one_by_one = |q: &[f64]| checker.is_valid(q);
    for (len, n) in [(2 * dof - 1, 2), (3 * dof + 2, 3), (dof, 5), (0, 3)] {
        let mut got = vec![false; n];
        let mut expected = vec![true; n];
        if len / n > 0 {
            one_by_one.check_batch(&flat[..len], &mut expected);
        } else {
            // (The default cannot split fewer values than states: each is the empty state.)
            expected.iter_mut().for_each(|v| *v = checker.is_valid(&[]));
        }
        checker.check_batch(&flat[..len], &mut got);
        assert_eq!(got, expected, "{len} values for {n} states");
    }
}

/// The fast path is taken: the screen alone decides most valid states of each arm of the
/// paper scene with the tool resting and the whole cable an obstacle (90 % when measured),
/// and with the tool held (87 %: the hanging cable, which passes near the torso's boxes, is
/// tested against their edges too).
#[test]
fn the_screen_decides_most_valid_states() {
    let scene = support::paper();
    let world = &scene.world;
    let home = world.home_configuration();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for (name, carry, cable) in [
        (
            "resting",
            Carry::Resting(scene.task.start),
            CableRule::Whole,
        ),
        (
            "held",
            Carry::Held(scene.task.grasps[0].pose),
            CableRule::AfterGrasp,
        ),
    ] {
        for group in world.groups() {
            let spec = MotionSpec {
                carry,
                cable,
                check_theta: matches!(carry, Carry::Held(_)),
            };
            let checker = ArmChecker::new(world, group, &home, spec).expect("a checker");
            let valid: Vec<Vec<f64>> = std::iter::repeat_with(|| random_q(&mut rng, group))
                .take(20_000)
                .filter(|q| checker.explain(q).is_none())
                .take(500)
                .collect();
            assert!(valid.len() > 100, "{name}: {} valid states", valid.len());
            let decided = valid.iter().filter(|q| checker.screened(q)).count();
            let least = 0.8;
            assert!(
                decided as f64 >= least * valid.len() as f64,
                "{} {name}: the screen decides {decided} of {} valid states",
                group.name(),
                valid.len()
            );
        }
    }
}

/// The screen also proves contacts: of the random states of the paper scene the exact check
/// rejects, with the tool resting, it decides most alone (a link's inner ball reaching into
/// the table, the torso's boxes or the resting tool; 70 % when measured), so a batch needs
/// no exact test for them.
#[test]
fn the_screen_proves_most_contacts() {
    let scene = support::paper();
    let world = &scene.world;
    let home = world.home_configuration();
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    for group in world.groups() {
        let spec = MotionSpec {
            carry: Carry::Resting(scene.task.start),
            cable: CableRule::Whole,
            check_theta: false,
        };
        let checker = ArmChecker::new(world, group, &home, spec).expect("a checker");
        let invalid: Vec<Vec<f64>> = std::iter::repeat_with(|| random_q(&mut rng, group))
            .take(2_000)
            .filter(|q| checker.explain(q).is_some())
            .take(500)
            .collect();
        assert!(invalid.len() > 100, "{} invalid states", invalid.len());
        let decided = invalid.iter().filter(|q| checker.screened(q)).count();
        assert!(
            decided as f64 >= 0.6 * invalid.len() as f64,
            "{}: the screen decides {decided} of {} invalid states",
            group.name(),
            invalid.len()
        );
    }
}
