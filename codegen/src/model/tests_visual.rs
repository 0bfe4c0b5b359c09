//! `[visual]` shapes, the default drawing and `[report] sweep`: what they resolve to, and
//! every error located at the offending text.

use super::tests_general::PEND;
use super::*;
use crate::expr::{Context, Evaluator};

/// `PEND` with its `[visual]` replaced by `visual` (and `extra` appended).
fn with_visual(visual: &str) -> String {
    let at = PEND.find("[visual]").unwrap();
    format!("{}{visual}", &PEND[..at])
}

/// The error of `text`: its kind, that it names the line and column of the first `at` after
/// `[visual]` (or `[report]`), and that its message contains `needle`.
fn bad(text: &str, kind: ModelErrorKind, at: &str, needle: &str) {
    let e = Model::from_str(text, "m.toml").expect_err("expected an error");
    let start = text.find("[visual]").or(text.find("[report]")).unwrap();
    let off = start
        + text[start..]
            .find(at)
            .unwrap_or_else(|| panic!("{at} not in the text"));
    let (line, col) = line_column(text, off);
    assert_eq!(e.kind, kind, "{e}");
    assert_eq!((e.line, e.column), (line, col), "{e}");
    assert!(e.message.contains(needle), "{e:?} lacks {needle:?}");
    assert!(!e.to_string().contains('\n'));
}

const WHEEL: &str = r##"[visual]
camera = [60, 20]
[[visual.shapes]]
shape = "torus"
frame = "A"
point = "P"
radius = "l/4"
tube_radius = 0.05
rotation = ["pi/2", 0, 0]
offset = [0, 0, "l/10"]
color = "#102030"
[[visual.shapes]]
shape = "sphere"
radius = "m/10"
"##;

/// Shapes resolve to drawn points and frames (the inertial frame is not a drawn frame),
/// their sizes, offsets and angles evaluate at the parameter values and follow
/// `set_parameter`, and the derived model reports the frame's orientation `ᴺR_A` (at q = 0.3,
/// a rotation about z) and the points.
#[test]
fn shapes_resolve_and_evaluate() {
    let mut m = Model::from_str(&with_visual(WHEEL), "m.toml").unwrap();
    let v = m.visual();
    assert!(!v.default);
    assert!(v.chains.is_empty());
    assert_eq!(v.camera, Some([60.0, 20.0]));
    assert_eq!(v.shapes.len(), 2);
    let s = &v.shapes[0];
    assert_eq!(
        s.kind,
        ShapeKind::Torus {
            radius: 0.5,
            tube_radius: 0.05
        }
    );
    assert_eq!(
        (s.point, s.frame, s.color),
        (0, Some(0), [0x10, 0x20, 0x30])
    );
    assert_eq!(s.offset, [0.0, 0.0, 0.2]);
    assert_eq!(s.rotation, [std::f64::consts::FRAC_PI_2, 0.0, 0.0]);
    let o = &v.shapes[1];
    assert_eq!((o.point, o.frame), (1, None));
    assert_eq!(o.kind, ShapeKind::Sphere { radius: 0.1 });
    m.set_parameter("l", 4.0).unwrap();
    assert_eq!(
        m.visual().shapes[0].kind,
        ShapeKind::Torus {
            radius: 1.0,
            tube_radius: 0.05
        }
    );
    let e = m.set_parameter("m", -1.0).unwrap_err();
    assert!(e.message.contains("mass"), "{e}");
    let mut ctx = Context::new();
    let eom = m.derive(&mut ctx).unwrap();
    let names: Vec<&str> = eom.points.iter().map(|p| p.0.as_str()).collect();
    assert_eq!(names, ["P", "O"]);
    assert_eq!(eom.frames.len(), 1);
    assert_eq!(eom.frames[0].0, "A");
    let mut ev = Evaluator::new();
    for (&s, &v) in eom.params.iter().zip(&eom.default_params) {
        ev.set(&ctx, s, v);
    }
    ev.set(&ctx, eom.q[0], 0.3);
    let r = ev.eval(&ctx, &eom.frames[0].1).unwrap();
    let (s3, c3) = 0.3f64.sin_cos();
    let want = [c3, -s3, 0.0, s3, c3, 0.0, 0.0, 0.0, 1.0];
    for (a, b) in r.iter().zip(want) {
        assert!((a - b).abs() < 1e-15, "{r:?}");
    }
}

/// A size that a parameter makes non-positive is refused by `set_parameter`.
#[test]
fn set_parameter_rechecks_sizes() {
    let mut m = Model::from_str(&with_visual(WHEEL), "m.toml").unwrap();
    let e = m.set_parameter("l", -2.0).unwrap_err();
    assert!(e.message.contains("size must be positive"), "{e}");
    assert_eq!(m.parameters()[1], 2.0, "unchanged on error");
}

