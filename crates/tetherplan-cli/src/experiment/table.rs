//! The experiment's tables in the paper's layout, beside the paper's own, and its CSV.

use super::{
    mean_peak_torque, paper_success_rate, success_rate, Cell, Label, GOAL_PITCHES_DEG,
    START_ROLLS_DEG,
};
use std::fmt::Write as _;
use std::path::Path;
use tetherplan::error::{Error, Result};

/// The paper's Table 1, constrained planner: one string per start roll, one symbol per goal
/// pitch (−20° … 20°).
pub const PAPER_CONSTRAINED: [&str; 8] = [
    "∘∘∘∘∘",
    "∘∘∘∘∘",
    "∘∘∘∘∘",
    "∘∘∘∘∘",
    "∘∘∘∘∘",
    "∘∘∘∘∘",
    "⊗⊗∘⊗⊗",
    "⊗⊗⊗⊗⊗",
];
/// The paper's Table 1, unconstrained planner.
pub const PAPER_UNCONSTRAINED: [&str; 8] = [
    "∘∘∘∘⋆",
    "∘∘∘⋆∘",
    "×∘∘∘∘",
    "×∘∘×∘",
    "⋆×∘××",
    "∘∘⋆×∘",
    "×∘×××",
    "×∘∘⊗×",
];
/// The paper's published success rates (constrained, unconstrained).
pub const PAPER_SUCCESS: (f64, f64) = (0.775, 0.575);
/// The paper's measured reduction of the peak cable torque with the constraint (the two arms).
pub const PAPER_TORQUE_REDUCTION: (f64, f64) = (0.261, 0.205);

/// The cell of the table `constrained` at start roll `roll` and goal pitch `pitch`
/// (degrees, as in [`START_ROLLS_DEG`] and [`GOAL_PITCHES_DEG`]).
pub fn find(cells: &[Cell], constrained: bool, roll: f64, pitch: f64) -> Option<&Cell> {
    cells.iter().find(|c| {
        c.constrained == constrained && c.start_roll_deg == roll && c.goal_pitch_deg == pitch
    })
}

/// The symbol of the cell at (`constrained`, `roll`, `pitch`) by `label(cell)`; blank
/// where there is no such cell.
fn symbol(
    cells: &[Cell],
    constrained: bool,
    roll: f64,
    pitch: f64,
    label: impl Fn(&Cell) -> Label,
) -> &'static str {
    find(cells, constrained, roll, pitch).map_or(" ", |c| label(c).symbol())
}

/// The change from `unconstrained` to `constrained` in percent of `unconstrained`, signed,
/// with its direction in words: `+12.3% (more)`, `-8.1% (less)`.
pub fn relative_change(constrained: f64, unconstrained: f64) -> String {
    let change = 100.0 * (constrained - unconstrained) / unconstrained;
    let words = if change > 0.0 {
        "more"
    } else if change < 0.0 {
        "less"
    } else {
        "the same"
    };
    format!("{change:+.1}% ({words})")
}

/// The cells of `cells` grouped by run: one (layout, cost model) group each, in the order
/// of their first cell.
pub fn runs(cells: &[Cell]) -> Vec<Vec<&Cell>> {
    let mut groups: Vec<Vec<&Cell>> = Vec::new();
    for cell in cells {
        match groups
            .iter_mut()
            .find(|g| g[0].layout == cell.layout && g[0].costs == cell.costs)
        {
            Some(group) => group.push(cell),
            None => groups.push(vec![cell]),
        }
    }
    groups
}

