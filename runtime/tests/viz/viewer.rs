//! The HTML viewer: a self-contained page, and the page driven in headless Chromium.

use super::models::{cart, damped_swing, spinning_top, top_trajectory};
use super::*;

/// Writes the viewer page for the damped swing and returns its path.
fn write_viewer(dir: &std::path::Path) -> PathBuf {
    let traj = damped_swing(3.0, 301);
    let path = dir.join("viewer.html");
    let opts = HtmlOptions {
        title: "Damped <swing> & test".into(),
        ..HtmlOptions::default()
    };
    html::write_html(&path, &traj, &cart(&LENGTHS), &opts).unwrap();
    path
}

/// Proves the page is self-contained (no src/href attribute, no URL other than the SVG XML
/// namespace), has the ids the browser tests and users rely on, escapes the title, and that its
/// inline data parses as JSON with one frame per sample.
#[test]
fn html_is_self_contained() {
    let dir = out_dir("html");
    let page = std::fs::read_to_string(write_viewer(&dir)).unwrap();
    for id in [
        "play",
        "slider",
        "speed",
        "time",
        "scene",
        "plots",
        "pydy-data",
    ] {
        assert!(page.contains(&format!("id=\"{id}\"")), "missing #{id}");
    }
    assert!(page.contains("Damped &lt;swing&gt; &amp; test"));
    for attr in ["src=", "href=", "@import", "url("] {
        assert!(
            !page.contains(attr),
            "page references something outside itself: {attr}"
        );
    }
    for url in page.match_indices("http") {
        let rest = &page[url.0..];
        assert!(
            rest.starts_with("http://www.w3.org/"),
            "unexpected URL: {}",
            &rest[..rest.len().min(60)]
        );
    }
    let data = page_data(&page);
    assert_eq!(data["t"].as_array().unwrap().len(), 301);
    // Three points (cart, two bobs), three coordinates each; one chain through all, one box.
    assert_eq!(data["points"][0].as_array().unwrap().len(), 9);
    assert_eq!(data["chains"], serde_json::json!([[0, 1, 2]]));
    assert_eq!(data["boxes"], serde_json::json!([0]));
    assert_eq!(data["view"], "xy");
    assert_eq!(data["plot"]["panels"].as_array().unwrap().len(), 2);
}

/// Proves, in headless Chromium when it is installed, for the cart pendulum (view plane "xy")
/// and the spinning top (3D), that the page runs without console errors, that
/// `pydyViewer.play()` advances time, that seeking changes the drawn scene and the slider, that
/// pause stops time, that the scene is drawn, and that dragging rotates the view. A screenshot
/// is written next to the page. Without `/usr/bin/chromium` this fails under `CI=true` and is
/// skipped with a message otherwise.
#[test]
fn html_viewer_in_chromium() {
    let chromium = std::path::Path::new("/usr/bin/chromium");
    if !chromium.exists() {
        let why = "/usr/bin/chromium not found (apt-get install -y chromium)";
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "html_viewer_in_chromium: {why}; under CI=true a missing tool fails the run"
        );
        eprintln!("SKIPPED html_viewer_in_chromium: {why} (this would fail under CI=true)");
        return;
    }
    for (name, page) in [
        ("cart", write_viewer(&out_dir("chromium"))),
        ("top", write_top_viewer(&out_dir("chromium-top"))),
        (
            "torus wheel",
            write_wheel_viewer(&out_dir("chromium-wheel")),
        ),
    ] {
        eprintln!("viewer of the {name}:");
        check_viewer_in_chromium(chromium, &page);
    }
}

/// Writes the viewer page for the spinning top (3D, no view plane) over 3 s and returns its path.
fn write_top_viewer(dir: &std::path::Path) -> PathBuf {
    let path = dir.join("viewer.html");
    html::write_html(
        &path,
        &top_trajectory(3.0, 301),
        &spinning_top(),
        &HtmlOptions::default(),
    )
    .unwrap();
    path
}

