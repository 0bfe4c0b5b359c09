//! The dense linear solves of `rhs` (`M_full ẋ = F_full`), beside the IR rather than in it:
//! [`ldlt`] writes `M = L D Lᵀ` into a program as IR instructions (small models), while
//! [`ldlt_kernel`] (symmetric positive definite `M`) and [`lu`] (`P A = L U`, partial
//! pivoting: constrained models) are numeric loops that the emitter copies into generated
//! code and the interpreter calls, the same source for both.

pub(crate) mod ldlt;
pub(crate) mod ldlt_kernel;
pub(crate) mod lu;
