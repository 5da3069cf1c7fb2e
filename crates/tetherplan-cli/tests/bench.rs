//! `tetherplan bench`: OMPL's Benchmark through the bridge (errors included), the planner
//! configurations, the task level's reproducibility over thread counts, and the CLI end to
//! end.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;
use tetherplan::motion::ompl::{self, BenchmarkPlanner, BenchmarkSettings, MotionQuery};
use tetherplan::regrasp::RegraspSettings;
use tetherplan::scene::Scene;
use tetherplan::Error;
use tetherplan_cli::bench::configs::PlannerConfigs;
use tetherplan_cli::bench::problems::paper_tasks;
use tetherplan_cli::bench::task::{run_tasks, TaskRun};

const LOWER: [f64; 2] = [0.0, 0.0];
const UPPER: [f64; 2] = [1.0, 1.0];
const START: [f64; 2] = [0.1, 0.1];

fn goals() -> Vec<Vec<f64>> {
    vec![vec![0.9, 0.9]]
}

fn query(goals: &[Vec<f64>]) -> MotionQuery<'_> {
    MotionQuery {
        lower: &LOWER,
        upper: &UPPER,
        start: &START,
        goals,
    }
}

fn planner(name: &str, planner: &str, params: &[(&str, &str)]) -> BenchmarkPlanner {
    BenchmarkPlanner {
        name: name.to_string(),
        planner: planner.to_string(),
        params: params
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
    }
}

/// A free square with a wall at x ∈ [0.45, 0.55] below y = 0.8.
fn wall(q: &[f64]) -> bool {
    !(q[0] > 0.45 && q[0] < 0.55 && q[1] < 0.8)
}

fn paper_scene() -> Scene {
    Scene::load(
        &Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("assets/scenes/paper.toml"),
    )
    .expect("the paper scene loads")
}

#[test]
fn benchmark_writes_an_ompl_log_with_every_configuration() {
    let dir = tempfile::tempdir().expect("temp dir");
    let log = dir.path().join("wall.log");
    let planners = [
        planner("RRTConnect_default", "RRTConnect", &[]),
        planner("RRTConnect_short", "RRTConnect", &[("range", "0.05")]),
        planner("PRM_default", "PRM", &[]),
    ];
    let settings = BenchmarkSettings {
        experiment: "wall".to_string(),
        runs: 3,
        time_limit_s: 0.5,
        ..BenchmarkSettings::default()
    };
    let goals = goals();
    ompl::benchmark(&query(&goals), &wall, &planners, &settings, &log).expect("benchmarks");
    let text = std::fs::read_to_string(&log).expect("the log exists");
    assert!(text.contains("Experiment wall"), "{text}");
    assert!(text.contains("3 runs per planner"), "{text}");
    assert!(text.contains("3 planners"), "{text}");
    for name in ["RRTConnect_default", "RRTConnect_short", "PRM_default"] {
        assert!(
            text.contains(&format!("geometric_{name}\n")),
            "{name}: {text}"
        );
    }
    // The short range is in the log's common properties of its planner.
    assert!(text.contains("range = 0.05"), "{text}");
    // Each planner's block lists its 3 runs (planners with progress data list them twice).
    assert!(text.matches("\n3 runs\n").count() >= 3, "{text}");
}

#[test]
fn a_checker_panic_inside_a_benchmark_is_an_error_and_stops_it() {
    let dir = tempfile::tempdir().expect("temp dir");
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let checker = |q: &[f64]| {
        if calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed) == 50 {
            panic!("checker exploded");
        }
        wall(q)
    };
    let settings = BenchmarkSettings {
        runs: 20,
        time_limit_s: 0.5,
        ..BenchmarkSettings::default()
    };
    let goals = goals();
    let started = Instant::now();
    let result = ompl::benchmark(
        &query(&goals),
        &checker,
        &[planner("RRTConnect", "RRTConnect", &[])],
        &settings,
        &dir.path().join("panic.log"),
    );
    match result {
        Err(Error::CheckerPanic(message)) => assert!(message.contains("exploded"), "{message}"),
        other => panic!("expected a checker panic, got {other:?}"),
    }
    // 20 runs of up to 0.5 s each would take up to 10 s: it stopped after the first.
    assert!(
        started.elapsed().as_secs_f64() < 5.0,
        "{:?}",
        started.elapsed()
    );
    // The process goes on: OMPL plans (and logs) normally afterwards.
    let path = ompl::plan(&query(&goals), &wall, &ompl::PlannerSettings::default());
    assert!(path.is_ok(), "{path:?}");
}