/// Writes the viewer page for a torus wheel turning about the vertical over 3 s (a shape on
/// a moving frame) and returns its path.
fn write_wheel_viewer(dir: &std::path::Path) -> PathBuf {
    let path = dir.join("viewer.html");
    let t: Vec<f64> = (0..301).map(|i| 3.0 * i as f64 / 300.0).collect();
    let traj = Trajectory {
        names: vec!["psi".into(), "u".into()],
        nq: 1,
        x: t.iter().map(|&s| vec![0.5 * s, 0.5]).collect(),
        t,
    };
    html::write_html(
        &path,
        &traj,
        &models::torus_wheel(None),
        &HtmlOptions::default(),
    )
    .unwrap();
    path
}

/// Drives the viewer `page` in headless Chromium (see [`html_viewer_in_chromium`]); for pages
/// with shapes also that their triangles are drawn, that time moves them and that zooming
/// redraws.
fn check_viewer_in_chromium(chromium: &std::path::Path, page: &std::path::Path) {
    let dir = page.parent().unwrap();
    // A test harness appended to a copy of the page: it drives the viewer and writes the
    // verdict into the DOM, which --dump-dom prints.
    let harness = r#"<script>
(async function () {
  const out = [];
  const check = (ok, what) => out.push((ok ? "PASS " : "FAIL ") + what);
  const v = window.pydyViewer;
  const canvas = document.getElementById("scene");
  const pixels = () => canvas.toDataURL();
  const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
  // Headless Chromium's virtual time runs timers but drives almost no animation frames (0 to
  // 2 in 3 s, measured with Chromium 148), so the page's frame clock is replaced by a 60 Hz
  // timer that passes performance.now(), as a browser's frame clock would. The viewer looks
  // requestAnimationFrame up at each call, so its real play loop runs on this clock.
  window.requestAnimationFrame = (cb) => setTimeout(() => cb(performance.now()), 1000 / 60);
  check(v && typeof v.play === "function", "pydyViewer exists");
  const before = pixels();
  v.seek(1.5);
  check(Math.abs(v.currentTime() - 1.5) < 1e-9, "seek sets time");
  check(pixels() !== before, "seek redraws the scene");
  check(document.getElementById("slider").value === "500", "slider follows seek: " + document.getElementById("slider").value);
  check(document.getElementById("time").textContent === "t = 1.50 s", "time label");
  const slider = document.getElementById("slider");
  const atSeek = pixels();
  slider.value = "900";
  slider.dispatchEvent(new Event("input"));
  check(Math.abs(v.currentTime() - 2.7) < 1e-9, "slider moves time: " + v.currentTime());
  check(pixels() !== atSeek, "slider moves the scene");
  v.seek(0);
  const p0 = performance.now();
  v.play();
  await sleep(600);
  // At speed 1 the scene's time advances by the clock's elapsed time `el`, less the first
  // frame (which only starts the clock) and the frames a loaded machine delays: never more
  // than `el` (speed 2 would give 2 el), and more than 0.6 el (speed 0.5 gives under 0.5 el).
  const el = (performance.now() - p0) / 1000;
  const played = v.currentTime();
  check(played > 0.6 * el && played <= el + 1e-9, "play advances time at speed 1: " + played + " s in " + el + " s");
  check(document.getElementById("play").textContent === "Pause", "button shows Pause while playing");
  v.pause();
  const paused = v.currentTime();
  await sleep(200);
  check(v.currentTime() === paused, "pause stops time");
  // The scene is drawn: many non-white pixels (links, bobs), not a blank canvas.
  const img = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
  let ink = 0;
  for (let i = 0; i < img.length; i += 4) if (img[i] < 200 || img[i + 1] < 200) ink++;
  check(ink > 500, "scene drawn: " + ink + " dark pixels");
  if (v.shapeCount() > 0) {
    v.seek(0.5);
    const tris = v.trianglesDrawn();
    check(tris > 100, "shapes drawn: " + tris + " triangles of " + v.shapeCount() + " shape(s)");
    const atHalf = pixels();
    v.seek(2.5);
    check(pixels() !== atHalf, "the shapes move with time");
    const beforeZoom = pixels();
    v.zoom(1.5);
    check(Math.abs(v.zoomLevel() - 1.5) < 1e-12 && pixels() !== beforeZoom, "zoom redraws the scene");
    canvas.dispatchEvent(new WheelEvent("wheel", { deltaY: 200, bubbles: true, cancelable: true }));
    check(v.zoomLevel() < 1.5, "the wheel zooms out: " + v.zoomLevel());
    v.zoom(1 / v.zoomLevel());
  }
  // Dragging rotates the camera and redraws; a double click restores the initial view.
  const right0 = v.camera().right.slice();
  const beforeDrag = pixels();
  canvas.dispatchEvent(new MouseEvent("mousedown", { clientX: 100, clientY: 100, bubbles: true }));
  window.dispatchEvent(new MouseEvent("mousemove", { clientX: 160, clientY: 130 }));
  window.dispatchEvent(new MouseEvent("mouseup", {}));
  check(v.camera().right.some((c, i) => Math.abs(c - right0[i]) > 0.1), "drag rotates the camera");
  check(pixels() !== beforeDrag, "drag redraws the scene");
  canvas.dispatchEvent(new MouseEvent("dblclick", { bubbles: true }));
  check(v.camera().right.every((c, i) => c === right0[i]), "double click resets the view");
  const res = document.createElement("pre");
  res.id = "test-result";
  res.textContent = out.join("\n") + "\nDONE";
  document.body.appendChild(res);
})();
</script></body>"#;
    let text = std::fs::read_to_string(page)
        .unwrap()
        .replace("</body>", harness);
    let test_page = dir.join("viewer-test.html");
    std::fs::write(&test_page, text).unwrap();
    let profile = dir.join("profile");
    let args = |extra: &[&str]| {
        let mut cmd = std::process::Command::new(chromium);
        cmd.args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-extensions",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1000,1400",
            "--virtual-time-budget=5000",
        ]);
        cmd.arg(format!("--user-data-dir={}", profile.display()));
        cmd.args(extra);
        cmd
    };
    let url = format!("file://{}", test_page.display());
    // One run of the harness: Ok(result) or Err(why). Headless Chromium on a loaded machine
    // sometimes starves the page's timers within the virtual-time budget, so a run that does
    // not finish, or lets a timing-dependent check miss, is retried (up to three times): a real
    // defect fails every attempt. Any console message fails the test at once.
    let attempt = || -> Result<String, String> {
        let out = args(&["--dump-dom", &url]).output().expect("chromium runs");
        let dom = String::from_utf8_lossy(&out.stdout);
        let log = String::from_utf8_lossy(&out.stderr);
        let console: Vec<&str> = log
            .lines()
            .filter(|l| l.contains("CONSOLE") || l.contains("Uncaught"))
            .collect();
        assert!(
            console.is_empty(),
            "console messages:\n{}",
            console.join("\n")
        );
        let Some(result) = dom.split("<pre id=\"test-result\">").nth(1) else {
            return Err(format!("harness did not finish; stderr:\n{log}"));
        };
        let result = result[..result.find("</pre>").unwrap()].to_string();
        if result.contains("DONE") && !result.contains("FAIL") {
            Ok(result)
        } else {
            Err(result)
        }
    };
    let mut last_err = String::new();
    let mut result = None;
    for _ in 0..3 {
        match attempt() {
            Ok(r) => {
                result = Some(r);
                break;
            }
            Err(e) => last_err = e,
        }
    }
    let result = result.unwrap_or_else(|| panic!("{last_err}"));
    eprintln!("{result}");

    let shot = dir.join("viewer.png");
    let page_url = format!("file://{}", page.display());
    let out = args(&[&format!("--screenshot={}", shot.display()), &page_url])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (w, h, _) = decode_png(&shot);
    assert_eq!((w, h), (1000, 1400));
}
