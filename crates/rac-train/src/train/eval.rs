//! Greedy evaluation: during training and `rac-train eval --checkpoint DIR`.

use crate::spec::parse_regularizer;
use crate::stats::mean_std;
use crate::train::checkpoint;
use crate::train::logs::q_bias::{QBias, QBiasSums, Segment, SegmentSums};
use crate::train::session::env::make_env;
use crate::train::session::learner::make_agent;
use crate::train::settings::config::RunConfig;
use anyhow::{bail, Result};
use burn::tensor::Device;
use rac_agent::learner::agent::Agent;
use rac_agent::learner::temperature::LambdaSetting;
use rac_envs::{Action, Env, Obs};

/// The longest evaluation episode, in env steps: envs without a time limit (MinAtar) can have
/// greedy policies that never end an episode (a Seaquest sub that never dives lives forever;
/// measured: a 20k-step evaluation that did not return). 27000 steps is the usual Atari
/// evaluation cap (108k frames at frame skip 4); time-limited envs end before it.
pub const EVAL_MAX_STEPS: usize = 27_000;

/// The envs an evaluation of `episodes` episodes plays on with `eval_batch` side by side:
/// `min(eval_batch, episodes)` of them, at least one.
pub fn eval_envs(env: &str, eval_batch: usize, episodes: usize) -> Result<Vec<Box<dyn Env>>> {
    check_eval_batch(eval_batch)?;
    (0..eval_batch.min(episodes).max(1))
        .map(|_| make_env(env))
        .collect()
}

/// An error for an `eval_batch` of 0.
fn check_eval_batch(eval_batch: usize) -> Result<()> {
    if eval_batch == 0 {
        bail!(
            "--eval-batch must be at least 1 (1 plays the evaluation episodes one after another)"
        );
    }
    Ok(())
}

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
/// [`EVAL_MAX_STEPS`] steps; episode k resets with `seed + k`. The envs of `envs` (all the same
/// env) play side by side: each plays one episode at a time and takes the next unplayed one when
/// its episode ends, and every step acts for all of them in one batched forward pass
/// ([`Agent::greedy`]), which is what a long episode costs least with (a greedy MinAtar Seaquest
/// policy that never dies plays all 27000 steps). One env plays them one after another. A seeded
/// reset is a whole new episode, so an episode's steps do not depend on which env plays it; with
/// more than one env the actions are a batch's rows, the same bits up to the matmul's summation
/// order (docs/design.md).
///
/// An env that reports its own episodes ([`Env::reports_episodes`]: the Atari stacks, whose
/// learner episodes are single lives with clipped rewards) is played until a whole game ends,
/// and its raw return is the episode's return. Along the way the critics' values of the states
/// are compared with their discounted returns (`gamma`, on the rewards and episodes the learner
/// sees; see [`crate::train::logs::q_bias`]), summed in episode order whatever env played them.
pub fn evaluate(
    learner: &dyn Agent,
    envs: &mut [Box<dyn Env>],
    episodes: usize,
    seed: u64,
    gamma: f64,
    dev: &Device,
) -> Result<Evaluation> {
    let mut done: Vec<Option<Played>> = (0..episodes).map(|_| None).collect();
    let mut next = 0;
    let mut playing: Vec<Option<Playing>> = Vec::with_capacity(envs.len());
    for env in envs.iter_mut() {
        playing.push(Playing::start(&mut next, episodes, env.as_mut(), seed));
    }
    // The observations of the envs still playing, in env order, and those envs.
    let (mut rows, mut live): (Vec<f32>, Vec<usize>) = (Vec::new(), Vec::new());
    while playing.iter().any(Option::is_some) {
        rows.clear();
        live.clear();
        for (i, p) in playing.iter().enumerate() {
            if let Some(p) = p {
                rows.extend(p.obs.iter().map(|&x| x as f32));
                live.push(i);
            }
        }
        let acts = learner.greedy(&rows, live.len(), dev)?;
        for (&i, act) in live.iter().zip(acts) {
            let env = envs[i].as_mut();
            let p = playing[i].as_mut().expect("a live env plays an episode");
            if p.step(env, act, gamma, learner, dev)? {
                let p = playing[i].take().expect("a live env plays an episode");
                done[p.episode] = Some(p.played);
                playing[i] = Playing::start(&mut next, episodes, env, seed);
            }
        }
        if crate::train::session::stop::stop_requested() {
            // The caller discards a cut evaluation.
            break;
        }
    }
    let mut sums = QBiasSums::default();
    let mut returns = Vec::with_capacity(episodes);
    for played in done.into_iter().flatten() {
        played.segments.iter().for_each(|seg| sums.include(seg));
        returns.push(played.ret);
    }
    Ok(Evaluation {
        returns,
        q_bias: sums.finish(),
    })
}

