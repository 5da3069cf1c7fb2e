//! Cost of the state validity checker's collision check: one arm of a 20-link dual-arm robot
//! moving, against the other arm, the torso, the table and two obstacles.

#[path = "../tests/collision_support/mod.rs"]
// Shared with the collision tests; the benchmark uses only part of it.
#[allow(dead_code)]
mod collision_support;

use criterion::{criterion_group, criterion_main, Criterion};
use parry3d_f64::shape::SharedShape;
use rand::{Rng, SeedableRng};
use std::hint::black_box;
use tetherplan::collision::{Acm, CollisionModel, LinkMask, Obstacle, DEFAULT_SAMPLES};
use tetherplan::math::{Iso3, Point3};

fn bench_prepared_check(c: &mut Criterion) {
    let robot = collision_support::dual_arm();
    let acm = Acm::sample_never_colliding(&robot, Acm::adjacent(&robot), DEFAULT_SAMPLES, 1)
        .expect("hand-made robot has finite limits");
    let obstacles = vec![
        Obstacle {
            name: "crate".into(),
            pose: Iso3::translation(0.3, 0.0, 0.15),
            shape: SharedShape::cuboid(0.15, 0.15, 0.15),
        },
        Obstacle {
            name: "wall".into(),
            pose: Iso3::translation(0.0, 1.2, 0.5),
            shape: SharedShape::cuboid(1.0, 0.05, 1.0),
        },
    ];
    let model = CollisionModel::new(&robot, &acm, obstacles).expect("matrix built for the robot");
    let left: Vec<usize> = (0..robot.joints().len())
        .filter(|&j| robot.joints()[j].name.starts_with("left_"))
        .collect();
    let moving = LinkMask::moved_by(&robot, &left);
    let check = model.prepare(&moving);
    let mut scratch = check.scratch();
    println!(
        "dual arm: {} links, {} self pairs in the model, {} for the left arm, {} links vs obstacles",
        robot.links().len(),
        model.self_pairs().len(),
        check.self_pairs().len(),
        check.env_links().len()
    );

    // Random configurations of the left arm, the rest at zero; poses precomputed.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let descendants = robot.descendant_joints(&left);
    let mut all_poses = Vec::new();
    let mut q = vec![0.0; robot.dof()];
    let mut base_poses = vec![Iso3::identity(); robot.links().len()];
    robot.link_poses(&q, &Iso3::identity(), &mut base_poses);
    let mut colliding = 0;
    for _ in 0..256 {
        for &j in &left {
            if let Some(i) = robot.joints()[j].dof_index {
                q[i] = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            }
        }
        let mut poses = base_poses.clone();
        robot.update_link_poses(&q, &descendants, &mut poses);
        colliding += usize::from(check.check(&poses, &mut scratch).is_some());
        all_poses.push(poses);
    }
    println!(
        "{colliding} of {} configurations in collision",
        all_poses.len()
    );
    let free: Vec<&Vec<Iso3>> = all_poses
        .iter()
        .filter(|p| check.check(p, &mut scratch).is_none())
        .collect();

    let mut i = 0;
    c.bench_function("prepared check, left arm moving, mixed states", |b| {
        b.iter(|| {
            i = (i + 1) % all_poses.len();
            black_box(check.check(black_box(&all_poses[i]), &mut scratch))
        })
    });
    let mut i = 0;
    c.bench_function("prepared check, left arm moving, free states", |b| {
        b.iter(|| {
            i = (i + 1) % free.len();
            black_box(check.check(black_box(free[i]), &mut scratch))
        })
    });
    let links: Vec<usize> = (0..robot.links().len()).collect();
    let mut i = 0;
    c.bench_function("cable capsule vs all links, free states", |b| {
        b.iter(|| {
            i = (i + 1) % free.len();
            black_box(model.capsule_collision(
                black_box(free[i]),
                &links,
                Point3::new(0.3, 0.6, 2.0),
                Point3::new(0.3, 0.6, 0.6),
                0.005,
            ))
        })
    });
}

criterion_group!(benches, bench_prepared_check);
criterion_main!(benches);
