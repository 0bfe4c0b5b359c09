"""The side-by-side anchor: pydy-rs's generated `rhs` beside Pinocchio's `aba` and
`computeABADerivatives` and MuJoCo's `mj_forward` on the seed's chain, in one run.

Usage: python3 benches/compare/anchor_time.py [--ns 5,10,20,50,100] [--passes 3]
                                              [--cpu 1] [--pydy-gen PATH]

Needs python3 with numpy, pinocchio (`pip install pin`: its wheel ships the C++ headers and
libpinocchio_default) and mujoco (`pip install mujoco`: the wheel ships mujoco.h and
libmujoco), g++, gcc and cargo. Everything is built under target/anchor/:
  * anchor/pin_bench.cpp against the pin wheel (-O3; its libraries are built without
    -march=native, and so is everything here: no target-cpu=native for the Rust side);
  * anchor/mj_bench.c against the mujoco wheel (-O3);
  * for each n, the crate `pydy-gen --links N --functions rhs` (plus `rhs_jacobian_x` when
    this pydy-gen has it), and one Rust binary timing them.
Every benchmark times its function by the same method (anchor/timing.h, and its copy in
the Rust binary): calls in batches of at least 2 ms, 51 batches, the median batch in ns per
call. Each engine runs alone, pinned to one core (`taskset -c CPU`, if present), for
--passes passes interleaved with the others; the table gives the median over passes of
the per-pass medians (and the fastest batch seen).

Before timing, the accelerations each engine computes at the timing state are compared
with ours (anchor_check.py's tolerance: 8 (n + 1) kappa(M) eps relative); a mismatch
stops the run.
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import anchor_models as am

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
WORK = ROOT / "target" / "anchor"


def sh(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"anchor: {' '.join(map(str, cmd))} failed:\n{r.stdout}\n{r.stderr}")
    return r.stdout


def seed_params(n):
    p = [9.81, 0.01 / n]
    for _ in range(n):
        p += [1.0 / n, 0.01 / n]
    return np.array(p)


def timing_state(n, rng):
    q = np.concatenate([[rng.uniform(-1, 1)], rng.uniform(-np.pi, np.pi, n)])
    u = rng.uniform(-1, 1, n + 1)
    return q, u, float(rng.uniform(-1, 1))


def build_c():
    import mujoco
    import pinocchio

    # the cmeel prefix that holds the C++ headers: the nearest ancestor of the module
    # with include/pinocchio (the wheel's layout has changed between releases)
    here = Path(pinocchio.__file__).resolve()
    cmeel = next((d for d in here.parents if (d / "include" / "pinocchio").is_dir()), None)
    if cmeel is None:
        sys.exit(f"anchor: no include/pinocchio above {here}")
    mj = Path(mujoco.__file__).resolve().parent
    libmj = sorted(mj.glob("libmujoco.so*"))
    if not libmj:
        sys.exit(f"anchor: no libmujoco.so in {mj}")
    WORK.mkdir(parents=True, exist_ok=True)
    pin_bin, mj_bin = WORK / "pin_bench", WORK / "mj_bench"
    src = HERE / "anchor"
    sh(["gcc", "-O3", "-o", mj_bin, src / "mj_bench.c", f"-I{mj / 'include'}", libmj[0],
        f"-Wl,-rpath,{mj}"])
    if not pin_bin.exists() or pin_bin.stat().st_mtime < (src / "pin_bench.cpp").stat().st_mtime:
        # Pinocchio's CMake interface definitions (lib/cmake/pinocchio), which the wheel's
        # library was built with.
        defs = ["-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
                "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "-DBOOST_FUSION_INVOKE_MAX_ARITY=12",
                "-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION"]
        print("# compiling pin_bench.cpp (about a minute) ...", file=sys.stderr)
        sh(["g++", "-O3", "-DNDEBUG", "-std=c++17", *defs, "-o", pin_bin, src / "pin_bench.cpp",
            f"-I{cmeel / 'include'}", f"-I{cmeel / 'include' / 'eigen3'}",
            f"-L{cmeel / 'lib'}", "-lpinocchio_default", f"-Wl,-rpath,{cmeel / 'lib'}"])
    return pin_bin, mj_bin


RUST_TIMER = r"""
use std::hint::black_box;
use std::time::Instant;