/// Every error of a shape, at its place.
#[test]
fn shape_errors_are_located() {
    let one = |body: &str| with_visual(&format!("[visual]\n[[visual.shapes]]\n{body}\n"));
    bad(
        &one("shape = \"donut\"\nradius = 1"),
        ModelErrorKind::Value,
        "\"donut\"",
        "not a shape",
    );
    bad(
        &one("shape = \"torus\"\nradius = 1"),
        ModelErrorKind::Schema,
        "\"torus\"",
        "needs tube_radius",
    );
    bad(
        &one("shape = \"sphere\"\nradius = 1\nlength = 2"),
        ModelErrorKind::Schema,
        "2",
        "has no length",
    );
    bad(
        &one("shape = \"sphere\"\nradius = \"l - 5\""),
        ModelErrorKind::Value,
        "\"l - 5\"",
        "positive",
    );
    bad(
        &one("shape = \"sphere\"\nradius = 1\npoint = \"Q\""),
        ModelErrorKind::Name,
        "\"Q\"",
        "not a declared point",
    );
    bad(
        &one("shape = \"sphere\"\nradius = 1\nframe = \"Z\""),
        ModelErrorKind::Name,
        "\"Z\"",
        "not a declared frame",
    );
    bad(
        &one("shape = \"sphere\"\nradius = 1\ncolor = \"mauve\""),
        ModelErrorKind::Value,
        "\"mauve\"",
        "not a colour",
    );
    bad(
        &one("shape = \"sphere\"\nradius = 1\noffset = [1, 2]"),
        ModelErrorKind::Shape,
        "[1, 2]",
        "three",
    );
    bad(
        &one("shape = \"sphere\"\nradius = 1\nrotation = [\"q\", 0, 0]"),
        ModelErrorKind::Type,
        "q\"",
        "state variable",
    );
    bad(
        &one("shape = \"box\"\nwidth = 1\nheight = 1\ndepth = 1\nsize = 3"),
        ModelErrorKind::Schema,
        "size",
        "",
    );
    let cam = with_visual("[visual]\ncamera = [10, 100]\nchains = [[\"O\", \"P\"]]\n");
    bad(&cam, ModelErrorKind::Value, "[10, 100]", "elevation");
}

/// A frame with only an angular velocity (no orientation) cannot carry a shape.
#[test]
fn shape_on_an_unoriented_frame_is_refused() {
    let text = PEND.replace(
        "[[points]]",
        "[[frames]]\nname = \"S\"\nang_vel = \"u*N.z\"\nang_vel_in = \"N\"\n[[points]]",
    );
    let text = with_visual_in(
        &text,
        "[visual]\n[[visual.shapes]]\nshape = \"sphere\"\nradius = 1\nframe = \"S\"\n",
    );
    bad(&text, ModelErrorKind::Value, "\"S\"", "no orientation");
}

fn with_visual_in(text: &str, visual: &str) -> String {
    let at = text.find("[visual]").unwrap();
    format!("{}{visual}", &text[..at])
}

/// Without `[visual]`, every point of the largest tree of origins is drawn, joined along
/// it: a chain follows first children, a branch starts a chain at its parent; points
/// outside the tree (here R, which has only a velocity) are left out.
#[test]
fn the_default_drawing_follows_the_origins() {
    let text = PEND.replace(
        "[[particles]]",
        "[[points]]\nname = \"Q\"\norigin = \"P\"\npos = \"l*A.y\"\n\
         [[points]]\nname = \"S\"\norigin = \"O\"\npos = \"-l*A.x\"\n\
         [[points]]\nname = \"W\"\norigin = \"Q\"\npos = \"l*A.x\"\n\
         [[points]]\nname = \"R\"\nvel = \"0\"\n[[particles]]",
    );
    let at = text.find("[visual]").unwrap();
    let m = Model::from_str(&text[..at], "m.toml").unwrap();
    let v = m.visual();
    assert!(v.default);
    assert_eq!(v.view, None);
    // Drawn points in declaration order: O, P, Q, S, W (indices 0..5).
    assert_eq!(v.chains, [vec![0, 1, 2, 4], vec![0, 3]]);
    let mut ctx = Context::new();
    let eom = m.derive(&mut ctx).unwrap();
    let names: Vec<&str> = eom.points.iter().map(|p| p.0.as_str()).collect();
    assert_eq!(names, ["O", "P", "Q", "S", "W"]);
}

/// `[report] sweep` reads NAME=START:STOP:COUNT with a parameter NAME; errors are located.
#[test]
fn report_sweep() {
    let ok = format!("{PEND}[report]\nsweep = \"l=1:3:21\"\n");
    let m = Model::from_str(&ok, "m.toml").unwrap();
    let s = m.report_sweep().unwrap();
    assert_eq!(
        (s.name.as_str(), s.start, s.stop, s.count),
        ("l", 1.0, 3.0, 21)
    );
    let e = format!("{PEND}[report]\nsweep = \"x=1:3:21\"\n");
    bad(&e, ModelErrorKind::Name, "\"x=1:3:21\"", "not a parameter");
    let e = format!("{PEND}[report]\nsweep = \"l=3:1:21\"\n");
    bad(
        &e,
        ModelErrorKind::Value,
        "\"l=3:1:21\"",
        "STOP must be greater",
    );
}
