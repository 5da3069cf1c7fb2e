//! Adds to an SRDF the `disable_collisions` pairs between parts of a composed robot, found by
//! sampling random configurations as MoveIt's setup assistant does
//! ([`Acm::sample_never_colliding`]: never in collision over the samples → written `Never`, as
//! the setup assistant writes them, always → `Always`), on the robot's collision geometry as
//! tetherplan models it. Only pairs whose links lie in different parts are added: a part is
//! the links whose names start with one of the given prefixes; links with none of them form
//! one more part (a common stand). Pairs inside one part keep what the input SRDF says of them.
//!
//! Sampling misses rare contacts: two hands meet in few random configurations of two arms,
//! yet they meet at every handover. So a sampled `Never` pair between parts is kept only
//! when the two links cannot reach a common point at all (their reach balls, [`reach_ball`],
//! are apart); the others stay checked, and the file's comment counts them.
//!
//! `scripts/fetch-robots.sh` runs it on the dual Panda:
//! `cargo run -p tetherplan --example srdf_pairs -- URDF IN.srdf OUT.srdf left_ right_`

use std::path::PathBuf;
use std::process::ExitCode;
use tetherplan::collision::{Acm, AllowReason, CollisionModel, DEFAULT_SAMPLES};
use tetherplan::math::{Iso3, Point3};
use tetherplan::robot::urdf::load_urdf;
use tetherplan::robot::{JointKind, Robot};

/// The seed of the sampled configurations: the same inputs give the same file.
const SEED: u64 = 1;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 4 {
        eprintln!("usage: srdf_pairs URDF IN.srdf OUT.srdf PREFIX [PREFIX…]");
        return ExitCode::from(2);
    }
    match run(
        &PathBuf::from(&args[0]),
        &PathBuf::from(&args[1]),
        &PathBuf::from(&args[2]),
        &args[3..],
    ) {
        Ok(added) => {
            println!("{}: {added} pairs between the parts added", args[2]);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn run(
    urdf: &PathBuf,
    input: &PathBuf,
    output: &PathBuf,
    prefixes: &[String],
) -> tetherplan::Result<usize> {
    let robot = load_urdf(urdf)?;
    let mut base = Acm::adjacent(&robot);
    base.union_with(&Acm::from_srdf_file(&robot, input)?);
    let sampled = Acm::sample_never_colliding(&robot, base.clone(), DEFAULT_SAMPLES, SEED)?;
    let model = CollisionModel::new(&robot, &base, Vec::new())?;
    let mut poses = vec![Iso3::identity(); robot.links().len()];
    robot.link_poses(&vec![0.0; robot.dof()], &Iso3::identity(), &mut poses);
    let ball = |link: usize| reach_ball(&robot, &model, &poses, link);
    let links = robot.links();
    let mut can_meet = 0;
    let part = |name: &str| prefixes.iter().position(|p| name.starts_with(p.as_str()));
    let mut lines = String::new();
    let mut added = 0;
    for (a, b, reason) in sampled.allowed_pairs() {
        let (na, nb) = (&links[a].name, &links[b].name);
        if base.is_allowed(a, b) || part(na) == part(nb) {
            continue;
        }
        // Sampling says `Sampled` for a pair it never saw in collision; the SRDF says `Never`,
        // and its pairs are trusted, so only pairs that cannot meet are written.
        let reason = if reason == AllowReason::Sampled {
            let apart = match (ball(a), ball(b)) {
                (Some((ca, ra)), Some((cb, rb))) => (ca - cb).norm() > ra + rb,
                _ => false,
            };
            if !apart {
                can_meet += 1;
                continue;
            }
            AllowReason::Never
        } else {
            reason
        };
        added += 1;
        lines.push_str(&format!(
            "  <disable_collisions link1=\"{}\" link2=\"{}\" reason=\"{}\"/>\n",
            tetherplan::markup::escape(na),
            tetherplan::markup::escape(nb),
            reason.as_str()
        ));
    }
    let text = std::fs::read_to_string(input).map_err(|e| tetherplan::Error::io(input, e))?;
    let Some(end) = text.rfind("</robot>") else {
        return Err(tetherplan::Error::Srdf {
            path: input.clone(),
            message: "no closing </robot>".to_string(),
        });
    };
    let comment = format!(
        "  <!-- Between the parts {prefixes:?} (and the rest): sampled over {DEFAULT_SAMPLES} \
         random configurations (seed {SEED}) by tetherplan's srdf_pairs example; \
         {can_meet} more never collided there but can reach a common point, and stay checked. -->\n"
    );
    let out = format!("{}{comment}{lines}{}", &text[..end], &text[end..]);
    let tmp = output.with_extension("srdf.tmp");
    std::fs::write(&tmp, out).map_err(|e| tetherplan::Error::io(&tmp, e))?;
    std::fs::rename(&tmp, output).map_err(|e| tetherplan::Error::io(output, e))?;
    Ok(added)
}

/// A ball, in the root frame, that holds link `link` in every configuration: centred on the
/// origin of the first movable joint on the path from the root to the link (at zero, which
/// that joint's own motion leaves in place), of radius the chain of joint offsets and
/// prismatic travels from there plus the link's bounding sphere. A link that no joint moves
/// gets its bounding sphere where it is. `None` for a link without geometry or a prismatic
/// joint of infinite travel.
fn reach_ball(
    robot: &Robot,
    model: &CollisionModel,
    zero_poses: &[Iso3],
    link: usize,
) -> Option<(Point3, f64)> {
    let (centre, r) = model.bounding_sphere(link)?;
    let joints = robot.joints();
    let mut path = Vec::new();
    let mut at = link;
    while let Some(j) = robot.links()[at].parent_joint {
        path.push(j);
        at = joints[j].parent_link;
    }
    path.reverse();
    let Some(first) = path
        .iter()
        .position(|&j| joints[j].kind != JointKind::Fixed)
    else {
        return Some((zero_poses[link] * centre, r));
    };
    let root = &joints[path[first]];
    let origin = zero_poses[root.parent_link] * Point3::from(root.origin.translation.vector);
    let mut radius = centre.coords.norm() + r;
    for (i, &j) in path.iter().enumerate().skip(first) {
        let joint = &joints[j];
        if i > first {
            radius += joint.origin.translation.vector.norm();
        }
        if joint.kind == JointKind::Prismatic {
            radius += Some(joint.lower.abs().max(joint.upper.abs())).filter(|t| t.is_finite())?;
        }
    }
    Some((origin, radius))
}
