//! Is each set `ang_vel` the rate of its frame's orientation? (`docs/model-format.md`,
//! `ang_vel`: the set angular velocity is the frame's angular velocity everywhere, the
//! orientation gives only the direction cosines; where they differ, the tool says so.)
//!
//! For a frame `F` with `ang_vel = ω` relative to `R`, the difference
//! `δ = ω − ᴿω_F(orientation)` is taken in `F`'s basis with the solved rates `q̇` in place of
//! the `q'` the orientation's rate is written in. It is zero symbolically when the kinematic
//! equations give each rate alone (`q̇ᵢ = …`, the seed's `q' − u`); otherwise it is evaluated
//! at [`super::check::TRIALS`] random states, with `q̇` from `k_q̇ q̇ = −(k_u u + f_k)`
//! solved numerically there, and with the parameters drawn around their values (so that a
//! rate that agrees only at the defaults counts as different: the generated code takes
//! parameters at run time). `|δᵢ| ≤ 10⁻⁹ (1 + |ω| + |ω_orientation|)` is agreement: the
//! rounding of a few dozen operations on O(1) values is ~10⁻¹⁴.

use super::check::{Rng, random_states};
use super::error::{line_column, quote};
use super::lower::Built;
use super::source::Src;
use crate::expr::hash::FxHashMap;
use crate::expr::{Context, Evaluator, ExprId};
use std::fmt;

/// Something a model file says that is valid but probably not meant. `Display` gives one
/// line, `FILE:LINE:COLUMN: warning: …`.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ModelWarning {
    /// `frames[index]` (named `frame`) sets an `ang_vel` that is not the rate of its
    /// orientation. SymPy's meaning is kept: the set angular velocity in every derivative
    /// and velocity, the orientation for the direction cosines.
    AngVelNotOrientationRate {
        /// The file name as given.
        path: String,
        /// 1-based line of the `ang_vel` string.
        line: usize,
        /// 1-based column of the `ang_vel` string.
        column: usize,
        /// The frame's index in `[[frames]]`.
        index: usize,
        /// The frame's name.
        frame: String,
    },
}

impl fmt::Display for ModelWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelWarning::AngVelNotOrientationRate {
                path,
                line,
                column,
                index,
                frame,
            } => write!(
                f,
                "{}:{line}:{column}: warning: frames[{index}] {}: the set ang_vel is not the \
                 rate of the frame's orientation; SymPy's meaning is used (the set angular \
                 velocity in every derivative, velocity and acceleration, the orientation \
                 for the direction cosines)",
                super::error::sanitize(path),
                quote(frame)
            ),
        }
    }
}

/// How one set `ang_vel` compares with its orientation's rate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Agreement {
    /// Equal (symbolically, or at every random state).
    Same,
    /// Different at some random state.
    Differs,
    /// Nothing to compare: the frame and its reference are in different orientation trees
    /// (a wheel known only by its angular velocity). No part of a vector is ever moved
    /// between such frames, so the derivation's frames do not depend on it.
    NotApplicable,
    /// No random state could be evaluated.
    Unknown,
}

/// The warnings of `b`, and whether every set rate is known to be its orientation's (then
/// the two-point theorem may use the cheaper frames: `World::set_rates_consistent`).
pub(super) fn check_rates(
    ctx: &mut Context,
    src: &Src<'_>,
    b: &mut Built,
    names: &[String],
    params: &[f64],
) -> (Vec<ModelWarning>, bool) {
    let mut warnings = Vec::new();
    let mut consistent = true;
    if b.set_ang_vels.is_empty() {
        return (warnings, true);
    }
    let kin = Kinematics::new(ctx, b);
    // Parameters drawn around their values: ×(1 ± 0.3) ± 0.1.
    let mut rng = Rng(0xD1B5_4A32_D192_ED03);
    let varied: Vec<f64> = params
        .iter()
        .map(|&p| p * (1.0 + 0.3 * rng.next()) + 0.1 * rng.next())
        .collect();
    let states = random_states(ctx, b, &varied);
    let sets: Vec<_> = b
        .set_ang_vels
        .iter()
        .map(|s| {
            (
                s.index,
                s.frame,
                s.reference,
                s.span.clone(),
                s.omega.clone(),
            )
        })
        .collect();
    for (index, frame, reference, span, omega) in sets {
        let a = agreement(ctx, b, &kin, &states, frame, reference, &omega);
        match a {
            Agreement::Same | Agreement::NotApplicable => {}
            Agreement::Unknown => consistent = false,
            Agreement::Differs => {
                consistent = false;
                let (line, column) = line_column(src.text, span.start);
                warnings.push(ModelWarning::AngVelNotOrientationRate {
                    path: src.path.to_string(),
                    line,
                    column,
                    index,
                    frame: names.get(index).cloned().unwrap_or_default(),
                });
            }
        }
    }
    (warnings, consistent)
}

