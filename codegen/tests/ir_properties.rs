//! Property test of the IR pipeline: random expression DAGs (sums, products, integer powers,
//! sin, cos, exp, sqrt, shared subexpressions), lowered and optimized by every pass, give what
//! the symbolic core's reference evaluator gives, and the optimized program is valid SSA.

use pydy_codegen::expr::{Context, Evaluator, ExprId, Matrix};
use pydy_codegen::ir::{self, Args, Lowering, Signature, interpret};

/// xorshift64*: deterministic, dependency-free.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_expr(ctx: &mut Context, rng: &mut Rng, pool: &mut Vec<ExprId>) -> ExprId {
    let pick = |rng: &mut Rng, pool: &Vec<ExprId>| pool[rng.below(pool.len() as u64) as usize];
    let e = match rng.below(9) {
        0 | 1 => {
            let k = 2 + rng.below(4);
            let items: Vec<ExprId> = (0..k).map(|_| pick(rng, pool)).collect();
            let c = ctx.rational(rng.below(7) as i64 - 3, 1 + rng.below(3) as i64);
            let t = ctx.mul(c, items[0]);
            ctx.sum(items.into_iter().skip(1).chain([t]))
        }
        2 | 3 => {
            let k = 2 + rng.below(3);
            let items: Vec<ExprId> = (0..k).map(|_| pick(rng, pool)).collect();
            ctx.product(items)
        }
        4 => {
            let a = pick(rng, pool);
            ctx.pow(a, rng.below(6) as i32 - 2)
        }
        5 => {
            let a = pick(rng, pool);
            ctx.sin(a)
        }
        6 => {
            let a = pick(rng, pool);
            ctx.cos(a)
        }
        7 => {
            // sqrt(a² + 1): always defined
            let a = pick(rng, pool);
            let a2 = ctx.pow(a, 2);
            let one = ctx.one();
            let s = ctx.add(a2, one);
            ctx.sqrt(s)
        }
        _ => {
            let a = pick(rng, pool);
            let s = ctx.sin(a);
            let c = ctx.cos(a);
            let s2 = ctx.pow(s, 2);
            let c2 = ctx.pow(c, 2);
            let k = ctx.int(3);
            let t = ctx.mul(k, s2);
            let u = ctx.mul(k, c2);
            ctx.sum([t, u, a])
        }
    };
    pool.push(e);
    e
}

#[test]
fn optimized_programs_agree_with_the_reference_evaluator() {
    for seed in 1..=300u64 {
        let mut rng = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
        let mut ctx = Context::new();
        let q: Vec<ExprId> = (0..3)
            .map(|i| ctx.dynamic_symbol(&format!("q{i}")).unwrap())
            .collect();
        let p: Vec<ExprId> = (0..3)
            .map(|i| ctx.symbol(&format!("p{i}")).unwrap())
            .collect();
        let mut pool: Vec<ExprId> = q.iter().chain(&p).copied().collect();
        let mut roots = Vec::new();
        for _ in 0..12 {
            roots.push(random_expr(&mut ctx, &mut rng, &mut pool));
        }
        if ctx.check().is_err() {
            continue;
        }
        let qv: Vec<f64> = (0..3).map(|_| rng.unit() * 2.0 - 1.0).collect();
        let pv: Vec<f64> = (0..3).map(|_| 0.5 + rng.unit()).collect();
        let mut ev = Evaluator::new();
        for (a, v) in q.iter().zip(&qv).chain(p.iter().zip(&pv)) {
            ev.set(&ctx, *a, *v);
        }
        let want = ev.eval(&ctx, &roots).unwrap();
        let sig = Signature::new(&q, &[], &[], &p, &[]);
        let mut l = Lowering::new(&ctx, &sig);
        let out = l.matrix(&Matrix::column(roots.clone()), "roots").unwrap();
        let lowered = l.finish(vec![out]);
        let (opt, stats) = ir::optimize(lowered.clone());
        opt.validate().unwrap();
        assert!(stats.last().unwrap().counts.total() <= stats[0].counts.total() + 12);
        let args = Args {
            q: &qv,
            p: &pv,
            ..Args::default()
        };
        let got = interpret(&opt, &args).swap_remove(0);
        let raw = interpret(&lowered, &args).swap_remove(0);
        for (i, ((g, w), r)) in got.iter().zip(&want).zip(&raw).enumerate() {
            if !w.is_finite() || w.abs() > 1e12 {
                continue;
            }
            let tol = 1e-9 * w.abs().max(1.0);
            assert!(
                (g - w).abs() <= tol,
                "seed {seed} root {i}: optimized {g} vs reference {w}"
            );
            assert!(
                (r - w).abs() <= tol,
                "seed {seed} root {i}: lowered {r} vs reference {w}"
            );
        }
    }
}

