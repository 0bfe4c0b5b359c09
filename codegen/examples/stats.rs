//! Print the op-count report of the n-link cart pendulum: `cargo run --example stats -- N`.
use pydy_codegen::expr::Context;
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let mut ctx = Context::new();
    let eom = pydy_codegen::systems::cart_pendulum(&mut ctx, n).unwrap();
    let model = pydy_codegen::compile(&mut ctx, &eom).unwrap();
    print!("{}", model.stats_report());
}