/// anchor/timing.h's method: batches of at least 2 ms, 51 batches, median and fastest.
fn time(engine: &str, n: usize, mut call: impl FnMut()) {
    let mut k: u64 = 1;
    loop {
        let t0 = Instant::now();
        for _ in 0..k { call(); }
        if t0.elapsed().as_nanos() >= 2_000_000 || k >= 1 << 30 { break; }
        k *= 2;
    }
    let mut per: Vec<f64> = (0..51).map(|_| {
        let t0 = Instant::now();
        for _ in 0..k { call(); }
        t0.elapsed().as_nanos() as f64 / k as f64
    }).collect();
    per.sort_by(f64::total_cmp);
    println!("{{\"engine\": \"{engine}\", \"n\": {n}, \"median_ns\": {:.1}, \"min_ns\": {:.1}, \"calls_per_batch\": {k}, \"batches\": 51}}", per[25], per[0]);
}
"""


def rust_block(n, p, q, u, f, jac):
    x = list(q) + list(u)
    lit = lambda v: ", ".join(repr(float(a)) for a in v)  # noqa: E731
    names = ", ".join(f'"{s}"' for s in ["g", "m0"] + sum([[f"l{i}", f"m{i + 1}"] for i in range(n)], []))
    jac_timing = (
        f'    time("pydy_rs_rhs_jacobian_x", {n}, || {{ black_box(m::rhs_jacobian_x(0.0, black_box(&x), black_box(&r), black_box(&p))); }});\n'
        if jac else ""
    )
    return f"""    {{
    use cart_pendulum_{n} as m;
    assert_eq!(m::PARAMETERS, [{names}]);
    let p: [f64; m::NP] = [{lit(p)}];
    let x: [f64; m::NX] = [{lit(x)}];
    let r = [{float(f)!r}];
    let xd = m::rhs(0.0, &x, &r, &p);
    let udot: Vec<String> = xd[m::NQ..].iter().map(|v| format!("{{v:e}}")).collect();
    println!("{{{{\\"engine\\": \\"pydy_rs\\", \\"n\\": {n}, \\"udot\\": [{{}}]}}}}", udot.join(", "));
    time("pydy_rs_rhs", {n}, || {{ black_box(m::rhs(0.0, black_box(&x), black_box(&r), black_box(&p))); }});
{jac_timing}    }}
"""


def build_rust(pydy_gen, cases, jac_max):
    crates = WORK / "crates"
    crates.mkdir(parents=True, exist_ok=True)
    probe = subprocess.run([pydy_gen, "-q", "--links", "1", "--functions", "rhs_jacobian_x",
                            "-o", crates / "probe", "--force"], capture_output=True, text=True)
    jac_ok = probe.returncode == 0
    functions = "rhs,rhs_jacobian_x" if jac_ok else "rhs"
    deps, blocks = [], []
    for n, (p, q, u, f) in cases.items():
        # the forward-mode Jacobian's crate grows like n^2 (26 MB of source at n = 100)
        jac = jac_ok and n <= jac_max
        sh([pydy_gen, "-q", "--links", str(n), "--functions", "rhs,rhs_jacobian_x" if jac else "rhs",
            "-o", crates / f"cart_pendulum_{n}", "--force"])
        deps.append(f'cart_pendulum_{n} = {{ path = "../crates/cart_pendulum_{n}" }}')
        blocks.append(rust_block(n, p, q, u, f, jac))
    bench = WORK / "rs_bench"
    (bench / "src").mkdir(parents=True, exist_ok=True)
    (bench / "Cargo.toml").write_text(
        '[package]\nname = "anchor_rs_bench"\nversion = "0.0.0"\nedition = "2024"\npublish = false\n\n'
        "[dependencies]\n" + "\n".join(deps) + "\n\n[workspace]\n"
    )
    main = RUST_TIMER + "\nfn main() {\n" + "".join(blocks) + "}\n"
    (bench / "src" / "main.rs").write_text(main)
    print(f"# cargo build --release of the rs bench ({functions}) ...", file=sys.stderr)
    t0 = time.monotonic()
    sh(["cargo", "build", "--release", "--quiet", "--manifest-path", bench / "Cargo.toml"],
       env={**os.environ, "CARGO_TARGET_DIR": str(WORK / "rs_target")})
    print(f"# built in {time.monotonic() - t0:.0f} s", file=sys.stderr)
    return WORK / "rs_target" / "release" / "anchor_rs_bench", functions


def run_lines(cmd, stdin, cpu):
    if cpu is not None and shutil.which("taskset"):
        cmd = ["taskset", "-c", str(cpu), *map(str, cmd)]
    out = sh(list(map(str, cmd)), input=stdin)
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def check_accelerations(n, p, q, u, f, ours, theirs, engine):
    """anchor_check.py's tolerance, with kappa of our M_abs = T^T M_rel T (Pinocchio's crba)."""
    import pinocchio as pin

    model = am.pinocchio_model(p)
    data = model.createData()
    qr, _ = am.to_rel(q, u)
    m_rel = pin.crba(model, data, qr)
    m_rel = np.triu(m_rel) + np.triu(m_rel, 1).T
    t = am.rel_map(n)
    kappa = np.linalg.cond(t.T @ m_rel @ t, np.inf)
    tol = 8 * (n + 1) * kappa * np.finfo(float).eps
    theirs_abs = am.accel_to_abs(theirs)
    err = np.abs(np.asarray(ours) - theirs_abs).max() / np.abs(ours).max()
    if not err <= tol:
        sys.exit(f"anchor: n = {n}: {engine}'s accelerations differ from ours by {err:.2e} "
                 f"relative (tolerance {tol:.2e}): not the same model, no timing")
    return err


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ns", default="5,10,20,50,100")
    ap.add_argument("--passes", type=int, default=3)
    ap.add_argument("--jac-max", type=int, default=50, help="time rhs_jacobian_x up to this n")
    ap.add_argument("--cpu", type=int, default=1, help="core to pin to (-1: no pinning)")
    ap.add_argument("--pydy-gen", default=str(ROOT / "target" / "release" / "pydy-gen"))
    a = ap.parse_args()
    ns = [int(s) for s in a.ns.split(",")]
    cpu = None if a.cpu < 0 else a.cpu
    rng = np.random.default_rng(20261221)
    cases = {}
    for n in ns:
        q, u, f = timing_state(n, rng)
        cases[n] = (seed_params(n), q, u, f)
    pin_bin, mj_bin = build_c()
    rs_bin, functions = build_rust(a.pydy_gen, cases, a.jac_max)

    results = {}  # (engine, n) -> list of (median, min) per pass
    udots = {}
    for _ in range(a.passes):
        for line in run_lines([rs_bin], "", cpu):
            if "udot" in line:
                udots[("pydy_rs", line["n"])] = line["udot"]
            else:
                results.setdefault((line["engine"], line["n"]), []).append((line["median_ns"], line["min_ns"]))
        for n in ns:
            p, q, u, f = cases[n]
            qr, ur = am.to_rel(q, u)
            state = " ".join(repr(float(v)) for v in [*qr, *ur, f])
            xml = WORK / f"chain_{n}.xml"
            xml.write_text(am.mjcf(p))
            for cmd, stdin in [
                ([pin_bin], f"{n} " + " ".join(repr(float(v)) for v in p) + " " + state),
                ([mj_bin, xml], f"{n} {state}"),
            ]:
                for line in run_lines(cmd, stdin, cpu):
                    if "udot_rel" in line:
                        udots[(line["engine"], n)] = line["udot_rel"]
                    else:
                        results.setdefault((line["engine"], n), []).append((line["median_ns"], line["min_ns"]))

    errs = {}
    for n in ns:
        p, q, u, f = cases[n]
        for engine in ["pinocchio", "mujoco"]:
            errs[(engine, n)] = check_accelerations(n, p, q, u, f, udots[("pydy_rs", n)], udots[(engine, n)], engine)

    engines = [("pydy_rs_rhs", f"pydy-rs `rhs` (`--functions {functions}`)")]
    if "rhs_jacobian_x" in functions:
        engines.append(("pydy_rs_rhs_jacobian_x", "pydy-rs `rhs_jacobian_x`"))
    engines += [
        ("pinocchio_aba", "Pinocchio `aba`"),
        ("mujoco_mj_forward", "MuJoCo `mj_forward`"),
        ("pinocchio_aba_derivatives", "Pinocchio `computeABADerivatives`"),
    ]
    med = lambda e, n: statistics.median(m for m, _ in results[(e, n)])  # noqa: E731
    fastest = lambda e, n: min(m for _, m in results[(e, n)])  # noqa: E731
    print(f"ns per call, median over {a.passes} passes of the median of 51 batches "
          f"(fastest batch in parentheses); one core{'' if cpu is None else f' (taskset -c {cpu})'}\n")
    print("| n | " + " | ".join(t for _, t in engines) + " | Pinocchio `aba` / ours | accelerations vs ours (Pinocchio, MuJoCo) |")
    print("|---:|" + "---:|" * len(engines) + "---:|---|")
    for n in ns:
        cells = [f"{med(e, n):,.0f} ({fastest(e, n):,.0f})".replace(",", " ") if (e, n) in results else "—"
                 for e, _ in engines]
        ratio = med("pinocchio_aba", n) / med("pydy_rs_rhs", n)
        print(f"| {n} | " + " | ".join(cells)
              + f" | {ratio:.2f} | {errs[('pinocchio', n)]:.0e}, {errs[('mujoco', n)]:.0e} |")


if __name__ == "__main__":
    main()
