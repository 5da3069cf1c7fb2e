//! The viewer page: its data agrees with the plan, the experiment's index links its cells,
//! and — in a real browser (Debian's headless Chromium, driven over the DevTools protocol) —
//! the page runs without a JavaScript error, draws frames, and its screenshot shows the
//! robot and the cable.
//!
//! The browser test skips (with a message) only when `/usr/bin/chromium` is missing and
//! `TETHERPLAN_REQUIRE_BROWSER` is not set; `.ci/run` sets it, and `scripts/bootstrap.sh`
//! installs Chromium.

use base64::Engine as _;
use serde_json::{json, Value};
use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};
use tetherplan::plan::{Plan, ToolState};
use tetherplan::scene::Scene;
use tetherplan_cli::experiment::{Cell, Label};
use tetherplan_cli::report::viewer::{self, render_plan_page, PageOptions, FRAME_RATE};

const CHROMIUM: &str = "/usr/bin/chromium";
const WIDTH: u32 = 1280;
const HEIGHT: u32 = 800;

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

fn paper_plan() -> &'static Plan {
    static PLAN: OnceLock<Plan> = OnceLock::new();
    PLAN.get_or_init(|| {
        let s = scene();
        tetherplan::regrasp::plan(&s.world, &s.task, &s.settings, &Default::default())
            .expect("the paper task has a plan")
    })
}

/// The JSON the page carries.
fn page_data(html: &str) -> Value {
    let start_tag = "<script type=\"application/json\" id=\"tetherplan-data\">";
    let start = html.find(start_tag).expect("page data element") + start_tag.len();
    let end = start + html[start..].find("</script>").expect("end of page data");
    serde_json::from_str(&html[start..end]).expect("page data is JSON")
}

