//! `NormalizeObservation`: observations standardized by running statistics (Gymnasium's
//! `NormalizeObservation` and its `RunningMeanStd`).

use crate::env::{Action, Env, EnvError, EnvState, Info, Obs, Step};
use crate::spaces::{BoxSpace, DType, Space};
use serde::{Deserialize, Serialize};

/// The count `RunningMeanStd` starts with (Gymnasium's `RunningMeanStd(epsilon=1e-4)`), standing
/// for a prior pseudo-sample with mean 0 and variance 1.
pub const RMS_INITIAL_COUNT: f64 = 1e-4;

/// Added to the variance before the square root in the normalization (Gymnasium's
/// `NormalizeObservation(epsilon=1e-8)`).
pub const NORMALIZE_EPSILON: f64 = 1e-8;

/// Per-coordinate running mean and (population) variance, merged batch by batch with the parallel
/// algorithm of Chan, Golub & LeVeque (1979), as Gymnasium's and SB3's `RunningMeanStd`:
///
/// ```text
/// delta = batch_mean - mean,   n = count + batch_count
/// mean' = mean + delta * batch_count / n
/// var'  = (var * count + batch_var * batch_count + delta^2 * count * batch_count / n) / n
/// count' = n
/// ```
///
/// It starts at mean 0, variance 1 and count [`RMS_INITIAL_COUNT`]. Serializable, so a checkpoint
/// can save and restore it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunningMeanStd {
    /// Running mean, per coordinate.
    pub mean: Vec<f64>,
    /// Running population variance, per coordinate.
    pub var: Vec<f64>,
    /// Number of samples merged (from [`RMS_INITIAL_COUNT`]).
    pub count: f64,
}

impl RunningMeanStd {
    /// Mean 0, variance 1, count [`RMS_INITIAL_COUNT`] in each of `dim` coordinates.
    pub fn new(dim: usize) -> Self {
        RunningMeanStd {
            mean: vec![0.0; dim],
            var: vec![1.0; dim],
            count: RMS_INITIAL_COUNT,
        }
    }

    /// The number of coordinates.
    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// Merges one sample (a batch of one: its mean is `x`, its variance 0).
    pub fn update(&mut self, x: &[f64]) {
        let zeros = vec![0.0; x.len()];
        self.update_from_moments(x, &zeros, 1.0);
    }

    /// Merges a batch given by its per-coordinate mean and population variance and its size
    /// (Chan et al.'s parallel update, see the type's doc).
    pub fn update_from_moments(&mut self, batch_mean: &[f64], batch_var: &[f64], batch_count: f64) {
        let total = self.count + batch_count;
        let batch = batch_mean.iter().zip(batch_var);
        for ((m, v), (&bm, &bv)) in self.mean.iter_mut().zip(self.var.iter_mut()).zip(batch) {
            let delta = bm - *m;
            let m2 = *v * self.count
                + bv * batch_count
                + delta * delta * self.count * batch_count / total;
            *m += delta * batch_count / total;
            *v = m2 / total;
        }
        self.count = total;
    }

    /// `(x - mean) / sqrt(var + epsilon)`, coordinate by coordinate.
    pub fn normalize(&self, x: &[f64], epsilon: f64) -> Vec<f64> {
        x.iter()
            .zip(self.mean.iter().zip(&self.var))
            .map(|(&x, (&m, &v))| (x - m) / (v + epsilon).sqrt())
            .collect()
    }

    /// Whether the statistics are usable: `mean` and `var` of the same length, finite, variances
    /// non-negative, count positive and finite.
    fn check(&self, dim: usize) -> Result<(), String> {
        if self.mean.len() != dim || self.var.len() != dim {
            return Err(format!(
                "expected mean and var of length {dim} (the observation size), got {} and {}",
                self.mean.len(),
                self.var.len()
            ));
        }
        if !self.mean.iter().all(|m| m.is_finite())
            || !self.var.iter().all(|v| v.is_finite() && *v >= 0.0)
        {
            return Err("mean must be finite and var finite and non-negative".into());
        }
        if !(self.count.is_finite() && self.count > 0.0) {
            return Err(format!(
                "count must be positive and finite, got {}",
                self.count
            ));
        }
        Ok(())
    }
}

