//! rac-agent: the building blocks of RAC, the regularized actor-critic of Li, Yang and Zhang
//! (NeurIPS 2019), Section 4 / Algorithm 1, on Burn (the backend is a run-time `Device`). Its
//! rooms, by role:
//!
//! - [`continuous`] and [`discrete`], the two learners, have the same shape: `actor` (the
//!   tanh-Gaussian actor; the softmax x ReLU head), `critic` (twin Q networks), `losses` (the
//!   learner's target and policy loss as pure functions of tensors) and, in the module itself,
//!   the learner and its whole update in order (Algorithm 1, equations beside the lines).
//! - [`learner`]: what both learners share: the training state ([`learner::state`]), the run of
//!   an update's halves and steps ([`learner::rac`]), the shared losses ([`learner::losses`]),
//!   lambda ([`learner::temperature`]), the [`learner::agent::Agent`] trait a training loop
//!   drives, checkpoints, settings ([`learner::config`]), metrics and diagnostics, the device
//!   path's divergence guard.
//! - [`nets`]: the networks' parts: the MLP, the CNN encoders, seeded initialization, the
//!   finiteness check of parameters, K MLPs stacked as one.
//! - [`optim`]: Adam (fused on the host, or as device tensor ops, placed by
//!   [`learner::config::Placement`]) and Polyak averaging.
//! - [`replay`]: the replay buffer (host, or with a copy of its rows on the learner's device)
//!   behind one trait, with the row formats the learners read, and its checkpoint file.
//! - [`batched`]: K continuous learners batched into one update on stacked networks (a
//!   stacked population, rac-train's `--stacked`; by default its populations keep K separate
//!   learners on threads, faster on the CPU backends).

#![warn(missing_docs)]

pub mod batched;
pub mod continuous;
pub mod discrete;
pub mod learner;
pub mod nets;
pub mod optim;
pub mod replay;
