//! `tetherplan check SCENE`: a doctor for a new set-up. It loads the scene and, without
//! planning a motion, reports what would stop a plan, each problem with its likely fix:
//!
//! - collisions at home (link against link, link against an obstacle, the arm against the
//!   hanging tool or its cable);
//! - each gripper: its finger joints and opening, against the tool's graspable widths; a TCP
//!   frame inside a link;
//! - each arm's reach of the tool's start and goal: grasps with IK, IK branches, valid
//!   branches, and the causes of the invalid ones, grouped with a count;
//! - the grasps that survive (valid for some arm at the start, and for some arm at the goal),
//!   and whether the task needs a handover and has handover positions for it.
//!
//! Exit codes ([`Verdict::code`]): 0 ready, 1 problems found, 2 the scene cannot load.

use std::fmt::Write as _;
use std::path::Path;
use tetherplan::causes::{counted, thousands};
use tetherplan::collision::{Contact, LinkMask};
use tetherplan::config::Shape;
use tetherplan::grasp::Grasp;
use tetherplan::math::{Iso3, Point3};
use tetherplan::scene::Scene;
use tetherplan::task::steps::Stepper;
use tetherplan::world::{arm_values, Group, World};

/// One problem found, and what most likely fixes it.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// What is wrong.
    pub what: String,
    /// The likely fix.
    pub fix: String,
}

/// The outcome of a check.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Nothing found that stops a plan.
    Ready,
    /// These problems.
    Problems(Vec<Problem>),
    /// The scene does not load: the error, and its likely fix.
    CannotLoad(Problem),
}

impl Verdict {
    /// The process exit code: 0 ready, 1 problems, 2 the scene cannot load.
    pub fn code(&self) -> u8 {
        match self {
            Verdict::Ready => 0,
            Verdict::Problems(_) => 1,
            Verdict::CannotLoad(_) => 2,
        }
    }
}

/// A check's report: the lines to print, and the verdict (whose problems the lines end
/// with).
#[derive(Debug, Clone)]
pub struct Report {
    /// What was found, in order.
    pub text: String,
    /// The verdict.
    pub verdict: Verdict,
}

/// Loads the scene at `path` and checks it ([`check_scene`]); a scene that does not load is
/// [`Verdict::CannotLoad`] with the error and a fix for the common causes.
pub fn check_file(path: &Path) -> Report {
    match Scene::load(path) {
        Ok(scene) => check_scene(&scene),
        Err(e) => {
            let what = e.to_string();
            let problem = Problem {
                fix: load_fix(&what),
                what,
            };
            let mut text = String::new();
            let _ = writeln!(text, "scene: {} does not load", path.display());
            push_problems(&mut text, std::slice::from_ref(&problem));
            Report {
                text,
                verdict: Verdict::CannotLoad(problem),
            }
        }
    }
}

/// The likely fix of a load error, from its words.
fn load_fix(error: &str) -> String {
    let fixes: [(&str, &str); 7] = [
        ("does not exist", "paths in the scene file are relative to the scene file's folder; a fetched robot comes with `bash scripts/fetch-robots.sh`"),
        ("package `", "a `package://NAME/...` mesh needs a folder called NAME at or next to the URDF's folder or one of its ancestors"),
        ("is not a link", "a group's `base_link`/`tip_link` and the SRDF's pairs must name links of the URDF (`check_urdf FILE` lists them)"),
        ("rigidly attached", "the gripper's links must be fixed to the TCP link, or moved by finger joints the group names (`finger_joints`, `fingers_open`, `fingers_closed`) or the model shows"),
        ("home", "`home_deg` needs one value (degrees) per movable joint of the chain, within the joint limits"),
        ("mesh", "the mesh must be STL, OBJ or COLLADA, with finite vertices that span a volume"),
        ("unknown field", "the scene file's keys are listed in docs/own-robot.md and the README"),
    ];
    fixes
        .iter()
        .find(|(words, _)| error.contains(words))
        .map_or(
            "read the error's field and file: see docs/own-robot.md",
            |(_, fix)| fix,
        )
        .to_string()
}