/// What one evaluation episode left: its return and its segments' critic sums, in order.
struct Played {
    ret: f64,
    segments: Vec<SegmentSums>,
}

/// An evaluation episode in play on one env.
struct Playing {
    episode: usize,
    obs: Obs,
    steps: usize,
    segment: Segment,
    played: Played,
}

impl Playing {
    /// Starts the next unplayed episode (`next`, then counted) on `env`, reset with
    /// `seed + episode`; `None` when all `episodes` have started.
    fn start(next: &mut usize, episodes: usize, env: &mut dyn Env, seed: u64) -> Option<Self> {
        if *next >= episodes {
            return None;
        }
        let episode = *next;
        *next += 1;
        let (obs, _) = env.reset(Some(seed.wrapping_add(episode as u64)));
        Some(Playing {
            episode,
            obs,
            steps: 0,
            segment: Segment::default(),
            played: Played {
                ret: 0.0,
                segments: Vec::new(),
            },
        })
    }

    /// One step with `act`; returns whether the episode is over (a whole game on an env that
    /// reports its episodes, or the step cap).
    fn step(
        &mut self,
        env: &mut dyn Env,
        act: Action,
        gamma: f64,
        learner: &dyn Agent,
        dev: &Device,
    ) -> Result<bool> {
        let step = env.step(&act)?;
        self.segment
            .push(&self.obs, &act, step.reward, learner, dev);
        self.played.ret += step.reward;
        self.steps += 1;
        let mut ended = false;
        if step.done() {
            let sums = self.segment.finish(step.terminated, gamma, learner, dev);
            self.played.segments.push(sums);
            match (env.reports_episodes(), step.info.episode) {
                (false, _) => ended = true,
                (true, Some(game)) => {
                    self.played.ret = game.ret;
                    ended = true;
                }
                // A lost life: the game goes on.
                (true, None) => self.obs = env.reset(None).0,
            }
        } else {
            self.obs = step.obs;
        }
        if !ended && self.steps == EVAL_MAX_STEPS {
            // Cut by the step cap: the rewards past the cut are missing.
            let sums = self.segment.finish(false, gamma, learner, dev);
            self.played.segments.push(sums);
            ended = true;
        }
        Ok(ended)
    }
}

