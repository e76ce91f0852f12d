//! What a run writes as it goes: [`csv`] (`eval.csv`, `metrics.csv`, `perf.csv`), [`events`]
//! and [`event_files`] (TensorBoard event files, written and read), [`logger`] (every scalar to
//! both), [`finished`] (`finished.json`, why a run ended) and [`q_bias`] (the critics'
//! overestimation against Monte Carlo returns).

pub(crate) mod csv;
pub mod event_files;
pub mod events;
pub(crate) mod finished;
pub(crate) mod logger;
pub(crate) mod q_bias;
