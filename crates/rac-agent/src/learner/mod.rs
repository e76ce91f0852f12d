//! What both learners share. The state and the update: [`state`] (the one training state),
//! [`rac`] (the learner: its update's halves run in the configured order and guarded, then the
//! steps), `halves` and `steps` (an update's two halves and its Adam/Polyak steps),
//! [`losses`] (the losses every learner calls), [`temperature`] (lambda, fixed or learned),
//! [`threads`] (two halves side by side), [`guard`] (the device path's divergence check).
//! The seams: [`agent`] (the `Agent` trait a training loop drives), [`config`] (the learner's
//! settings), [`update`] (the minibatch, the metrics, the error), [`diagnostics`] (what an
//! update can measure), [`checkpoint`] (one file per part of the state).

pub mod agent;
pub mod checkpoint;
pub mod config;
pub mod diagnostics;
pub mod guard;
pub(crate) mod halves;
pub mod losses;
pub mod rac;
pub mod state;
pub(crate) mod steps;
pub mod temperature;
pub mod threads;
pub mod update;