fn floats(base64: &Value) -> Vec<f32> {
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(base64.as_str().expect("base64 string"))
        .expect("valid base64");
    bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

#[test]
fn page_data_follows_the_plan() {
    let (world, plan) = (&scene().world, paper_plan());
    let html = render_plan_page(world, plan, &PageOptions::new("paper <scene>")).unwrap();
    assert!(html.contains("<title>paper &lt;scene&gt;</title>"));
    let data = page_data(&html);
    let frames = &data["frames"];
    let count = frames["count"].as_u64().unwrap() as usize;
    assert_eq!(
        count,
        (plan.duration() * FRAME_RATE).ceil() as usize + 1,
        "one frame per 1/{FRAME_RATE} s of plan time"
    );
    let moving = frames["moving"].as_u64().unwrap() as usize;
    let poses = floats(&frames["poses"]);
    assert_eq!(poses.len(), count * moving * 7);
    // The last frame is the last waypoint: the tool (the last moving body) rests at the
    // pose the last segment gives it.
    let last = plan.segments.last().unwrap();
    let ToolState::Resting { pose } = &last.tool else {
        panic!("the plan ends with the tool placed");
    };
    let tool = &poses[((count - 1) * moving + moving - 1) * 7..][..3];
    let expected = pose.translation.vector;
    for axis in 0..3 {
        assert!(
            (f64::from(tool[axis]) - expected[axis]).abs() < 1e-5,
            "{tool:?}"
        );
    }
    // θ per frame stays below the threshold of this certified plan, and the largest one
    // agrees with the certifier's.
    let theta: Vec<f64> = frames["theta_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let threshold = data["threshold_deg"].as_f64().unwrap();
    assert!(theta.iter().all(|&t| t <= threshold));
    assert!(theta.iter().cloned().fold(0.0, f64::max) <= plan.max_theta_deg() + 0.5);
    // A certified plan: nothing touches the cable in any frame.
    assert!(frames["contact"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c.as_i64() == Some(-1)));
    // Every segment appears, in order.
    let segments: Vec<u64> = frames["segment"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert!(segments.windows(2).all(|w| w[0] <= w[1]));
    assert_eq!(
        segments.last().copied(),
        Some(plan.segments.len() as u64 - 1)
    );
    // The robot's links with geometry and the tool are all there.
    let bodies = data["bodies"].as_array().unwrap();
    assert!(bodies
        .iter()
        .any(|b| b["name"] == "table" && b["role"] == "fixed"));
    assert!(bodies
        .iter()
        .any(|b| b["name"] == "left_forearm_link" && b["role"] == "arm"));
    assert!(bodies.iter().any(|b| b["role"] == "tool"));
}

#[test]
fn frames_name_the_link_that_touches_the_cable() {
    // The balancer moved into the torso: the cable runs through it in every frame.
    let mut world = scene().world.clone();
    let torso = world.robot().link_index("torso").unwrap();
    world = world
        .clone()
        .with_anchor(
            world.link_poses(&world.home_configuration())[torso]
                .translation
                .vector,
        )
        .expect("a valid anchor");
    let html = render_plan_page(&world, paper_plan(), &PageOptions::new("x")).unwrap();
    let frames = &page_data(&html)["frames"];
    assert_eq!(frames["contact_names"], json!(["torso"]));
    assert!(frames["contact"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c.as_i64() == Some(0)));
}

#[test]
fn a_plan_of_another_robot_is_refused() {
    let mut plan = paper_plan().clone();
    plan.joint_names[0] = "elsewhere_joint".into();
    let err = render_plan_page(&scene().world, &plan, &PageOptions::new("x")).unwrap_err();
    assert!(err.to_string().contains("elsewhere_joint"), "{err}");
    let mut plan = paper_plan().clone();
    plan.segments[1].times.pop();
    let err = render_plan_page(&scene().world, &plan, &PageOptions::new("x")).unwrap_err();
    assert!(err.to_string().contains("segment 1"), "{err}");
}

#[test]
fn plan_json_round_trips_into_the_view_command() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("plan.json");
    let html = dir.path().join("plan.html");
    tetherplan_cli::report::write_plan_json(paper_plan(), &json).unwrap();
    let read = tetherplan_cli::report::read_plan_json(&json).unwrap();
    assert_eq!(read.segments.len(), paper_plan().segments.len());
    assert_eq!(read.segments[2].tool, paper_plan().segments[2].tool);
    let scene_path =
        Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("assets/scenes/paper.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_tetherplan"))
        .args(["view".as_ref(), json.as_os_str(), "--scene".as_ref()])
        .arg(&scene_path)
        .arg("-o")
        .arg(&html)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let page = std::fs::read_to_string(&html).unwrap();
    assert_eq!(
        page_data(&page)["segments"].as_array().unwrap().len(),
        paper_plan().segments.len()
    );
    // Not a plan: the error names the file.
    std::fs::write(&json, "{\"segments\": 3}").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_tetherplan"))
        .args(["view".as_ref(), json.as_os_str(), "--scene".as_ref()])
        .arg(&scene_path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("plan.json"));
}

fn cell(constrained: bool, roll: f64, pitch: f64, label: Label, plan: Option<Plan>) -> Cell {
    Cell {
        layout: "paper".to_string(),
        costs: tetherplan::regrasp::graph::CostModel::Tetherplan,
        constrained,
        start_roll_deg: roll,
        goal_pitch_deg: pitch,
        label,
        paper_label: label,
        planning_time_s: 0.1,
        handovers: 0,
        peak_torque: vec![0.0, 0.0],
        reason: (plan.is_none()).then(|| "no grasp <reachable>".to_string()),
        plan,
    }
}

#[test]
fn experiment_index_links_each_planned_cell_to_its_page() {
    let cells = vec![
        cell(true, 0.0, 0.0, Label::Success, Some(paper_plan().clone())),
        cell(false, 90.0, 20.0, Label::NoPlan, None),
    ];
    let dir = tempfile::tempdir().unwrap();
    let index = viewer::write_experiment_pages(&scene().world, &cells, dir.path()).unwrap();
    let html = std::fs::read_to_string(&index).unwrap();
    let page = viewer::cell_page_name(&cells[0]);
    assert_eq!(page, "constrained_roll0_pitch0.html");
    assert!(html.contains(&format!("<a href=\"{page}\"")), "{html}");
    assert_eq!(
        html.matches("<a href=").count(),
        1,
        "only planned cells link"
    );
    assert!(html.contains("no grasp &lt;reachable&gt;"));
    let cell_page = std::fs::read_to_string(dir.path().join(&page)).unwrap();
    assert!(cell_page.contains(&format!(
        "<script src=\"{}\"></script>",
        viewer::LIBRARY_FILE
    )));
    assert_eq!(page_data(&cell_page)["back_link"], "index.html");
    assert_eq!(
        std::fs::read_to_string(dir.path().join(viewer::LIBRARY_FILE)).unwrap(),
        viewer::LIBRARY_JS
    );
}

/// Headless Chromium with its DevTools websocket.
struct Browser {
    child: Child,
    socket: tungstenite::WebSocket<TcpStream>,
    next_id: u64,
    /// JavaScript errors the protocol reported (exceptions, `console.error`, error logs).
    errors: Vec<String>,
    _profile: tempfile::TempDir,
}

impl Browser {
    fn launch() -> Browser {
        let profile = tempfile::tempdir().unwrap();
        let mut child = Command::new(CHROMIUM)
            .args([
                "--headless",
                "--no-sandbox",
                "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader",
                "--no-first-run",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--disable-quic",
                "--remote-debugging-port=0",
                &format!("--window-size={WIDTH},{HEIGHT}"),
            ])
            .arg(format!("--user-data-dir={}", profile.path().display()))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("chromium starts");
        // Chromium prints its websocket URL on stderr; keep draining stderr afterwards.
        let stderr = child.stderr.take().unwrap();
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                if let Some(at) = line.find("ws://") {
                    let _ = tx.send(line[at..].trim().to_string());
                }
            }
        });
        let url = match rx.recv_timeout(Duration::from_secs(60)) {
            Ok(url) => url,
            Err(e) => {
                let _ = child.kill();
                panic!("chromium printed no DevTools URL within 60 s: {e}");
            }
        };
        let host = url["ws://".len()..].split('/').next().unwrap().to_string();
        let stream = TcpStream::connect(&host).unwrap();
        stream
            .set_read_timeout(Some(Duration::from_secs(60)))
            .unwrap();
        let (socket, _) = tungstenite::client(url.as_str(), stream).expect("websocket handshake");
        Browser {
            child,
            socket,
            next_id: 0,
            errors: Vec::new(),
            _profile: profile,
        }
    }

    /// Sends one command (to the page `session`, when given) and returns its result,
    /// recording the error events that arrive meanwhile.
    fn call(&mut self, session: Option<&str>, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        let mut message = json!({"id": id, "method": method, "params": params});
        if let Some(session) = session {
            message["sessionId"] = json!(session);
        }
        self.socket
            .send(tungstenite::Message::Text(message.to_string().into()))
            .unwrap();
        loop {
            let reply = self.socket.read().expect("DevTools reply");
            let Ok(text) = reply.to_text() else { continue };
            let value: Value = serde_json::from_str(text).unwrap();
            if value["id"] == json!(id) {
                assert!(value.get("error").is_none(), "{method}: {}", value["error"]);
                return value["result"].clone();
            }
            self.record(&value);
        }
    }

    fn record(&mut self, event: &Value) {
        let params = &event["params"];
        match event["method"].as_str() {
            Some("Runtime.exceptionThrown") => {
                self.errors
                    .push(format!("exception: {}", params["exceptionDetails"]));
            }
            Some("Runtime.consoleAPICalled") if params["type"] == "error" => {
                self.errors
                    .push(format!("console.error: {}", params["args"]));
            }
            Some("Log.entryAdded") if params["entry"]["level"] == "error" => {
                self.errors
                    .push(format!("log: {}", params["entry"]["text"]));
            }
            _ => {}
        }
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.socket.send(tungstenite::Message::Text(
            json!({"id": 0, "method": "Browser.close"})
                .to_string()
                .into(),
        ));
        let deadline = Instant::now() + Duration::from_secs(10);
        while Instant::now() < deadline {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Hue (degrees), saturation and value of an RGB pixel.
fn hsv(r: u8, g: u8, b: u8) -> (f64, f64, f64) {
    let (r, g, b) = (
        f64::from(r) / 255.0,
        f64::from(g) / 255.0,
        f64::from(b) / 255.0,
    );
    let max = r.max(g).max(b);
    let min = r.min(g).min(b);
    let delta = max - min;
    let hue = if delta <= 0.0 {
        0.0
    } else if max == r {
        60.0 * ((g - b) / delta).rem_euclid(6.0)
    } else if max == g {
        60.0 * ((b - r) / delta + 2.0)
    } else {
        60.0 * ((r - g) / delta + 4.0)
    };
    (hue, if max > 0.0 { delta / max } else { 0.0 }, max)
}

/// Pixels of the screenshot whose hue is within `hues` (saturated, not dark).
fn count_hue(rgba: &[u8], hues: std::ops::RangeInclusive<f64>) -> usize {
    rgba.chunks_exact(4)
        .filter(|p| {
            let (h, s, v) = hsv(p[0], p[1], p[2]);
            hues.contains(&h) && s > 0.45 && v > 0.3
        })
        .count()
}

fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().unwrap();
    let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buffer).unwrap();
    buffer.truncate(info.buffer_size());
    let rgba = match info.color_type {
        png::ColorType::Rgba => buffer,
        png::ColorType::Rgb => buffer
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect(),
        other => panic!("unexpected screenshot colour type {other:?}"),
    };
    (info.width, info.height, rgba)
}

