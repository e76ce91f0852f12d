//! rac-agent: the building blocks of RAC, the regularized actor-critic of Li, Yang and Zhang
//! (NeurIPS 2019), Section 4 / Algorithm 1, on Burn (the backend is a run-time `Device`).
//!
//! - [`mlp`]: the MLP used by actors and critics.
//! - [`actor`]: the tanh-Gaussian reparameterized actor for continuous actions.
//! - [`critic`]: twin Q networks (the caller takes the min).
//! - [`losses`]: the critic target and the two losses as pure functions of tensors.
//! - [`polyak`]: Polyak averaging of target networks.
//! - [`adam`]: Adam fused into one host pass per parameter.
//!
//! - [`rac`]: what both learners share (state, the order of an update), [`threads`]: its two
//!   halves side by side.
//! - [`continuous`] and [`discrete`]: the learners (Algorithm 1), [`temperature`]: lambda,
//!   fixed or learned, [`checkpoint`]: saving and loading their state; [`config`] and [`update`]:
//!   the hyperparameters, the minibatch and the metrics both share.

#![warn(missing_docs)]

pub mod actor;
pub mod adam;
pub mod checkpoint;
pub mod config;
pub mod continuous;
pub mod critic;
pub mod discrete;
pub mod encoder;
pub mod finite_params;
pub mod losses;
pub mod mlp;
pub mod polyak;
pub mod rac;
pub mod temperature;
pub mod threads;
pub mod update;
