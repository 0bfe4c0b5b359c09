#!/usr/bin/env bash
# rhs of the seed, order-n against dense, at n = 5 10 20 50 100 (default), and
# rhs_jacobian_x of the order-n n = 50 crate against its rhs, measured in one criterion run.
# Generates each crate with `pydy-gen --links N --rhs order-n|dense --functions rhs` into a scratch
# directory outside the workspace (BENCH_DIR, default /tmp/pydy_order_n_bench), renames
# them on_N / dense_N, writes a bench crate that depends on all of them (the workspace's
# Cargo.lock pins criterion) and runs `cargo bench` there. Prints criterion's report.
# Usage: benches/order_n/run.sh [N ...]     DENSE_MAX=N skips dense crates above N.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
cd "$root"
# PYDY_GEN=/path/to/pydy-gen uses that binary instead of building one.
if [ -z "${PYDY_GEN:-}" ]; then
  cargo build --release -q --bin pydy-gen
  PYDY_GEN="$root/target/release/pydy-gen"
fi
gen="$PYDY_GEN"
ns=("$@"); [ ${#ns[@]} -gt 0 ] || ns=(5 10 20 50 100)
dense_max=${DENSE_MAX:-100}
dir=${BENCH_DIR:-/tmp/pydy_order_n_bench}
mkdir -p "$dir/bench/benches"
deps=""
cases=""
for n in "${ns[@]}"; do
  for kind in on dense; do
    [ "$kind" = dense ] && [ "$n" -gt "$dense_max" ] && continue
    rhs=$([ "$kind" = on ] && echo order-n || echo dense)
    # Only what is timed (the rhs Jacobians are written on request only).
    funcs=rhs
    [ "$kind" = on ] && [ "$n" = 50 ] && funcs=rhs,rhs_jacobian_x
    "$gen" -q --links "$n" --max-links "$((n > 100 ? n : 100))" --rhs "$rhs" --functions "$funcs" \
      -o "$dir/${kind}_$n" --force >/dev/null
    sed -i "s/^name = \"cart_pendulum_$n\"/name = \"${kind}_$n\"/" "$dir/${kind}_$n/Cargo.toml"
    deps+="${kind}_$n = { path = \"../${kind}_$n\" }"$'\n'
    cases+="bench_rhs!(c, ${kind}_$n, \"rhs ${rhs} n=$n\");"$'\n'
  done
done
if [[ " ${ns[*]} " == *" 50 "* ]]; then
  cases+='{ use on_50 as m; let p = m::DEFAULT_PARAMETERS; let x: [f64; m::NX] = state(m::NQ); let r = [0.25];
    c.bench_function("rhs_jacobian_x order-n n=50", |b| b.iter(|| m::rhs_jacobian_x(black_box(0.0), black_box(&x), black_box(&r), black_box(&p)))); }'$'\n'
fi
cat > "$dir/bench/Cargo.toml" <<TOML
[package]
name = "order_n_bench"
version = "0.1.0"
edition = "2024"
publish = false
build = "build.rs"

[workspace]

[dependencies]
$deps
[dev-dependencies]
criterion = { version = "0.8", default-features = false, features = ["cargo_bench_support"] }

[[bench]]
name = "rhs"
harness = false

[profile.release]
codegen-units = 16
TOML
printf '{\n%s}\n' "$cases" > "$dir/bench/cases.rs"
cat > "$dir/bench/build.rs" <<'RS'
fn main() {
    let out = std::env::var("OUT_DIR").unwrap();
    std::fs::copy("cases.rs", format!("{out}/cases.rs")).unwrap();
    println!("cargo:rerun-if-changed=cases.rs");
}
RS
mkdir -p "$dir/bench/src" && echo "" > "$dir/bench/src/lib.rs"
cp "$here/rhs.rs" "$dir/bench/benches/rhs.rs"
cp "$root/Cargo.lock" "$dir/bench/Cargo.lock"
cd "$dir/bench"
cargo bench --offline -q --bench rhs -- --noplot 2>&1 | grep -E "^rhs|time:" 
