//! The gripper's moving fingers in a plan (issue 21, item 1): on the dual Panda's hands
//! (`scripts/fetch-robots.sh`), the finger joints are open in every waypoint before an arm's
//! grasp and after its release, closed to the grasp's width while it holds the tool, and the
//! plan's events mark each close and open with its width. The fingers close and open in
//! segments of their own, timed under their velocity limits while the arm stands still
//! (sampled at 1 ms), and certified densely: a sweep pushed into an obstacle is refused. The
//! plan re-certifies in sequence, and a jump of the fingers is refused. Skips without the
//! fetched robots unless `TETHERPLAN_REQUIRE_ROBOTS` is set.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use support::{ball_in_the_fingers_way, bundled_scene, fetched};
use tetherplan::motion::certify::{certify_motion, certify_sequence};
use tetherplan::plan::{CheckKind, GripKind, Plan, SegmentKind, ToolState};
use tetherplan::regrasp::Planner;
use tetherplan::scene::Scene;
use tetherplan::world::World;

/// How far (m) the fingers' opening while holding may be from the grasp's width: the
/// opening is interpolated between samples of the finger geometry.
const WIDTH_TOLERANCE: f64 = 1e-4;

/// Which arm holds the tool during segment `s` (none while it rests).
fn holder(s: &tetherplan::plan::Segment) -> Option<&str> {
    match &s.tool {
        ToolState::Held { arm, .. } => Some(arm),
        ToolState::Resting { .. } | ToolState::Absent => None,
    }
}

/// Checks every waypoint's finger values of every arm of `world` in `plan` against the
/// events: open until the arm's close, the grasp's width until its open, open after; in the
/// event's own segment they go from the one to the other.
fn check_fingers(world: &World, plan: &Plan) {
    let tool = &world.tool().shapes;
    for group in world.groups() {
        let fingers = group.fingers().expect("the Panda hand's fingers");
        let gripper = group.gripper(world.robot()).expect("gripper");
        let check_values = |i, q: &Vec<f64>, closed| check_fingers_at(fingers, i, q, closed);
        let mine: Vec<_> = plan
            .events
            .iter()
            .filter(|e| e.arm == group.name())
            .collect();
        // Closed (with the width the fingers give) from each close to the next open.
        let mut closed: Option<f64> = None;
        for (i, segment) in plan.segments.iter().enumerate() {
            let gripping = segment.kind.is_grip() && segment.arm == group.name();
            if gripping {
                // The fingers start as the segment before left them.
                check_values(i, &segment.path[0], closed);
            }
            for event in mine.iter().filter(|e| e.segment == i) {
                assert_eq!(event.joints, fingers.names, "{event:?}");
                assert!((event.time - segment.times[0]).abs() < 1e-12, "{event:?}");
                assert!((event.duration_s - segment.duration()).abs() < 1e-12);
                assert!(event.duration_s > 0.0, "{event:?}");
                let expected = match event.kind {
                    GripKind::Close => SegmentKind::Close,
                    GripKind::Open => SegmentKind::Open,
                };
                assert_eq!(
                    (segment.kind, segment.arm.as_str()),
                    (expected, group.name())
                );
                match event.kind {
                    GripKind::Close => {
                        assert!(closed.is_none(), "closes twice: {event:?}");
                        let Some(ToolState::Held { grasp, .. }) = plan.segments[i..]
                            .iter()
                            .find(|s| holder(s) == Some(group.name()))
                            .map(|s| &s.tool)
                        else {
                            panic!("{}: closes but never holds", group.name())
                        };
                        let width = gripper.grasp_width(grasp, tool).expect("grasp width");
                        assert!((event.width_m - width).abs() < 1e-12, "{event:?} {width}");
                        assert!(width > 0.005 && width < fingers.open_width(), "{width}");
                        closed = Some(width);
                    }
                    GripKind::Open => {
                        assert!(closed.is_some(), "opens before closing: {event:?}");
                        assert!((event.width_m - fingers.open_width()).abs() < 1e-12);
                        closed = None;
                    }
                }
            }
            assert_eq!(
                gripping,
                mine.iter().any(|e| e.segment == i),
                "segment {i}: a grip of {} without its event, or the other way",
                group.name()
            );
            if holder(segment) == Some(group.name()) {
                assert!(closed.is_some(), "segment {i} held with open fingers");
            }
            if gripping {
                // The fingers end as the event leaves them; between, they move.
                check_values(i, segment.path.last().expect("a path"), closed);
            } else {
                for q in segment.path.iter().chain(&segment.waypoints) {
                    check_values(i, q, closed);
                }
            }
        }
        assert!(closed.is_none(), "{} ends closed", group.name());
        assert!(
            mine.iter().any(|e| e.kind == GripKind::Close),
            "{} never closes",
            group.name()
        );
    }
}

