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
