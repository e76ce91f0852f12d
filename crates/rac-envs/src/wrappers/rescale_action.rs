//! `RescaleAction`: the agent acts in `[min_action, max_action]` (typically `[-1, 1]`), the env in
//! its own `Box` bounds (Gymnasium's `RescaleAction`).

use crate::env::{continuous_action, Action, Env, EnvError, Step};
use crate::spaces::{BoxSpace, Space};

/// Maps an action from the box `[min_action, max_action]^d` affinely onto the inner env's box
/// `[low, high]`, coordinate by coordinate, as Gymnasium's `RescaleAction` does:
///
/// `a_env = clip(low + (high - low) * ((a - min_action) / (max_action - min_action)), low, high)`
///
/// so `min_action -> low`, `max_action -> high`, the midpoint to the midpoint, and anything
/// outside `[min_action, max_action]` is clipped onto the bounds (Gymnasium 1.x clips instead of
/// asserting). The wrapper's `action_space()` is the box `[min_action, max_action]` with the inner
/// shape and dtype.
///
/// `new` fails (an [`EnvError`], not a panic) if the inner action space is `Discrete` or has an
/// infinite bound, or if `min_action < max_action` does not hold with finite values.
#[derive(Debug, Clone)]
pub struct RescaleAction<E: Env> {
    env: E,
    min_action: f64,
    max_action: f64,
    space: Space,
    inner_box: BoxSpace,
}

impl<E: Env> RescaleAction<E> {
    /// Wraps `env` so that it takes actions in `[min_action, max_action]`.
    pub fn new(env: E, min_action: f64, max_action: f64) -> Result<Self, EnvError> {
        let unsupported = |what: String| EnvError::Unsupported {
            env: env.id().to_string(),
            what,
        };
        let inner_box = match env.action_space() {
            Space::Box(b) if b.is_bounded() => b.clone(),
            Space::Box(_) => {
                return Err(unsupported(format!(
                    "RescaleAction on the unbounded action space {}: it needs finite bounds to map onto",
                    env.action_space().describe()
                )))
            }
            Space::Discrete { n } => {
                return Err(unsupported(format!(
                    "RescaleAction on the discrete action space Discrete({n}): it needs a bounded Box"
                )))
            }
        };
        if !(min_action.is_finite() && max_action.is_finite() && min_action < max_action) {
            return Err(unsupported(format!(
                "RescaleAction to [{min_action}, {max_action}]: \
                 give finite bounds with min_action < max_action, e.g. -1 and 1"
            )));
        }
        let space = Space::Box(BoxSpace::uniform(
            min_action,
            max_action,
            &inner_box.shape,
            inner_box.dtype,
        ));
        Ok(RescaleAction {
            env,
            min_action,
            max_action,
            space,
            inner_box,
        })
    }

    /// The agent-side bounds `(min_action, max_action)`.
    pub fn bounds(&self) -> (f64, f64) {
        (self.min_action, self.max_action)
    }

    /// The env action for the agent action `a` (already checked for length and finiteness).
    pub fn rescale(&self, a: &[f64]) -> Vec<f64> {
        let span = self.max_action - self.min_action;
        let mapped: Vec<f64> = a
            .iter()
            .zip(self.inner_box.low.iter().zip(&self.inner_box.high))
            .map(|(&x, (&low, &high))| low + (high - low) * ((x - self.min_action) / span))
            .collect();
        self.inner_box.clip(&mapped)
    }

    inner_accessors!();
}

impl<E: Env> Env for RescaleAction<E> {
    forward_env!(
        id,
        observation_space,
        reset,
        set_state,
        max_episode_steps,
        reports_episodes
    );
    /// The box `[min_action, max_action]` with the inner shape and dtype.
    fn action_space(&self) -> &Space {
        &self.space
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        let a = continuous_action(self.env.id(), &self.space, action)?;
        let env_action = Action::Continuous(self.rescale(a));
        self.env.step(&env_action)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spaces::DType;
    use crate::wrappers::test_env::CounterEnv;

    const TOL: f64 = 1e-12;

    fn sent(env: &RescaleAction<CounterEnv>) -> Vec<f64> {
        match &env.inner().last_action {
            Some(Action::Continuous(a)) => a.clone(),
            other => panic!("expected a continuous action, got {other:?}"),
        }
    }

    fn assert_close(got: &[f64], want: &[f64]) {
        assert_eq!(got.len(), want.len());
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            assert!(
                (g - w).abs() <= TOL,
                "coordinate {i}: got {g}, want {w} (tol {TOL})"
            );
        }
    }

    #[test]
    fn maps_min_mid_max_to_low_mid_high_and_clips() {
        // Inner box [-2, 3]^2: -1 -> -2, 0 -> 0.5, 1 -> 3.
        let mut env = RescaleAction::new(CounterEnv::new(100), -1.0, 1.0).expect("bounded box");
        assert_eq!(
            env.action_space(),
            &Space::Box(BoxSpace::uniform(-1.0, 1.0, &[2], DType::Float32))
        );
        env.reset(Some(0));
        for (a, want) in [(-1.0, -2.0), (0.0, 0.5), (1.0, 3.0), (0.5, 1.75)] {
            env.step(&Action::Continuous(vec![a, a]))
                .expect("valid action");
            assert_close(&sent(&env), &[want, want]);
        }
        // Out of [-1, 1]: clipped onto [low, high].
        env.step(&Action::Continuous(vec![-7.0, 2.5]))
            .expect("valid action");
        assert_close(&sent(&env), &[-2.0, 3.0]);
    }

    #[test]
    fn other_agent_bounds() {
        let mut env = RescaleAction::new(CounterEnv::new(100), 0.0, 4.0).expect("bounded box");
        env.reset(Some(0));
        env.step(&Action::Continuous(vec![0.0, 4.0]))
            .expect("valid action");
        assert_close(&sent(&env), &[-2.0, 3.0]);
        env.step(&Action::Continuous(vec![1.0, 3.0]))
            .expect("valid action");
        assert_close(&sent(&env), &[-0.75, 1.75]);
    }

    #[test]
    fn rejects_discrete_unbounded_and_bad_bounds() {
        assert!(RescaleAction::new(
            CounterEnv::with_action_space(5, Space::Discrete { n: 3 }),
            -1.0,
            1.0
        )
        .is_err());
        let low = vec![-1.0, f64::NEG_INFINITY];
        let unbounded = Space::Box(BoxSpace::from_bounds(low, vec![1.0, 1.0], DType::Float32));
        assert!(
            RescaleAction::new(CounterEnv::with_action_space(5, unbounded), -1.0, 1.0).is_err()
        );
        assert!(RescaleAction::new(CounterEnv::new(5), 1.0, 1.0).is_err());
        assert!(RescaleAction::new(CounterEnv::new(5), f64::NAN, 1.0).is_err());
    }

    #[test]
    fn rejects_bad_actions_without_stepping() {
        let mut env = RescaleAction::new(CounterEnv::new(100), -1.0, 1.0).expect("bounded box");
        env.reset(Some(0));
        assert!(env.step(&Action::Continuous(vec![0.0])).is_err());
        assert!(env.step(&Action::Continuous(vec![0.0, f64::NAN])).is_err());
        assert!(env.step(&Action::Discrete(1)).is_err());
        assert_eq!(env.inner().last_action, None);
    }
}