fn push_problems(text: &mut String, problems: &[Problem]) {
    if problems.is_empty() {
        let _ = writeln!(text, "ready: no problem found");
        return;
    }
    let _ = writeln!(text, "problems: {}", problems.len());
    for (i, p) in problems.iter().enumerate() {
        let _ = writeln!(text, "{}. {}\n   fix: {}", i + 1, p.what, p.fix);
    }
}

/// Checks a loaded scene; see the [module documentation](self).
pub fn check_scene(scene: &Scene) -> Report {
    let mut text = String::new();
    let mut problems = Vec::new();
    let world = &scene.world;
    let _ = writeln!(
        text,
        "robot `{}`: {} links, {} joints, arms {}",
        world.robot().name,
        world.robot().links().len(),
        world.robot().dof(),
        world
            .groups()
            .iter()
            .map(|g| format!("{} ({} joints)", g.name(), g.chain().dof()))
            .collect::<Vec<_>>()
            .join(", ")
    );
    home_collisions(scene, &mut text, &mut problems);
    grippers(scene, &mut text, &mut problems);
    reach(scene, &mut text, &mut problems);
    push_problems(&mut text, &problems);
    Report {
        text,
        verdict: if problems.is_empty() {
            Verdict::Ready
        } else {
            Verdict::Problems(problems)
        },
    }
}

/// Collisions of the robot at home: link pairs, links against obstacles, each arm against the
/// hanging tool and its cable.
fn home_collisions(scene: &Scene, text: &mut String, problems: &mut Vec<Problem>) {
    let world = &scene.world;
    let home = world.home_configuration();
    let poses = world.link_poses(&home);
    let collision = world.collision();
    let links = world.robot().links().len();
    let mut found = Vec::new();
    for link in 0..links {
        let mut only = LinkMask::new(links);
        only.insert(link);
        if let Some((a, b)) = collision.self_collision(&poses, &only) {
            let pair = (a.min(b), a.max(b));
            if !found.contains(&pair) {
                found.push(pair);
                let (na, nb) = (
                    &world.robot().links()[pair.0].name,
                    &world.robot().links()[pair.1].name,
                );
                problems.push(Problem {
                    what: format!(
                        "at home {}",
                        collision.describe(&Contact::SelfCollision {
                            a: pair.0,
                            b: pair.1
                        })
                    ),
                    fix: format!(
                        "if the two touch by design, disable the pair in the SRDF \
                         (<disable_collisions link1=\"{na}\" link2=\"{nb}\" reason=\"Default\"/>); \
                         else change the arm's `home_deg`"
                    ),
                });
            }
        }
    }
    for link in 0..links {
        if let Some((l, obstacle)) = collision.env_collision(&poses, &[link]) {
            let what = collision.describe(&Contact::Obstacle { link: l, obstacle });
            problems.push(Problem {
                what: format!("at home {what}"),
                fix: "move the obstacle (`[[environment]]`) or change the arm's `home_deg`"
                    .to_string(),
            });
        }
    }
    let stepper = Stepper::new(
        world,
        &scene.settings,
        scene.task.constrained,
        scene.task.approach_distance,
    );
    let mut tool_hits = 0;
    for group in world.groups() {
        let Ok(checker) = stepper.resting_checker(group, &scene.task.start) else {
            continue;
        };
        if let Some(why) = checker.explain(&arm_values(&home, group.chain())) {
            // Link-link and obstacle contacts are reported above.
            if why.starts_with("the tool hits") || why.ends_with("touches the cable") {
                tool_hits += 1;
                problems.push(Problem {
                    what: format!("at home, with the tool hanging at its start, {}: {why}", group.name()),
                    fix: "move `tool.start` (and the balancer's `anchor` above it) away from the arm's home, or change `home_deg`".to_string(),
                });
            }
        }
    }
    let count = problems.len();
    let _ = writeln!(
        text,
        "home: {}",
        if count == 0 {
            "free (no link pair, obstacle, tool or cable contact)".to_string()
        } else {
            format!(
                "{} contacts ({} link pairs, {} with the tool or cable)",
                count,
                found.len(),
                tool_hits
            )
        }
    );
}