/// The tables of every run in `cells` (see [`runs`]), each under a line naming its layout
/// and cost model.
pub fn render_runs(cells: &[Cell], arms: &[&str]) -> String {
    runs(cells)
        .into_iter()
        .map(|group| {
            let run: Vec<Cell> = group.into_iter().cloned().collect();
            format!(
                "== layout {}, costs {}, {} tasks\n{}",
                run[0].layout,
                run[0].costs.name(),
                run.len(),
                render(&run, arms)
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Both tables of one run, each beside the paper's; the tables by the paper's criterion
/// where any cell's label differs from ours; then the success rates by both criteria, the
/// handovers per plan and the torque comparison.
pub fn render(cells: &[Cell], arms: &[&str]) -> String {
    let mut out = String::new();
    let header: String = GOAL_PITCHES_DEG.iter().map(|p| format!("{p:>4}")).collect();
    let ours = |c: &Cell| c.label;
    let papers = |c: &Cell| c.paper_label;
    for (criterion, label) in [
        ("", &ours as &dyn Fn(&Cell) -> Label),
        (", the paper's criterion", &papers),
    ] {
        for (constrained, paper) in [(true, &PAPER_CONSTRAINED), (false, &PAPER_UNCONSTRAINED)] {
            let mode: Vec<&Cell> = cells
                .iter()
                .filter(|c| c.constrained == constrained)
                .collect();
            if !criterion.is_empty() && mode.iter().all(|c| c.label == c.paper_label) {
                continue;
            }
            let name = if constrained {
                "constrained"
            } else {
                "unconstrained"
            };
            let _ = writeln!(out, "{name}{criterion}: tetherplan{:>14}paper", "");
            let _ = writeln!(out, "roll\\pitch{header}   {header}");
            for (row, roll) in START_ROLLS_DEG.iter().enumerate() {
                let ours: String = GOAL_PITCHES_DEG
                    .iter()
                    .map(|&p| format!("{:>4}", symbol(cells, constrained, *roll, p, label)))
                    .collect();
                let theirs: String = paper[row].chars().map(|c| format!("{c:>4}")).collect();
                let _ = writeln!(out, "{:>9}°{ours}   {theirs}", roll);
            }
            let _ = writeln!(out);
        }
    }
    let (paper_c, paper_u) = PAPER_SUCCESS;
    let _ = writeln!(
        out,
        "success: constrained {:.1}% (paper {:.1}%), unconstrained {:.1}% (paper {:.1}%)",
        100.0 * success_rate(cells, true),
        100.0 * paper_c,
        100.0 * success_rate(cells, false),
        100.0 * paper_u
    );
    let _ = writeln!(
        out,
        "success by the paper's criterion (only ×, ⋆, ⊗ fail): constrained {:.1}%, unconstrained {:.1}%",
        100.0 * paper_success_rate(cells, true),
        100.0 * paper_success_rate(cells, false),
    );
    for constrained in [true, false] {
        let handovers: Vec<usize> = cells
            .iter()
            .filter(|c| c.constrained == constrained && c.plan.is_some())
            .map(|c| c.handovers)
            .collect();
        let _ = writeln!(
            out,
            "{}: handovers per plan: mean {:.2}, none in {}, at least one in {} of {} plans",
            if constrained {
                "constrained"
            } else {
                "unconstrained"
            },
            handovers.iter().sum::<usize>() as f64 / handovers.len().max(1) as f64,
            handovers.iter().filter(|&&h| h == 0).count(),
            handovers.iter().filter(|&&h| h > 0).count(),
            handovers.len()
        );
    }
    let paper_reduction = [PAPER_TORQUE_REDUCTION.0, PAPER_TORQUE_REDUCTION.1];
    for (i, arm) in arms.iter().enumerate() {
        let paper = paper_reduction.get(i).map_or(String::new(), |r| {
            format!(" (paper: {})", relative_change(1.0 - r, 1.0))
        });
        match (
            mean_peak_torque(cells, true, i),
            mean_peak_torque(cells, false, i),
        ) {
            (Some(c), Some(u)) => {
                let _ = writeln!(
                    out,
                    "{arm}: mean peak cable torque {c:.3} N·m constrained, {u:.3} N·m unconstrained: {} with the constraint{paper}",
                    relative_change(c, u)
                );
            }
            _ => {
                let _ = writeln!(
                    out,
                    "{arm}: held the tool in too few tasks of one mode to compare{paper}"
                );
            }
        }
    }
    let times: Vec<f64> = cells.iter().map(|c| c.planning_time_s).collect();
    let _ = writeln!(
        out,
        "planning time per task: median {:.3} s, total {:.1} s",
        median(&times),
        times.iter().sum::<f64>()
    );
    out
}

/// The median of `values` (0 for none).
pub fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    match sorted.len() {
        0 => 0.0,
        n if n % 2 == 1 => sorted[n / 2],
        n => 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
    }
}

/// Writes one row per task: layout, cost model, mode, start roll, goal pitch, our label and
/// its symbol, the label by the paper's criterion and its symbol, planning time, handovers,
/// the plan's duration of motion and each segment's (in order, separated by `;`; both empty
/// without a plan), each arm's peak torque and the reason of a failure.
pub fn write_csv(cells: &[Cell], arms: &[&str], path: &Path) -> Result<()> {
    let mut text = String::from(
        "layout,costs,mode,start_roll_deg,goal_pitch_deg,label,symbol,paper_label,paper_symbol,planning_time_s,handovers,duration_s,segment_durations_s",
    );
    for arm in arms {
        let _ = write!(text, ",peak_torque_{arm}_nm");
    }
    text.push_str(",reason\n");
    for c in cells {
        let mode = if c.constrained {
            "constrained"
        } else {
            "unconstrained"
        };
        let name = |label: Label| {
            serde_json::to_value(label)
                .ok()
                .and_then(|v| v.as_str().map(String::from))
                .unwrap_or_default()
        };
        let _ = write!(
            text,
            "{},{},{mode},{},{},{},{},{},{},{:.4},{}",
            c.layout,
            c.costs.name(),
            c.start_roll_deg,
            c.goal_pitch_deg,
            name(c.label),
            c.label.symbol(),
            name(c.paper_label),
            c.paper_label.symbol(),
            c.planning_time_s,
            c.handovers
        );
        match &c.plan {
            Some(plan) => {
                let segments: Vec<String> = plan
                    .segments
                    .iter()
                    .map(|s| format!("{:.4}", s.duration()))
                    .collect();
                let _ = write!(text, ",{:.4},{}", plan.duration(), segments.join(";"));
            }
            None => text.push_str(",,"),
        }
        for t in &c.peak_torque {
            let _ = write!(text, ",{t:.4}");
        }
        let reason = c.reason.as_deref().unwrap_or("").replace('"', "'");
        let _ = writeln!(text, ",\"{reason}\"");
    }
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}
