//! Pieces of the `report` page: numbers as a person writes them, the equations of motion
//! folded when they are large (the full text in a file beside the page), and the
//! eigenvalue sweep of `[report] sweep`.

use super::output::{self, shown};
use super::ui::Ui;
use anyhow::Context as _;
use pydy::analysis;
use pydy_codegen::expr::{Context, Matrix, Node, Style};
use pydy_codegen::model::Model;
use pydy_runtime::System;
use std::fmt::Write as _;
use std::path::Path;

/// Significant digits of a printed number.
const DIGITS: usize = 6;

/// The file beside the page with the full equations.
pub const EQUATIONS_FILE: &str = "equations.txt";

/// Above this many characters the page shows the equations folded.
const FOLD_CHARS: usize = 6_000;

/// Entries shown when folded, and the characters shown of each.
const FOLD_ENTRIES: usize = 6;
const FOLD_ENTRY_CHARS: usize = 400;

/// `v` with [`DIGITS`] significant digits, trailing zeros dropped: `0` for zero (and `−0`),
/// fixed notation from `1e-4` to below `1e6`, else `m e k` (`1.5e-7`, `-2e8`). Never
/// `-0.000000` or `0.000000e0`.
pub fn num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        let decimals = (DIGITS as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        let s = trim_zeros(&s);
        if s == "-0" { "0".into() } else { s }
    } else {
        let s = format!("{v:.prec$e}", prec = DIGITS - 1);
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{e}", trim_zeros(m))
    }
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// A complex number: `a`, `a + bi` or `a − bi` with [`num`]'s digits.
pub fn complex(z: nalgebra::Complex<f64>) -> String {
    if z.im == 0.0 {
        num(z.re)
    } else {
        let sign = if z.im < 0.0 { "−" } else { "+" };
        format!("{} {sign} {}i", num(z.re), num(z.im.abs()))
    }
}

/// The nonzero entries of `m` as `name[i,j] = …` lines (`name[i] = …` for a vector).
fn entries(ctx: &Context, name: &str, m: &Matrix, vector: bool) -> Vec<String> {
    let mut out = Vec::new();
    for i in 0..m.rows {
        for j in 0..m.cols {
            let e = m.get(i, j);
            if ctx.is_zero(e) {
                continue;
            }
            let idx = if vector {
                format!("[{i}]")
            } else {
                format!("[{i},{j}]")
            };
            out.push(format!("{name}{idx} = {}", ctx.print(e, Style::Text)));
        }
    }
    out
}

/// Distinct operations of `m`: the nodes of its DAG that are not numbers, symbols or time.
fn operations(ctx: &Context, m: &Matrix) -> usize {
    let roots: Vec<_> = (0..m.rows)
        .flat_map(|i| (0..m.cols).map(move |j| (i, j)))
        .map(|(i, j)| m.get(i, j))
        .collect();
    ctx.topo_order(&roots)
        .into_iter()
        .filter(|&e| {
            !matches!(
                ctx.node(e),
                Node::Num(_) | Node::Sym(_) | Node::Dyn { .. } | Node::Time
            )
        })
        .count()
}

/// The equations section's HTML (text escaped by `esc`): all entries of `M` and `f` when
/// short; else the first entries (each cut), the entry and operation counts, and a link to
/// [`EQUATIONS_FILE`], which this writes into `dir` either way.
pub fn equations_section(
    dir: &Path,
    ctx: &Context,
    mass: &Matrix,
    forcing: &Matrix,
    esc: impl Fn(&str) -> String,
) -> anyhow::Result<String> {
    let (m, f) = (
        entries(ctx, "M", mass, false),
        entries(ctx, "f", forcing, true),
    );
    let full = format!("{}\n\n{}\n", m.join("\n"), f.join("\n"));
    output::write_file(&dir.join(EQUATIONS_FILE), full.as_bytes())?;
    let counts = format!(
        "M: {} nonzero entries, {} distinct operations; f: {} nonzero entries, {} distinct \
         operations (shared subexpressions counted once).",
        m.len(),
        operations(ctx, mass),
        f.len(),
        operations(ctx, forcing)
    );
    let link = format!(
        "<p>{counts} Full text: <a href=\"{EQUATIONS_FILE}\">{EQUATIONS_FILE}</a> ({} kB).</p>",
        full.len().div_ceil(1000)
    );
    if full.len() <= FOLD_CHARS {
        return Ok(format!("<pre>{}</pre>{link}", esc(&full)));
    }
    let mut shown_text = String::new();
    for (k, line) in m.iter().chain(&f).take(FOLD_ENTRIES).enumerate() {
        let cut: String = line.chars().take(FOLD_ENTRY_CHARS).collect();
        let more = line.chars().count() > FOLD_ENTRY_CHARS;
        let _ = writeln!(shown_text, "{cut}{}", if more { " …" } else { "" });
        if k + 1 == FOLD_ENTRIES {
            let _ = writeln!(
                shown_text,
                "… ({} more entries)",
                m.len() + f.len() - FOLD_ENTRIES
            );
        }
    }
    Ok(format!(
        "<p>The equations are large; the first entries:</p><pre>{}</pre>{link}",
        esc(&shown_text)
    ))
}

