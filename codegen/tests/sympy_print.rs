//! `Style::Sympy` printing is real SymPy: the printed `fr`, `frstar`, `M` and `f` of the seed
//! (n = 1, 2, 3) are parsed back by `sympy.sympify` and agree with SymPy's own
//! `KanesMethod` result to 1e-20 relative at 30-digit random points (exact expressions on
//! both sides, so only the 30-digit evaluation rounds). This also checks `fr` and `frstar`
//! against SymPy, which the numeric reference data does not cover.
//!
//! Needs python3 with SymPy (`.ci/run` installs it). Without it the test fails under `CI=true`
//! and is skipped with a message otherwise.

mod support;

use pydy_codegen::expr::{Context, Matrix, Style};
use pydy_codegen::systems::cart_pendulum;
use std::io::Write;
use std::process::{Command, Stdio};

fn printed(ctx: &Context, m: &Matrix) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = (0..m.rows)
        .map(|i| {
            let r: Vec<String> = (0..m.cols)
                .map(|j| ctx.print(m.get(i, j), Style::Sympy))
                .collect();
            serde_json::json!(r)
        })
        .collect();
    serde_json::Value::Array(rows)
}

#[test]
fn sympy_printing_parses_back_to_sympys_equations() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/python");
    let have = Command::new("python3")
        .args(["-c", "import sympy"])
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    if !have {
        support::skip_or_fail_under_ci(
            "sympy_printing_parses_back_to_sympys_equations",
            "python3 with sympy not found (pip install sympy==1.14.0)",
        );
        return;
    }
    for n in 1..=3 {
        let mut ctx = Context::new();
        let eom = cart_pendulum(&mut ctx, n).unwrap();
        let input = serde_json::json!({
            "n": n,
            "exprs": {
                "M": printed(&ctx, &eom.mass_matrix),
                "F": printed(&ctx, &eom.forcing),
                "fr": printed(&ctx, &eom.fr),
                "frstar": printed(&ctx, &eom.frstar),
            }
        });
        let mut child = Command::new("python3")
            .arg(format!("{dir}/check_sympy_print.py"))
            .current_dir(dir)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        child
            .stdin
            .take()
            .unwrap()
            .write_all(input.to_string().as_bytes())
            .unwrap();
        let out = child.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "n = {n}: {}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// `abs`, `sign`, `heaviside`, `min` and `max` print as SymPy's `Abs`, `sign`,
/// `Heaviside(x, 1/2)`, `Min`, `Max`: each printed expression and its derivatives with respect
/// to x and y (taken by `Context::diff`) sympify back to the meaning of the model language's
/// text (`tools/model_sympy.py`'s `SCALAR_FUNCS`, parsed from our `Style::Text`) and to
/// SymPy's own derivatives of it, at 30 digits at random points (1e-25 relative: exact on both
/// sides).
#[test]
fn nonsmooth_functions_round_trip_through_sympy() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/python");
    let have = Command::new("python3")
        .args(["-c", "import sympy"])
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    if !have {
        support::skip_or_fail_under_ci(
            "nonsmooth_functions_round_trip_through_sympy",
            "python3 with sympy not found (pip install sympy==1.14.0)",
        );
        return;
    }
    let mut c = Context::new();
    let x = c.symbol("x").unwrap();
    let y = c.symbol("y").unwrap();
    let xy = c.mul(x, y);
    let one = c.one();
    let xy1 = c.sub(xy, one);
    let sx = c.sin(x);
    let y2 = c.pow(y, 2);
    let half = c.rational(1, 2);
    let nx = c.neg(x);
    let ym = c.sub(y, x);
    let mut exprs = vec![
        c.abs(xy1),
        c.sign(sx),
        c.heaviside(ym),
        c.heaviside(nx),
        c.min(x, y2),
        c.max(xy, half),
    ];
    // Products and nesting: friction-like laws.
    let a = c.abs(y);
    let e = c.product([a, y, sx]);
    exprs.push(e);
    let mx = c.max(nx, y2);
    let mn = c.min(mx, xy1);
    exprs.push(mn);
    let sy = c.sign(ym);
    let hx = c.heaviside(x);
    let e = c.product([sy, hx, y2]);
    exprs.push(e);
    let cases: Vec<serde_json::Value> = exprs
        .iter()
        .map(|&e| {
            let dx = c.diff(e, x).unwrap();
            let dy = c.diff(e, y).unwrap();
            serde_json::json!({
                "text": c.print(e, Style::Text),
                "sympy": c.print(e, Style::Sympy),
                "dx": c.print(dx, Style::Sympy),
                "dy": c.print(dy, Style::Sympy),
            })
        })
        .collect();
    let input = serde_json::json!({ "cases": cases });
    let mut child = Command::new("python3")
        .arg(format!("{dir}/check_sympy_nonsmooth.py"))
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.to_string().as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