/// Opens `page` (at plan time `t`, paused), waits until it has drawn frames, and returns
/// the screenshot's PNG bytes; fails on any JavaScript error.
fn screenshot(page: &Path, t: f64) -> Vec<u8> {
    let mut browser = Browser::launch();
    let targets = browser.call(None, "Target.getTargets", json!({}));
    let target = targets["targetInfos"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["type"] == "page")
        .expect("a page target")["targetId"]
        .clone();
    let attached = browser.call(
        None,
        "Target.attachToTarget",
        json!({"targetId": target, "flatten": true}),
    );
    let session = attached["sessionId"].as_str().unwrap().to_string();
    let s = Some(session.as_str());
    for domain in ["Runtime.enable", "Log.enable", "Page.enable"] {
        browser.call(s, domain, json!({}));
    }
    browser.call(
        s,
        "Emulation.setDeviceMetricsOverride",
        json!({"width": WIDTH, "height": HEIGHT, "deviceScaleFactor": 1, "mobile": false}),
    );
    let url = format!("file://{}#t={t}", page.display());
    browser.call(s, "Page.navigate", json!({ "url": url }));
    let deadline = Instant::now() + Duration::from_secs(120);
    let status = loop {
        let result = browser.call(
            s,
            "Runtime.evaluate",
            json!({"expression": "JSON.stringify(window.__tetherplan || null)", "returnByValue": true}),
        );
        let status: Value =
            serde_json::from_str(result["result"]["value"].as_str().unwrap_or("null")).unwrap();
        let frames = status["frames"].as_u64().unwrap_or(0);
        let failed = status["errors"].as_array().is_some_and(|e| !e.is_empty());
        if frames >= 30 || failed || Instant::now() > deadline {
            break status;
        }
        std::thread::sleep(Duration::from_millis(250));
    };
    assert_eq!(status["errors"], json!([]), "the page's JavaScript errors");
    assert!(
        browser.errors.is_empty(),
        "JavaScript errors: {:?}",
        browser.errors
    );
    assert!(
        status["frames"].as_u64().unwrap_or(0) >= 30,
        "the page drew too few frames within 120 s: {status}"
    );
    let shot = browser.call(s, "Page.captureScreenshot", json!({"format": "png"}));
    assert!(
        browser.errors.is_empty(),
        "JavaScript errors: {:?}",
        browser.errors
    );
    base64::engine::general_purpose::STANDARD
        .decode(shot["data"].as_str().unwrap())
        .unwrap()
}