#[test]
fn cpp_exceptions_and_refused_parameters_inside_a_benchmark_are_errors() {
    let dir = tempfile::tempdir().expect("temp dir");
    let goals = goals();
    let log = dir.path().join("bad.log");
    // OMPL throws for a resolution outside (0, 1).
    let settings = BenchmarkSettings {
        runs: 1,
        time_limit_s: 0.2,
        resolution: 1.5,
        ..BenchmarkSettings::default()
    };
    let planners = [planner("RRTConnect", "RRTConnect", &[])];
    match ompl::benchmark(&query(&goals), &wall, &planners, &settings, &log) {
        Err(Error::Ompl(message)) => assert!(message.contains("fraction"), "{message}"),
        other => panic!("expected an OMPL exception, got {other:?}"),
    }
    // An unknown parameter of the second planner: named with its planner.
    let settings = BenchmarkSettings {
        runs: 1,
        time_limit_s: 0.2,
        ..BenchmarkSettings::default()
    };
    let planners = [
        planner("RRTConnect", "RRTConnect", &[]),
        planner("PRM_bad", "PRM", &[("no_such_param", "1")]),
    ];
    match ompl::benchmark(&query(&goals), &wall, &planners, &settings, &log) {
        Err(Error::PlannerParameter { planner, key, .. }) => {
            assert_eq!((planner.as_str(), key.as_str()), ("PRM", "no_such_param"))
        }
        other => panic!("expected a refused parameter, got {other:?}"),
    }
    assert!(!log.exists(), "no log is written for a failed benchmark");
    // An unwritable log.
    let planners = [planner("RRTConnect", "RRTConnect", &[])];
    let missing = dir.path().join("no/such/dir/x.log");
    match ompl::benchmark(&query(&goals), &wall, &planners, &settings, &missing) {
        Err(Error::Io { path, .. }) => assert_eq!(path, missing),
        other => panic!("expected an I/O error, got {other:?}"),
    }
}

#[test]
fn ompl_benchmark_statistics_turns_the_log_into_a_planner_arena_database() {
    let script = Path::new("/usr/bin/ompl_benchmark_statistics");
    if !script.exists() {
        assert!(
            std::env::var_os("TETHERPLAN_REQUIRE_OMPL_DEMOS").is_none(),
            "TETHERPLAN_REQUIRE_OMPL_DEMOS is set but {} is missing: run scripts/bootstrap.sh",
            script.display()
        );
        eprintln!(
            "skipped: {} is missing (apt-get install ompl-demos, or run scripts/bootstrap.sh; \
             set TETHERPLAN_REQUIRE_OMPL_DEMOS=1 to make this a failure)",
            script.display()
        );
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let log = dir.path().join("wall.log");
    let settings = BenchmarkSettings {
        runs: 2,
        time_limit_s: 0.5,
        ..BenchmarkSettings::default()
    };
    let planners = [
        planner("RRTConnect_default", "RRTConnect", &[]),
        planner("KPIECE1_default", "KPIECE1", &[]),
    ];
    let goals = goals();
    ompl::benchmark(&query(&goals), &wall, &planners, &settings, &log).expect("benchmarks");
    let db = dir.path().join("wall.db");
    let run = Command::new(script)
        .arg(&log)
        .arg("-d")
        .arg(&db)
        .output()
        .expect("the script runs");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    // Planner Arena reads these tables; the SQLite file names them in its schema.
    let bytes = std::fs::read(&db).expect("the database exists");
    assert!(bytes.starts_with(b"SQLite format 3\0"));
    let text = String::from_utf8_lossy(&bytes);
    for table in [
        "CREATE TABLE experiments",
        "CREATE TABLE plannerConfigs",
        "CREATE TABLE runs",
        "CREATE TABLE enums",
    ] {
        assert!(text.contains(table), "{table} missing");
    }
    assert!(text.contains("geometric_KPIECE1_default"));
}

#[test]
fn planner_configs_load_and_name_the_file_and_config_in_errors() {
    let bundled = PlannerConfigs::bundled().expect("the bundled configs load");
    let default: Vec<String> = bundled
        .select(&[])
        .expect("the default set")
        .into_iter()
        .map(|c| c.planner)
        .collect();
    for planner in [
        "RRTConnect",
        "PRM",
        "RRTstar",
        "BiTRRT",
        "KPIECE1",
        "LazyPRM",
    ] {
        assert!(
            default.iter().any(|p| p == planner),
            "{planner} not in {default:?}"
        );
    }
    // Two configs of one planner side by side; a planner type means its default config;
    // a planner without one gets no parameters.
    let chosen = bundled
        .select(&["RRTConnect_short".into(), "RRTConnect".into(), "EST".into()])
        .expect("selects");
    assert_eq!(chosen[0].params, [("range".to_string(), "0.5".to_string())]);
    assert_eq!(chosen[1].name, "RRTConnect_default");
    assert_eq!(
        (chosen[2].name.as_str(), chosen[2].params.len()),
        ("EST", 0)
    );
    assert!(bundled.select(&["Nope".into()]).is_err());

    let file = Path::new("mine.toml");
    let parsed = PlannerConfigs::parse(
        "default = [\"a\"]\n[configs.a]\ntype = \"geometric::PRM\"\nmax_nearest_neighbors = 7\n",
        file,
    )
    .expect("parses");
    assert_eq!(parsed.configs["a"].planner, "PRM");
    assert_eq!(
        parsed.configs["a"].params,
        [("max_nearest_neighbors".to_string(), "7".to_string())]
    );
    let cases = [
        ("[configs.a]\ntype = \"Nope\"\n", "configs.a.type"),
        (
            "[configs.a]\ntype = \"RRTConnect\"\nspeed = 1\n",
            "configs.a.speed",
        ),
        (
            "[configs.a]\ntype = \"RRTConnect\"\nrange = \"fast\"\n",
            "configs.a.range",
        ),
        ("[configs.a]\nrange = 1.0\n", "configs.a"),
        (
            "default = [\"b\"]\n[configs.a]\ntype = \"PRM\"\n",
            "default[0]",
        ),
        ("defaults = []\n", ""),
    ];
    for (text, want) in cases {
        match PlannerConfigs::parse(text, file) {
            Err(e @ Error::PlannerConfig { .. }) => {
                let Error::PlannerConfig { file: f, field, .. } = &e else {
                    unreachable!()
                };
                assert_eq!(f, file, "{e}");
                assert!(field.starts_with(want), "{text}: {e}");
            }
            other => panic!("{text}: expected a config error, got {other:?}"),
        }
    }
}

/// The task-level figures that do not depend on the machine (all but the time).
fn outcome(runs: &[TaskRun]) -> Vec<TaskRun> {
    runs.iter()
        .map(|r| TaskRun {
            planning_time_s: 0.0,
            ..r.clone()
        })
        .collect()
}

#[test]
fn task_level_results_do_not_depend_on_the_thread_count() {
    let mut scene = paper_scene();
    // Searches end on a solution or on the iteration limit, never on the machine's speed.
    scene.settings.planner.time_limit_s = 30.0;
    scene.settings.planner.max_iterations = 20_000;
    // A cell whose plans differ from seed to seed.
    let tasks = paper_tasks(&scene, &["constrained_roll45_pitch10".to_string()]).expect("task");
    let configs = PlannerConfigs::bundled()
        .and_then(|c| c.select(&["RRTConnect_default".into(), "RRTConnect_short".into()]))
        .expect("configs");
    let run_on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| {
                run_tasks(
                    &scene.world,
                    &tasks,
                    &scene.settings,
                    &RegraspSettings::default(),
                    &configs,
                    2,
                    false,
                )
            })
            .expect("runs")
    };
    let one = run_on(1);
    let two = run_on(2);
    assert_eq!(one.len(), 4);
    assert!(one.iter().any(TaskRun::success), "{one:?}");
    assert_eq!(outcome(&one), outcome(&two));
    // Each run has a seed of its own.
    let mut seeds: Vec<u64> = one.iter().map(|r| r.seed).collect();
    seeds.dedup();
    assert_eq!(seeds.len(), 4);
}

