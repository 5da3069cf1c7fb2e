//! The plan viewer: one HTML page per plan that draws the robot, the tool, the obstacles and
//! the balancer's cable in 3D with three.js and plays the plan (play, pause, scrub, speed,
//! the segment and arm, θ drawn on the tool with its gauge, the cable red where the
//! collision model finds something touching it, orbit and zoom); and the experiment's two
//! tables as a page whose cells link to each task's animation.
//!
//! Everything the page shows is computed here, in Rust: the plan is sampled at
//! [`FRAME_RATE`] frames per second of plan time, each frame's robot configuration is the
//! one on the curve the robot runs at that time ([`Plan::sample`]: the path with its corners
//! blended, as certified) and goes through forward kinematics, and the page only
//! interpolates between frames. The shapes drawn are the collision shapes the checks use
//! (meshes as their convex hulls).
//!
//! The JavaScript (three.js from `viewer/node_modules`, installed by `scripts/bootstrap.sh`,
//! and the viewer's own `viewer/src/viewer.js`) is packed at build time by `build.rs`; a page
//! holds it inline ([`Library::Inline`], a single file that works offline) or loads it from a
//! file beside it ([`Library::File`], for the experiment's many pages).
//!
//! ```no_run
//! use tetherplan_cli::report::viewer::{render_plan_page, write_plan_page, PageOptions};
//! # fn main() -> tetherplan::Result<()> {
//! let scene = tetherplan::scene::Scene::load("assets/scenes/paper.toml".as_ref())?;
//! let plan = tetherplan::regrasp::plan(&scene.world, &scene.task, &scene.settings, &Default::default())?;
//! let html: String = render_plan_page(&scene.world, &plan, &PageOptions::new("paper scene"))?;
//! write_plan_page(&scene.world, &plan, "paper scene", "plan.html".as_ref())?;
//! # Ok(()) }
//! ```

mod encode;
mod experiment;
mod frames;
mod geometry;
mod page;

pub use experiment::{cell_page_name, render_experiment_index, write_experiment_pages};
pub use frames::FRAME_RATE;
pub use page::{Library, LIBRARY_FILE, LIBRARY_JS};

use serde::Serialize;
use tetherplan::error::{Error, Result};
use tetherplan::plan::Plan;
use tetherplan::world::World;

#[derive(Serialize)]
struct SegmentData<'a> {
    name: &'a str,
    arm: &'a str,
    kind: tetherplan::plan::SegmentKind,
    held: bool,
    /// How long its motion takes (s).
    duration_s: f64,
    certified: bool,
    failure: Option<String>,
}

#[derive(Serialize)]
struct FramesData {
    count: usize,
    moving: usize,
    times: Vec<f64>,
    segment: Vec<usize>,
    theta_deg: Vec<f64>,
    contact: Vec<i64>,
    contact_names: Vec<String>,
    poses: String,
    cable: String,
}

#[derive(Serialize)]
struct PageData<'a> {
    title: &'a str,
    constrained: bool,
    certified: bool,
    failure: Option<String>,
    threshold_deg: f64,
    cable_radius: f64,
    anchor: [f64; 3],
    bodies: Vec<geometry::Body>,
    segments: Vec<SegmentData<'a>>,
    frames: FramesData,
    back_link: Option<&'a str>,
}

/// The page data of `plan` in `world` as JSON (what `viewer/src/viewer.js` reads).
fn page_data(world: &World, plan: &Plan, title: &str, back_link: Option<&str>) -> Result<String> {
    frames::check_fits(world, plan)?;
    if plan.segments.is_empty() {
        return Err(Error::Plan("the plan has no segments to show".into()));
    }
    let (bodies, moving) = geometry::bodies(world, &world.home_configuration())?;
    let frames = frames::sample(world, plan, &moving)?;
    let describe = |v: &tetherplan::plan::Violation| {
        format!(
            "{:?} in segment {} at waypoint {:.1}: {}",
            v.check, v.segment, v.waypoint, v.detail
        )
    };
    let anchor = world.tether().anchor;
    let data = PageData {
        title,
        constrained: plan.constrained,
        certified: plan.certified(),
        failure: plan.failure().map(describe),
        threshold_deg: world.tether().threshold.to_degrees(),
        cable_radius: world.tether().cable_radius,
        anchor: [anchor.x, anchor.y, anchor.z],
        bodies,
        segments: plan
            .segments
            .iter()
            .map(|s| SegmentData {
                name: &s.name,
                arm: &s.arm,
                kind: s.kind,
                held: matches!(s.tool, tetherplan::plan::ToolState::Held { .. }),
                duration_s: s.duration(),
                certified: s.certificate.certified,
                failure: s.certificate.failure.as_ref().map(describe),
            })
            .collect(),
        frames: FramesData {
            count: frames.times.len(),
            moving: moving.len() + 1,
            times: frames.times,
            segment: frames.segment,
            theta_deg: frames.theta_deg,
            contact: frames.contact,
            contact_names: frames.contact_names,
            poses: encode::floats_base64(frames.poses),
            cable: encode::floats_base64(frames.cable),
        },
        back_link,
    };
    serde_json::to_string(&data).map_err(|e| Error::Plan(format!("page data: {e}")))
}

/// How to make a viewer page.
#[derive(Debug, Clone, Copy)]
pub struct PageOptions<'a> {
    /// The page's title.
    pub title: &'a str,
    /// Where the page finds its JavaScript.
    pub library: Library<'a>,
    /// A link (relative URL) back to where the page was listed, shown on the page.
    pub back_link: Option<&'a str>,
}

impl<'a> PageOptions<'a> {
    /// A self-contained page titled `title`, without a back link.
    pub fn new(title: &'a str) -> Self {
        PageOptions {
            title,
            library: Library::Inline,
            back_link: None,
        }
    }
}

/// The viewer page of `plan`, made in `world` (the world the plan was planned in: its robot
/// must have the plan's joints).
///
/// # Errors
///
/// [`Error::Plan`] when the plan does not fit the world (other joints, an unknown arm,
/// waypoints and times that disagree) or has no segments; [`Error::Robot`] for a shape the
/// page cannot draw.
pub fn render_plan_page(world: &World, plan: &Plan, options: &PageOptions<'_>) -> Result<String> {
    let data = page_data(world, plan, options.title, options.back_link)?;
    Ok(page::plan_page(options.title, &data, options.library))
}

/// Writes the self-contained viewer page of `plan`, titled `title`, to `path`.
pub fn write_plan_page(
    world: &World,
    plan: &Plan,
    title: &str,
    path: &std::path::Path,
) -> Result<()> {
    let html = render_plan_page(world, plan, &PageOptions::new(title))?;
    std::fs::write(path, html).map_err(|e| Error::io(path, e))
}
