//! `ClipAction`: clips continuous actions into the env's `Box` (Gymnasium's `ClipAction`).

use crate::env::{continuous_action, Action, Env, EnvError, Step};
use crate::spaces::{BoxSpace, Space};

/// Clips every continuous action into the inner env's action box, coordinate by coordinate,
/// before passing it on. As in Gymnasium's `ClipAction`, the wrapper's `action_space()` is widened
/// to `Box(-inf, inf)` with the inner shape and dtype, since any finite action is now accepted.
///
/// Actions must still have the right length and be finite (NaN and infinities are errors, as for
/// every rac env). On a `Discrete` action space, where there is nothing to clip, the wrapper passes
/// actions through unchanged and keeps the inner space (Gymnasium asserts a `Box` instead).
#[derive(Debug, Clone)]
pub struct ClipAction<E: Env> {
    env: E,
    space: Space,
}

impl<E: Env> ClipAction<E> {
    /// Wraps `env`.
    pub fn new(env: E) -> Self {
        let space = match env.action_space() {
            Space::Box(b) => Space::Box(BoxSpace::uniform(
                f64::NEG_INFINITY,
                f64::INFINITY,
                &b.shape,
                b.dtype,
            )),
            discrete @ Space::Discrete { .. } => discrete.clone(),
        };
        ClipAction { env, space }
    }

    inner_accessors!();
}

impl<E: Env> Env for ClipAction<E> {
    forward_env!(
        id,
        observation_space,
        reset,
        set_state,
        max_episode_steps,
        reports_episodes
    );
    /// `Box(-inf, inf)` of the inner shape and dtype (the inner space if it is `Discrete`).
    fn action_space(&self) -> &Space {
        &self.space
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        match self.env.action_space() {
            Space::Box(b) => {
                let a = continuous_action(self.env.id(), &self.space, action)?;
                let clipped = Action::Continuous(b.clip(a));
                self.env.step(&clipped)
            }
            Space::Discrete { .. } => self.env.step(action),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spaces::DType;
    use crate::wrappers::test_env::CounterEnv;

    #[test]
    fn clips_into_the_inner_box_and_widens_the_space() {
        let mut env = ClipAction::new(CounterEnv::new(100));
        assert_eq!(
            env.action_space(),
            &Space::Box(BoxSpace::uniform(
                f64::NEG_INFINITY,
                f64::INFINITY,
                &[2],
                DType::Float32
            ))
        );
        env.reset(Some(0));
        // Inner box [-2, 3]^2; clipping is exact, so compare with tolerance 0.
        for (a, want) in [
            ([-5.0, 10.0], [-2.0, 3.0]),
            ([0.25, -1.5], [0.25, -1.5]),
            ([3.0, -2.0], [3.0, -2.0]),
        ] {
            env.step(&Action::Continuous(a.to_vec()))
                .expect("valid action");
            assert_eq!(
                env.inner().last_action,
                Some(Action::Continuous(want.to_vec())),
                "action {a:?}"
            );
        }
    }

    #[test]
    fn rejects_bad_actions_and_passes_discrete_through() {
        let mut env = ClipAction::new(CounterEnv::new(100));
        env.reset(Some(0));
        assert!(env.step(&Action::Continuous(vec![f64::NAN, 0.0])).is_err());
        assert!(env.step(&Action::Continuous(vec![1.0, 2.0, 3.0])).is_err());
        assert_eq!(env.inner().last_action, None);

        let mut env = ClipAction::new(CounterEnv::with_action_space(100, Space::Discrete { n: 4 }));
        assert_eq!(env.action_space(), &Space::Discrete { n: 4 });
        env.reset(Some(0));
        env.step(&Action::Discrete(3)).expect("valid action");
        assert_eq!(env.inner().last_action, Some(Action::Discrete(3)));
        assert!(env.step(&Action::Discrete(4)).is_err());
    }
}