/// The kinematic equations as `k_q̇` (rows of `(column, entry)`) and `k_u u + f_k`, and the
/// symbolic solution of the rows that give one rate alone.
struct Kinematics {
    qd: Vec<ExprId>,
    k: Vec<Vec<(usize, ExprId)>>,
    rest: Vec<ExprId>,
    single: FxHashMap<ExprId, ExprId>,
}

impl Kinematics {
    fn new(ctx: &mut Context, b: &Built) -> Kinematics {
        let qd: Vec<ExprId> = b.q.iter().map(|&q| ctx.diff_t(q)).collect();
        let zero: FxHashMap<ExprId, ExprId> = qd.iter().map(|&v| (v, ctx.zero())).collect();
        let rest = ctx.subs_many(&b.kd, &zero);
        let mut k = Vec::with_capacity(b.kd.len());
        let mut single = FxHashMap::default();
        for (i, &e) in b.kd.iter().enumerate() {
            let mut row = Vec::new();
            for (j, &v) in qd.iter().enumerate() {
                // The form check has run: every equation is linear in the rates.
                if let Ok(d) = ctx.diff(e, v)
                    && !ctx.is_zero(d)
                {
                    row.push((j, d));
                }
            }
            if let [(j, c)] = row[..] {
                let n = ctx.neg(rest[i]);
                single.insert(qd[j], ctx.div(n, c));
            }
            k.push(row);
        }
        Kinematics {
            qd,
            k,
            rest,
            single,
        }
    }

    /// Set the solved rates in `ev` (false when `k_q̇` is singular or not finite there).
    fn set_rates(&self, ctx: &Context, ev: &mut Evaluator) -> bool {
        let n = self.qd.len();
        let value = |e: ExprId| ev.eval(ctx, &[e]).map_or(f64::NAN, |v| v[0]);
        let mut a = vec![vec![0.0; n + 1]; n];
        for (i, row) in self.k.iter().enumerate() {
            for &(j, e) in row {
                a[i][j] = value(e);
            }
            a[i][n] = -value(self.rest[i]);
        }
        let Some(x) = solve_dense(a) else {
            return false;
        };
        for (&v, &x) in self.qd.iter().zip(&x) {
            ev.set(ctx, v, x);
        }
        true
    }
}

/// Gaussian elimination with partial pivoting on the augmented `n × (n + 1)` matrix.
fn solve_dense(mut a: Vec<Vec<f64>>) -> Option<Vec<f64>> {
    let n = a.len();
    if a.iter().flatten().any(|x| !x.is_finite()) {
        return None;
    }
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-12 {
            return None;
        }
        a.swap(p, c);
        let pivot = a[c].clone();
        for row in a.iter_mut().skip(c + 1) {
            let f = row[c] / pivot[c];
            for (x, p) in row.iter_mut().zip(&pivot).skip(c) {
                *x -= f * p;
            }
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i][j] * x[j]).sum();
        x[i] = (a[i][n] - s) / a[i][i];
    }
    Some(x)
}

fn agreement(
    ctx: &mut Context,
    b: &mut Built,
    kin: &Kinematics,
    states: &[Evaluator],
    frame: crate::mechanics::FrameId,
    reference: crate::mechanics::FrameId,
    omega: &crate::mechanics::Vector,
) -> Agreement {
    let Some(own) = b.world.orientation_rate(ctx, frame, reference) else {
        return Agreement::NotApplicable;
    };
    let delta = omega.sub(ctx, &own);
    let (Ok(d), Ok(w1), Ok(w2)) = (
        b.world.express(ctx, &delta, frame),
        b.world.express(ctx, omega, frame),
        b.world.express(ctx, &own, frame),
    ) else {
        return Agreement::NotApplicable;
    };
    let d = d.map(|e| ctx.subs(e, &kin.single));
    if d.iter().all(|&e| ctx.is_zero(e)) {
        return Agreement::Same;
    }
    let mut evaluated = 0;
    for ev in states {
        let mut ev = ev.clone();
        if !kin.set_rates(ctx, &mut ev) {
            continue;
        }
        let Ok(v) = ev.eval(ctx, &[d, w1, w2].concat()) else {
            continue;
        };
        if v.iter().any(|x| !x.is_finite()) {
            continue;
        }
        let norm = |s: &[f64]| s.iter().map(|x| x * x).sum::<f64>().sqrt();
        let tol = 1e-9 * (1.0 + norm(&v[3..6]) + norm(&v[6..9]));
        if v[..3].iter().any(|x| x.abs() > tol) {
            return Agreement::Differs;
        }
        evaluated += 1;
    }
    if evaluated == 0 {
        Agreement::Unknown
    } else {
        Agreement::Same
    }
}
