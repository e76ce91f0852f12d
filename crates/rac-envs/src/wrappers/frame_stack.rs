//! `FrameStack`: the last `k` observations side by side, so that a policy sees motion.

use crate::env::{Action, Env, EnvError, Info, Obs, Step};
use crate::spaces::{BoxSpace, Space};

/// Stacks the last `k` observations along a new last axis: an inner `Box` of shape `S` becomes
/// `S + [k]`, oldest first (`[84, 84] -> [84, 84, 4]`, channel-last like SB3's
/// `VecFrameStack`, which is the layout rac's CNN encoders read; Gymnasium's
/// `FrameStackObservation` puts the stack axis first instead). On reset the stack is filled
/// with the reset observation (Gymnasium's `padding_type="reset"`).
#[derive(Debug, Clone)]
pub struct FrameStack<E: Env> {
    env: E,
    k: usize,
    frames: std::collections::VecDeque<Obs>,
    space: Space,
}

impl<E: Env> FrameStack<E> {
    /// Errors unless the observation space is a `Box` and `k >= 1`.
    pub fn new(env: E, k: usize) -> Result<Self, EnvError> {
        let Space::Box(b) = env.observation_space() else {
            return Err(EnvError::Unsupported {
                env: env.id().to_string(),
                what: "FrameStack on a non-Box observation space".into(),
            });
        };
        if k == 0 {
            return Err(EnvError::Unsupported {
                env: env.id().to_string(),
                what: "FrameStack of 0 frames (use k >= 1)".into(),
            });
        }
        let stack = |v: &[f64]| v.iter().flat_map(|&x| std::iter::repeat_n(x, k)).collect();
        let mut shape = b.shape.clone();
        shape.push(k);
        let space = Space::Box(BoxSpace {
            low: stack(&b.low),
            high: stack(&b.high),
            shape,
            dtype: b.dtype,
        });
        Ok(FrameStack {
            env,
            k,
            frames: std::collections::VecDeque::with_capacity(k),
            space,
        })
    }

    inner_accessors!();

    fn observe(&self) -> Obs {
        let n = self.frames[0].len();
        let mut out = vec![0.0; n * self.k];
        for (j, frame) in self.frames.iter().enumerate() {
            for (i, &v) in frame.iter().enumerate() {
                out[i * self.k + j] = v;
            }
        }
        out
    }
}

impl<E: Env> Env for FrameStack<E> {
    forward_env!(id, action_space, max_episode_steps, reports_episodes);
    fn observation_space(&self) -> &Space {
        &self.space
    }
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        let (obs, info) = self.env.reset(seed);
        self.frames.clear();
        self.frames.extend(std::iter::repeat_n(obs, self.k));
        (self.observe(), info)
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        if self.frames.is_empty() {
            return Err(EnvError::NotReset(self.env.id().to_string()));
        }
        let mut step = self.env.step(action)?;
        self.frames.pop_front();
        self.frames.push_back(std::mem::take(&mut step.obs));
        step.obs = self.observe();
        if let Some(last) = step.info.final_obs.take() {
            // The stack of the episode that just ended (same-step autoreset inside).
            let mut frames = self.frames.clone();
            frames.pop_back();
            frames.push_back(last);
            let kept = std::mem::replace(&mut self.frames, frames);
            step.info.final_obs = Some(self.observe());
            self.frames = kept;
        }
        Ok(step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrappers::test_env::LivesEnv;

    #[test]
    fn stacks_oldest_first_along_a_new_last_axis() {
        let mut env = FrameStack::new(LivesEnv::new(&[0.0], &[], 1), 3).unwrap();
        let Space::Box(b) = env.observation_space().clone() else {
            panic!()
        };
        assert_eq!(b.shape, vec![2, 3]);
        // Reset: the reset observation [0, 1] three times, each value repeated along the axis.
        assert_eq!(env.reset(None).0, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        env.step(&Action::Discrete(0)).unwrap();
        let obs = env.step(&Action::Discrete(0)).unwrap().obs;
        // Frames [0,1], [1,1], [2,1]: element (i, j) = frame j's value i.
        assert_eq!(obs, vec![0.0, 1.0, 2.0, 1.0, 1.0, 1.0]);
        assert!(b.contains(&obs));
        assert!(FrameStack::new(LivesEnv::new(&[0.0], &[], 1), 0).is_err());
    }
}