/// Standardizes each observation coordinate with running statistics, as Gymnasium's
/// `NormalizeObservation`: every observation the env returns (from `reset` and `step`) first
/// updates the [`RunningMeanStd`] (unless frozen with [`set_update(false)`](Self::set_update)),
/// then is returned as
///
/// `obs_out = (obs - mean) / sqrt(var + 1e-8)`.
///
/// An `info.final_obs` (set by a same-step `AutoReset` inside this wrapper) is normalized with the
/// same statistics but does not update them, as SB3's `VecNormalize` does with
/// `terminal_observation`; so `obs` and `final_obs` of one step share one normalization. The
/// observation returned by `set_state` is normalized without updating, too.
///
/// `observation_space()` is the unbounded `Float64` box of the inner shape (`[1]` for a
/// `Discrete` inner space).
#[derive(Debug, Clone)]
pub struct NormalizeObservation<E: Env> {
    env: E,
    space: Space,
    rms: RunningMeanStd,
    update: bool,
}

impl<E: Env> NormalizeObservation<E> {
    /// Wraps `env`, with fresh statistics, updating.
    pub fn new(env: E) -> Self {
        let shape = match env.observation_space() {
            Space::Box(b) => b.shape.clone(),
            Space::Discrete { .. } => vec![1],
        };
        let space = Space::Box(BoxSpace::uniform(
            f64::NEG_INFINITY,
            f64::INFINITY,
            &shape,
            DType::Float64,
        ));
        let rms = RunningMeanStd::new(space.flat_dim());
        NormalizeObservation {
            env,
            space,
            rms,
            update: true,
        }
    }

    /// Turns the update of the statistics on (training, the default) or off (evaluation: the
    /// statistics are frozen and only applied).
    pub fn set_update(&mut self, update: bool) {
        self.update = update;
    }
    /// Whether observations update the statistics.
    pub fn is_updating(&self) -> bool {
        self.update
    }

    /// The running statistics (to save in a checkpoint).
    pub fn stats(&self) -> &RunningMeanStd {
        &self.rms
    }
    /// Restores saved statistics; an error if their size does not match the observation size or
    /// they are not finite (variances non-negative, count positive).
    pub fn set_stats(&mut self, stats: RunningMeanStd) -> Result<(), EnvError> {
        stats
            .check(self.space.flat_dim())
            .map_err(|reason| EnvError::InvalidState {
                env: self.env.id().to_string(),
                reason: format!("observation statistics: {reason}"),
            })?;
        self.rms = stats;
        Ok(())
    }
    /// The running mean.
    pub fn mean(&self) -> &[f64] {
        &self.rms.mean
    }
    /// The running variance.
    pub fn var(&self) -> &[f64] {
        &self.rms.var
    }
    /// The running sample count.
    pub fn count(&self) -> f64 {
        self.rms.count
    }

    /// Normalizes `obs` with the current statistics, without updating them.
    pub fn normalize(&self, obs: &[f64]) -> Obs {
        self.rms.normalize(obs, NORMALIZE_EPSILON)
    }

    inner_accessors!();

    fn observe(&mut self, obs: &[f64]) -> Obs {
        if self.update {
            self.rms.update(obs);
        }
        self.normalize(obs)
    }
}

