//! Plots of a plan and of the experiment, as PNG or SVG (chosen by the file's extension).
//!
//! Drawn with `plotters`: its bitmap backend (encoded with `png`) and its SVG backend. Text
//! is laid out with `ab_glyph` from the DejaVu Sans bytes of the `dejavu` crate, so no system
//! font library is needed; DejaVu Sans has the paper's symbols ∘ × ⋆ ⊗.

use crate::experiment::table::{PAPER_CONSTRAINED, PAPER_SUCCESS, PAPER_UNCONSTRAINED};
use crate::experiment::{success_rate, Cell, Label, GOAL_PITCHES_DEG, START_ROLLS_DEG};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use std::sync::OnceLock;
use tetherplan::error::{Error, Result};
use tetherplan::plan::{Plan, Segment, ToolState};

/// The font family every plot uses (registered from the `dejavu` crate).
pub(crate) const FONT: &str = "sans-serif";
/// Segment boundaries: light grey vertical lines.
const BOUNDARY: RGBColor = RGBColor(200, 200, 200);

/// Writes θ (degrees) over the plan's time, the threshold `threshold_deg` as a horizontal red
/// line and the segment boundaries as light vertical lines, to `path` (`.png` or `.svg`).
pub fn theta_plot(plan: &Plan, threshold_deg: f64, path: &Path) -> Result<()> {
    write_figure(
        &ThetaFigure {
            plans: vec![plan],
            threshold_deg,
        },
        (1000, 500),
        path,
    )
}

/// As [`theta_plot`], with the θ of two plans of one task on the same axes: the
/// `constrained` plan's (blue, with its segment boundaries) and the `unconstrained` one's
/// (orange).
pub fn theta_comparison_plot(
    constrained: &Plan,
    unconstrained: &Plan,
    threshold_deg: f64,
    path: &Path,
) -> Result<()> {
    write_figure(
        &ThetaFigure {
            plans: vec![constrained, unconstrained],
            threshold_deg,
        },
        (1000, 500),
        path,
    )
}

/// Writes the cable-induced joint torques |τ| of each arm in `arms` while it holds the tool,
/// one line per joint, the `constrained` plan's panel beside the `unconstrained` one's on the
/// same scales, to `path` (`.png` or `.svg`).
pub fn torque_plot(
    constrained: &Plan,
    unconstrained: &Plan,
    arms: &[&str],
    path: &Path,
) -> Result<()> {
    write_figure(
        &TorqueFigure {
            plans: [constrained, unconstrained],
            arms,
        },
        (1400, 550),
        path,
    )
}

/// Writes the experiment's two tables as a figure in the paper's style, to `path` (`.png` or
/// `.svg`): rows are start rolls, columns goal pitches; tetherplan's constrained and
/// unconstrained tables side by side above the paper's; each cell shows its label's symbol
/// on a colour of its own, explained in a legend. Cells missing from `cells` stay blank.
pub fn experiment_figure(cells: &[Cell], path: &Path) -> Result<()> {
    write_figure(&ExperimentFigure { cells }, (1100, 1150), path)
}

/// A figure that can be drawn on any plotters backend.
pub(crate) trait Figure {
    /// Draws the figure on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB>;
}

pub(crate) type Drawn<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Draws `figure` at `size` pixels and writes it to `path` as PNG or SVG.
pub(crate) fn write_figure(figure: &impl Figure, size: (u32, u32), path: &Path) -> Result<()> {
    let failed = |what: String| Error::io(path, std::io::Error::other(what));
    register_font().map_err(|e| failed(e.clone()))?;
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let bytes = match extension.as_deref() {
        Some("png") => {
            let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
                draw_on(figure, &root).map_err(failed)?;
            }
            encode_png(&rgb, size).map_err(failed)?
        }
        Some("svg") => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
                draw_on(figure, &root).map_err(failed)?;
            }
            svg.into_bytes()
        }
        _ => {
            return Err(Error::io(
                path,
                std::io::Error::new(
                    std::io::ErrorKind::InvalidInput,
                    "a plot file must end in .png or .svg",
                ),
            ))
        }
    };
    std::fs::write(path, bytes).map_err(|e| Error::io(path, e))
}

fn draw_on<DB: DrawingBackend>(
    figure: &impl Figure,
    root: &DrawingArea<DB, Shift>,
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    figure.draw(root).map_err(|e| format!("drawing: {e}"))?;
    root.present().map_err(|e| format!("drawing: {e}"))
}

