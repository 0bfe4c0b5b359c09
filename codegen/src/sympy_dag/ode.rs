//! PyDy's three forms of the equations of motion as [`EquationsOfMotion`].
//!
//! `pydy.codegen.ode_function_generators.ODEFunctionGenerator` takes one of
//! ```text
//!     [1] ẋ = F(x, t, r, p)
//!     [2] M(x, p) ẋ = F(x, t, r, p)                      (full mass matrix, nx × nx)
//!     [3] M(q, p) u̇ = F(q, u, t, r, p),  q̇ = G(q, u, t, r, p)   (minimal mass matrix, nu × nu)
//! ```
//! with `x = [q; u]`. All three are `M_full ẋ = F_full` of the contract: \[1\] with
//! `M_full = I`, \[2\] as given, \[3\] with `M_full = diag(I, M)` and `F_full = [G; F]`. The
//! contract's `mass_matrix` and `forcing` are the lower-right `nu × nu` block and the last
//! `nu` rows of the full forms (in form \[3\] exactly `M` and `F`).
//! The atoms are named by role (`q0…`, `u0…`, `r0…`, `p0…`): the SymPy names stay in Python,
//! so any SymPy name (`m_{1}`, `θ`) works.

use super::DagError;
use crate::expr::{Context, ExprId, Matrix};
use crate::mechanics::{Constraints, EquationsOfMotion};

/// The model's atoms: coordinates, speeds, specifieds (inputs) and constants.
#[derive(Clone, Debug)]
pub struct Atoms {
    /// Coordinates `q` (dynamic symbols `q0…`).
    pub q: Vec<ExprId>,
    /// Speeds `u` (`u0…`).
    pub u: Vec<ExprId>,
    /// Specifieds `r` (`r0…`).
    pub r: Vec<ExprId>,
    /// Constants `p` (constant symbols `p0…`).
    pub p: Vec<ExprId>,
}

impl Atoms {
    /// Fresh atoms for the given counts.
    pub fn new(
        ctx: &mut Context,
        nq: usize,
        nu: usize,
        nr: usize,
        np: usize,
    ) -> Result<Atoms, DagError> {
        let mut dynamic = |prefix: &str, n: usize| -> Result<Vec<ExprId>, DagError> {
            (0..n)
                .map(|i| Ok(ctx.dynamic_symbol(&format!("{prefix}{i}"))?))
                .collect()
        };
        let q = dynamic("q", nq)?;
        let u = dynamic("u", nu)?;
        let r = dynamic("r", nr)?;
        let p = (0..np)
            .map(|i| Ok(ctx.symbol(&format!("p{i}"))?))
            .collect::<Result<_, DagError>>()?;
        Ok(Atoms { q, u, r, p })
    }

    /// `[q; u; r; p; t]`: the atom of each binding index the Python side uses.
    pub fn binding_order(&self, ctx: &mut Context) -> Vec<ExprId> {
        let mut all: Vec<ExprId> = [&self.q, &self.u, &self.r, &self.p]
            .into_iter()
            .flatten()
            .copied()
            .collect();
        all.push(ctx.time());
        all
    }
}

/// The matrices of one of PyDy's forms (see the module docs): the form is \[3\] when `qdot` is
/// given, else \[2\] when `mass` is, else \[1\].
#[derive(Clone, Debug)]
pub struct Forms {
    /// PyDy's `right_hand_side`.
    pub rhs: Matrix,
    /// PyDy's `mass_matrix` (full or minimal).
    pub mass: Option<Matrix>,
    /// PyDy's `coordinate_derivatives`.
    pub qdot: Option<Matrix>,
}

fn expect(what: &str, m: &Matrix, rows: usize, cols: usize) -> Result<(), DagError> {
    if m.rows == rows && m.cols == cols && m.data.len() == rows * cols {
        return Ok(());
    }
    Err(DagError::Shape(format!(
        "{what} has shape ({}, {}), expected ({rows}, {cols})",
        m.rows, m.cols
    )))
}

fn square(what: &str, m: &Matrix) -> Result<(), DagError> {
    match m.rows == m.cols {
        true => Ok(()),
        false => Err(DagError::Shape(format!(
            "{what} must be square, got shape ({}, {})",
            m.rows, m.cols
        ))),
    }
}

/// `[[a, 0], [0, b]]`.
fn block_diag(ctx: &Context, a: &Matrix, b: &Matrix) -> Matrix {
    let n = a.rows + b.rows;
    let mut m = Matrix::zeros(ctx, n, n);
    for i in 0..a.rows {
        for j in 0..a.cols {
            m.data[i * n + j] = a.get(i, j);
        }
    }
    for i in 0..b.rows {
        for j in 0..b.cols {
            m.data[(a.rows + i) * n + a.cols + j] = b.get(i, j);
        }
    }
    m
}

fn identity(ctx: &Context, n: usize) -> Matrix {
    let mut m = Matrix::zeros(ctx, n, n);
    for i in 0..n {
        m.data[i * n + i] = ctx.one();
    }
    m
}

/// The equations of motion of `forms` over `atoms`, after PyDy's consistency checks (as
/// [`DagError::Shape`] errors naming the matrix and its shape).
pub fn equations(
    ctx: &mut Context,
    name: &str,
    atoms: &Atoms,
    forms: &Forms,
) -> Result<EquationsOfMotion, DagError> {
    let (nq, nu) = (atoms.q.len(), atoms.u.len());
    let nx = nq + nu;
    let (mass_full, forcing_full) = match (&forms.mass, &forms.qdot) {
        (Some(m), Some(g)) => {
            square("the mass matrix", m)?;
            expect("the mass matrix (minimal form)", m, nu, nu)?;
            expect("the right-hand side (minimal form)", &forms.rhs, nu, 1)?;
            expect("the coordinate derivatives", g, nq, 1)?;
            let data = g.data.iter().chain(&forms.rhs.data).copied().collect();
            (block_diag(ctx, &identity(ctx, nq), m), Matrix::column(data))
        }
        (None, Some(_)) => {
            return Err(DagError::Shape(
                "coordinate derivatives need a (minimal) mass matrix".into(),
            ));
        }
        (Some(m), None) => {
            square("the mass matrix", m)?;
            expect("the mass matrix (full form)", m, nx, nx)?;
            expect("the right-hand side (full form)", &forms.rhs, nx, 1)?;
            (m.clone(), forms.rhs.clone())
        }
        (None, None) => {
            expect("the right-hand side", &forms.rhs, nx, 1)?;
            (identity(ctx, nx), forms.rhs.clone())
        }
    };
    let mass_matrix = Matrix {
        rows: nu,
        cols: nu,
        data: (nq..nx)
            .flat_map(|i| (nq..nx).map(move |j| (i, j)))
            .map(|(i, j)| mass_full.get(i, j))
            .collect(),
    };
    let forcing = Matrix::column(forcing_full.data[nq..].to_vec());
    Ok(EquationsOfMotion {
        name: name.to_string(),
        q: atoms.q.clone(),
        u: atoms.u.clone(),
        r: atoms.r.clone(),
        params: atoms.p.clone(),
        default_params: vec![0.0; atoms.p.len()],
        // Not known from PyDy's forms (only Kane's method has them); nothing compiled
        // reads them.
        fr: Matrix::zeros(ctx, nu, 1),
        frstar: Matrix::zeros(ctx, nu, 1),
        mass_matrix,
        forcing,
        mass_matrix_full: mass_full,
        forcing_full,
        energy: None,
        constraints: Constraints::default(),
        points: Vec::new(),
        frames: Vec::new(),
        outputs: Vec::new(),
    })
}
