//! The scheduled interpreter (`ir::Tape`) computes exactly what the plain interpreter
//! (`ir::interpret_into`, one instruction after the other in program order) computes: for
//! every function of every shipped model (`models/*.toml`) at random inputs, every output
//! entry is equal bit for bit. The tape only reorders independent instructions, each still
//! one IEEE operation on the same operands, so any difference (even one ulp) is a bug, and
//! the check is exact. Programs with n-ary instructions are not scheduled and still run.

use pydy_codegen::CompiledModel;
use pydy_codegen::compile;
use pydy_codegen::expr::{Context, Matrix};
use pydy_codegen::ir::{Args, Lowering, Signature, Tape, interpret_into};
use pydy_codegen::model::Model;
use std::path::Path;

/// xorshift64*: deterministic, dependency-free.
struct Rng(u64);
impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| lo + (hi - lo) * self.unit()).collect()
    }
}

fn compiled(file: &Path) -> CompiledModel {
    let model = Model::from_file(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    let mut ctx = Context::new();
    let eom = model
        .derive(&mut ctx)
        .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    compile(&mut ctx, &eom).unwrap_or_else(|e| panic!("{}: {e}", file.display()))
}

#[test]
fn the_tape_equals_the_plain_interpreter_bit_for_bit_on_every_shipped_model() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() > 5, "the shipped models are found");
    let mut rng = Rng(0x7a9e_5eed);
    let (mut checked, mut insts, mut runs) = (0usize, 0usize, 0usize);
    for file in &files {
        let m = compiled(file);
        let s = m.sizes();
        for f in &m.functions {
            let out_len = f.program.outputs[0].data.len();
            let tape_runs = f.tape.runs().unwrap_or_else(|| {
                panic!("{}: {} is not scheduled", file.display(), f.kind.name())
            });
            insts += f.program.insts.len();
            runs += tape_runs;
            for _ in 0..3 {
                let x = rng.vec(s.nq + s.nu, -1.5, 1.5);
                let (r, p) = (rng.vec(s.nr, -1.0, 1.0), rng.vec(s.np, 0.5, 1.5));
                let v = rng.vec(s.nq + s.nu, -1.0, 1.0);
                let args = Args {
                    q: &x[..s.nq],
                    u: &x[s.nq..],
                    r: &r,
                    t: rng.unit(),
                    p: &p,
                    v: &v,
                };
                let (mut want, mut got) = (vec![0.0; out_len], vec![f64::NAN; out_len]);
                interpret_into(&f.program, &args, &mut Vec::new(), &mut want);
                // A register file dirty from another program: every register is written.
                let mut scratch = vec![f64::NAN; 7];
                f.tape.run_into(&f.program, &args, &mut scratch, &mut got);
                for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                    assert_eq!(
                        g.to_bits(),
                        w.to_bits(),
                        "{} {} entry {k}: tape {g:e} vs interpreter {w:e}",
                        file.display(),
                        f.kind.name()
                    );
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "{checked} evaluations compared");
    // The point of the tape: far fewer dispatches than instructions.
    assert!(runs * 3 < insts, "{runs} runs for {insts} instructions");
}

/// A program still holding n-ary sums and products (as lowered) is not scheduled, and the
/// tape runs it by the plain interpreter.
#[test]
fn an_nary_program_runs_unscheduled() {
    let mut ctx = Context::new();
    let q = ctx.dynamic_symbol("q").unwrap();
    let p = ctx.symbol("p").unwrap();
    let s = ctx.sin(q);
    let prod = ctx.product([s, p, q]);
    let e = ctx.sum([prod, p, q]);
    let sig = Signature::new(&[q], &[], &[], &[p], &[]);
    let mut l = Lowering::new(&ctx, &sig);
    let out = l.matrix(&Matrix::column(vec![e]), "e").unwrap();
    let prog = l.finish(vec![out]);
    let tape = Tape::new(&prog);
    assert_eq!(tape.runs(), None);
    let args = Args {
        q: &[0.3],
        p: &[1.7],
        ..Args::default()
    };
    let (mut got, mut want) = ([0.0], [0.0]);
    tape.run_into(&prog, &args, &mut Vec::new(), &mut got);
    interpret_into(&prog, &args, &mut Vec::new(), &mut want);
    assert_eq!(got[0].to_bits(), want[0].to_bits());
    // And it is the value (a few roundings apart in whatever order the sum is taken).
    let exact = 0.3f64.sin() * 1.7 * 0.3 + 1.7 + 0.3;
    assert!(
        (got[0] - exact).abs() < 1e-15 * exact,
        "{} vs {exact}",
        got[0]
    );
}
