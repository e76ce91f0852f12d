//! `VecEnv`: N envs stepped one after the other in this thread, with same-step autoreset
//! (SB3's `DummyVecEnv`, Gymnasium's `SyncVectorEnv` in `AutoresetMode.SAME_STEP`).

use crate::env::{continuous_action, discrete_action, Action, Env, EnvError, Info, Obs, Step};
use crate::spaces::Space;
use crate::wrappers::same_step_autoreset;

/// A batch of envs with the same observation and action spaces.
///
/// * `reset(Some(seed))` seeds env `i` with `seed + i` (Gymnasium's vector-env convention);
///   `reset(None)` continues each env's stream.
/// * `step(actions)` steps env `i` with `actions[i]`. An env whose episode ends is reset at once
///   (with `reset(None)`): its step's `obs` is the first observation of the new episode and the
///   last observation of the finished one is in `info.final_obs`, as `terminal_observation` in
///   SB3's `DummyVecEnv`. See [`crate::wrappers::AutoresetMode::SameStep`] for how to store such
///   steps in a replay buffer.
pub struct VecEnv {
    envs: Vec<Box<dyn Env>>,
}

impl VecEnv {
    /// An error if `envs` is empty or the envs' observation or action spaces differ.
    pub fn new(envs: Vec<Box<dyn Env>>) -> Result<Self, EnvError> {
        let Some(first) = envs.first() else {
            return Err(EnvError::Unsupported {
                env: "VecEnv".into(),
                what: "an empty list of envs: pass at least one env".into(),
            });
        };
        for (i, env) in envs.iter().enumerate().skip(1) {
            for (kind, a, b) in [
                (
                    "observation",
                    first.observation_space(),
                    env.observation_space(),
                ),
                ("action", first.action_space(), env.action_space()),
            ] {
                if a != b {
                    return Err(EnvError::Unsupported {
                        env: "VecEnv".into(),
                        what: format!(
                            "envs with different {kind} spaces: env 0 ({}) has {}, env {i} ({}) has {}; \
                             every env of a VecEnv must have the same spaces",
                            first.id(),
                            a.describe(),
                            env.id(),
                            b.describe()
                        ),
                    });
                }
            }
        }
        Ok(VecEnv { envs })
    }

    /// Number of envs.
    pub fn num_envs(&self) -> usize {
        self.envs.len()
    }

    /// The id of env 0.
    pub fn id(&self) -> &str {
        self.envs[0].id()
    }
    /// The observation space of one env (env 0's; all are equal).
    pub fn observation_space(&self) -> &Space {
        self.envs[0].observation_space()
    }
    /// The action space of one env (env 0's; all are equal).
    pub fn action_space(&self) -> &Space {
        self.envs[0].action_space()
    }
    /// Env 0's time limit.
    pub fn max_episode_steps(&self) -> Option<usize> {
        self.envs[0].max_episode_steps()
    }

    /// Resets every env, env `i` with seed `seed + i` (wrapping), and returns the observations.
    pub fn reset(&mut self, seed: Option<u64>) -> Vec<Obs> {
        self.reset_with_info(seed)
            .into_iter()
            .map(|(obs, _)| obs)
            .collect()
    }

    /// [`reset`](Self::reset), with each env's reset info.
    pub fn reset_with_info(&mut self, seed: Option<u64>) -> Vec<(Obs, Info)> {
        self.envs
            .iter_mut()
            .enumerate()
            .map(|(i, env)| env.reset(seed.map(|s| s.wrapping_add(i as u64))))
            .collect()
    }

    /// Steps env `i` with `actions[i]`, resetting envs whose episode ended (same-step autoreset).
    ///
    /// Every action is checked against the action space (kind, length, finiteness, range of a
    /// discrete action) before any env moves, so a bad action is an error that leaves all envs
    /// as they were. An error from an env itself (e.g. `NotReset`) is returned as is; the envs
    /// before it have then stepped, and the batch should be reset.
    pub fn step(&mut self, actions: &[Action]) -> Result<Vec<Step>, EnvError> {
        if actions.len() != self.envs.len() {
            return Err(EnvError::InvalidAction {
                env: format!("VecEnv of {}", self.id()),
                reason: format!(
                    "expected {} actions (one per env), got {}",
                    self.envs.len(),
                    actions.len()
                ),
            });
        }
        let space = self.action_space();
        for (i, action) in actions.iter().enumerate() {
            let env = format!("env {i} ({}) of the VecEnv", self.id());
            match space {
                Space::Box(_) => continuous_action(&env, space, action).map(|_| ())?,
                Space::Discrete { n } => discrete_action(&env, *n, action).map(|_| ())?,
            }
        }
        self.envs
            .iter_mut()
            .zip(actions)
            .map(|(env, action)| {
                let step = env.step(action)?;
                Ok(same_step_autoreset(env, step))
            })
            .collect()
    }