impl<E: Env> Env for NormalizeObservation<E> {
    forward_env!(id, action_space, max_episode_steps, reports_episodes);
    /// The unbounded `Float64` box of the inner shape.
    fn observation_space(&self) -> &Space {
        &self.space
    }
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        let (obs, info) = self.env.reset(seed);
        (self.observe(&obs), info)
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        let mut step = self.env.step(action)?;
        step.obs = self.observe(&step.obs);
        if let Some(final_obs) = step.info.final_obs.take() {
            step.info.final_obs = Some(self.normalize(&final_obs));
        }
        Ok(step)
    }
    fn set_state(&mut self, state: &EnvState) -> Result<Obs, EnvError> {
        let obs = self.env.set_state(state)?;
        Ok(self.normalize(&obs))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrappers::test_env::CounterEnv;
    use crate::wrappers::AutoReset;

    const TOL: f64 = 1e-9;

    fn act() -> Action {
        Action::Continuous(vec![0.0, 0.0])
    }

    /// The statistics of `samples` pooled with the prior pseudo-sample (mean 0, variance 1,
    /// weight `RMS_INITIAL_COUNT`), computed directly in two passes.
    fn direct(samples: &[Obs]) -> (Vec<f64>, Vec<f64>) {
        let dim = samples[0].len();
        let n = samples.len() as f64 + RMS_INITIAL_COUNT;
        let mean: Vec<f64> = (0..dim)
            .map(|j| samples.iter().map(|s| s[j]).sum::<f64>() / n)
            .collect();
        let var = (0..dim)
            .map(|j| {
                let m = mean[j];
                let data: f64 = samples.iter().map(|s| (s[j] - m).powi(2)).sum();
                (RMS_INITIAL_COUNT * (1.0 + m * m) + data) / n
            })
            .collect();
        (mean, var)
    }

    /// The last of `samples`, normalized by hand: `(x - mean) / sqrt(var + 1e-8)`.
    fn expected(samples: &[Obs], mean: &[f64], var: &[f64]) -> Vec<f64> {
        let last = &samples[samples.len() - 1];
        last.iter()
            .zip(mean.iter().zip(var))
            .map(|(x, (m, v))| (x - m) / (v + 1e-8).sqrt())
            .collect()
    }

    fn assert_close(what: &str, got: &[f64], want: &[f64]) {
        assert_eq!(got.len(), want.len(), "{what}");
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            assert!(
                (g - w).abs() <= TOL,
                "{what}[{i}]: got {g}, want {w} (tol {TOL})"
            );
        }
    }

    #[test]
    fn running_stats_match_a_direct_computation() {
        let mut env = NormalizeObservation::new(CounterEnv::new(4));
        let mut raw = CounterEnv::new(4);
        let mut seen = Vec::new();
        for episode in 0..3u64 {
            let (obs, _) = env.reset(Some(episode));
            let (raw_obs, _) = raw.reset(Some(episode));
            seen.push(raw_obs);
            let (mean, var) = direct(&seen);
            assert_close("mean", env.mean(), &mean);
            assert_close("var", env.var(), &var);
            assert_close("reset obs", &obs, &expected(&seen, &mean, &var));
            for _ in 0..4 {
                let step = env.step(&act()).expect("valid action");
                seen.push(raw.step(&act()).expect("valid action").obs);
                let (mean, var) = direct(&seen);
                assert_close("mean", env.mean(), &mean);
                assert_close("var", env.var(), &var);
                assert_close("step obs", &step.obs, &expected(&seen, &mean, &var));
            }
        }
        assert!((env.count() - (15.0 + RMS_INITIAL_COUNT)).abs() <= TOL);
        let space = env
            .observation_space()
            .as_box()
            .map(|b| (b.shape.clone(), b.dtype, b.is_bounded()));
        assert_eq!(space, Some((vec![3], DType::Float64, false)));
    }

    #[test]
    fn frozen_stats_do_not_move_and_round_trip_through_serde() {
        let mut env = NormalizeObservation::new(CounterEnv::new(100));
        let mut raw = CounterEnv::new(100);
        env.reset(Some(3));
        raw.reset(Some(3));
        for _ in 0..5 {
            env.step(&act()).expect("valid action");
            raw.step(&act()).expect("valid action");
        }
        env.set_update(false);
        assert!(!env.is_updating());
        let frozen = env.stats().clone();
        let step = env.step(&act()).expect("valid action");
        let raw_obs = raw.step(&act()).expect("valid action").obs;
        assert_eq!(env.stats(), &frozen, "frozen statistics changed");
        assert_close(
            "frozen obs",
            &step.obs,
            &frozen.normalize(&raw_obs, NORMALIZE_EPSILON),
        );

        let json = serde_json::to_string(&frozen).expect("serializable");
        let restored: RunningMeanStd = serde_json::from_str(&json).expect("deserializable");
        assert_eq!(restored, frozen, "serde round trip must be exact");
        let mut fresh = NormalizeObservation::new(CounterEnv::new(100));
        fresh.set_stats(restored).expect("matching size");
        assert_eq!(fresh.stats(), &frozen);
        assert!(fresh.set_stats(RunningMeanStd::new(2)).is_err());
        assert!(fresh
            .set_stats(RunningMeanStd {
                count: 0.0,
                ..RunningMeanStd::new(3)
            })
            .is_err());
        assert!(fresh
            .set_stats(RunningMeanStd {
                var: vec![1.0, -1.0, 1.0],
                ..RunningMeanStd::new(3)
            })
            .is_err());
    }

    #[test]
    fn final_obs_is_normalized_without_updating() {
        let mut env = NormalizeObservation::new(AutoReset::new(CounterEnv::new(2)));
        let (raw_first, _) = CounterEnv::new(2).reset(Some(0));
        env.reset(Some(0));
        env.step(&act()).expect("valid action");
        let before = env.stats().clone();
        let step = env.step(&act()).expect("valid action");
        assert!(step.terminated);
        assert!(
            (env.count() - (before.count + 1.0)).abs() <= TOL,
            "only obs updates the stats"
        );
        // The episode's last raw obs is [2, seed 0, the draw of the seeded reset].
        let raw_final = vec![2.0, 0.0, raw_first[2]];
        let final_obs = step
            .info
            .final_obs
            .expect("same-step autoreset sets final_obs");
        assert_close("final_obs", &final_obs, &env.normalize(&raw_final));
    }
}