/// The width (m) a gripper closes on, per tool shape: across a cylinder, capsule or sphere
/// (its diameter), a box's smallest side, a mesh's smallest extent.
fn tool_widths(world: &World) -> Vec<(String, f64)> {
    world
        .tool()
        .shapes
        .iter()
        .map(|s| {
            let width = match &s.source {
                Shape::Cylinder { radius, .. }
                | Shape::Capsule { radius, .. }
                | Shape::Sphere { radius } => 2.0 * radius,
                Shape::Box { size } => size.iter().copied().fold(f64::INFINITY, f64::min),
                _ => 2.0 * s.shape.compute_local_aabb().half_extents().min(),
            };
            (s.source.type_name().to_string(), width)
        })
        .collect()
}

/// Each gripper's fingers and opening against the tool's widths, and its TCP's place.
fn grippers(scene: &Scene, text: &mut String, problems: &mut Vec<Problem>) {
    let world = &scene.world;
    let widths = tool_widths(world);
    let _ = writeln!(
        text,
        "tool `{}`: widths to grasp {}",
        world.tool().name,
        widths
            .iter()
            .map(|(kind, w)| format!("{kind} {:.1} mm", w * 1e3))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let home = world.home_configuration();
    let poses = world.link_poses(&home);
    for group in world.groups() {
        let fingers = match group.fingers() {
            Some(f) => format!("finger joints {}", f.names.join(", ")),
            None => "fingers fixed to the hand".to_string(),
        };
        let opening = match group.gripper(world.robot()) {
            Ok(g) => g.opening,
            Err(e) => {
                problems.push(Problem {
                    what: format!("{}: its gripper cannot be modelled: {e}", group.name()),
                    fix: "the links past the arm's last joint must be fixed to the TCP or moved by finger joints".to_string(),
                });
                continue;
            }
        };
        let (low, high) = opening.unwrap_or((
            0.0,
            tetherplan::grasp::GraspSamplerSettings::default().stroke,
        ));
        let _ = writeln!(
            text,
            "{}: {fingers}; opening {:.1}–{:.1} mm{}",
            group.name(),
            low * 1e3,
            high * 1e3,
            if opening.is_none() {
                " (the grasp sampler's stroke)"
            } else {
                ""
            }
        );
        if !widths.iter().any(|&(_, w)| w >= low && w <= high) {
            let narrowest = widths.iter().map(|&(_, w)| w).fold(f64::INFINITY, f64::min);
            problems.push(Problem {
                what: format!(
                    "{}: the gripper opens {:.1}–{:.1} mm, and no part of the tool fits (narrowest {:.1} mm)",
                    group.name(),
                    low * 1e3,
                    high * 1e3,
                    narrowest * 1e3
                ),
                fix: if narrowest > high {
                    "a gripper or fingers that open wider (the finger joints' limits), or a tool with a thinner handle".to_string()
                } else {
                    "fingers that close further (the finger joints' limits)".to_string()
                },
            });
        }
        let tcp = Point3::from(poses[group.chain().tip_link()].translation.vector);
        for &l in group.gripper_links() {
            let link = &world.robot().links()[l];
            if link
                .collision
                .iter()
                .any(|s| s.shape.contains_point(&(poses[l] * s.origin), &tcp))
            {
                problems.push(Problem {
                    what: format!(
                        "{}: the TCP `{}` lies inside link `{}`",
                        group.name(),
                        world.robot().links()[group.chain().tip_link()].name,
                        link.name
                    ),
                    fix: "the TCP must be the grasp centre between the fingertips (z the approach axis, x the closing direction): move the TCP joint's origin along z past the hand".to_string(),
                });
            }
        }
    }
}

/// Per arm and place (start, goal), the grasps with IK, the IK branches, the valid ones,
/// and the causes of the others.
struct Reach {
    with_ik: usize,
    branches: usize,
    valid_branches: usize,
    /// Per grasp: whether some branch is valid.
    valid: Vec<bool>,
    /// The first cause of each grasp without a valid branch.
    causes: Vec<String>,
}

fn reach_of(
    scene: &Scene,
    stepper: &Stepper,
    group: &Group,
    grasps: &[Grasp],
    tool: &Iso3,
) -> Reach {
    let world = &scene.world;
    let home = world.home_configuration();
    let base = world.arm_base_pose(group, &home);
    let seed = arm_values(&home, group.chain());
    let mut r = Reach {
        with_ik: 0,
        branches: 0,
        valid_branches: 0,
        valid: Vec::new(),
        causes: Vec::new(),
    };
    for grasp in grasps {
        let target = base.inverse() * (tool * grasp.pose);
        let branches = group.ik().solve_all(&target, &seed).unwrap_or_default();
        if branches.is_empty() {
            r.valid.push(false);
            r.causes
                .push("no IK (out of reach or past the joint limits)".to_string());
            continue;
        }
        r.with_ik += 1;
        r.branches += branches.len();
        let checker = match stepper.holding_checker(group, grasp) {
            Ok(c) => c,
            Err(e) => {
                r.valid.push(false);
                r.causes.push(e.to_string());
                continue;
            }
        };
        let mut first = None;
        let mut valid = 0;
        for q in &branches {
            match checker.explain(q) {
                None => valid += 1,
                Some(why) => {
                    first.get_or_insert(why);
                }
            }
        }
        r.valid_branches += valid;
        r.valid.push(valid > 0);
        if valid == 0 {
            r.causes.push(first.unwrap_or_default());
        }
    }
    r
}

/// How many distinct causes [`push_causes`] lists when there are more than one more; the
/// others are summed up in one line.
const CAUSES_SHOWN: usize = 4;

/// The causes, grouped with a count, one indented line each, the most frequent first; of
/// more than `CAUSES_SHOWN + 1` distinct causes, the first [`CAUSES_SHOWN`], then one line
/// that sums up the rest.
fn push_causes(text: &mut String, causes: &[String]) {
    let counted = counted(causes.iter().cloned());
    let shown = if counted.len() > CAUSES_SHOWN + 1 {
        CAUSES_SHOWN
    } else {
        counted.len()
    };
    for (n, cause) in &counted[..shown] {
        let noun = if *n == 1 { "grasp" } else { "grasps" };
        let _ = writeln!(text, "  {} {noun}: {cause}", thousands(*n));
    }
    let rest = &counted[shown..];
    if !rest.is_empty() {
        let _ = writeln!(
            text,
            "  {} grasps: {} other causes",
            thousands(rest.iter().map(|(n, _)| n).sum()),
            rest.len()
        );
    }
}

/// Each arm's reach of the start and the goal, the surviving grasps, and the handover.
fn reach(scene: &Scene, text: &mut String, problems: &mut Vec<Problem>) {
    let world = &scene.world;
    let task = &scene.task;
    let from_scene = scene.config.task.grasps.len().min(task.grasps.len());
    let regrasp = match scene.regrasp_settings() {
        Ok(r) => r,
        Err(e) => {
            problems.push(Problem {
                what: format!("the regrasp settings: {e}"),
                fix: "check the scene's `[regrasp]` and `[handover]` tables".to_string(),
            });
            return;
        }
    };
    let grasps = &task.grasps[..task.grasps.len().min(regrasp.max_grasps)];
    let _ = writeln!(
        text,
        "grasps: {} ({} from the scene, {} sampled); the regrasp planner uses the first {}, checked below",
        thousands(task.grasps.len()),
        thousands(from_scene),
        thousands(task.grasps.len() - from_scene),
        grasps.len()
    );
    if grasps.is_empty() {
        problems.push(Problem {
            what: "the task has no grasps".to_string(),
            fix: "add `[[task.grasps]]`, or let the sampler find them (`task.sampled_grasps` unset or above 0)".to_string(),
        });
        return;
    }
    if let Err(e) = task.check_goal(world) {
        problems.push(Problem {
            what: format!("the goal: {e}"),
            fix: "tilt the goal less (`task.goal.rpy_deg`): the cable's angle θ must stay within `balancer.threshold_deg`".to_string(),
        });
    }
    // Holding the tool at the start or the goal: the cable rule after the grasp applies.
    let held = Stepper::new(
        world,
        &scene.settings,
        task.constrained,
        task.approach_distance,
    )
    .after_grasp();
    let mut at_start = vec![false; grasps.len()];
    let mut at_goal = vec![false; grasps.len()];
    let mut pickers = Vec::new();
    let mut placers = Vec::new();
    for (arm, group) in world.groups().iter().enumerate() {
        for (place, pose) in [("start", &task.start), ("goal", &task.goal)] {
            let r = reach_of(scene, &held, group, grasps, pose);
            let ok = r.valid.iter().filter(|&&v| v).count();
            let _ = writeln!(
                text,
                "{} at the tool's {place}: IK for {} of {} grasps ({} branches), {} valid branches on {} grasps",
                group.name(),
                thousands(r.with_ik),
                thousands(grasps.len()),
                thousands(r.branches),
                thousands(r.valid_branches),
                thousands(ok),
            );
            push_causes(text, &r.causes);
            let (flags, arms) = if place == "start" {
                (&mut at_start, &mut pickers)
            } else {
                (&mut at_goal, &mut placers)
            };
            for (f, v) in flags.iter_mut().zip(&r.valid) {
                *f |= v;
            }
            if ok > 0 {
                arms.push(arm);
            }
        }
    }
    let survive = at_start
        .iter()
        .zip(&at_goal)
        .filter(|(s, g)| **s || **g)
        .count();
    let _ = writeln!(
        text,
        "grasps that survive: {} valid at the start, {} at the goal, {} at either, of {}",
        thousands(at_start.iter().filter(|&&v| v).count()),
        thousands(at_goal.iter().filter(|&&v| v).count()),
        thousands(survive),
        thousands(grasps.len())
    );
    let shoulders = |p: &Iso3| {
        world
            .groups()
            .iter()
            .map(|g| {
                let home = world.home_configuration();
                let d = (world.arm_base_pose(g, &home).translation.vector - p.translation.vector)
                    .norm();
                format!("{} {:.2} m", g.name(), d)
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    if pickers.is_empty() {
        problems.push(Problem {
            what: "no arm can grasp the tool at its start (see the causes above)".to_string(),
            fix: format!(
                "move `tool.start` (and the balancer's `anchor` above it) into an arm's reach, clear of obstacles (distance from each arm's base: {})",
                shoulders(&task.start)
            ),
        });
    }
    if placers.is_empty() {
        problems.push(Problem {
            what: "no arm can hold the tool at its goal (see the causes above)".to_string(),
            fix: format!(
                "move `task.goal` into an arm's reach, clear of obstacles, with θ within the threshold (distance from each arm's base: {})",
                shoulders(&task.goal)
            ),
        });
    }
    if !pickers.is_empty() && !placers.is_empty() && !pickers.iter().any(|a| placers.contains(a)) {
        let poses = regrasp.handover.poses(world);
        match poses {
            Ok(p) if !p.is_empty() => {
                let _ = writeln!(
                    text,
                    "handover: needed (no arm both picks and places); {} candidate handover poses",
                    thousands(p.len())
                );
            }
            Ok(_) => problems.push(Problem {
                what: "the task needs a handover (no arm both picks and places), and no handover position is reached by both arms".to_string(),
                fix: "give `[handover] positions` where both arms reach, or move the start or the goal so that one arm does both".to_string(),
            }),
            Err(e) => problems.push(Problem {
                what: format!("handover poses: {e}"),
                fix: "check the scene's `[handover]` table".to_string(),
            }),
        }
    } else if !pickers.is_empty() && !placers.is_empty() {
        let _ = writeln!(text, "handover: not needed (an arm both picks and places)");
    }
}
