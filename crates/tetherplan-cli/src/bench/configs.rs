//! Named planner configurations, MoveIt style (`assets/planners.toml`).
//!
//! ```toml
//! default = ["RRTConnect_default", "RRTConnect_short"]
//!
//! [configs.RRTConnect_default]
//! type = "RRTConnect"          # or "geometric::RRTConnect"
//! range = 0.0
//!
//! [configs.RRTConnect_short]
//! type = "RRTConnect"
//! range = 0.5
//! ```
//!
//! Every key of a configuration but `type` is a parameter of that planner (OMPL's
//! `ParamSet` name); values are stringified as in a scene's `[planner.params]`. Loading checks
//! the planner type, the parameter names and (by setting them on a planner) the values, and
//! names the file and the configuration in every error ([`Error::PlannerConfig`]).

use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use tetherplan::error::{Error, Result};
use tetherplan::motion::ompl::{self, BenchmarkPlanner, MotionQuery, PlannerSettings};

/// The bundled configurations (`assets/planners.toml`).
const BUNDLED: &str = include_str!("../../../../assets/planners.toml");

/// A set of named planner configurations and the default selection.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerConfigs {
    /// The file they came from (`assets/planners.toml` for the bundled set).
    pub file: PathBuf,
    /// The configurations benchmarked when none are chosen, in order.
    pub default: Vec<String>,
    /// Every configuration by name; each one's [`BenchmarkPlanner::name`] is its key.
    pub configs: BTreeMap<String, BenchmarkPlanner>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ConfigsFile {
    #[serde(default)]
    default: Vec<String>,
    #[serde(default)]
    configs: BTreeMap<String, RawConfig>,
}

#[derive(Deserialize)]
struct RawConfig {
    #[serde(rename = "type")]
    planner: String,
    #[serde(flatten, deserialize_with = "tetherplan::scene::deserialize_params")]
    params: BTreeMap<String, String>,
}

impl PlannerConfigs {
    /// The bundled set, `assets/planners.toml` (compiled in).
    pub fn bundled() -> Result<Self> {
        Self::parse(BUNDLED, Path::new("assets/planners.toml"))
    }

    /// Reads and checks the configuration file at `path`.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::parse(&text, path)
    }

    /// Parses and checks configuration TOML `text`; `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<Self> {
        let fail = |field: &str, message: String| Error::PlannerConfig {
            file: file.to_path_buf(),
            field: field.to_string(),
            message,
        };
        let deserializer = toml::Deserializer::parse(text).map_err(|e| fail("", e.to_string()))?;
        let raw: ConfigsFile = serde_path_to_error::deserialize(deserializer)
            .map_err(|e| fail(&e.path().to_string(), e.inner().message().to_string()))?;
        let mut configs = BTreeMap::new();
        for (name, config) in raw.configs {
            let planner = config
                .planner
                .strip_prefix("geometric::")
                .unwrap_or(&config.planner)
                .to_string();
            let config = BenchmarkPlanner {
                name: name.clone(),
                planner,
                params: config.params.into_iter().collect(),
            };
            check(&config).map_err(|(field, message)| {
                let field = match field {
                    Some(key) => format!("configs.{name}.{key}"),
                    None => format!("configs.{name}"),
                };
                fail(&field, message)
            })?;
            configs.insert(name, config);
        }
        for (i, name) in raw.default.iter().enumerate() {
            if !configs.contains_key(name) {
                return Err(fail(
                    &format!("default[{i}]"),
                    format!("no configuration `{name}` in the file"),
                ));
            }
        }
        Ok(PlannerConfigs {
            file: file.to_path_buf(),
            default: raw.default,
            configs,
        })
    }

    /// The configurations called `names`, in order (the default selection when `names` is
    /// empty). A name that is no configuration but a planner type means the configuration
    /// `<type>_default`, or the planner with no parameters when there is none.
    pub fn select(&self, names: &[String]) -> Result<Vec<BenchmarkPlanner>> {
        let names = if names.is_empty() {
            &self.default
        } else {
            names
        };
        let known = ompl::planner_names();
        names
            .iter()
            .map(|name| {
                if let Some(config) = self.configs.get(name) {
                    return Ok(config.clone());
                }
                if let Some(config) = self.configs.get(&format!("{name}_default")) {
                    return Ok(config.clone());
                }
                if known.contains(name) {
                    return Ok(BenchmarkPlanner {
                        name: name.clone(),
                        planner: name.clone(),
                        params: Vec::new(),
                    });
                }
                Err(Error::PlannerConfig {
                    file: self.file.clone(),
                    field: "configs".to_string(),
                    message: format!(
                        "`{name}` is neither a configuration ({}) nor a planner ({})",
                        self.configs.keys().cloned().collect::<Vec<_>>().join(", "),
                        known.join(", ")
                    ),
                })
            })
            .collect()
    }
}

/// Checks the planner type, the parameter names and, by setting them on a planner of a
/// trivial query, the values; the offending key (none: the type) and why.
fn check(config: &BenchmarkPlanner) -> std::result::Result<(), (Option<String>, String)> {
    let valid = ompl::planner_parameters(&config.planner)
        .map_err(|e| (Some("type".to_string()), e.to_string()))?;
    for (key, _) in &config.params {
        if !valid.contains(key) {
            return Err((
                Some(key.clone()),
                format!(
                    "{} has no parameter `{key}`; its parameters: {}",
                    config.planner,
                    valid.join(", ")
                ),
            ));
        }
    }
    let (lower, upper, start, goals) = ([0.0, 0.0], [1.0, 1.0], [0.1, 0.1], [vec![0.9, 0.9]]);
    let query = MotionQuery {
        lower: &lower,
        upper: &upper,
        start: &start,
        goals: &goals,
    };
    let settings = PlannerSettings {
        planner: config.planner.clone(),
        params: config.params.clone(),
        time_limit_s: 0.05,
        simplify: false,
        max_iterations: 1,
        ..PlannerSettings::default()
    };
    match ompl::plan(&query, &|_: &[f64]| true, &settings) {
        Err(Error::PlannerParameter { key, value, .. }) => Err((
            Some(key.clone()),
            format!("{} refused the value `{value}`", config.planner),
        )),
        Err(Error::Ompl(why)) => Err((None, format!("OMPL: {why}"))),
        _ => Ok(()),
    }
}