/// Checks the finger values of one gripper (`fingers`) in configuration `q` of segment `i`:
/// open (`closed` is `None`), or giving the grasp width `closed`.
fn check_fingers_at(
    fingers: &tetherplan::grasp::Fingers,
    i: usize,
    q: &[f64],
    closed: Option<f64>,
) {
    let values: Vec<f64> = fingers.dof_indices.iter().map(|&k| q[k]).collect();
    match closed {
        None => assert_eq!(values, fingers.open, "segment {i}: not open"),
        Some(width) => {
            // The opening these values give (they lie on the line from closed
            // to open) is the grasp's width.
            let (c, o) = (fingers.closed[0], fingers.open[0]);
            let s = (values[0] - c) / (o - c);
            let on_line = fingers.values_at(s);
            assert!(
                values
                    .iter()
                    .zip(&on_line)
                    .all(|(a, b)| (a - b).abs() < 1e-12),
                "segment {i}: {values:?} off the line closed–open"
            );
            let opening = fingers.width(s);
            assert!(
                (opening - width).abs() < WIDTH_TOLERANCE,
                "segment {i}: opening {opening} for a grasp {width} wide"
            );
        }
    }
}

/// The dual Panda scene and its handover plan, certified; `None` without the fetched robots.
fn handover_plan() -> Option<(Scene, Plan)> {
    fetched("dual_panda/dual_panda.urdf")?;
    let scene = bundled_scene("dual_panda.toml");
    let planner = Planner::new(&scene.world, scene.settings.clone());
    let plan = planner
        .plan(&scene.task, &scene.world.home_configuration())
        .expect("the dual Panda plans");
    assert!(plan.certified(), "{:?}", plan.failure());
    Some((scene, plan))
}

/// The dual Panda's handover task: the right hand picks (closes), hands over to the left
/// (which closes, then the right opens), the left places and opens; every waypoint's fingers
/// agree with the events, and the events are in the plan's JSON.
#[test]
fn the_panda_hands_close_to_the_grasp_width_while_holding_and_open_otherwise() {
    let Some((scene, plan)) = handover_plan() else {
        return;
    };
    let world = &scene.world;
    assert_eq!(plan.format, tetherplan::plan::PLAN_FORMAT);
    assert!(
        plan.segments
            .iter()
            .any(|s| s.kind == SegmentKind::Transfer),
        "a transfer"
    );
    // Four events: each arm closes and opens once.
    assert_eq!(plan.events.len(), 4, "{:?}", plan.events);
    assert!(plan.events.windows(2).all(|w| w[0].time <= w[1].time));
    check_fingers(world, &plan);

    // The plan re-certifies as a sequence: nothing jumps.
    let certificates = certify_sequence(world, &plan.motions(), &scene.settings.certify);
    assert!(certificates.iter().all(|c| c.certified), "{certificates:?}");
    // Without its first close (the fingers jump, as in a plan of format 3), the segment
    // after it starts away from the one before.
    let first_close = plan.events[0].segment;
    let mut jumping = plan.clone();
    jumping.segments.remove(first_close);
    let refused = certify_sequence(world, &jumping.motions(), &scene.settings.certify);
    assert_eq!(
        refused[first_close].failure.as_ref().map(|f| f.check),
        Some(CheckKind::Continuity)
    );
    // A close in which an arm joint moves too is refused.
    let mut moving = plan.clone();
    let sweep = &mut moving.segments[first_close].path;
    let arm_joint = world
        .arm(&plan.events[0].arm)
        .expect("the arm")
        .chain()
        .dof_indices()[0];
    sweep.last_mut().expect("a path")[arm_joint] += 1e-3;
    let motions = moving.motions();
    let refused = certify_motion(
        world,
        first_close,
        &motions[first_close],
        &scene.settings.certify,
    );
    assert_eq!(
        refused.failure.map(|f| f.check),
        Some(CheckKind::Continuity)
    );

    // The JSON marks each event: segment, time, duration, arm, kind and width.
    let json: serde_json::Value =
        serde_json::from_str(&serde_json::to_string(&plan).expect("JSON")).expect("parses");
    let events = json["events"].as_array().expect("events");
    assert_eq!(events.len(), 4);
    for (e, event) in events.iter().zip(&plan.events) {
        assert_eq!(e["segment"].as_u64(), Some(event.segment as u64));
        assert_eq!(e["arm"].as_str(), Some(event.arm.as_str()));
        assert_eq!(e["width_m"].as_f64(), Some(event.width_m));
        let duration = e["duration_s"].as_f64().expect("a duration");
        assert!((duration - event.duration_s).abs() < 1e-12, "{e}");
        assert!(e["time"].as_f64().is_some());
        assert!(matches!(e["kind"].as_str(), Some("close" | "open")), "{e}");
    }
    // JSON's decimal numbers read back within an ulp or so.
    let read: Plan = serde_json::from_value(json).expect("reads back");
    assert_eq!(read.events.len(), plan.events.len());
    for (a, b) in read.events.iter().zip(&plan.events) {
        let close = |x: f64, y: f64| (x - y).abs() < 1e-12;
        assert!(
            close(a.time, b.time) && close(a.duration_s, b.duration_s),
            "{a:?}"
        );
        assert!(close(a.width_m, b.width_m), "{a:?}");
        assert_eq!((&a.arm, a.kind, a.segment), (&b.arm, b.kind, b.segment));
        assert_eq!(a.joints, b.joints);
        assert!(a.values.iter().zip(&b.values).all(|(x, y)| close(*x, *y)));
    }
}