#[test]
fn the_page_draws_the_robot_and_the_cable_in_chromium() {
    if !Path::new(CHROMIUM).exists() {
        assert!(
            std::env::var_os("TETHERPLAN_REQUIRE_BROWSER").is_none(),
            "TETHERPLAN_REQUIRE_BROWSER is set but {CHROMIUM} is missing: run scripts/bootstrap.sh"
        );
        eprintln!(
            "SKIPPED the browser test: {CHROMIUM} is missing (scripts/bootstrap.sh installs \
             Debian's chromium; set TETHERPLAN_REQUIRE_BROWSER=1 to make this a failure)"
        );
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let page: PathBuf = dir.path().join("plan.html");
    viewer::write_plan_page(&scene().world, paper_plan(), "paper scene", &page).unwrap();
    // Mid-transfer: the tool in the gripper, away from where it hung.
    let transfer = paper_plan()
        .segments
        .iter()
        .find(|s| s.kind == tetherplan::plan::SegmentKind::Transfer)
        .unwrap();
    let t = 0.5 * (transfer.times[0] + transfer.times[transfer.times.len() - 1]);
    let png_bytes = screenshot(&page, t);
    if let Some(out) = std::env::var_os("TETHERPLAN_VIEWER_SCREENSHOT") {
        std::fs::write(&out, &png_bytes).unwrap();
    }
    let (width, height, rgba) = decode_png(&png_bytes);
    assert_eq!((width, height), (WIDTH, HEIGHT));
    // Orange robot links (#e8731c, hue 26°), the magenta cable (#d01cd0, hue 300°), the green
    // tool (#2bb24c, hue 134°): shading changes their brightness, not their hue.
    let robot = count_hue(&rgba, 15.0..=40.0);
    let cable = count_hue(&rgba, 285.0..=315.0);
    let tool = count_hue(&rgba, 115.0..=150.0);
    eprintln!("screenshot pixels: robot {robot}, cable {cable}, tool {tool}");
    assert!(robot > 20_000, "robot pixels: {robot}");
    assert!(cable > 300, "cable pixels: {cable}");
    assert!(tool > 300, "tool pixels: {tool}");
}