/// `rhs` on a model whose `M_full` is not block diagonal (full `LDLᵀ`) and on one whose
/// kinematic block is not the identity (block-wise solve).
#[test]
fn rhs_solves_general_mass_matrices() {
    use pydy_codegen::mechanics::EquationsOfMotion;
    use pydy_codegen::{FnKind, compile};
    for coupled in [true, false] {
        let mut ctx = Context::new();
        let q = ctx.dynamic_symbol("q").unwrap();
        let u = ctx.dynamic_symbol("u").unwrap();
        let f = ctx.dynamic_symbol("f").unwrap();
        let a = ctx.symbol("a").unwrap();
        let c = ctx.symbol("c").unwrap();
        let two = ctx.int(2);
        let cq = ctx.cos(q);
        let m00 = ctx.add(a, two);
        let m01 = if coupled { ctx.mul(a, cq) } else { ctx.zero() };
        let m11 = ctx.add(c, a);
        let mf = Matrix {
            rows: 2,
            cols: 2,
            data: vec![m00, m01, m01, m11],
        };
        let sq = ctx.sin(q);
        let fu = ctx.mul(u, sq);
        let f1 = ctx.add(fu, f);
        let ff = Matrix::column(vec![u, f1]);
        let eom = EquationsOfMotion {
            name: "general".into(),
            q: vec![q],
            u: vec![u],
            r: vec![f],
            params: vec![a, c],
            default_params: vec![1.0, 2.0],
            fr: Matrix::column(vec![]),
            frstar: Matrix::column(vec![]),
            mass_matrix: Matrix {
                rows: 1,
                cols: 1,
                data: vec![m11],
            },
            forcing: Matrix::column(vec![f1]),
            mass_matrix_full: mf,
            forcing_full: ff,
            energy: None,
            constraints: Default::default(),
            points: Vec::new(),
            frames: Vec::new(),
            outputs: Vec::new(),
            order_n: None,
        };
        let model = compile(&mut ctx, &eom).unwrap();
        assert!(model.function(FnKind::TotalEnergy).is_none());
        let (x, r, p) = ([0.7, -0.4], [0.3], [1.5, 0.8]);
        let m = model
            .eval(FnKind::MassMatrixFull, &x, &r, 0.0, &p, &[])
            .unwrap();
        let b = model
            .eval(FnKind::ForcingFull, &x, &r, 0.0, &p, &[])
            .unwrap();
        let xd = model.eval(FnKind::Rhs, &x, &r, 0.0, &p, &[]).unwrap();
        let det = m[0] * m[3] - m[1] * m[2];
        let want = [
            (m[3] * b[0] - m[1] * b[1]) / det,
            (m[0] * b[1] - m[2] * b[0]) / det,
        ];
        for (g, w) in xd.iter().zip(want) {
            assert!(
                (g - w).abs() < 1e-14,
                "coupled = {coupled}: {xd:?} vs {want:?}"
            );
        }
        let src = pydy_codegen::emit(&model, &Default::default()).unwrap();
        assert!(!src.contains("total_energy"));
    }
}