#[test]
fn bench_cli_writes_logs_csv_json_and_plots() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    let plots = dir.path().join("plots");
    let run = Command::new(env!("CARGO_BIN_EXE_tetherplan"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .args([
            "bench",
            "paper",
            "--planners",
            "RRTConnect,RRTConnect_short",
        ])
        .args([
            "--runs",
            "1",
            "--time",
            "1",
            "--tasks",
            "constrained_roll0_pitch0",
        ])
        .arg("--out")
        .arg(&out)
        .arg("--plots")
        .arg(&plots)
        .output()
        .expect("runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let logs: Vec<PathBuf> = ["transit", "transfer"]
        .iter()
        .map(|m| out.join(format!("ompl/constrained_roll0_pitch0_{m}.log")))
        .collect();
    for log in &logs {
        let text = std::fs::read_to_string(log).expect("the OMPL log exists");
        assert!(text.contains("geometric_RRTConnect_short"), "{text}");
    }
    let csv = std::fs::read_to_string(out.join("tasks.csv")).expect("the CSV exists");
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3, "{csv}");
    assert_eq!(rows[0][..4], ["config", "planner", "task", "run"]);
    assert_eq!(
        rows[1][..4],
        [
            "RRTConnect_default",
            "RRTConnect",
            "constrained_roll0_pitch0",
            "0"
        ]
    );
    assert_eq!(
        rows[2][..4],
        [
            "RRTConnect_short",
            "RRTConnect",
            "constrained_roll0_pitch0",
            "0"
        ]
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("tasks.json")).expect("JSON"))
            .expect("valid JSON");
    assert_eq!(json["runs"].as_array().map(Vec::len), Some(2));
    assert_eq!(json["summary"][1]["config"], "RRTConnect_short");
    for name in ["bench_times", "bench_success"] {
        let png = std::fs::read(plots.join(format!("{name}.png"))).expect("PNG");
        assert!(png.starts_with(b"\x89PNG"));
        let svg = std::fs::read_to_string(plots.join(format!("{name}.svg"))).expect("SVG");
        assert!(
            svg.contains("RRTConnect_short"),
            "{name}.svg names the configs"
        );
    }
    assert!(stdout.contains("RRTConnect_short"), "{stdout}");
    assert!(stdout.contains("ompl_benchmark_statistics"), "{stdout}");
}
