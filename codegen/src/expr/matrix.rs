//! A dense matrix of expressions, row-major.

use super::{Context, ExprError, ExprId};

/// `rows × cols` expressions; entry `(i, j)` is `data[i * cols + j]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Matrix {
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// Entries, row-major.
    pub data: Vec<ExprId>,
}

impl Matrix {
    /// The `rows × cols` zero matrix.
    pub fn zeros(ctx: &Context, rows: usize, cols: usize) -> Matrix {
        Matrix {
            rows,
            cols,
            data: vec![ctx.zero(); rows * cols],
        }
    }

    /// A column vector.
    pub fn column(data: Vec<ExprId>) -> Matrix {
        Matrix {
            rows: data.len(),
            cols: 1,
            data,
        }
    }

    /// Entry `(i, j)`.
    pub fn get(&self, i: usize, j: usize) -> ExprId {
        self.data[i * self.cols + j]
    }

    /// Set entry `(i, j)`.
    pub fn set(&mut self, i: usize, j: usize, e: ExprId) {
        self.data[i * self.cols + j] = e;
    }

    /// The Jacobian `∂self/∂vars` of a column vector: `rows × vars.len()`, entry `(i, j)` =
    /// `∂selfᵢ/∂varsⱼ`. Memoized differentiation; each entry is one DAG node.
    pub fn jacobian(&self, ctx: &mut Context, vars: &[ExprId]) -> Result<Matrix, ExprError> {
        let n = self.data.len();
        let mut out = Matrix::zeros(ctx, n, vars.len());
        for (i, &e) in self.data.iter().enumerate() {
            for (j, &v) in vars.iter().enumerate() {
                let d = ctx.diff(e, v)?;
                out.set(i, j, d);
            }
        }
        ctx.check()?;
        Ok(out)
    }
}