/// Registers DejaVu Sans as [`FONT`] once per process.
fn register_font() -> std::result::Result<(), &'static String> {
    static REGISTERED: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
                .map_err(|_| "the bundled DejaVu Sans font could not be read".to_string())
        })
        .as_ref()
        .map(|_| ())
}

fn encode_png(rgb: &[u8], (width, height): (u32, u32)) -> std::result::Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder
        .write_header()
        .map_err(|e| format!("PNG encoding: {e}"))?;
    writer
        .write_image_data(rgb)
        .map_err(|e| format!("PNG encoding: {e}"))?;
    writer.finish().map_err(|e| format!("PNG encoding: {e}"))?;
    Ok(bytes)
}

/// Text of `size` pixels in [`FONT`], anchored at `pos`.
pub(crate) fn styled(size: impl Into<f64>, pos: Pos) -> TextStyle<'static> {
    TextStyle::from((FONT, size.into()).into_font()).pos(pos)
}

fn mode_name(plan: &Plan) -> &'static str {
    if plan.constrained {
        "constrained"
    } else {
        "unconstrained"
    }
}

/// Times at which a segment after the first starts.
fn boundaries(plan: &Plan) -> impl Iterator<Item = (usize, f64)> + '_ {
    plan.segments
        .iter()
        .enumerate()
        .skip(1)
        .filter_map(|(i, s)| s.times.first().map(|&t| (i, t)))
}

struct ThetaFigure<'a> {
    /// One plan, or a constrained and an unconstrained plan of one task.
    plans: Vec<&'a Plan>,
    threshold_deg: f64,
}

/// The colours of [`ThetaFigure`]'s plans, in order.
const THETA_COLOURS: [RGBColor; 2] = [BLUE, RGBColor(230, 120, 0)];

impl Figure for ThetaFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let threshold = self.threshold_deg;
        let described: Vec<String> = self
            .plans
            .iter()
            .map(|p| format!("{} plan, max θ {:.1}°", mode_name(p), p.max_theta_deg()))
            .collect();
        let title = format!(
            "θ over time: {} while the tool moved, threshold {:.0}°",
            described.join("; "),
            threshold
        );
        let series: Vec<Vec<(f64, f64)>> = self
            .plans
            .iter()
            .map(|plan| {
                plan.segments
                    .iter()
                    .flat_map(|s| s.times.iter().copied().zip(s.theta_deg.iter().copied()))
                    .filter(|(t, theta)| t.is_finite() && theta.is_finite())
                    .collect()
            })
            .collect();
        let t_end = self.plans.iter().map(|p| p.duration()).fold(1e-3, f64::max);
        let y_max = series
            .iter()
            .flatten()
            .map(|p| p.1)
            .fold(threshold, f64::max)
            .max(1.0)
            * 1.1;
        let mut chart = ChartBuilder::on(root)
            .caption(title, (FONT, 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_end, 0.0..y_max)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("time (s)")
            .y_desc("θ (°)")
            .label_style((FONT, 15))
            .draw()?;
        if let Some(first) = self.plans.first() {
            for (index, t) in boundaries(first) {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(t, 0.0), (t, y_max)],
                    BOUNDARY,
                )))?;
                chart.draw_series(std::iter::once(Text::new(
                    format!("{index}"),
                    (t, y_max),
                    (FONT, 13).into_font().color(&BLACK.mix(0.5)),
                )))?;
            }
        }
        let red = RED.stroke_width(2);
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, threshold), (t_end, threshold)],
                red,
            )))?
            .label(format!("threshold {threshold:.0}°"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], red));
        let single = self.plans.len() == 1;
        for ((plan, points), colour) in self.plans.iter().zip(series).zip(THETA_COLOURS) {
            let style = colour.stroke_width(2);
            let label = if single {
                "θ".to_string()
            } else {
                format!("θ, {}", mode_name(plan))
            };
            chart
                .draw_series(LineSeries::new(points, style))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::MiddleRight)
            .label_font((FONT, 15))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
    }
}

struct TorqueFigure<'a> {
    plans: [&'a Plan; 2],
    arms: &'a [&'a str],
}

impl TorqueFigure<'_> {
    /// The segments of `plan` in which `arm` holds the tool.
    fn held<'p>(plan: &'p Plan, arm: &'p str) -> impl Iterator<Item = &'p Segment> + 'p {
        plan.segments.iter().filter(
            move |s| matches!(&s.tool, ToolState::Held { arm: holder, .. } if holder == arm),
        )
    }
}