/// `rac-train eval --checkpoint DIR`: the saved policy's greedy returns, one JSON line.
/// `eval_batch` episodes play side by side ([`evaluate`]).
pub fn eval_checkpoint(
    dir: &std::path::Path,
    episodes: usize,
    seed: u64,
    eval_batch: usize,
) -> Result<()> {
    if episodes == 0 {
        bail!("--episodes must be at least 1");
    }
    check_eval_batch(eval_batch)?;
    let run_dir = if dir.ends_with("checkpoint") {
        dir.parent().unwrap_or(dir).to_path_buf()
    } else {
        dir.to_path_buf()
    };
    let opts = RunConfig::from_run_dir(&run_dir)?;
    let reg = parse_regularizer(&opts.reg)?;
    let mut envs = eval_envs(&opts.env, eval_batch, episodes)?;
    let env = envs[0].as_ref();
    let action_space = env.action_space().clone();
    let base = opts.device.device()?;
    let fresh = || {
        make_agent(
            env.observation_space(),
            &action_space,
            reg.clone(),
            LambdaSetting::Fixed(1.0),
            opts.rac_config(),
            &base.clone().autodiff(),
            seed,
        )
    };
    // A fixed-lambda learner ignores the temperature files: acting needs only the networks. A
    // training run may be saving a new checkpoint in its place right now (its files move for
    // a moment): a failed load is tried again, for up to 2 s, before it counts.
    let mut tries = 0;
    let learner = loop {
        match checkpoint::load(&run_dir, fresh()) {
            Ok((learner, _)) => break learner,
            Err(_) if tries < 20 => {
                tries += 1;
                std::thread::sleep(std::time::Duration::from_millis(100));
            }
            Err(e) => return Err(e),
        }
    };
    let returns = evaluate(
        learner.as_ref(),
        &mut envs,
        episodes,
        seed,
        opts.gamma,
        &base,
    )?
    .returns;
    let (mean, std) = mean_std(&returns);
    crate::say!(
        "{}",
        serde_json::json!({"mean_return": mean, "std_return": std, "episodes": episodes, "env": opts.env, "reg": opts.reg})
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rac_agent::continuous::RacConfig;
    use rac_envs::{Action, BoxSpace, DType, EnvError, Info, Obs, Space, Step};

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
        let stack = || -> Box<dyn Env> {
            Box::new(ClipReward::new(EpisodicLife::new(
                RecordEpisodeStatistics::new(endless(Some(3))),
            )))
        };
        let dev = burn::tensor::Device::flex();
        for batch in [1, 2] {
            let mut envs: Vec<Box<dyn Env>> = (0..batch).map(|_| stack()).collect();
            assert!(envs[0].reports_episodes());
            let returns = evaluate(learner(&dev).as_ref(), &mut envs, 3, 0, 0.99, &dev)
                .unwrap()
                .returns;
            // 30 steps of reward 5 over 3 lives (not 10 clipped rewards of one life).
            assert_eq!(returns, vec![150.0; 3], "{batch} side by side");
        }
    }

    #[test]
    fn an_evaluation_episode_that_never_ends_is_cut_at_eval_max_steps() {
        let dev = burn::tensor::Device::flex();
        for batch in [1, 2] {
            let mut envs: Vec<Box<dyn Env>> =
                (0..batch).map(|_| Box::new(endless(None)) as _).collect();
            let returns = evaluate(learner(&dev).as_ref(), &mut envs, 3, 0, 0.99, &dev)
                .unwrap()
                .returns;
            assert_eq!(
                returns,
                vec![EVAL_MAX_STEPS as f64; 3],
                "{batch} side by side"
            );
        }
    }

    /// Episodes played side by side are the episodes played one after another, bit for bit,
    /// returns and critic sums, for networks up to 256 wide (where a batch's rows are the
    /// bits of each row alone): CartPole (discrete, episodes of different lengths, so envs
    /// take new episodes at different steps) and Pendulum (continuous, 200 steps each).
    #[test]
    fn side_by_side_episodes_are_the_one_by_one_episodes_bit_for_bit() {
        let dev = burn::tensor::Device::flex();
        for (env_id, hidden) in [("CartPole", vec![64, 64]), ("Pendulum", vec![256, 256])] {
            let probe = make_env(env_id).unwrap();
            let agent = make_agent(
                probe.observation_space(),
                probe.action_space(),
                parse_regularizer("tsallis").unwrap(),
                LambdaSetting::Fixed(0.1),
                RacConfig {
                    hidden,
                    ..RacConfig::default()
                },
                &dev.clone().autodiff(),
                3,
            );
            let run = |batch: usize| {
                let mut envs = eval_envs(env_id, batch, 7).unwrap();
                assert_eq!(envs.len(), batch.min(7));
                evaluate(agent.as_ref(), &mut envs, 7, 50, 0.99, &dev).unwrap()
            };
            let alone = run(1);
            assert_eq!(alone.returns.len(), 7);
            // CartPole's episodes end at terminal states, so their states count; Pendulum's are
            // cut by its time limit 200 steps in, shorter than the 459 steps of margin.
            assert_eq!(alone.q_bias.is_some(), env_id == "CartPole", "{env_id}");
            for batch in [2, 3, 7, 10] {
                assert_eq!(run(batch), alone, "{env_id}, {batch} side by side");
            }
        }
    }

    #[test]
    fn an_eval_batch_of_zero_is_refused_with_the_flag_named() {
        let Err(err) = eval_envs("CartPole", 0, 10) else {
            panic!("an eval batch of 0 was accepted")
        };
        let err = err.to_string();
        assert!(err.contains("--eval-batch must be at least 1"), "{err}");
    }
}
