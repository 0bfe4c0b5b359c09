//! `pydy-gen eom`: print Fr, Fr*, M and f as text, SymPy or LaTeX.

use super::args::{Cse, EomArgs, Format, Global};
use super::source;
use super::ui::Ui;
use pydy::expr::{Context, EquationsOfMotion, ExprId, Matrix, Node, SharedPrint, Style};
use std::io::{self, BufWriter, Write};

pub(super) fn run(a: &EomArgs, g: &Global, ui: &Ui) -> anyhow::Result<()> {
    let model = source::load(&a.source, g, ui)?;
    let (ctx, eom) = source::derive(&model, ui)?;
    let stdout = io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    write_eom(&mut out, &ctx, &eom, a.format, a.cse)?;
    out.flush()?;
    ui.detail("printed");
    Ok(())
}

/// The name of an atom (a parameter symbol or a dynamic symbol).
pub(super) fn atom_name(ctx: &Context, e: ExprId) -> String {
    match ctx.node(e) {
        Node::Sym(s) | Node::Dyn { sym: s, order: 0 } => ctx.symbol_name(*s).to_string(),
        _ => ctx.print(e, Style::Text),
    }
}

const SECTIONS: [(&str, &str, &str); 4] = [
    ("fr", "F_r", "generalized active forces Fr"),
    ("frstar", "F_r^*", "generalized inertia forces Fr*"),
    ("mass_matrix", "M", "mass matrix M (M u' = f)"),
    ("forcing", "f", "forcing f"),
];

fn matrices(eom: &EquationsOfMotion) -> [&Matrix; 4] {
    [&eom.fr, &eom.frstar, &eom.mass_matrix, &eom.forcing]
}

/// `--cse auto` prints the CSE'd form above this many tree nodes (the plain print of the
/// seed at n = 3 has about 2 000; the Whipple bicycle's has billions, 139 MB printed).
pub(super) const CSE_TREE_NODES: u64 = 100_000;

/// Every entry of the four matrices, row-major, matrix after matrix.
fn entries(eom: &EquationsOfMotion) -> Vec<ExprId> {
    matrices(eom)
        .iter()
        .flat_map(|m| (0..m.rows).flat_map(move |i| (0..m.cols).map(move |j| m.get(i, j))))
        .collect()
}

/// The printed entries (row-major, matrix after matrix) and the definitions before them.
fn printed(ctx: &Context, eom: &EquationsOfMotion, style: Style, cse: Cse) -> SharedPrint {
    let all = entries(eom);
    let shared = match cse {
        Cse::Always => style != Style::Latex,
        Cse::Never => false,
        Cse::Auto => {
            style != Style::Latex && ctx.tree_size(&all, CSE_TREE_NODES + 1) > CSE_TREE_NODES
        }
    };
    if shared {
        ctx.print_shared(&all, style)
    } else {
        SharedPrint {
            definitions: vec![],
            roots: all.iter().map(|&e| ctx.print(e, style)).collect(),
        }
    }
}

pub(super) fn write_eom(
    out: &mut impl Write,
    ctx: &Context,
    eom: &EquationsOfMotion,
    format: Format,
    cse: Cse,
) -> io::Result<()> {
    let style = match format {
        Format::Text => Style::Text,
        Format::Sympy => Style::Sympy,
        Format::Latex => Style::Latex,
    };
    let SharedPrint { definitions, roots } = printed(ctx, eom, style, cse);
    let mut text = roots.into_iter();
    let mut next = || text.next().unwrap_or_default();
    let names = |v: &[ExprId]| v.iter().map(|&e| atom_name(ctx, e)).collect::<Vec<_>>();
    let (q, u, r, p) = (
        names(&eom.q),
        names(&eom.u),
        names(&eom.r),
        names(&eom.params),
    );
    match format {
        Format::Text => {
            writeln!(out, "# {}: equations of motion by Kane's method", eom.name)?;
            writeln!(
                out,
                "# coordinates {}; speeds {}; inputs {}; parameters {}",
                q.join(", "),
                u.join(", "),
                r.join(", "),
                p.join(", ")
            )?;
            if !definitions.is_empty() {
                writeln!(out, "\n# shared subexpressions")?;
            }
            for (name, def) in &definitions {
                writeln!(out, "{name} = {def}")?;
            }
            for ((key, _, title), m) in SECTIONS.iter().zip(matrices(eom)) {
                writeln!(out, "\n# {title}, {} x {}", m.rows, m.cols)?;
                for i in 0..m.rows {
                    for j in 0..m.cols {
                        let idx = if m.cols == 1 {
                            format!("[{i}]")
                        } else {
                            format!("[{i}][{j}]")
                        };
                        writeln!(out, "{key}{idx} = {}", next())?;
                    }
                }
            }
        }
        Format::Sympy => {
            writeln!(out, "# {}: equations of motion by Kane's method", eom.name)?;
            writeln!(out, "from sympy import *")?;
            writeln!(out, "t = Symbol('t')")?;
            if !p.is_empty() {
                writeln!(out, "{}, = symbols('{}')", p.join(", "), p.join(" "))?;
            }
            let dynamic: Vec<String> = q.iter().chain(&u).chain(&r).cloned().collect();
            if !dynamic.is_empty() {
                writeln!(
                    out,
                    "{}, = symbols('{}', cls=Function)",
                    dynamic.join(", "),
                    dynamic.join(" ")
                )?;
            }
            if !definitions.is_empty() {
                writeln!(out, "# shared subexpressions (CSE)")?;
            }
            for (name, def) in &definitions {
                writeln!(out, "{name} = {def}")?;
            }
            for ((key, _, title), m) in SECTIONS.iter().zip(matrices(eom)) {
                writeln!(out, "# {title}")?;
                writeln!(out, "{key} = Matrix([")?;
                for _ in 0..m.rows {
                    let row: Vec<String> = (0..m.cols).map(|_| next()).collect();
                    writeln!(out, "    [{}],", row.join(", "))?;
                }
                writeln!(out, "])")?;
            }
        }
        Format::Latex => {
            writeln!(out, "% {}: equations of motion by Kane's method", eom.name)?;
            for ((_, sym, title), m) in SECTIONS.iter().zip(matrices(eom)) {
                writeln!(out, "% {title}")?;
                writeln!(out, "{sym} = \\begin{{bmatrix}}")?;
                for i in 0..m.rows {
                    let row: Vec<String> = (0..m.cols).map(|_| next()).collect();
                    let end = if i + 1 < m.rows { " \\\\" } else { "" };
                    writeln!(out, "  {}{end}", row.join(" & "))?;
                }
                writeln!(out, "\\end{{bmatrix}}\n")?;
            }
        }
    }
    Ok(())
}
