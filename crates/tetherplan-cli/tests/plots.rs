//! The plots of a plan and of the experiment: PNG and SVG files that decode and show what
//! they should.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use tetherplan::plan::Plan;
use tetherplan::scene::Scene;
use tetherplan::Error;
use tetherplan_cli::experiment::{self, Cell, Label};
use tetherplan_cli::report::plots::{
    experiment_figure, theta_comparison_plot, theta_plot, torque_plot,
};

fn scene() -> &'static Scene {
    static SCENE: OnceLock<Scene> = OnceLock::new();
    SCENE.get_or_init(|| {
        Scene::load(
            &Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
                .join("assets/scenes/paper.toml"),
        )
        .expect("the bundled paper scene loads")
    })
}

/// The paper scene's task planned constrained and unconstrained.
fn plans() -> &'static (Plan, Plan) {
    static PLANS: OnceLock<(Plan, Plan)> = OnceLock::new();
    PLANS.get_or_init(|| {
        let scene = scene();
        let mut task = scene.task.clone();
        task.constrained = true;
        let constrained =
            tetherplan::regrasp::plan(&scene.world, &task, &scene.settings, &Default::default())
                .expect("the constrained paper task has a plan");
        task.constrained = false;
        let unconstrained =
            tetherplan::regrasp::plan(&scene.world, &task, &scene.settings, &Default::default())
                .expect("the unconstrained paper task has a plan");
        (constrained, unconstrained)
    })
}

fn threshold_deg() -> f64 {
    scene().world.tether().threshold.to_degrees()
}

fn arms() -> Vec<&'static str> {
    scene().world.groups().iter().map(|g| g.name()).collect()
}

/// Decodes a PNG file and checks it is an RGB image of real content (not a blank canvas).
fn assert_real_png(path: &Path) {
    let bytes = std::fs::read(path).expect("the PNG was written");
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "PNG signature");
    assert!(
        bytes.len() > 5_000,
        "{} is only {} bytes",
        path.display(),
        bytes.len()
    );
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("the PNG header decodes");
    let mut pixels = vec![0; reader.output_buffer_size().expect("a sane size")];
    let frame = reader.next_frame(&mut pixels).expect("the PNG decodes");
    assert!(frame.width >= 500 && frame.height >= 400);
    let pixels = &pixels[..frame.buffer_size()];
    let white = pixels.chunks(3).filter(|p| *p == [255, 255, 255]).count();
    let total = pixels.len() / 3;
    assert!(white > total / 3, "mostly white background");
    assert!(white < total * 99 / 100, "something is drawn on it");
}

/// Red pixels (the threshold line) in a decoded PNG.
fn red_pixels(path: &Path) -> usize {
    let bytes = std::fs::read(path).expect("the PNG was written");
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .expect("the PNG header decodes");
    let mut pixels = vec![0; reader.output_buffer_size().expect("a sane size")];
    let frame = reader.next_frame(&mut pixels).expect("the PNG decodes");
    pixels[..frame.buffer_size()]
        .chunks(3)
        .filter(|p| p[0] > 200 && p[1] < 60 && p[2] < 60)
        .count()
}

/// The SVG polylines drawn in `colour` (`#RRGGBB`), as lists of points.
fn polylines(svg: &str, colour: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .filter(|element| element.contains(&format!("stroke=\"{colour}\"")))
        .filter_map(|element| {
            let points = element.split("points=\"").nth(1)?.split('"').next()?;
            Some(
                points
                    .split_whitespace()
                    .filter_map(|xy| {
                        let (x, y) = xy.split_once(',')?;
                        Some((x.parse().ok()?, y.parse().ok()?))
                    })
                    .collect(),
            )
        })
        .collect()
}

/// The contents of the SVG's text elements, trimmed.
fn texts(svg: &str) -> Vec<&str> {
    svg.split("<text")
        .skip(1)
        .filter_map(|element| {
            let content = element.split_once('>')?.1;
            Some(content.split("</text>").next()?.trim())
        })
        .collect()
}

fn out_dir() -> tempfile::TempDir {
    tempfile::tempdir().expect("a temporary folder")
}

/// The comparison draws each plan's θ through all of its waypoints, in its own colour,
/// each named in the legend.
#[test]
fn theta_comparison_plot_draws_both_plans() {
    let (constrained, unconstrained) = plans();
    let dir = out_dir();
    let svg_path = dir.path().join("theta.svg");
    theta_comparison_plot(constrained, unconstrained, threshold_deg(), &svg_path)
        .expect("the SVG plot is written");
    let svg = std::fs::read_to_string(&svg_path).expect("the SVG was written");
    let waypoints = |plan: &Plan| plan.segments.iter().map(|s| s.times.len()).sum::<usize>();
    assert!(polylines(&svg, "#0000FF")
        .iter()
        .any(|line| line.len() == waypoints(constrained)));
    assert!(polylines(&svg, "#E67800")
        .iter()
        .any(|line| line.len() == waypoints(unconstrained)));
    let labels = texts(&svg);
    assert!(labels.contains(&"θ, constrained"), "{labels:?}");
    assert!(labels.contains(&"θ, unconstrained"), "{labels:?}");
}