    /// The envs.
    pub fn envs(&self) -> &[Box<dyn Env>] {
        &self.envs
    }
    /// The envs, mutably.
    pub fn envs_mut(&mut self) -> &mut [Box<dyn Env>] {
        &mut self.envs
    }
    /// The envs, unwrapped from the `VecEnv`.
    pub fn into_envs(self) -> Vec<Box<dyn Env>> {
        self.envs
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spaces::{BoxSpace, DType};
    use crate::wrappers::test_env::CounterEnv;
    use crate::wrappers::RecordEpisodeStatistics;

    fn counters(n: usize, terminate_after: usize) -> Vec<Box<dyn Env>> {
        (0..n)
            .map(|_| Box::new(CounterEnv::new(terminate_after)) as Box<dyn Env>)
            .collect()
    }

    fn acts(n: usize) -> Vec<Action> {
        vec![Action::Continuous(vec![0.0, 1.0]); n]
    }

    #[test]
    fn rejects_empty_and_mismatched_envs() {
        assert!(VecEnv::new(Vec::new()).is_err());
        let mut envs = counters(2, 5);
        envs.push(Box::new(CounterEnv::with_action_space(
            5,
            Space::Discrete { n: 2 },
        )));
        assert!(VecEnv::new(envs).is_err());
        let mut envs = counters(1, 5);
        let wider = Space::Box(BoxSpace::uniform(-2.0, 4.0, &[2], DType::Float32));
        envs.push(Box::new(CounterEnv::with_action_space(5, wider)));
        assert!(VecEnv::new(envs).is_err());
    }

    #[test]
    fn seeds_env_i_with_seed_plus_i() {
        let mut vec_env = VecEnv::new(counters(3, 5)).expect("equal spaces");
        assert_eq!(vec_env.num_envs(), 3);
        let obs = vec_env.reset(Some(100));
        for (i, o) in obs.iter().enumerate() {
            let (want, _) = CounterEnv::new(5).reset(Some(100 + i as u64));
            assert_eq!(o, &want, "env {i} must be seeded with 100 + {i}");
        }
        // The same seed again gives the same batch; reset(None) continues the streams.
        assert_eq!(vec_env.reset(Some(100)), obs);
        let next = vec_env.reset(None);
        assert_ne!(next, obs);
        assert_eq!(
            next.iter().map(|o| o[1]).collect::<Vec<_>>(),
            vec![100.0, 101.0, 102.0]
        );
    }

    #[test]
    fn autoresets_on_the_same_step() {
        let envs: Vec<Box<dyn Env>> = vec![
            Box::new(RecordEpisodeStatistics::new(CounterEnv::new(2))),
            Box::new(RecordEpisodeStatistics::new(CounterEnv::new(3))),
        ];
        let mut vec_env = VecEnv::new(envs).expect("equal spaces");
        vec_env.reset(Some(0));
        let s1 = vec_env.step(&acts(2)).expect("valid actions");
        assert!(s1.iter().all(|s| !s.done() && s.info.final_obs.is_none()));
        let s2 = vec_env.step(&acts(2)).expect("valid actions");
        // Env 0 ended (2 steps): reset at once, final obs kept; env 1 goes on.
        assert!(s2[0].terminated);
        assert_eq!(s2[0].info.final_obs.as_ref().map(|o| o[0]), Some(2.0));
        assert_eq!(s2[0].obs[0], 0.0);
        let stats = s2[0].info.episode.expect("stats of the finished episode");
        assert!((stats.ret - 3.0).abs() <= 1e-12 && stats.length == 2);
        assert!(!s2[1].done() && s2[1].obs[0] == 2.0);
        let s3 = vec_env.step(&acts(2)).expect("valid actions");
        assert_eq!(s3[0].obs[0], 1.0);
        assert!(s3[1].terminated && s3[1].obs[0] == 0.0);
    }

    #[test]
    fn bad_actions_are_errors_before_any_env_moves() {
        let mut vec_env = VecEnv::new(counters(2, 5)).expect("equal spaces");
        vec_env.reset(Some(0));
        assert!(vec_env.step(&acts(1)).is_err());
        let mixed = vec![
            Action::Continuous(vec![0.0, 0.0]),
            Action::Continuous(vec![0.0]),
        ];
        assert!(vec_env.step(&mixed).is_err());
        let steps = vec_env.step(&acts(2)).expect("valid actions");
        assert!(
            steps.iter().all(|s| s.obs[0] == 1.0),
            "no env moved on the failed calls"
        );
    }
}
