//! `FireReset`: presses FIRE after each reset, for games that wait for it (SB3's
//! `FireResetEnv`; Breakout does not serve the ball until FIRE).

use crate::env::{Action, Env, EnvError, Info, Obs, Step};

/// After the wrapped env's reset it takes action `fire` (FIRE) and then action `fire + 1`
/// (UP in the minimal sets of the games that need it), resetting again if either ends the
/// episode. The Atari stacks use it where the game's action 1 means FIRE and it has at least
/// 3 actions, as SB3's `AtariWrapper` does.
#[derive(Debug, Clone)]
pub struct FireReset<E: Env> {
    env: E,
    fire: usize,
}

impl<E: Env> FireReset<E> {
    /// `fire`: the index of FIRE in the action space (1 in ALE's action sets).
    pub fn new(env: E, fire: usize) -> Self {
        FireReset { env, fire }
    }

    inner_accessors!();
}

impl<E: Env> Env for FireReset<E> {
    forward_env!(all but reset and step);
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        self.env.reset(seed);
        super::step_or_reset(&mut self.env, self.fire, seed);
        super::step_or_reset(&mut self.env, self.fire + 1, seed)
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        self.env.step(action)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrappers::test_env::LivesEnv;

    #[test]
    fn reset_presses_fire_then_up() {
        let mut env = FireReset::new(LivesEnv::new(&[0.0], &[], 1), 1);
        let (obs, info) = env.reset(Some(3));
        assert_eq!(env.inner().actions, vec![1, 2]);
        assert_eq!(obs, vec![2.0, 1.0]);
        assert_eq!(info.lives, Some(1));
        // A game that ends on the first step is reset after FIRE and again after UP.
        let mut env = FireReset::new(LivesEnv::new(&[0.0], &[1], 1), 1);
        env.reset(None);
        assert_eq!(env.inner().resets, 3);
    }
}
