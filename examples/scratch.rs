use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use tetherplan::math::Iso3;
use tetherplan::motion::checker::{ArmChecker, CableRule, Carry, MotionSpec};
use tetherplan::scene::Scene;
use tetherplan::world::{arm_values, set_arm};
fn main() {
    let scene = Scene::load(std::path::Path::new("assets/scenes/paper.toml")).unwrap();
    let w = &scene.world;
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    // left TCP: position, z axis forward tilted down by args[3] deg, x axis = up-ish
    let pos = Vector3::new(args[0], args[1], args[2]);
    let rot = UnitQuaternion::from_euler_angles(0.0, (90.0f64 + args[3]).to_radians(), 0.0);
    let left = Iso3::from_parts(Translation3::from(pos), rot);
    let m = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
    let rm = Rotation3::from_matrix_unchecked(m * rot.to_rotation_matrix().matrix() * m);
    let right = Iso3::from_parts(
        Translation3::new(pos.x, -pos.y, pos.z),
        UnitQuaternion::from_rotation_matrix(&rm),
    );
    let home = w.home_configuration();
    let mut q = home.clone();
    for (gi, target) in [(0usize, left), (1, right)] {
        let g = &w.groups[gi];
        let base = w.arm_base_pose(g, &home);
        let sols = g.ik.solve_all(&(base.inverse() * target), &g.home).unwrap();
        for s in &sols {
            let mut qq = q.clone();
            set_arm(&mut qq, &g.chain, s);
            let c = ArmChecker::new(
                w,
                g,
                &qq,
                MotionSpec {
                    carry: Carry::Resting(scene.task.start),
                    cable: CableRule::Whole,
                    check_theta: false,
                },
            )
            .unwrap();
            let ok = c.check(&arm_values(&qq, &g.chain));
            let seg = tetherplan::plan::Segment {
                name: "x".into(),
                kind: tetherplan::plan::SegmentKind::Transit,
                arm: g.name.clone(),
                tool: tetherplan::plan::ToolState::Resting {
                    pose: scene.task.start,
                },
                gripper_closed: false,
                waypoints: vec![qq.clone()],
                times: vec![0.0],
                theta_deg: vec![0.0],
                torques: vec![],
                certificate: tetherplan::plan::Certificate {
                    certified: false,
                    failure: None,
                    max_theta_deg: 0.0,
                    states_checked: 0,
                },
            };
            let cert = tetherplan::motion::certify::certify_segment(
                w,
                0,
                &seg,
                false,
                &Default::default(),
            );
            println!(
                "{} {:?} valid={ok} {:?}",
                g.name,
                s.iter().map(|v| v.to_degrees().round()).collect::<Vec<_>>(),
                cert.failure.map(|f| f.detail)
            );
        }
        if let Some(s) = sols.first() {
            set_arm(&mut q, &g.chain, s);
        }
    }
}
