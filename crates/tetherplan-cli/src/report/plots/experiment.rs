//! The experiment's figure: tetherplan's constrained and unconstrained tables beside the
//! paper's, in the paper's style.

use super::figure::{styled, write_figure, Drawn, Figure, FONT};
use crate::experiment::table::{PAPER_CONSTRAINED, PAPER_SUCCESS, PAPER_UNCONSTRAINED};
use crate::experiment::{success_rate, Cell, Label, GOAL_PITCHES_DEG, START_ROLLS_DEG};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use tetherplan::error::Result;

/// Writes the experiment's two tables as a figure in the paper's style, to `path` (`.png` or
/// `.svg`): rows are start rolls, columns goal pitches; tetherplan's constrained and
/// unconstrained tables side by side above the paper's; each cell shows its label's symbol
/// on a colour of its own, explained in a legend. Cells missing from `cells` stay blank.
pub fn experiment_figure(cells: &[Cell], path: &Path) -> Result<()> {
    write_figure(&ExperimentFigure { cells }, (1100, 1150), path)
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
