//! The gripper's moving fingers in a plan (issue 21, item 1): on the dual Panda's hands
//! (`scripts/fetch-robots.sh`), the finger joints are open in every waypoint before an arm's
//! grasp and after its release, closed to the grasp's width while it holds the tool, and the
//! plan's events mark each close and open with its width. The plan re-certifies in sequence
//! (the fingers jump only at its events). Skips without the fetched robots unless
//! `TETHERPLAN_REQUIRE_ROBOTS` is set.
//!
//! Plans with the OMPL bridge: built with the `ompl` feature (the default).
#![cfg(feature = "ompl")]

mod support;

use support::{bundled_scene, fetched};
use tetherplan::motion::certify::certify_sequence;
use tetherplan::plan::{GripKind, Plan, SegmentKind, ToolState};
use tetherplan::regrasp::Planner;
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
/// events: open until the arm's close, the grasp's width until its open, open after.
fn check_fingers(world: &World, plan: &Plan) {
    let tool = &world.tool().shapes;
    for group in world.groups() {
        let fingers = group.fingers().expect("the Panda hand's fingers");
        let gripper = group.gripper(world.robot()).expect("gripper");
        let mine: Vec<_> = plan
            .events
            .iter()
            .filter(|e| e.arm == group.name())
            .collect();
        // Closed (with the width the fingers give) from each close to the next open.
        let mut closed: Option<f64> = None;
        for (i, segment) in plan.segments.iter().enumerate() {
            for event in mine.iter().filter(|e| e.segment == i) {
                assert_eq!(event.joints, fingers.names, "{event:?}");
                assert!((event.time - segment.times[0]).abs() < 1e-12, "{event:?}");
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
            if holder(segment) == Some(group.name()) {
                assert!(closed.is_some(), "segment {i} held with open fingers");
            }
            for q in segment.path.iter().chain(&segment.waypoints) {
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
        }
        assert!(closed.is_none(), "{} ends closed", group.name());
        assert!(
            mine.iter().any(|e| e.kind == GripKind::Close),
            "{} never closes",
            group.name()
        );
    }
}

/// The dual Panda's handover task: the right hand picks (closes), hands over to the left
/// (which closes, then the right opens), the left places and opens; every waypoint's fingers
/// agree with the events, and the events are in the plan's JSON.
#[test]
fn the_panda_hands_close_to_the_grasp_width_while_holding_and_open_otherwise() {
    let Some(_) = fetched("dual_panda/dual_panda.urdf") else {
        return;
    };
    let scene = bundled_scene("dual_panda.toml");
    let world = &scene.world;
    let planner = Planner::new(world, scene.settings.clone());
    let plan = planner
        .plan(&scene.task, &world.home_configuration())
        .expect("the dual Panda plans");
    assert!(plan.certified(), "{:?}", plan.failure());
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

    // The plan re-certifies as a sequence: the fingers jump only where the events say.
    let certificates = certify_sequence(world, &plan.motions(), &scene.settings.certify);
    assert!(certificates.iter().all(|c| c.certified), "{certificates:?}");
    // Without its events, the segment after a close starts away from the one before.
    let mut bare = plan.clone();
    bare.events.clear();
    let refused = certify_sequence(world, &bare.motions(), &scene.settings.certify);
    let first_close = plan.events[0].segment;
    assert_eq!(
        refused[first_close].failure.as_ref().map(|f| f.check),
        Some(tetherplan::plan::CheckKind::Continuity)
    );

    // The JSON marks each event: segment, time, arm, kind and width.
    let json: serde_json::Value =
        serde_json::from_str(&serde_json::to_string(&plan).expect("JSON")).expect("parses");
    let events = json["events"].as_array().expect("events");
    assert_eq!(events.len(), 4);
    for (e, event) in events.iter().zip(&plan.events) {
        assert_eq!(e["segment"].as_u64(), Some(event.segment as u64));
        assert_eq!(e["arm"].as_str(), Some(event.arm.as_str()));
        assert_eq!(e["width_m"].as_f64(), Some(event.width_m));
        assert!(e["time"].as_f64().is_some());
        assert!(matches!(e["kind"].as_str(), Some("close" | "open")), "{e}");
    }
    let read: Plan = serde_json::from_value(json).expect("reads back");
    assert_eq!(read.events, plan.events);
}
