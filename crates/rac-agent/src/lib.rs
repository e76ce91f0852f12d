//! rac-agent: the building blocks of RAC, the regularized actor-critic of Li, Yang and Zhang
//! (NeurIPS 2019), Section 4 / Algorithm 1, on Burn (the backend is a run-time `Device`).
//!
//! - [`mlp`]: the MLP used by actors and critics, [`encoder`]: the CNNs of grid and image
//!   observations.
//! - [`continuous`] and [`discrete`] have the same shape: `actor` (the tanh-Gaussian actor; the
//!   softmax x ReLU head), `critic` (twin Q networks), `losses` (the critic target and the policy
//!   loss as pure functions of tensors) and, in the module itself, the learner (Algorithm 1);
//!   [`losses`] holds what both share (the discount, the twin-critic loss).
//! - [`stacked`]: K MLPs of one shape as `[K, in, out]` weights (a population's networks);
//!   [`population`]: K continuous learners in one batched update on them.
//! - [`polyak`]: Polyak averaging of target networks.
//! - [`optimizer`]: the learners' Adam, placed by [`config::Placement`]: [`adam`] fused into
//!   one host pass per parameter, or [`adam_device`] as device tensor ops; [`guard`]: the
//!   device path's periodic divergence check.
//!
//! - [`rac`]: what both learners share (state, the order of an update), [`threads`]: its two
//!   halves side by side.
//! - [`agent`]: the [`agent::Agent`] trait a training loop drives (act, update, save, load).
//! - [`temperature`]: lambda, fixed or learned; [`checkpoint`]: saving and loading the learners'
//!   state; [`config`] and [`update`]: the hyperparameters, the minibatch, the metrics and the
//!   error both share; [`diagnostics`]: what an update can measure to diagnose a learner
//!   (entropy, the critics' spread and disagreement, the TD error, gradient norms); [`init`]:
//!   seeded network initialization, safe across threads.

#![warn(missing_docs)]

pub mod adam;
pub mod adam_device;
pub mod agent;
pub mod checkpoint;
pub mod config;
pub mod continuous;
pub mod diagnostics;
pub mod discrete;
pub mod encoder;
pub mod finite_params;
pub mod guard;
mod halves;
pub mod init;
pub mod losses;
pub mod mlp;
pub mod optimizer;
pub mod polyak;
pub mod population;
pub mod rac;
pub mod stacked;
pub mod state;
mod steps;
pub mod temperature;
pub mod threads;
pub mod update;