impl Figure for TorqueFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let root = root.titled(
            "cable-induced joint torques |τ| of the arm holding the tool",
            (FONT, 22),
        )?;
        let mut y_max: f64 = 0.0;
        for plan in self.plans {
            for arm in self.arms {
                for segment in Self::held(plan, arm) {
                    let peak = segment.torques.iter().flatten().map(|t| t.abs());
                    y_max = peak.filter(|t| t.is_finite()).fold(y_max, f64::max);
                }
            }
        }
        let y_max = (y_max * 1.1).max(1e-3);
        let t_end = self.plans.iter().map(|p| p.duration()).fold(1e-3, f64::max);
        for (panel, plan) in root.split_evenly((1, 2)).iter().zip(self.plans) {
            let mut chart = ChartBuilder::on(panel)
                .caption(mode_name(plan), (FONT, 18))
                .margin(15)
                .x_label_area_size(45)
                .y_label_area_size(65)
                .build_cartesian_2d(0.0..t_end, 0.0..y_max)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc("time (s)")
                .y_desc("|τ| (N·m)")
                .label_style((FONT, 14))
                .draw()?;
            for (_, t) in boundaries(plan) {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(t, 0.0), (t, y_max)],
                    BOUNDARY,
                )))?;
            }
            let mut any = false;
            for (a, arm) in self.arms.iter().enumerate() {
                let joints = Self::held(plan, arm)
                    .flat_map(|s| s.torques.iter().map(Vec::len))
                    .max()
                    .unwrap_or(0);
                for joint in 0..joints {
                    let colour = Palette99::pick(a * joints + joint).stroke_width(2);
                    for (k, segment) in Self::held(plan, arm).enumerate() {
                        let line = segment
                            .times
                            .iter()
                            .zip(&segment.torques)
                            .filter_map(|(&t, tau)| tau.get(joint).map(|v| (t, v.abs())));
                        let series = chart.draw_series(LineSeries::new(line, colour))?;
                        if k == 0 {
                            series.label(format!("{arm} joint {}", joint + 1)).legend(
                                move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour),
                            );
                        }
                        any = true;
                    }
                }
            }
            if any {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperRight)
                    .label_font((FONT, 13))
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .draw()?;
            } else {
                chart.draw_series(std::iter::once(Text::new(
                    "none of these arms holds the tool",
                    (t_end / 2.0, y_max / 2.0),
                    styled(16, Pos::new(HPos::Center, VPos::Center)),
                )))?;
            }
        }
        Ok(())
    }
}

/// Every label, in the legend's order, with its cell colour and meaning.
const LABELS: [(Label, RGBColor, &str); 5] = [
    (Label::Success, RGBColor(200, 235, 200), "certified"),
    (Label::Bend, RGBColor(250, 205, 150), "θ above threshold"),
    (
        Label::CableCollision,
        RGBColor(215, 195, 240),
        "cable hit before grasp",
    ),
    (Label::NoPlan, RGBColor(215, 215, 215), "no plan"),
    (
        Label::Collision,
        RGBColor(245, 165, 165),
        "other failed check",
    ),
];

fn colour(label: Label) -> RGBColor {
    LABELS
        .iter()
        .find(|(l, _, _)| *l == label)
        .map_or(WHITE, |(_, c, _)| *c)
}

/// The label whose symbol is `symbol` (for the paper's tables).
fn label_of(symbol: char) -> Option<Label> {
    LABELS
        .iter()
        .map(|(l, _, _)| *l)
        .find(|l| l.symbol().starts_with(symbol))
}

struct ExperimentFigure<'a> {
    cells: &'a [Cell],
}

impl ExperimentFigure<'_> {
    fn ours(&self, constrained: bool, row: usize, column: usize) -> Option<Label> {
        self.cells
            .iter()
            .find(|c| {
                c.constrained == constrained
                    && c.start_roll_deg == START_ROLLS_DEG[row]
                    && c.goal_pitch_deg == GOAL_PITCHES_DEG[column]
            })
            .map(|c| c.label)
    }
}

fn paper(constrained: bool, row: usize, column: usize) -> Option<Label> {
    let table = if constrained {
        &PAPER_CONSTRAINED
    } else {
        &PAPER_UNCONSTRAINED
    };
    table
        .get(row)
        .and_then(|r| r.chars().nth(column))
        .and_then(label_of)
}

