//! A readable summary of a plan for the terminal.

use std::fmt::Write as _;
use tetherplan::plan::Plan;

/// The plan as a few lines of text: one per segment (its path's waypoints and how long its
/// motion takes), then the verdict.
pub fn plan_summary(plan: &Plan) -> String {
    let mut out = String::new();
    let mode = if plan.constrained {
        "constrained"
    } else {
        "unconstrained"
    };
    let _ = writeln!(
        out,
        "plan ({mode}): {} segments, {:.2} s of motion, planned in {:.3} s",
        plan.segments.len(),
        plan.duration(),
        plan.planning_time_s
    );
    let _ = writeln!(
        out,
        "  {:<3} {:<40} {:>9} {:>8} {:>10}  certified",
        "#", "segment", "waypoints", "time s", "max θ °"
    );
    for (i, s) in plan.segments.iter().enumerate() {
        let theta = s.theta_deg.iter().copied().fold(0.0, f64::max);
        let verdict = if s.certificate.certified {
            "yes".to_string()
        } else {
            "NO".to_string()
        };
        let _ = writeln!(
            out,
            "  {:<3} {:<40} {:>9} {:>8.2} {:>10.1}  {verdict}",
            i,
            s.name,
            s.certified_path().len(),
            s.duration(),
            theta
        );
    }
    match plan.failure() {
        None => {
            let _ = writeln!(
                out,
                "certified: yes (max θ {:.1}° while the tool moved)",
                plan.max_theta_deg()
            );
        }
        Some(v) => {
            let _ = writeln!(
                out,
                "certified: NO — {:?} in segment {} at waypoint {:.2}: {}",
                v.check, v.segment, v.waypoint, v.detail
            );
        }
    }
    out
}
