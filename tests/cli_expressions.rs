//! The third version's additions through the CLI (issue 18, items 4–6): bad `[expressions]`
//! (a cycle, a self-reference, a forward reference, a redefinition, a vector, a use where
//! only constants are allowed), non-smooth functions with the wrong number of arguments,
//! and a rotation sequence that is no sequence each give exit code 2, one line naming
//! `m.toml:LINE:COL` of the offending text, and write nothing; the keyword-named model keeps
//! its names in what the user sees.

mod common;

use common::{Scratch, fails_with, run_in};

fn shipped(name: &str) -> String {
    std::fs::read_to_string(format!("models/{name}.toml")).unwrap()
}

/// `m.toml:LINE:COL:` of `pat` in the first line of `text` that contains `line_pat`.
fn at(text: &str, line_pat: &str, pat: &str) -> String {
    let (i, line) = text
        .lines()
        .enumerate()
        .find(|(_, l)| !l.trim_start().starts_with('#') && l.contains(line_pat))
        .unwrap_or_else(|| panic!("{line_pat:?} is in no line"));
    format!("m.toml:{}:{}:", i + 1, line.find(pat).unwrap() + 1)
}

/// `base` with `from` replaced by `to` fails with exit 2 under `eom`, `linearize` and
/// generation, at `line_pat`/`pat` of the edited text, naming `needle`; nothing is written.
fn bad(base: &str, from: &str, to: &str, (line_pat, pat): (&str, &str), needle: &str) {
    // Replace in the first line that is not a comment (the shipped files quote their
    // expressions in comments too).
    let mut done = false;
    let text: String = base
        .lines()
        .map(|l| {
            if !done && !l.trim_start().starts_with('#') && l.contains(from) {
                done = true;
                format!("{}\n", l.replacen(from, to, 1))
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    assert!(done, "{from:?} is in no line of the model");
    let files: &[(&str, &[u8])] = &[("m.toml", text.as_bytes())];
    let place = at(&text, line_pat, pat);
    for args in [
        &["eom", "m.toml"][..],
        &["linearize", "m.toml"],
        &["m.toml", "-o", "out"],
    ] {
        fails_with(args, "", files, 2, &place);
        fails_with(args, "", files, 2, needle);
    }
}

#[test]
fn bad_expressions() {
    let belt = shipped("belt_friction");
    bad(
        &belt,
        "vrel = \"x' - vb\"",
        "vrel = \"x' - vb + 0*friction\"",
        ("vrel =", "friction"),
        "is part of a cycle: \"vrel\" uses \"friction\", which uses \"vrel\"",
    );
    bad(
        &belt,
        "Nf = \"(m + mb)*g\"",
        "Nf = \"(m + mb)*g + 0*Nf\"",
        ("Nf =", "Nf\""),
        "refers to itself (a cycle)",
    );
    bad(
        &belt,
        "vrel = \"x' - vb\"",
        "vrel = \"x' - vb + 0*dx\"",
        ("vrel =", "dx"),
        "is defined further down (line",
    );
    bad(
        &belt,
        "dx = \"l*sin(th)\"",
        "k = \"l*sin(th)\"",
        ("k = \"l", "k"),
        "\"k\" is declared twice: as an expression here and as a parameter",
    );
    bad(
        &belt,
        "dy = \"-l*cos(th)\"",
        "dy = \"-l*cos(th)*N.y\"",
        ("dy =", "N.y"),
        "\"N.y\" is a frame; an expression is a scalar",
    );
    bad(
        &belt,
        "mass = \"m\"",
        "mass = \"m + 0*vrel\"",
        ("mass = \"m +", "vrel"),
        "is an expression that uses the coordinate rate of \"x\"; only parameters and numbers",
    );
}

#[test]
fn nonsmooth_functions_with_wrong_arity() {
    let belt = shipped("belt_friction");
    bad(
        &belt,
        "min(mu*Nf, -kv*vrel)",
        "min(mu*Nf)",
        ("friction =", "min"),
        "calls min with 1 argument; it takes 2 or more",
    );
    bad(
        &belt,
        "max(-mu*Nf, min(mu*Nf, -kv*vrel))",
        "max()",
        ("friction =", "max"),
        "calls max with 0 arguments; it takes 2 or more",
    );
    bad(
        &belt,
        "abs(w)",
        "abs(w, w)",
        ("torque =", "abs"),
        "calls abs with 2 arguments; it takes 1",
    );
}

#[test]
fn rotation_sequences_and_model_names() {
    let kw = shipped("keyword_names");
    bad(
        &kw,
        "body = \"zxy\"",
        "body = \"zzy\"",
        ("body =", "\"zzy\""),
        "is not a rotation sequence: write three axes, no axis twice in a row, as letters or \
         digits (\"ZXY\", \"zxy\" or \"312\"",
    );
    bad(
        &kw,
        "name = \"keyword_names\"",
        "name = \"fn\"",
        ("name =", "\"fn\""),
        "is a Rust keyword (a model's name becomes a module name; \"fn_\" would work)",
    );
}

/// Keyword names go through unchanged: `linearize` reports the states and inputs as written.
#[test]
fn keyword_names_are_kept() {
    let dir = Scratch::new("kw");
    std::fs::write(dir.path().join("m.toml"), shipped("keyword_names")).unwrap();
    let r = run_in(dir.path(), &["linearize", "m.toml"], "");
    assert_eq!(r.code, 0, "{}", r.stderr);
    for name in [
        "\"do\"", "\"fn\"", "\"loop\"", "\"move\"", "\"ref\"", "\"dyn\"", "\"box\"",
    ] {
        assert!(r.stdout.contains(name), "{name} in {}", r.stdout);
    }
}
