//! Write the n-link cart pendulum as a standalone crate: `cargo run --example gen_crate -- N DIR`.
use pydy_codegen::expr::Context;
fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(5);
    let dir = args.next().unwrap_or_else(|| format!("cart_pendulum_{n}"));
    let t0 = std::time::Instant::now();
    let mut ctx = Context::new();
    let eom = pydy_codegen::systems::cart_pendulum(&mut ctx, n).unwrap();
    let t1 = std::time::Instant::now();
    let model = pydy_codegen::compile(&mut ctx, &eom).unwrap();
    eprintln!(
        "derive {:.2} s, compile {:.2} s",
        (t1 - t0).as_secs_f64(),
        t1.elapsed().as_secs_f64()
    );
    pydy_codegen::write_crate(std::path::Path::new(&dir), &model, &Default::default()).unwrap();
    eprintln!("wrote {dir} in {:.2} s", t0.elapsed().as_secs_f64());
}
