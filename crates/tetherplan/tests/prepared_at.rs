//! `CollisionModel::prepare_at` (the links that do not move placed in the world once) against
//! `CollisionModel::prepare` (every link transformed per state) on the paper scene: the same
//! verdict on random states of either arm, with the other arm at random configurations, at
//! the planning margin and without it, and on states next to a contact found by bisection.

mod support;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tetherplan::collision::{LinkMask, PreparedCheck};
use tetherplan::math::Iso3;
use tetherplan::world::{set_arm, Group, World};

fn paper_world() -> World {
    support::paper().world
}

fn random_q(rng: &mut ChaCha8Rng, lower: &[f64], upper: &[f64]) -> Vec<f64> {
    lower
        .iter()
        .zip(upper)
        .map(|(&l, &u)| rng.random_range(l..u))
        .collect()
}

/// The poses of every link with `group` at `arm_q` and the other joints at `base`.
fn poses_at(world: &World, group: &Group, base: &[f64], arm_q: &[f64]) -> Vec<Iso3> {
    let mut q = base.to_vec();
    set_arm(&mut q, group.chain(), arm_q);
    world.link_poses(&q)
}

/// Whether the two checks collide at `arm_q`, `(reference, fixed)`.
fn verdicts(
    world: &World,
    group: &Group,
    base: &[f64],
    arm_q: &[f64],
    checks: (&PreparedCheck, &PreparedCheck),
) -> (bool, bool) {
    let poses = poses_at(world, group, base, arm_q);
    let mut scratch = Default::default();
    (
        checks.0.check(&poses, &mut scratch).is_some(),
        checks.1.check(&poses, &mut scratch).is_some(),
    )
}

/// Compares the two checks on `states` random states per base configuration of the other
/// joints, and on the boundary points between colliding and free states; returns the counts
/// of (free, colliding, boundary pairs) states checked.
fn compare(world: &World, seed: u64, bases: usize, states: usize) -> (usize, usize, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let dof = world.robot().dof();
    let (mut free, mut colliding, mut boundaries) = (0, 0, 0);
    for group in world.groups() {
        let moving = LinkMask::from_links(world.robot().links().len(), group.moving_links());
        let reference = world.collision().prepare(&moving);
        for _ in 0..bases {
            let mut base = vec![0.0; dof];
            for other in world.groups() {
                let q = random_q(&mut rng, other.chain().lower(), other.chain().upper());
                set_arm(&mut base, other.chain(), &q);
            }
            let fixed = world
                .collision()
                .prepare_at(&moving, &world.link_poses(&base));
            assert_eq!(
                fixed.self_pairs().collect::<Vec<_>>(),
                reference.self_pairs().collect::<Vec<_>>()
            );
            let checks = (&reference, &fixed);
            let (lower, upper) = (group.chain().lower(), group.chain().upper());
            let mut last: Option<(Vec<f64>, bool)> = None;
            for _ in 0..states {
                let q = random_q(&mut rng, lower, upper);
                let (want, got) = verdicts(world, group, &base, &q, checks);
                assert_eq!(got, want, "group {} at {q:?}, base {base:?}", group.name());
                if want {
                    colliding += 1;
                } else {
                    free += 1;
                }
                // Bisect towards the contact between this state and the previous one when
                // their verdicts differ, and compare on both sides of it.
                if let Some((prev, prev_hit)) = last.take() {
                    if prev_hit != want {
                        let (mut a, mut b) = (prev, q.clone());
                        for _ in 0..40 {
                            let mid: Vec<f64> =
                                a.iter().zip(&b).map(|(x, y)| 0.5 * (x + y)).collect();
                            let (want_mid, got_mid) = verdicts(world, group, &base, &mid, checks);
                            assert_eq!(got_mid, want_mid, "group {} at {mid:?}", group.name());
                            if want_mid == prev_hit {
                                a = mid;
                            } else {
                                b = mid;
                            }
                        }
                        boundaries += 1;
                    }
                }
                last = Some((q, want));
            }
        }
    }
    (free, colliding, boundaries)
}

#[test]
fn fixed_links_give_the_same_verdicts_at_the_planning_margin() {
    let world = paper_world();
    assert!(world.planning_margin() > 0.0);
    let (free, colliding, boundaries) = compare(&world, 1, 24, 400);
    // Both verdicts occur often enough for the comparison to mean something.
    assert!(
        free > 1000 && colliding > 1000,
        "{free} free, {colliding} colliding"
    );
    assert!(boundaries > 500, "{boundaries} boundaries");
}

#[test]
fn fixed_links_give_the_same_verdicts_without_a_margin() {
    let world = paper_world()
        .with_planning_margin(0.0)
        .expect("a zero margin is valid");
    let (free, colliding, boundaries) = compare(&world, 2, 12, 400);
    assert!(
        free > 500 && colliding > 500,
        "{free} free, {colliding} colliding"
    );
    assert!(boundaries > 250, "{boundaries} boundaries");
}
