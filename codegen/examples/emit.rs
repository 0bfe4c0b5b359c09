//! Print the generated module of the n-link cart pendulum: `cargo run --example emit -- N`.
use pydy_codegen::expr::Context;
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(2);
    let chunk: usize = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1000);
    let mut ctx = Context::new();
    let eom = pydy_codegen::systems::cart_pendulum(&mut ctx, n).unwrap();
    let model = pydy_codegen::compile(&mut ctx, &eom).unwrap();
    let opts = pydy_codegen::EmitOptions {
        target: pydy_codegen::Target::CrateRoot,
        runtime: pydy_codegen::RuntimeImpl::Feature("runtime".into()),
        chunk_statements: chunk,
        ..Default::default()
    };
    print!("{}", pydy_codegen::emit(&model, &opts).unwrap());
}
