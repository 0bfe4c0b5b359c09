//! Test support: a hand-written n-link cart pendulum built directly with the expression API
//! (point masses, the closed-form Kane equations), independent of the mechanics layer, and
//! the reference data reader, and a client crate for the tests that build generated code.
#![allow(dead_code)]

use pydy_codegen::expr::{Context, ExprId, Matrix};
use pydy_codegen::mechanics::EquationsOfMotion;

/// The seed's parameters `[g, m0, l0, m1, l1, …, l(n-1), mn]`.
pub(crate) fn seed_params(n: usize) -> Vec<f64> {
    let mut p = vec![9.81, 0.01 / n as f64];
    for _ in 0..n {
        p.push(1.0 / n as f64);
        p.push(0.01 / n as f64);
    }
    p
}

/// The n-link cart pendulum, by hand.
pub(crate) fn hand_cart_pendulum(ctx: &mut Context, n: usize) -> EquationsOfMotion {
    let g = ctx.symbol("g").unwrap();
    let m: Vec<ExprId> = (0..=n)
        .map(|i| ctx.symbol(&format!("m{i}")).unwrap())
        .collect();
    let l: Vec<ExprId> = (0..n)
        .map(|i| ctx.symbol(&format!("l{i}")).unwrap())
        .collect();
    let q: Vec<ExprId> = (0..=n)
        .map(|i| ctx.dynamic_symbol(&format!("q{i}")).unwrap())
        .collect();
    let u: Vec<ExprId> = (0..=n)
        .map(|i| ctx.dynamic_symbol(&format!("u{i}")).unwrap())
        .collect();
    let f = ctx.dynamic_symbol("f").unwrap();
    let mut params = vec![g, m[0]];
    for i in 0..n {
        params.push(l[i]);
        params.push(m[i + 1]);
    }
    let s: Vec<ExprId> = (0..=n).map(|i| ctx.sin(q[i])).collect();
    let c: Vec<ExprId> = (0..=n).map(|i| ctx.cos(q[i])).collect();
    // suffix sums of masses
    let suffix: Vec<ExprId> = (0..=n).map(|k| ctx.sum(m[k..].iter().copied())).collect();
    let nu = n + 1;
    let mut mm = Matrix::zeros(ctx, nu, nu);
    mm.set(0, 0, suffix[0]);
    for j in 1..=n {
        let e = ctx.product([suffix[j], l[j - 1], s[j]]);
        let e = ctx.neg(e);
        mm.set(0, j, e);
        mm.set(j, 0, e);
        for i in 1..=j {
            let ss = ctx.mul(s[i], s[j]);
            let cc = ctx.mul(c[i], c[j]);
            let cos_diff = ctx.add(ss, cc);
            let e = ctx.product([suffix[j.max(i)], l[i - 1], l[j - 1], cos_diff]);
            mm.set(i, j, e);
            mm.set(j, i, e);
        }
    }
    let mut forcing = Vec::new();
    // F0 = f + Σ_k m_k Σ_{1≤i≤k} l_{i-1} u_i² cos q_i = f + Σ_i S_i l_{i-1} u_i² cos q_i
    let mut t0 = vec![f];
    for i in 1..=n {
        let u2 = ctx.pow(u[i], 2);
        t0.push(ctx.product([suffix[i], l[i - 1], u2, c[i]]));
    }
    forcing.push(ctx.sum(t0));
    for j in 1..=n {
        let mut terms = Vec::new();
        // gravity: -S_j g l_{j-1} cos q_j
        let gr = ctx.product([suffix[j], g, l[j - 1], c[j]]);
        terms.push(ctx.neg(gr));
        // Σ_k m_k Σ_{i≤k} ... = Σ_i S_{max(i,j)} l_{i-1} l_{j-1} u_i² (sin q_i cos q_j − cos q_i sin q_j)
        for i in 1..=n {
            let sc = ctx.mul(s[i], c[j]);
            let cs = ctx.mul(c[i], s[j]);
            let sd = ctx.sub(sc, cs);
            let u2 = ctx.pow(u[i], 2);
            terms.push(ctx.product([suffix[i.max(j)], l[i - 1], l[j - 1], u2, sd]));
        }
        forcing.push(ctx.sum(terms));
    }
    let nx = 2 * nu;
    let mut mf = Matrix::zeros(ctx, nx, nx);
    for i in 0..nu {
        mf.set(i, i, ctx.one());
        for j in 0..nu {
            mf.set(nu + i, nu + j, mm.get(i, j));
        }
    }
    let ff: Vec<ExprId> = u.iter().copied().chain(forcing.iter().copied()).collect();
    // Energies: velocities v_k = (u0 − Σ_{i≤k} l u_i s_i, Σ_{i≤k} l u_i c_i); heights y_k.
    let mut tke = Vec::new();
    let mut pe = Vec::new();
    let mut vx = u[0];
    let mut vy = ctx.zero();
    let mut y = ctx.zero();
    let half = ctx.rational(1, 2);
    for k in 0..=n {
        if k > 0 {
            let a = ctx.product([l[k - 1], u[k], s[k]]);
            vx = ctx.sub(vx, a);
            let b = ctx.product([l[k - 1], u[k], c[k]]);
            vy = ctx.add(vy, b);
            let h = ctx.mul(l[k - 1], s[k]);
            y = ctx.add(y, h);
        }
        let vx2 = ctx.pow(vx, 2);
        let vy2 = ctx.pow(vy, 2);
        let v2 = ctx.add(vx2, vy2);
        tke.push(ctx.product([half, m[k], v2]));
        pe.push(ctx.product([m[k], g, y]));
    }
    let tk = ctx.sum(tke);
    let vp = ctx.sum(pe);
    EquationsOfMotion {
        name: format!("cart_pendulum_{n}"),
        q: q.clone(),
        u: u.clone(),
        r: vec![f],
        params,
        default_params: seed_params(n),
        fr: Matrix::column(vec![]),
        frstar: Matrix::column(vec![]),
        mass_matrix: mm,
        forcing: Matrix::column(forcing),
        mass_matrix_full: mf,
        forcing_full: Matrix::column(ff),
        energy: Some((tk, vp)),
        constraints: Default::default(),
        points: Vec::new(),
        frames: Vec::new(),
        outputs: Vec::new(),
        order_n: None,
    }
}

