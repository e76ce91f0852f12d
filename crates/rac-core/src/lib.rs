//! # rac-core
//!
//! The mathematics of *A Regularized Approach to Sparse Optimal Policy in Reinforcement Learning*
//! (Li, Yang and Zhang, NeurIPS 2019), with no I/O:
//!
//! - [`regularizer`]: policy regularizers `phi(x)` (Section 3.1) with a scalar `f64` face and a
//!   differentiable Burn tensor face, the combinators of Propositions 1 and 2, a spec-string
//!   parser, and a numerical check of Assumptions 1 and 2;
//! - [`greedy`]: the regularized greedy step of Theorem 1 / Lemma 1 (closed forms and one exact
//!   generic solver);
//! - [`tabular`]: tabular regularized MDPs, exact policy evaluation, regularized value iteration
//!   and regularized policy iteration (Appendix F).

#![warn(missing_docs)]

pub mod greedy;
pub mod regularizer;
pub mod tabular;

pub use greedy::{greedy_step, greedy_step_batch, GreedyError, GreedyStep};
pub use regularizer::{
    parse_spec, validate, DensityExtension, DensityPhi, Regularizer, RegularizerExt,
    SharedRegularizer,
};

/// Re-export of the tensor types used by the tensor faces, so users need not depend on burn
/// directly.
pub use burn::tensor::{Device, Tensor};
