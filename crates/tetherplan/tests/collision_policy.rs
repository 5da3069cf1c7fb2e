//! One collision policy, as MoveIt has it: a pair the SRDF disables (for any reason) is
//! skipped by the planner's checker and by the certifier alike, and the certificate lists
//! it; a pair tetherplan found by sampling is skipped by the planner but checked by the
//! certifier; a checked pair that touches is named with the rule and the geometry.

use tetherplan::collision::AllowReason;
use tetherplan::math::iso_xyz_rpy;
use tetherplan::motion::certify::{certify_motion, CertifySettings};
use tetherplan::motion::checker::{ArmChecker, CableRule, Carry, MotionSpec};
use tetherplan::motion::description::{Motion, ToolState};
use tetherplan::scene::{BalancerConfig, GroupConfig, IkKind, Pose, Shape, ToolConfig, ToolShape};
use tetherplan::world::{World, WorldBuilder};

/// A one-joint arm whose bar sweeps through a post fixed to the base at 90°.
const URDF: &str = r#"<robot name="sweeper">
  <link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="bar"><collision><origin xyz="0.3 0 0.5"/><geometry><box size="0.6 0.05 0.05"/></geometry></collision></link>
  <link name="post"><collision><origin xyz="0 0.3 0.5"/><geometry><box size="0.05 0.05 0.2"/></geometry></collision></link>
  <link name="tcp"/>
  <joint name="turn" type="revolute"><parent link="base"/><child link="bar"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="post_joint" type="fixed"><parent link="base"/><child link="post"/></joint>
  <joint name="tcp_joint" type="fixed"><parent link="bar"/><child link="tcp"/><origin xyz="0.6 0 0.5"/></joint>
</robot>"#;

/// The sweeper; the SRDF disables the bar–post pair for `srdf_reason`, or nothing.
fn world(srdf_reason: Option<&str>) -> World {
    let srdf = match srdf_reason {
        Some(reason) => format!(
            r#"<robot name="sweeper"><disable_collisions link1="bar" link2="post" reason="{reason}"/></robot>"#
        ),
        None => r#"<robot name="sweeper"/>"#.to_string(),
    };
    let start = Pose {
        xyz: [1.5, 1.5, 0.5],
        rpy_deg: [0.0; 3],
    };
    WorldBuilder::new()
        .urdf_str(URDF, ".")
        .srdf_str(&srdf)
        .group(GroupConfig {
            name: "arm".into(),
            base_link: "base".into(),
            tip_link: "tcp".into(),
            ik: IkKind::Numeric,
            home_deg: vec![0.0],
            max_acceleration_deg_s2: 180.0,
            finger_joints: vec![],
            fingers_open: vec![],
            fingers_closed: vec![],
        })
        .tool(ToolConfig {
            name: "tool".into(),
            mass_kg: 0.3,
            center_of_mass: [0.0; 3],
            connection_point: [0.0, 0.0, 0.05],
            shapes: vec![ToolShape {
                shape: Shape::Cylinder {
                    radius: 0.01,
                    length: 0.1,
                },
                pose: Pose::default(),
            }],
            start,
        })
        .balancer(BalancerConfig::new([1.5, 1.5, 1.5]))
        .build()
        .expect("the sweeper world builds")
}

/// The certificate of the bar's quarter turn into the post.
fn sweep_certificate(world: &World) -> tetherplan::plan::Certificate {
    let waypoints = vec![vec![0.0], vec![std::f64::consts::FRAC_PI_2]];
    let tool = ToolState::Resting {
        pose: iso_xyz_rpy([1.5, 1.5, 0.5], [0.0; 3]),
    };
    let motion = Motion {
        waypoints: &waypoints,
        blends: &[],
        tool: &tool,
        tool_was_grasped: false,
        gripping: None,
    };
    certify_motion(world, 0, &motion, &CertifySettings::default())
}

#[test]
fn an_srdf_pair_of_any_reason_is_trusted_by_planner_and_certifier_and_listed() {
    for reason in ["Never", "Default", "User"] {
        let world = world(Some(reason));
        let (bar, post) = (
            world.robot().link_index("bar").unwrap(),
            world.robot().link_index("post").unwrap(),
        );
        assert!(world.acm().is_trusted(bar, post), "{reason}");
        // The planner's model does not test the pair either.
        assert!(!world
            .collision()
            .self_pairs()
            .contains(&(bar.min(post), bar.max(post))));
        let certificate = sweep_certificate(&world);
        assert!(certificate.certified, "{reason}: {certificate:?}");
        let listed: Vec<(&str, &str, &str)> = certificate
            .trusted_pairs
            .iter()
            .map(|p| (p.link1.as_str(), p.link2.as_str(), p.reason.as_str()))
            .collect();
        assert!(
            listed.contains(&("bar", "post", reason)) || listed.contains(&("post", "bar", reason)),
            "{reason}: {listed:?}"
        );
    }
}

#[test]
fn a_sampled_pair_is_checked_by_the_certifier_and_its_failure_names_the_rule() {
    let world = world(Some("Sampled"));
    let (bar, post) = (
        world.robot().link_index("bar").unwrap(),
        world.robot().link_index("post").unwrap(),
    );
    assert_eq!(world.acm().reason(bar, post), Some(AllowReason::Sampled));
    assert!(!world.acm().is_trusted(bar, post));
    let certificate = sweep_certificate(&world);
    assert!(!certificate.certified);
    assert!(certificate.trusted_pairs.is_empty(), "{certificate:?}");
    let detail = certificate.failure.expect("a failure").detail;
    assert!(detail.contains("bar hits post"), "{detail}");
    assert!(detail.contains("sampled pairs"), "{detail}");
    assert!(
        detail.contains("bar: box") && detail.contains("post: box"),
        "{detail}"
    );
}

#[test]
fn a_pair_no_rule_disables_is_checked_and_named_with_its_rule_and_geometry() {
    let world = world(None);
    let (bar, post) = (
        world.robot().link_index("bar").unwrap(),
        world.robot().link_index("post").unwrap(),
    );
    assert_eq!(world.acm().reason(bar, post), None);
    let group = world.arm("arm").expect("the arm group");
    let spec = MotionSpec {
        carry: Carry::Resting(iso_xyz_rpy([1.5, 1.5, 0.5], [0.0; 3])),
        cable: CableRule::Whole,
        check_theta: false,
    };
    let checker = ArmChecker::new(&world, group, &[0.0], spec).unwrap();
    assert!(checker.check(&[0.0]));
    let why = checker
        .explain(&[std::f64::consts::FRAC_PI_2])
        .expect("in collision");
    assert!(why.contains("bar hits post"), "{why}");
    assert!(why.contains("not disabled by the SRDF"), "{why}");
    assert!(why.contains("post: box"), "{why}");
    let certificate = sweep_certificate(&world);
    let detail = certificate.failure.expect("refused").detail;
    assert!(detail.contains("not disabled by the SRDF"), "{detail}");
}