/// One reference case.
pub(crate) struct Case {
    pub n: usize,
    pub p: Vec<f64>,
    pub x: Vec<f64>,
    pub f: f64,
    pub m_full: Vec<f64>,
    pub f_full: Vec<f64>,
    pub m: Vec<f64>,
    pub forcing: Vec<f64>,
    pub xdot: Vec<f64>,
    pub jx: Vec<f64>,
    pub jr: Vec<f64>,
}

fn flat(v: &serde_json::Value) -> Vec<f64> {
    match v {
        serde_json::Value::Array(a) => a.iter().flat_map(flat).collect(),
        serde_json::Value::Number(x) => vec![x.as_f64().unwrap()],
        _ => panic!("unexpected {v}"),
    }
}

/// The public reference cases (tests/data/reference_public.json of the workspace).
pub(crate) fn reference_cases() -> Vec<Case> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = [root.join("tests/data"), root.join("../tests/data")]
        .into_iter()
        .map(|d| d.join("reference_public.json"))
        .find(|p| p.is_file())
        .expect("tests/data/reference_public.json in the workspace");
    let text = std::fs::read_to_string(path).expect("reference data");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let n = c["n"].as_u64().unwrap() as usize;
            let ps = &c["params"];
            let mut p = vec![ps["g"].as_f64().unwrap(), ps["m0"].as_f64().unwrap()];
            for i in 0..n {
                p.push(ps[format!("l{i}")].as_f64().unwrap());
                p.push(ps[format!("m{}", i + 1)].as_f64().unwrap());
            }
            let mut x = flat(&c["q"]);
            x.extend(flat(&c["u"]));
            Case {
                n,
                p,
                x,
                f: c["f"].as_f64().unwrap(),
                m_full: flat(&c["M_full"]),
                f_full: flat(&c["F_full"]),
                m: flat(&c["M"]),
                forcing: flat(&c["F"]),
                xdot: flat(&c["xdot"]),
                jx: flat(&c["dF_full_dx"]),
                jr: flat(&c["dF_full_df"]),
            }
        })
        .collect()
}

/// `max |a − b| / max(1, |b|_∞)` style relative error: `max_i |a_i − b_i| / max(scale, |b|_∞)`.
pub(crate) fn rel_err(a: &[f64], b: &[f64], floor: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(floor, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// Sets `path`'s modification time to 2001-09-09 and returns it: a later rewrite of the file
/// changes it even on a file system with coarse timestamps, so "the mtime is unchanged" proves
/// the file was not rewritten (no sleeping, no race with the clock's granularity).
pub(crate) fn backdate(path: &std::path::Path) -> std::time::SystemTime {
    let old = std::time::UNIX_EPOCH + std::time::Duration::from_secs(1_000_000_000);
    std::fs::File::options()
        .write(true)
        .open(path)
        .and_then(|f| f.set_modified(old))
        .unwrap_or_else(|e| panic!("cannot set the mtime of {}: {e}", path.display()));
    old
}

/// A test that cannot run on this machine because `why` (a tool or file system is missing).
/// Under `CI=true` that is a failure: this panics with the reason. Locally it prints why the
/// test is skipped; the caller then returns.
pub(crate) fn skip_or_fail_under_ci(test: &str, why: &str) {
    if std::env::var("CI").as_deref() == Ok("true") {
        panic!("{test}: {why}; under CI=true a missing tool fails the run instead of skipping");
    }
    eprintln!("SKIPPED {test}: {why} (this would fail under CI=true)");
}

/// A binary crate `root/client` with the given `[dependencies]` lines and `src/main.rs`, in
/// a workspace of its own; returns its directory.
pub(crate) fn client(root: &std::path::Path, deps: &str, main: &str) -> std::path::PathBuf {
    let dir = root.join("client");
    std::fs::create_dir_all(dir.join("src")).unwrap();
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"client\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\n\
             [dependencies]\n{deps}\n\n[workspace]\n"
        ),
    )
    .unwrap();
    std::fs::write(dir.join("src/main.rs"), main).unwrap();
    dir
}

/// Run `cargo ARGS` offline in `dir` with its own target directory and `RUSTFLAGS`
/// (the generated crates' tests); fails the test with cargo's stderr.
pub(crate) fn cargo(
    dir: &std::path::Path,
    target: &std::path::Path,
    args: &[&str],
    rustflags: &str,
) {
    let out = std::process::Command::new(env!("CARGO"))
        .arg(args[0])
        .arg("--offline")
        .args(&args[1..])
        .current_dir(dir)
        .env("CARGO_TARGET_DIR", target)
        .env("RUSTFLAGS", rustflags)
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo {args:?} in {} failed:\n{}",
        dir.display(),
        String::from_utf8_lossy(&out.stderr)
    );
}
