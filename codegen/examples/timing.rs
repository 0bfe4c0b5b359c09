use pydy_codegen::expr::Context;
use std::time::Instant;
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let mut ctx = Context::new();
    let eom = pydy_codegen::systems::cart_pendulum(&mut ctx, n).unwrap();
    let t = Instant::now();
    let o = pydy_codegen::outputs::derive_outputs(&mut ctx, &eom).unwrap();
    eprintln!("derive_outputs {:.3}", t.elapsed().as_secs_f64());
    let sig = pydy_codegen::ir::Signature::of(&o);
    for (name, m) in [
        ("jx", &o.forcing_full_jacobian_x),
        ("mvj", &o.mass_matrix_full_times_jacobian_x),
        ("ff", &o.forcing_full),
    ] {
        let t = Instant::now();
        let mut l = pydy_codegen::ir::Lowering::new(&ctx, &sig);
        let out = l.matrix(m, name).unwrap();
        let mut p = l.finish(vec![out]);
        eprintln!(
            "{name}: lower {:.3} ({} insts)",
            t.elapsed().as_secs_f64(),
            p.insts.len()
        );
        use pydy_codegen::ir::*;
        let passes: [(&str, Pass); 12] = [
            ("dce", dce::run),
            ("partial_sums", partial_sums::run),
            ("factor", factor::run),
            ("dce", dce::run),
            ("linearize", linearize::run),
            ("fold", fold::run),
            ("negation", negation::run),
            ("powers", powers::run),
            ("fold", fold::run),
            ("sin_cos", sin_cos::run),
            ("cse", cse::run),
            ("dce", dce::run),
        ];
        for (pn, pass) in passes {
            let t = Instant::now();
            p = pass(&p);
            eprintln!(
                "  {pn} {:.3} ({} insts)",
                t.elapsed().as_secs_f64(),
                p.insts.len()
            );
        }
    }
}
