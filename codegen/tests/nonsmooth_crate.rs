//! Generated crates of the third version's shipped models, end to end through cargo:
//! `belt_friction` (abs, sign, heaviside, min, max; whole and split into small chunks) and
//! `keyword_names` (every name a Rust keyword). A client prints every contract function at
//! three states of each model, one of them exactly on the switches (x = xs, v = vb: sign and
//! heaviside of 0, min/max at a tie), and the compiled values equal the IR interpreter's bit
//! for bit. The crates pass `cargo clippy -- -D warnings` (the keyword model with its runtime
//! impl too, and `belt_friction` as `no_std`), so the helpers appear only where used and the
//! names cost nothing.

mod support;

use support::cargo;

use pydy_codegen::expr::Context;
use pydy_codegen::model::Model;
use pydy_codegen::{CompiledModel, CrateOptions, FnKind, RuntimeDependency, compile, write_crate};
use std::path::Path;
use std::process::Command;

fn compiled(name: &str) -> CompiledModel {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../models/{name}.toml"));
    let model = Model::from_file(path).unwrap();
    let mut ctx = Context::new();
    let eom = model.derive(&mut ctx).unwrap();
    compile(&mut ctx, &eom).unwrap()
}

/// The functions the client prints, in its order (both models have no constraints).
const KINDS: [FnKind; 8] = [
    FnKind::MassMatrix,
    FnKind::Forcing,
    FnKind::MassMatrixFull,
    FnKind::ForcingFull,
    FnKind::ForcingFullJacobianX,
    FnKind::ForcingFullJacobianR,
    FnKind::MassMatrixFullTimesJacobianX,
    FnKind::Rhs,
];

#[test]
fn nonsmooth_and_keyword_crates_match_the_interpreter() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    let target = root.join("target");
    let runtime = Path::new(env!("CARGO_MANIFEST_DIR")).join("../runtime");
    let belt = compiled("belt_friction");
    let kw = compiled("keyword_names");
    for (dir, m, chunk, rt) in [
        ("belt_friction", &belt, 1000, false),
        ("belt_chunked", &belt, 5, false),
        ("keyword_names", &kw, 1000, true),
    ] {
        let mut opts = CrateOptions {
            chunk_statements: chunk,
            ..CrateOptions::default()
        };
        if rt {
            opts.runtime = Some(RuntimeDependency::Path(runtime.canonicalize().unwrap()));
        }
        let mut m = m.clone();
        if dir == "belt_chunked" {
            m.name = "belt_chunked".into();
        }
        write_crate(&root.join(dir), &m, &opts).unwrap();
    }
    // States [x; u] (belt: x, th, v, w; xs = 0.5 and vb = 0.5; keyword: do, fn, loop, move,
    // ref, dyn), the second belt state exactly on every switch.
    let belt_x: [[f64; 4]; 3] = [
        [0.7, 0.3, -0.2, 0.5],
        [0.5, -0.4, 0.5, 0.0],
        [-0.3, 1.1, 1.4, -0.9],
    ];
    let kw_x: [[f64; 6]; 3] = [
        [0.1, -0.7, 1.3, 0.4, 0.5, -1.1],
        [0.0; 6],
        [2.0, 0.3, -0.5, -0.2, 0.9, 0.0],
    ];
    let r = [0.3];
    let v4 = [0.2, 0.1, -0.3, 0.5];
    let v6 = [0.2, 0.1, -0.3, 0.5, 0.7, -0.2];
    let main = format!(
        r#"
macro_rules! dump {{
    ($m:ident, $x:expr, $v:expr) => {{{{
        use $m as m;
        let p = m::DEFAULT_PARAMETERS;
        let r: [f64; m::NR] = {r:?};
        for x in $x {{
            let x: [f64; m::NX] = x;
            let q: [f64; m::NQ] = x[..m::NQ].try_into().unwrap();
            let u: [f64; m::NU] = x[m::NQ..].try_into().unwrap();
            println!("{{:?}}", m::mass_matrix(&q, &p).concat());
            println!("{{:?}}", m::forcing(&q, &u, &r, 0.0, &p));
            println!("{{:?}}", m::mass_matrix_full(&x, &p).concat());
            println!("{{:?}}", m::forcing_full(&x, &r, 0.0, &p));
            println!("{{:?}}", m::forcing_full_jacobian_x(&x, &r, 0.0, &p).concat());
            println!("{{:?}}", m::forcing_full_jacobian_r(&x, &r, 0.0, &p).concat());
            println!("{{:?}}", m::mass_matrix_full_times_jacobian_x(&x, &$v, &p).concat());
            println!("{{:?}}", m::rhs(0.0, &x, &r, &p));
        }}
    }}}};
}}
fn main() {{
    dump!(belt_friction, {belt_x:?}, {v4:?});
    dump!(belt_chunked, {belt_x:?}, {v4:?});
    dump!(keyword_names, {kw_x:?}, {v6:?});
}}
"#
    );
    let client = support::client(
        root,
        "belt_friction = { path = \"../belt_friction\" }\n\
         belt_chunked = { path = \"../belt_chunked\" }\n\
         keyword_names = { path = \"../keyword_names\" }",
        &main,
    );
    cargo(&client, &target, &["build", "-q"], "-D warnings");
    let out = Command::new(target.join("debug/client")).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    let mut want = Vec::new();
    for (m, xs, v) in [
        (&belt, belt_x.map(|x| x.to_vec()).to_vec(), v4.to_vec()),
        (&belt, belt_x.map(|x| x.to_vec()).to_vec(), v4.to_vec()),
        (&kw, kw_x.map(|x| x.to_vec()).to_vec(), v6.to_vec()),
    ] {
        let p = m.default_parameters.clone();
        for x in &xs {
            for kind in KINDS {
                let w = m.eval(kind, x, &r, 0.0, &p, &v).unwrap();
                want.push((kind, format!("{w:?}")));
            }
        }
    }
    for (kind, w) in want {
        assert_eq!(
            lines.next(),
            Some(w.as_str()),
            "compiled vs interpreted {}",
            kind.name()
        );
    }
    assert_eq!(lines.next(), None);
    for (dir, features) in [
        ("belt_chunked", &[][..]),
        ("keyword_names", &["--features", "runtime"][..]),
    ] {
        let mut args = vec!["clippy", "-q"];
        args.extend(features);
        args.extend(["--", "-D", "warnings"]);
        cargo(&root.join(dir), &target, &args, "");
    }
    // no_std: the helpers use core only.
    let mut m = belt.clone();
    m.name = "belt_no_std".into();
    let opts = CrateOptions {
        no_std: true,
        ..CrateOptions::default()
    };
    write_crate(&root.join("belt_no_std"), &m, &opts).unwrap();
    cargo(
        &root.join("belt_no_std"),
        &target,
        &["clippy", "-q", "--", "-D", "warnings"],
        "",
    );
    let lib = std::fs::read_to_string(root.join("belt_no_std/src/lib.rs")).unwrap();
    for helper in ["fn sign(", "fn heaviside(", "fn nan_min(", "fn nan_max("] {
        assert!(lib.contains(helper), "{helper} in the belt crate");
    }
    let kw_lib = std::fs::read_to_string(root.join("keyword_names/src/lib.rs")).unwrap();
    assert!(!kw_lib.contains("fn nan_min("), "an unused helper");
    assert!(
        kw_lib.contains("\"type\"") && kw_lib.contains("\"do\""),
        "names kept"
    );
}
