//! The optimizers' steps: [`optimizer`] (the learners' Adam, placed by
//! [`crate::learner::config::Placement`]: [`adam`] fused into one host pass per parameter, or
//! [`adam_device`] as device tensor ops) and [`polyak`] (Polyak averaging of target networks).

pub mod adam;
pub mod adam_device;
pub mod optimizer;
pub mod polyak;
