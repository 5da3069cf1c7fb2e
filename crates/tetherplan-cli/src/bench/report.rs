//! Task-level results per planner configuration: summary, table, CSV and JSON.

use super::task::TaskRun;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;
use tetherplan::error::{Error, Result};
use tetherplan::motion::ompl::BenchmarkPlanner;

/// The runs of one planner configuration, summarized. Plan metrics are over its certified
/// plans only (`None` when it has none).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConfigSummary {
    /// The configuration's name.
    pub config: String,
    /// Its OMPL planner.
    pub planner: String,
    /// Number of runs.
    pub runs: usize,
    /// Runs that gave a certified plan.
    pub successes: usize,
    /// `successes / runs` (0 without runs).
    pub success_rate: f64,
    /// Median planning time (s) over all runs.
    pub median_time_s: Option<f64>,
    /// Mean planning time (s) over all runs.
    pub mean_time_s: Option<f64>,
    /// Mean joint-space path length (rad).
    pub mean_path_length_rad: Option<f64>,
    /// Mean number of handovers.
    pub mean_handovers: Option<f64>,
    /// Smallest θ margin (degrees).
    pub min_theta_margin_deg: Option<f64>,
    /// Largest peak torque (N·m).
    pub max_peak_torque_nm: Option<f64>,
}

/// The summary of each configuration of `configs`, in order.
pub fn summarize(runs: &[TaskRun], configs: &[BenchmarkPlanner]) -> Vec<ConfigSummary> {
    configs
        .iter()
        .map(|config| {
            let mine: Vec<&TaskRun> = runs.iter().filter(|r| r.config == config.name).collect();
            let successes = mine.iter().filter(|r| r.success()).count();
            let times: Vec<f64> = mine.iter().map(|r| r.planning_time_s).collect();
            let of = |metric: fn(&TaskRun) -> Option<f64>| -> Vec<f64> {
                mine.iter().filter_map(|r| metric(r)).collect()
            };
            ConfigSummary {
                config: config.name.clone(),
                planner: config.planner.clone(),
                runs: mine.len(),
                successes,
                success_rate: if mine.is_empty() {
                    0.0
                } else {
                    successes as f64 / mine.len() as f64
                },
                median_time_s: median(&times),
                mean_time_s: mean(&times),
                mean_path_length_rad: mean(&of(|r| r.path_length_rad)),
                mean_handovers: mean(&of(|r| r.handovers.map(|h| h as f64))),
                min_theta_margin_deg: of(|r| r.theta_margin_deg).into_iter().reduce(f64::min),
                max_peak_torque_nm: of(|r| r.peak_torque_nm).into_iter().reduce(f64::max),
            }
        })
        .collect()
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// The median (the mean of the two middle values for an even count).
pub fn median(values: &[f64]) -> Option<f64> {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(sorted[n / 2]),
        _ => Some(0.5 * (sorted[n / 2 - 1] + sorted[n / 2])),
    }
}

/// The summaries as a text table, one line per configuration.
pub fn render_table(summaries: &[ConfigSummary]) -> String {
    let width = summaries
        .iter()
        .map(|s| s.config.len())
        .chain([6])
        .max()
        .unwrap_or(6);
    let cell = |v: Option<f64>, digits: usize| match v {
        Some(v) => format!("{v:.digits$}"),
        None => "-".to_string(),
    };
    let mut out = format!(
        "{:width$}  {:>7}  {:>8}  {:>10}  {:>8}  {:>8}  {:>9}  {:>9}  {:>8}\n",
        "config",
        "success",
        "median s",
        "mean s",
        "len rad",
        "handover",
        "θ margin°",
        "peak N·m",
        "runs"
    );
    for s in summaries {
        let _ = writeln!(
            out,
            "{:width$}  {:>6.0}%  {:>8}  {:>10}  {:>8}  {:>8}  {:>9}  {:>9}  {:>8}",
            s.config,
            100.0 * s.success_rate,
            cell(s.median_time_s, 3),
            cell(s.mean_time_s, 3),
            cell(s.mean_path_length_rad, 2),
            cell(s.mean_handovers, 2),
            cell(s.min_theta_margin_deg, 1),
            cell(s.max_peak_torque_nm, 3),
            format!("{}/{}", s.successes, s.runs),
        );
    }
    out
}

/// Writes one CSV row per run (header first) to `path`.
pub fn write_csv(runs: &[TaskRun], path: &Path) -> Result<()> {
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    let mut text = String::from(
        "config,planner,task,run,seed,label,success,planning_time_s,path_length_rad,handovers,theta_margin_deg,peak_torque_nm\n",
    );
    for r in runs {
        let _ = writeln!(
            text,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            r.config,
            r.planner,
            r.task,
            r.run,
            r.seed,
            label_name(r),
            r.success(),
            r.planning_time_s,
            opt(r.path_length_rad),
            r.handovers.map_or(String::new(), |h| h.to_string()),
            opt(r.theta_margin_deg),
            opt(r.peak_torque_nm),
        );
    }
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

/// The run's label as the JSON writes it (`success`, `no_plan`, ...).
fn label_name(run: &TaskRun) -> String {
    serde_json::to_value(run.label)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// Everything the task level measured, as written to JSON.
#[derive(Debug, Clone, Serialize)]
pub struct TaskReport<'a> {
    /// The configurations benchmarked.
    pub configs: Vec<ConfigJson<'a>>,
    /// Runs of each configuration on each task.
    pub runs_per_task: u32,
    /// Time limit of one motion query (s).
    pub time_limit_s: f64,
    /// The base seed of [`run_seed`](super::task::run_seed).
    pub seed: u64,
    /// The summaries, in configuration order.
    pub summary: &'a [ConfigSummary],
    /// Every run, in the order configuration, task, run.
    pub runs: &'a [TaskRun],
}

/// A configuration as written to JSON.
#[derive(Debug, Clone, Serialize)]
pub struct ConfigJson<'a> {
    /// Its name.
    pub name: &'a str,
    /// Its planner.
    pub planner: &'a str,
    /// Its parameters.
    pub params: &'a [(String, String)],
}

impl<'a> ConfigJson<'a> {
    /// The JSON view of `config`.
    pub fn of(config: &'a BenchmarkPlanner) -> Self {
        ConfigJson {
            name: &config.name,
            planner: &config.planner,
            params: &config.params,
        }
    }
}

/// Writes `report` as JSON to `path`.
pub fn write_json(report: &TaskReport, path: &Path) -> Result<()> {
    let text = serde_json::to_string_pretty(report)
        .map_err(|e| Error::io(path, std::io::Error::other(e.to_string())))?;
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}