/// The `[report] sweep` section: eigenvalues against the parameter (`sweep.svg`), the
/// stable ranges. Empty without a sweep; a sweep that fails is a finding on the page.
pub fn sweep_section(
    dir: &Path,
    model: &Model,
    sys: &dyn System,
    ui: &Ui,
    esc: impl Fn(&str) -> String,
) -> anyhow::Result<String> {
    let Some(s) = model.report_sweep() else {
        return Ok(String::new());
    };
    let n = s.count;
    let values: Vec<f64> = (0..n)
        .map(|i| s.start + (s.stop - s.start) * i as f64 / (n - 1) as f64)
        .collect();
    let spin = ui.spinner(&format!("sweeping {}", s.name));
    let result = analysis::sweep(model, sys, &s.name, &values);
    spin.finish_and_clear();
    let head = format!("<h2>Eigenvalues against {}</h2>", esc(&s.name));
    let r = match result {
        Ok(r) => r,
        Err(e) => {
            return Ok(format!(
                "{head}<p class=\"bad\">The sweep failed: {}</p>",
                esc(&e.to_string())
            ));
        }
    };
    let title = format!("{}: eigenvalues against {}", model.name, s.name);
    let plot = pydy_runtime::viz::sweep_plot::SweepPlot {
        parameter: &s.name,
        values: &r.values,
        eigenvalues: &r.spectra,
        stable: &r.stable,
        title: &title,
    };
    let path = dir.join("sweep.svg");
    pydy_runtime::viz::sweep_plot::write_sweep_plot(&path, &plot)
        .with_context(|| format!("cannot write {}", shown(&path)))?;
    let ranges: Vec<String> = r
        .stable
        .iter()
        .map(|&(a, b)| format!("{} ≤ {} ≤ {}", num(a), esc(&s.name), num(b)))
        .collect();
    let stable = if ranges.is_empty() {
        "no stable range in the sweep".to_string()
    } else {
        format!("stable for {}", ranges.join(" and "))
    };
    Ok(format!(
        "{head}<p>The linearization at {n} values of {name} from {a} to {b} (the other \
         parameters as above; {zeros} eigenvalues that are zero at every value left out of \
         the test): {stable} (shaded).</p><img class=\"plot\" src=\"sweep.svg\" \
         alt=\"eigenvalues against {name}\">",
        name = esc(&s.name),
        a = num(s.start),
        b = num(s.stop),
        zeros = r.zeros,
    ))
}

#[cfg(test)]
mod tests {
    use super::num;

    /// Numbers print as a person writes them: no negative zero, no `0.000000e0`, six
    /// significant digits with trailing zeros dropped.
    #[test]
    fn numbers_read_naturally() {
        assert_eq!(num(0.0), "0");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(1.0), "1");
        assert_eq!(num(-2.5), "-2.5");
        assert_eq!(num(9.81), "9.81");
        assert_eq!(num(1.0 / 3.0), "0.333333");
        assert_eq!(num(-1234.5678), "-1234.57");
        assert_eq!(num(1.5e-7), "1.5e-7");
        assert_eq!(num(-2e8), "-2e8");
        assert_eq!(num(16.666666666666668), "16.6667");
        assert_eq!(num(0.0001), "0.0001");
    }
}
