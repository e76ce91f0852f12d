//! `ClipReward`: the sign of the reward, for training on Atari (Mnih et al., 2015).

use crate::env::{Action, Env, EnvError, Step};

/// Replaces each reward by its sign (-1, 0 or 1), as SB3's `ClipRewardEnv` and the DQN
/// pipeline do. Put a `RecordEpisodeStatistics` inside it to report the raw return.
#[derive(Debug, Clone)]
pub struct ClipReward<E: Env> {
    env: E,
}

impl<E: Env> ClipReward<E> {
    /// Wraps `env`.
    pub fn new(env: E) -> Self {
        ClipReward { env }
    }

    inner_accessors!();
}

impl<E: Env> Env for ClipReward<E> {
    forward_env!(
        id,
        observation_space,
        action_space,
        reset,
        set_state,
        max_episode_steps,
        reports_episodes
    );
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        let mut step = self.env.step(action)?;
        // f64::signum(0.0) is 1.0; NumPy's sign gives 0 there.
        step.reward = if step.reward == 0.0 {
            0.0
        } else {
            step.reward.signum()
        };
        Ok(step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrappers::test_env::LivesEnv;

    #[test]
    fn rewards_become_their_sign() {
        let mut env = ClipReward::new(LivesEnv::new(&[5.0, 0.0, -0.25, 1.0], &[], 1));
        env.reset(Some(0));
        let got: Vec<f64> = (0..4)
            .map(|_| env.step(&Action::Discrete(0)).unwrap().reward)
            .collect();
        assert_eq!(got, vec![1.0, 0.0, -1.0, 1.0]);
    }
}