/// Draws one table: a grid of start rolls × goal pitches, each cell coloured by its label.
fn draw_table<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    label: impl Fn(usize, usize) -> Option<Label>,
) -> Drawn<DB> {
    let area = area.titled(title, (FONT, 20))?;
    let (width, height) = area.dim_in_pixel();
    let (left, top) = (95, 50);
    let cell_w = (width as i32 - left - 20) / GOAL_PITCHES_DEG.len() as i32;
    let cell_h = (height as i32 - top - 15) / START_ROLLS_DEG.len() as i32;
    let centre = Pos::new(HPos::Center, VPos::Center);
    area.draw(&Text::new(
        "goal pitch",
        (left + cell_w * GOAL_PITCHES_DEG.len() as i32 / 2, 8),
        styled(15, Pos::new(HPos::Center, VPos::Top)),
    ))?;
    area.draw(&Text::new(
        "start roll",
        (8, top - 18),
        styled(15, Pos::new(HPos::Left, VPos::Center)),
    ))?;
    for (column, pitch) in GOAL_PITCHES_DEG.iter().enumerate() {
        area.draw(&Text::new(
            format!("{pitch:.0}°"),
            (left + cell_w * column as i32 + cell_w / 2, top - 15),
            styled(16, centre),
        ))?;
    }
    let symbol_size = f64::from(cell_h.min(cell_w)) * 0.7;
    for (row, roll) in START_ROLLS_DEG.iter().enumerate() {
        let y = top + cell_h * row as i32;
        area.draw(&Text::new(
            format!("{roll:.0}°"),
            (left - 15, y + cell_h / 2),
            styled(16, Pos::new(HPos::Right, VPos::Center)),
        ))?;
        for column in 0..GOAL_PITCHES_DEG.len() {
            let x = left + cell_w * column as i32;
            let corners = [(x, y), (x + cell_w, y + cell_h)];
            let cell = label(row, column);
            let fill = cell.map_or(WHITE, colour);
            area.draw(&Rectangle::new(corners, fill.filled()))?;
            area.draw(&Rectangle::new(corners, BLACK.mix(0.4)))?;
            if let Some(cell) = cell {
                area.draw(&Text::new(
                    cell.symbol(),
                    (x + cell_w / 2, y + cell_h / 2),
                    styled(symbol_size, centre),
                ))?;
            }
        }
    }
    Ok(())
}

impl Figure for ExperimentFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let root = root.titled(
            "the experiment: each task's label (rows: start roll, columns: goal pitch)",
            (FONT, 22),
        )?;
        let (_, height) = root.dim_in_pixel();
        let (grid, legend) = root.split_vertically(height.saturating_sub(70));
        let panels = grid.split_evenly((2, 2));
        for (panel, (ours, constrained)) in
            panels
                .iter()
                .zip([(true, true), (true, false), (false, true), (false, false)])
        {
            let mode = if constrained {
                "constrained"
            } else {
                "unconstrained"
            };
            if ours {
                let rate = 100.0 * success_rate(self.cells, constrained);
                draw_table(
                    panel,
                    &format!("tetherplan, {mode}: {rate:.1}% ∘"),
                    |r, c| self.ours(constrained, r, c),
                )?;
            } else {
                let rate = 100.0
                    * if constrained {
                        PAPER_SUCCESS.0
                    } else {
                        PAPER_SUCCESS.1
                    };
                draw_table(panel, &format!("paper, {mode}: {rate:.1}% ∘"), |r, c| {
                    paper(constrained, r, c)
                })?;
            }
        }
        let (width, _) = legend.dim_in_pixel();
        let step = width as i32 / LABELS.len() as i32;
        for (i, (label, fill, meaning)) in LABELS.iter().enumerate() {
            let x = 15 + step * i as i32;
            let corners = [(x, 15), (x + 36, 51)];
            legend.draw(&Rectangle::new(corners, fill.filled()))?;
            legend.draw(&Rectangle::new(corners, BLACK.mix(0.4)))?;
            legend.draw(&Text::new(
                label.symbol(),
                (x + 18, 33),
                styled(26, Pos::new(HPos::Center, VPos::Center)),
            ))?;
            legend.draw(&Text::new(
                *meaning,
                (x + 44, 33),
                styled(14, Pos::new(HPos::Left, VPos::Center)),
            ))?;
        }
        Ok(())
    }
}
