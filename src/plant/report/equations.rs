//! The report's equations of motion: every nonzero entry of `M` and `f` as text, shown in
//! full when short, else folded (the first entries, each cut, and the counts), the full
//! text in [`EQUATIONS_FILE`] beside the page.

use super::text::esc;
use pydy_codegen::expr::{Context, Matrix, Node, Style};
use std::fmt::Write as _;

/// The file beside the page with the full equations.
pub const EQUATIONS_FILE: &str = "equations.txt";

/// Above this many characters the page shows the equations folded.
const FOLD_CHARS: usize = 6_000;

/// Entries shown when folded, and the characters shown of each.
const FOLD_ENTRIES: usize = 6;
const FOLD_ENTRY_CHARS: usize = 400;

/// The equations section: its HTML, and the full text for [`EQUATIONS_FILE`].
pub struct Equations {
    /// The section's HTML.
    pub html: String,
    /// Every nonzero entry, `M` then `f`, one a line.
    pub full: String,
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

/// The equations section of `M u̇ = f` (module docs).
pub fn equations(ctx: &Context, mass: &Matrix, forcing: &Matrix) -> Equations {
    let (m, f) = (
        entries(ctx, "M", mass, false),
        entries(ctx, "f", forcing, true),
    );
    let full = format!("{}\n\n{}\n", m.join("\n"), f.join("\n"));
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
        let html = format!("<pre>{}</pre>{link}", esc(&full));
        return Equations { html, full };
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
    let html = format!(
        "<p>The equations are large; the first entries:</p><pre>{}</pre>{link}",
        esc(&shown_text)
    );
    Equations { html, full }
}