#[test]
fn theta_plot_writes_a_png_and_an_svg_with_the_threshold_line() {
    let (plan, _) = plans();
    let dir = out_dir();
    let png_path = dir.path().join("theta.png");
    let svg_path = dir.path().join("theta.svg");
    theta_plot(plan, threshold_deg(), &png_path).expect("the PNG plot is written");
    theta_plot(plan, threshold_deg(), &svg_path).expect("the SVG plot is written");
    assert_real_png(&png_path);
    assert!(
        red_pixels(&png_path) > 500,
        "the red threshold line is drawn"
    );

    let svg = std::fs::read_to_string(&svg_path).expect("the SVG was written");
    assert!(svg.starts_with("<svg"));
    assert!(
        texts(&svg).contains(&"threshold 95°"),
        "the threshold is labelled"
    );
    // The threshold: a horizontal red line across the plot (the legend's sample is short).
    let across = polylines(&svg, "#FF0000").into_iter().any(|line| {
        line.len() == 2 && line[0].1 == line[1].1 && (line[1].0 - line[0].0).abs() > 500.0
    });
    assert!(across, "a horizontal red threshold line");
    // One light vertical line per segment boundary.
    let boundaries = polylines(&svg, "#C8C8C8")
        .into_iter()
        .filter(|line| line.len() == 2 && line[0].0 == line[1].0)
        .count();
    assert_eq!(boundaries, plan.segments.len() - 1);
    // θ itself: the blue line through every waypoint.
    let waypoints: usize = plan.segments.iter().map(|s| s.times.len()).sum();
    assert!(polylines(&svg, "#0000FF")
        .iter()
        .any(|line| line.len() == waypoints));
}

#[test]
fn torque_plot_puts_both_modes_side_by_side() {
    let (constrained, unconstrained) = plans();
    let dir = out_dir();
    let png_path = dir.path().join("torques.png");
    let svg_path = dir.path().join("torques.svg");
    let arms = arms();
    torque_plot(constrained, unconstrained, &arms, &png_path).expect("the PNG plot is written");
    torque_plot(constrained, unconstrained, &arms, &svg_path).expect("the SVG plot is written");
    assert_real_png(&png_path);
    let svg = std::fs::read_to_string(&svg_path).expect("the SVG was written");
    let texts = texts(&svg);
    for text in ["constrained", "unconstrained", "|τ| (N·m)"] {
        assert_eq!(
            texts.iter().filter(|t| **t == text).count(),
            if text.starts_with('|') { 2 } else { 1 },
            "{text}"
        );
    }
    for joint in 1..=6 {
        let label = format!("left_arm joint {joint}");
        assert_eq!(
            texts.iter().filter(|t| **t == label).count(),
            2,
            "{label} in both legends"
        );
    }
}

#[test]
fn experiment_figure_shows_every_table_and_the_legend() {
    let scene = scene();
    let settings = Default::default();
    let setup = experiment::Setup {
        scene,
        layout: "paper",
        costs: tetherplan::regrasp::graph::CostModel::Tetherplan,
    };
    let cells: Vec<Cell> = [(true, 0.0, 0.0), (false, 90.0, 20.0)]
        .into_iter()
        .map(|(constrained, roll, pitch)| {
            experiment::run_cell(&setup, &settings, constrained, roll, pitch)
                .expect("the cell runs")
        })
        .collect();
    assert_eq!(cells[0].label, Label::Success);
    let dir = out_dir();
    let png_path = dir.path().join("experiment.png");
    let svg_path = dir.path().join("experiment.svg");
    experiment_figure(&cells, &png_path).expect("the PNG figure is written");
    experiment_figure(&cells, &svg_path).expect("the SVG figure is written");
    assert_real_png(&png_path);
    let svg = std::fs::read_to_string(&svg_path).expect("the SVG was written");
    let texts = texts(&svg);
    for title in [
        "tetherplan, constrained",
        "tetherplan, unconstrained",
        "paper, constrained: 77.5%",
        "paper, unconstrained: 57.5%",
    ] {
        assert!(texts.iter().any(|t| t.starts_with(title)), "{title}");
    }
    // The paper's two tables have 80 symbols, ours the two cells run, the legend 5.
    let symbols: usize = ["∘", "×", "⋆", "⊗", "!"]
        .iter()
        .map(|s| texts.iter().filter(|t| *t == s).count())
        .sum();
    assert_eq!(symbols, 80 + cells.len() + 5);
    // ⊗: the paper's ten, the legend's and ours.
    let ours = cells.iter().filter(|c| c.label == Label::NoPlan).count();
    assert_eq!(texts.iter().filter(|t| **t == "⊗").count(), 10 + 1 + ours);
}

#[test]
fn an_unwritable_path_is_an_io_error_naming_the_file() {
    let (plan, _) = plans();
    let dir = out_dir();
    let path: PathBuf = dir.path().join("no such folder").join("theta.png");
    match theta_plot(plan, threshold_deg(), &path) {
        Err(Error::Io { path: named, .. }) => assert_eq!(named, path),
        other => panic!("expected an I/O error naming the file, got {other:?}"),
    }
    let text = dir.path().join("theta.txt");
    match theta_plot(plan, threshold_deg(), &text) {
        Err(e @ Error::Io { .. }) => {
            assert!(e.to_string().contains("theta.txt") && e.to_string().contains(".svg"))
        }
        other => panic!("expected an I/O error for the extension, got {other:?}"),
    }
    assert!(!text.exists());
}
