//! The experiment as pages: an index with the two tables (each beside the paper's) whose
//! cells link to the animation of that task's plan, and one viewer page per planned task.

use super::page::{Library, LIBRARY_FILE, LIBRARY_JS};
use super::{render_plan_page, PageOptions};
use crate::experiment::table::{find, PAPER_CONSTRAINED, PAPER_UNCONSTRAINED};
use crate::experiment::{success_rate, Cell, GOAL_PITCHES_DEG, START_ROLLS_DEG};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use tetherplan::error::{Error, Result};
use tetherplan::markup::escape;
use tetherplan::world::World;

/// The index page's name in [`write_experiment_pages`]' folder.
const INDEX: &str = "index.html";

fn mode_name(constrained: bool) -> &'static str {
    if constrained {
        "constrained"
    } else {
        "unconstrained"
    }
}

/// The file name of a task's viewer page, for example `constrained_roll30_pitch-10.html`.
pub fn cell_page_name(cell: &Cell) -> String {
    format!(
        "{}_roll{}_pitch{}.html",
        mode_name(cell.constrained),
        cell.start_roll_deg,
        cell.goal_pitch_deg
    )
}

fn cell_title(cell: &Cell) -> String {
    format!(
        "{}, start roll {}°, goal pitch {}°: {} {}",
        mode_name(cell.constrained),
        cell.start_roll_deg,
        cell.goal_pitch_deg,
        cell.label.symbol(),
        cell.reason.as_deref().unwrap_or("certified")
    )
}

/// The index page: both tables beside the paper's, the success rates and a legend. Each
/// cell with a plan links to `link(cell)`; a cell without one (`⊗`) says why in its tooltip.
pub fn render_experiment_index(cells: &[Cell], link: impl Fn(&Cell) -> String) -> String {
    let mut html = String::from(
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>tetherplan: the paper's experiment</title>\n<style>\n\
         body { font: 15px/1.4 system-ui, sans-serif; margin: 2em; color: #222; }\n\
         table { border-collapse: collapse; margin: 0 2em 1em 0; display: inline-table; }\n\
         td, th { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: center; }\n\
         td a { text-decoration: none; font-size: 1.3em; }\n\
         td.success a { color: #1a7f37; } td.fail a, td.fail { color: #c62828; }\n\
         caption { font-weight: bold; margin-bottom: 0.3em; }\n\
         </style>\n</head>\n<body>\n<h1>The paper's experiment</h1>\n\
         <p>Rows: the tool's start roll; columns: the goal pitch. Each planned task links to \
         its animation. ∘ certified plan, × θ above the threshold, ⋆ the robot touched the \
         cable before the grasp, ⊗ no plan, ! another failed check.</p>\n",
    );
    for (constrained, paper) in [(true, &PAPER_CONSTRAINED), (false, &PAPER_UNCONSTRAINED)] {
        let mode = mode_name(constrained);
        let header: String = GOAL_PITCHES_DEG
            .iter()
            .map(|p| format!("<th>{p}°</th>"))
            .collect();
        let _ = writeln!(
            html,
            "<h2>{mode}: success {:.1}%</h2>",
            100.0 * success_rate(cells, constrained)
        );
        let _ = write!(
            html,
            "<table id=\"{mode}\"><caption>tetherplan</caption>\n<tr><th>roll \\ pitch</th>{header}</tr>\n"
        );
        for roll in START_ROLLS_DEG {
            let _ = write!(html, "<tr><th>{roll}°</th>");
            for pitch in GOAL_PITCHES_DEG {
                match find(cells, constrained, roll, pitch) {
                    None => html.push_str("<td></td>"),
                    Some(cell) => {
                        let class = if cell.label == crate::experiment::Label::Success {
                            "success"
                        } else {
                            "fail"
                        };
                        let tip = escape(&cell_title(cell));
                        let symbol = cell.label.symbol();
                        let _ = match cell.plan {
                            Some(_) => write!(
                                html,
                                "<td class=\"{class}\"><a href=\"{}\" title=\"{tip}\">{symbol}</a></td>",
                                escape(&link(cell))
                            ),
                            None => write!(html, "<td class=\"{class}\" title=\"{tip}\">{symbol}</td>"),
                        };
                    }
                }
            }
            html.push_str("</tr>\n");
        }
        html.push_str("</table>\n");
        let _ = write!(
            html,
            "<table><caption>the paper</caption>\n<tr><th>roll \\ pitch</th>{header}</tr>\n"
        );
        for (row, roll) in paper.iter().zip(START_ROLLS_DEG) {
            let symbols: String = row.chars().map(|c| format!("<td>{c}</td>")).collect();
            let _ = writeln!(html, "<tr><th>{roll}°</th>{symbols}</tr>");
        }
        html.push_str("</table>\n");
    }
    html.push_str("</body>\n</html>\n");
    html
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

/// Writes the experiment into `dir`: `index.html` ([`render_experiment_index`]), one viewer
/// page per planned task named by [`cell_page_name`] (with a link back to the index), and
/// the JavaScript they share as [`LIBRARY_FILE`]. `world` is the world the cells were
/// planned in. Returns the index page's path.
pub fn write_experiment_pages(world: &World, cells: &[Cell], dir: &Path) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    write(&dir.join(LIBRARY_FILE), LIBRARY_JS)?;
    for cell in cells {
        if let Some(plan) = &cell.plan {
            let title = cell_title(cell);
            let options = PageOptions {
                title: &title,
                library: Library::File(LIBRARY_FILE),
                back_link: Some(INDEX),
            };
            let html = render_plan_page(world, plan, &options)?;
            write(&dir.join(cell_page_name(cell)), &html)?;
        }
    }
    let index = dir.join(INDEX);
    write(&index, &render_experiment_index(cells, cell_page_name))?;
    Ok(index)
}
