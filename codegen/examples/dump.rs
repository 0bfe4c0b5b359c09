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
