//! `EpisodicLife`: a lost life ends the episode for the learner, not the game (Mnih et al.,
//! 2015; SB3's `EpisodicLifeEnv`).

use crate::env::{Action, Env, EnvError, Info, Obs, Step};

/// On a step where `info.lives` drops (and lives are left) it sets `terminated = true`, so the
/// learner does not bootstrap across a death. The following `reset` then does not restart the
/// game: it takes one no-op step (action 0) and goes on from there. Only a real game end (or a
/// seeded reset, which asks for a fresh episode) resets the wrapped env. Put a
/// `RecordEpisodeStatistics` inside it to report whole games.
#[derive(Debug, Clone)]
pub struct EpisodicLife<E: Env> {
    env: E,
    lives: u32,
    real_done: bool,
}

impl<E: Env> EpisodicLife<E> {
    /// Wraps `env`.
    pub fn new(env: E) -> Self {
        EpisodicLife {
            env,
            lives: 0,
            real_done: true,
        }
    }

    inner_accessors!();
}

impl<E: Env> Env for EpisodicLife<E> {
    forward_env!(all but reset and step);
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        let (obs, info) = if self.real_done || seed.is_some() {
            self.env.reset(seed)
        } else {
            super::step_or_reset(&mut self.env, 0, None)
        };
        self.real_done = false;
        self.lives = info.lives.unwrap_or(0);
        (obs, info)
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        let mut step = self.env.step(action)?;
        self.real_done = step.done();
        let lives = step.info.lives.unwrap_or(0);
        if lives > 0 && lives < self.lives {
            step.terminated = true;
        }
        self.lives = lives;
        Ok(step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrappers::test_env::LivesEnv;

    #[test]
    fn a_lost_life_terminates_and_the_reset_continues_the_game() {
        // 3 lives, lost on game steps 2 and 4; the game ends on step 6.
        let mut env = EpisodicLife::new(LivesEnv::new(&[1.0], &[2, 4, 6], 3));
        let (obs, _) = env.reset(Some(0));
        assert_eq!(obs, vec![0.0, 3.0]);
        assert!(!env.step(&Action::Discrete(2)).unwrap().terminated);
        let s = env.step(&Action::Discrete(2)).unwrap();
        assert!(s.terminated && s.obs == vec![2.0, 2.0]);
        // The reset is a no-op step of the same game (game step 3), not a restart.
        let (obs, _) = env.reset(None);
        assert_eq!(obs, vec![3.0, 2.0]);
        assert_eq!(env.inner().resets, 1);
        assert_eq!(env.inner().actions, vec![2, 2, 0]);
        assert!(env.step(&Action::Discrete(3)).unwrap().terminated); // step 4: a life lost
        env.reset(None); // step 5
        let s = env.step(&Action::Discrete(3)).unwrap(); // step 6: the real end
        assert!(s.terminated && s.obs == vec![6.0, 0.0]);
        // After the real end the reset restarts the game.
        let (obs, _) = env.reset(None);
        assert_eq!(obs, vec![0.0, 3.0]);
        assert_eq!(env.inner().resets, 2);
    }
}
