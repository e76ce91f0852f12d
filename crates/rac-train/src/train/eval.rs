//! Greedy evaluation: during training and `rac-train eval --checkpoint DIR`.

use super::checkpoint;
use super::config::RunConfig;
use super::env::make_env;
use super::learner::{env_action, make_agent, Mode};
use super::q_bias::{QBias, QBiasSums, Segment};
use crate::spec::parse_regularizer;
use crate::stats::mean_std;
use anyhow::{bail, Result};
use burn::tensor::Device;
use rac_agent::agent::Agent;
use rac_agent::temperature::LambdaSetting;
use rac_envs::Env;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The longest evaluation episode, in env steps: envs without a time limit (MinAtar) can have
/// greedy policies that never end an episode (a Seaquest sub that never dives lives forever;
/// measured: a 20k-step evaluation that did not return). 27000 steps is the usual Atari
/// evaluation cap (108k frames at frame skip 4); time-limited envs end before it.
pub const EVAL_MAX_STEPS: usize = 27_000;

/// What an evaluation measured: each episode's return and the critics against the Monte Carlo
/// returns of its states ([`QBias`]; `None` where no state counted).
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The return of each episode.
    pub returns: Vec<f64>,
    /// The critics' `Q(s_t, a_t)` against `G_t` (discount `gamma`) over the episodes' states.
    pub q_bias: Option<QBias>,
}

/// Runs `episodes` episodes with the greedy policy (`tanh(mean)` or the argmax), each at most
/// [`EVAL_MAX_STEPS`] steps; episode k resets with `seed + k`. An env that reports its own
/// episodes ([`Env::reports_episodes`]: the Atari stacks, whose learner episodes are single
/// lives with clipped rewards) is played until a whole game ends, and its raw return is the
/// episode's return. Along the way the critics' values of the states are compared with their
/// discounted returns (`gamma`, on the rewards and episodes the learner sees; see
/// [`super::q_bias`]).
pub fn evaluate(
    learner: &dyn Agent,
    env: &mut dyn Env,
    episodes: usize,
    seed: u64,
    gamma: f64,
    dev: &Device,
    rng: &mut ChaCha8Rng,
) -> Result<Evaluation> {
    let mut returns = Vec::with_capacity(episodes);
    let whole_games = env.reports_episodes();
    let (mut segment, mut sums) = (Segment::default(), QBiasSums::default());
    for k in 0..episodes {
        let (mut obs, _) = env.reset(Some(seed.wrapping_add(k as u64)));
        let mut ret = 0.0;
        let mut ended = false;
        for _ in 0..EVAL_MAX_STEPS {
            let act = learner.act(&obs, Mode::Greedy, dev, rng)?;
            let step = env.step(&env_action(act.clone()))?;
            segment.push(&obs, &act, step.reward, learner, dev);
            ret += step.reward;
            if super::stop::stop_requested() {
                break;
            }
            if step.done() {
                sums.add(&mut segment, step.terminated, gamma, learner, dev);
                match (whole_games, step.info.episode) {
                    (false, _) => ended = true,
                    (true, Some(game)) => {
                        ret = game.ret;
                        ended = true;
                    }
                    // A lost life: the game goes on.
                    (true, None) => obs = env.reset(None).0,
                }
                if ended {
                    break;
                }
            } else {
                obs = step.obs;
            }
        }
        if !ended {
            // Cut by the step cap (or a signal): the rewards past the cut are missing.
            sums.add(&mut segment, false, gamma, learner, dev);
        }
        returns.push(ret);
    }
    Ok(Evaluation {
        returns,
        q_bias: sums.finish(),
    })
}

