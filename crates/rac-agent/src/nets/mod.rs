//! The networks' parts: [`mlp`] (the MLP of actors and critics), [`encoder`] (the CNNs of grid
//! and image observations), [`init`] (seeded initialization, safe across threads),
//! [`finite_params`] (whether a module's parameters are all finite) and [`stacked`] (K MLPs of
//! one shape as `[K, in, out]` weights, a population's networks).

pub mod encoder;
pub mod finite_params;
pub mod init;
pub mod mlp;
pub mod stacked;