/// The shortest time (s) from rest to rest over `distance` under speed `v` and acceleration
/// `a`: a trapezoid, or a triangle when the distance is too short to reach `v`.
fn rest_to_rest(distance: f64, v: f64, a: f64) -> f64 {
    if distance >= v * v / a {
        distance / v + v / a
    } else {
        2.0 * (distance / a).sqrt()
    }
}

/// The trajectory sampled at 1 ms through each close and open: the fingers move
/// continuously within their velocity limits (1 %), reach the event's values, and every other
/// joint stands still meanwhile; each takes about as long as the fastest rest-to-rest motion
/// of its slowest finger joint.
#[test]
fn the_fingers_close_and_open_over_time_within_their_speed_while_the_arm_stands_still() {
    let Some((scene, plan)) = handover_plan() else {
        return;
    };
    let world = &scene.world;
    let limits = world.joint_limits();
    let sampler = plan.sampler();
    let dt = 1e-3;
    for event in &plan.events {
        let fingers = world
            .arm(&event.arm)
            .expect("the arm")
            .fingers()
            .expect("fingers");
        let dofs = &fingers.dof_indices;
        let (start, end) = (event.time, event.time + event.duration_s);
        let (before, _) = sampler.at(start).expect("a sample");
        // The fastest rest-to-rest motion of each finger joint bounds the duration below;
        // TOPP-RA on its grid comes within a few percent of it.
        let fastest = dofs
            .iter()
            .zip(&event.values)
            .map(|(&k, &value)| {
                rest_to_rest(
                    (value - before[k]).abs(),
                    limits.velocity()[k],
                    limits.acceleration()[k],
                )
            })
            .fold(0.0, f64::max);
        assert!(
            event.duration_s >= fastest * (1.0 - 1e-6) && event.duration_s <= fastest * 1.05,
            "{event:?}: {} s, the fastest {fastest} s",
            event.duration_s
        );
        let mut previous = sampler.at(start - 0.05).expect("a sample").0;
        let mut moved = false;
        let mut t = start - 0.05 + dt;
        while t <= end + 0.05 {
            let (q, v) = sampler.at(t).expect("a sample");
            for &k in dofs {
                let limit = limits.velocity()[k] * 1.01;
                assert!(v[k].abs() <= limit, "{event:?} at {t}: {} m/s", v[k]);
                let step = (q[k] - previous[k]).abs();
                assert!(
                    step <= limit * dt + 1e-12,
                    "{event:?} at {t}: {step} in 1 ms"
                );
            }
            if t >= start && t <= end {
                for k in (0..q.len()).filter(|k| !dofs.contains(k)) {
                    assert!(
                        q[k] == before[k] && v[k] == 0.0,
                        "{event:?} at {t}: joint {k} moves while the fingers do"
                    );
                }
                moved |= dofs.iter().zip(&event.values).all(|(&k, &value)| {
                    (q[k] - before[k]).abs() > 1e-4 && (q[k] - value).abs() > 1e-4
                });
            }
            previous = q;
            t += dt;
        }
        assert!(
            moved,
            "{event:?}: the fingers never pass between their two values"
        );
        let (after, _) = sampler.at(end).expect("a sample");
        for (&k, &value) in dofs.iter().zip(&event.values) {
            assert!(
                (after[k] - value).abs() < 1e-9,
                "{event:?}: {} at the end",
                after[k]
            );
        }
        if event.kind == GripKind::Close {
            let s = (after[dofs[0]] - fingers.closed[0]) / (fingers.open[0] - fingers.closed[0]);
            assert!(
                (fingers.width(s) - event.width_m).abs() < WIDTH_TOLERANCE,
                "{event:?}: closes to {} m",
                fingers.width(s)
            );
        }
    }
}

/// A small ball where the first close's fingers pass halfway (in neither the open nor the
/// closed fingers): the certifier refuses that close between its two ends, naming the ball,
/// and so does it the plan in sequence. A check of the two ends alone would pass it.
#[test]
fn a_close_whose_fingers_sweep_through_an_obstacle_is_refused_between_its_ends() {
    let Some((scene, plan)) = handover_plan() else {
        return;
    };
    let index = plan.events[0].segment;
    let world = ball_in_the_fingers_way(&scene.world, &plan, 0);
    let motions = plan.motions();
    let certificate = certify_motion(&world, index, &motions[index], &scene.settings.certify);
    let failure = certificate.failure.expect("the close is refused");
    assert_eq!(failure.check, CheckKind::Collision, "{failure:?}");
    assert!(
        failure.detail.contains("ball_in_the_fingers_way"),
        "{failure:?}"
    );
    assert!(
        failure.waypoint > 0.0 && failure.waypoint < 1.0,
        "refused at waypoint {}, not between the ends: {failure:?}",
        failure.waypoint
    );
    let sequence = certify_sequence(&world, &motions, &scene.settings.certify);
    assert_eq!(sequence[index].failure.as_ref(), Some(&failure));
}