/// `rac-train eval --checkpoint DIR`: the saved policy's greedy returns, one JSON line.
pub fn eval_checkpoint(dir: &std::path::Path, episodes: usize, seed: u64) -> Result<()> {
    if episodes == 0 {
        bail!("--episodes must be at least 1");
    }
    let run_dir = if dir.ends_with("checkpoint") {
        dir.parent().unwrap_or(dir).to_path_buf()
    } else {
        dir.to_path_buf()
    };
    let opts = RunConfig::from_run_dir(&run_dir)?;
    let reg = parse_regularizer(&opts.reg)?;
    let mut env = make_env(&opts.env)?;
    let action_space = env.action_space().clone();
    let base = opts.device.device()?;
    let fresh = make_agent(
        env.observation_space(),
        &action_space,
        reg,
        LambdaSetting::Fixed(1.0),
        opts.rac_config(),
        &base.clone().autodiff(),
        seed,
    );
    // A fixed-lambda learner ignores the temperature files: acting needs only the networks.
    let learner = checkpoint::load(&run_dir, fresh)?.0;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let returns = evaluate(
        learner.as_ref(),
        env.as_mut(),
        episodes,
        seed,
        opts.gamma,
        &base,
        &mut rng,
    )?
    .returns;
    let (mean, std) = mean_std(&returns);
    println!(
        "{}",
        serde_json::json!({"mean_return": mean, "std_return": std, "episodes": episodes, "env": opts.env, "reg": opts.reg})
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rac_agent::continuous::RacConfig;
    use rac_envs::{Action, BoxSpace, DType, EnvError, Info, Obs, Space, Step};
    use rand::SeedableRng;

    /// `lives: None`: an env whose episodes never end (like a MinAtar Seaquest sub that stays at
    /// the surface), reward 1 per step. `Some(3)`: a game of 3 lives, one lost every 10 steps,
    /// reward 5 per step.
    struct Endless {
        obs_space: Space,
        act_space: Space,
        lives: Option<u32>,
        t: u32,
    }

    impl Env for Endless {
        fn id(&self) -> &str {
            "Endless"
        }
        fn observation_space(&self) -> &Space {
            &self.obs_space
        }
        fn action_space(&self) -> &Space {
            &self.act_space
        }
        fn reset(&mut self, _seed: Option<u64>) -> (Obs, Info) {
            self.t = 0;
            let info = Info {
                lives: self.lives,
                ..Info::default()
            };
            (vec![0.0], info)
        }
        fn step(&mut self, _action: &Action) -> Result<Step, EnvError> {
            self.t += 1;
            let lives = self.lives.map(|n| n.saturating_sub(self.t / 10));
            Ok(Step {
                obs: vec![0.0],
                reward: if lives.is_some() { 5.0 } else { 1.0 },
                terminated: lives == Some(0),
                truncated: false,
                info: Info {
                    lives,
                    ..Info::default()
                },
            })
        }
    }

    fn endless(lives: Option<u32>) -> Endless {
        Endless {
            obs_space: Space::Box(BoxSpace::uniform(-1.0, 1.0, &[1], DType::Float64)),
            act_space: Space::Discrete { n: 2 },
            lives,
            t: 0,
        }
    }

    fn learner(dev: &Device) -> Box<dyn Agent> {
        make_agent(
            &Space::Box(BoxSpace::uniform(-1.0, 1.0, &[1], DType::Float64)),
            &Space::Discrete { n: 2 },
            parse_regularizer("tsallis").unwrap(),
            LambdaSetting::Fixed(0.1),
            RacConfig {
                hidden: vec![4],
                ..RacConfig::default()
            },
            &dev.clone().autodiff(),
            0,
        )
    }

    #[test]
    fn a_stack_with_life_episodes_is_evaluated_on_whole_games_and_raw_rewards() {
        use rac_envs::wrappers::{ClipReward, EpisodicLife, RecordEpisodeStatistics};
        let mut env = ClipReward::new(EpisodicLife::new(RecordEpisodeStatistics::new(endless(
            Some(3),
        ))));
        assert!(env.reports_episodes());
        let dev = burn::tensor::Device::flex();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let returns = evaluate(learner(&dev).as_ref(), &mut env, 2, 0, 0.99, &dev, &mut rng)
            .unwrap()
            .returns;
        // 30 steps of reward 5 over 3 lives (not 10 clipped rewards of one life).
        assert_eq!(returns, vec![150.0; 2]);
    }

    #[test]
    fn an_evaluation_episode_that_never_ends_is_cut_at_eval_max_steps() {
        let mut env = endless(None);
        let dev = burn::tensor::Device::flex();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let returns = evaluate(learner(&dev).as_ref(), &mut env, 2, 0, 0.99, &dev, &mut rng)
            .unwrap()
            .returns;
        assert_eq!(returns, vec![EVAL_MAX_STEPS as f64; 2]);
    }
}
