//! Prints the seed's `M` and `f` (the n-link cart pendulum, n from the first argument,
//! default 2) as text, one entry a line: `cargo run -p pydy-codegen --example dump -- 3`.

use pydy_codegen::expr::Context;
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(2);
    let mut ctx = Context::new();
    let eom = pydy_codegen::systems::cart_pendulum(&mut ctx, n).unwrap();
    for (i, &e) in eom.mass_matrix.data.iter().enumerate() {
        println!("M[{i}] = {}", ctx.print(e, pydy_codegen::expr::Style::Text));
    }
    for (i, &e) in eom.forcing.data.iter().enumerate() {
        println!("F[{i}] = {}", ctx.print(e, pydy_codegen::expr::Style::Text));
    }
}
