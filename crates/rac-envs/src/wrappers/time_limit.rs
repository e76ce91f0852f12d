//! `TimeLimit`: truncates episodes after a fixed number of steps (Gymnasium's `TimeLimit`).

use crate::env::{Action, Env, EnvError, Info, Obs, Step};

/// Ends every episode after `max_episode_steps` steps by setting `truncated = true`.
///
/// Gymnasium semantics (`gymnasium.wrappers.TimeLimit`): the wrapper counts the steps since the
/// last `reset`, and on the step where the count reaches the limit it sets `truncated = true`,
/// *even if the inner env also reported `terminated = true`* on that step (a learner must then
/// still not bootstrap, since `terminated` wins). The count restarts on `reset`.
///
/// A limit of 0 behaves like a limit of 1 (every step is truncated); Gymnasium rejects it.
#[derive(Debug, Clone)]
pub struct TimeLimit<E: Env> {
    env: E,
    max_episode_steps: usize,
    elapsed_steps: usize,
}

impl<E: Env> TimeLimit<E> {
    /// Wraps `env`, truncating after `max_episode_steps` steps.
    pub fn new(env: E, max_episode_steps: usize) -> Self {
        TimeLimit {
            env,
            max_episode_steps,
            elapsed_steps: 0,
        }
    }

    /// Steps taken since the last reset.
    pub fn elapsed_steps(&self) -> usize {
        self.elapsed_steps
    }

    inner_accessors!();
}

impl<E: Env> Env for TimeLimit<E> {
    // `set_state` leaves the step count alone (as Gymnasium's `set_state` on the unwrapped env).
    forward_env!(
        id,
        observation_space,
        action_space,
        set_state,
        reports_episodes
    );
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        self.elapsed_steps = 0;
        self.env.reset(seed)
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        let mut step = self.env.step(action)?;
        self.elapsed_steps += 1;
        if self.elapsed_steps >= self.max_episode_steps {
            step.truncated = true;
        }
        Ok(step)
    }
    /// This wrapper's limit.
    fn max_episode_steps(&self) -> Option<usize> {
        Some(self.max_episode_steps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::EnvState;
    use crate::wrappers::test_env::CounterEnv;

    fn act() -> Action {
        Action::Continuous(vec![0.0, 0.0])
    }

    #[test]
    fn truncates_at_exactly_the_limit_and_resets_the_count() {
        let mut env = TimeLimit::new(CounterEnv::new(100), 5);
        assert_eq!(env.max_episode_steps(), Some(5));
        for _episode in 0..2 {
            env.reset(Some(0));
            for t in 1..=5 {
                let step = env.step(&act()).expect("valid action");
                assert_eq!(step.truncated, t == 5, "step {t}");
                assert!(!step.terminated, "step {t}");
                assert_eq!(env.elapsed_steps(), t);
            }
        }
    }

    #[test]
    fn truncated_is_set_even_when_terminated() {
        let mut env = TimeLimit::new(CounterEnv::new(3), 3);
        env.reset(Some(0));
        env.step(&act()).expect("valid action");
        env.step(&act()).expect("valid action");
        let last = env.step(&act()).expect("valid action");
        assert!(last.terminated && last.truncated);
    }

    #[test]
    fn forwards_errors_without_counting() {
        let mut env = TimeLimit::new(CounterEnv::new(10), 2);
        env.reset(None);
        assert!(env.step(&Action::Discrete(0)).is_err());
        assert_eq!(env.elapsed_steps(), 0);
        assert_eq!(env.id(), crate::wrappers::test_env::ID);
        assert_eq!(
            env.set_state(&EnvState::Classic { state: vec![4.0] })
                .expect("valid state")[0],
            4.0
        );
    }
}
