//! An env checker in the spirit of Gymnasium's `check_env`: determinism under a seed, space
//! conformance of every observation, finite rewards, reset after the end of an episode, and
//! clear errors (not panics) for bad actions and for stepping before a reset.

use crate::env::{Action, Env, EnvError, Obs};
use crate::seeding::EnvRng;
use crate::spaces::Space;
use rand::{Rng, SeedableRng};

/// What the checker looked at.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CheckReport {
    /// Random steps taken in the first rollout.
    pub steps: usize,
    /// Episodes that ended in it.
    pub episodes: usize,
    /// Every problem found; empty means the env passed.
    pub problems: Vec<String>,
}

/// A uniformly random action from `space`.
pub fn sample_action(space: &Space, rng: &mut impl Rng) -> Action {
    match space {
        Space::Box(b) => Action::Continuous(b.sample(rng)),
        Space::Discrete { n } => Action::Discrete(rng.random_range(0..*n)),
    }
}

type Trajectory = Vec<(Obs, f64, bool, bool)>;

/// Runs `steps` random steps from `reset(Some(seed))`, resetting (unseeded) whenever an episode
/// ends; records every transition and checks each observation against the space.
fn rollout(env: &mut dyn Env, seed: u64, steps: usize, report: &mut CheckReport) -> Trajectory {
    let mut rng = EnvRng::seed_from_u64(seed ^ 0x5eed);
    let obs_space = env.observation_space().clone();
    let act_space = env.action_space().clone();
    let (obs, _) = env.reset(Some(seed));
    check_obs(&obs_space, &obs, "reset", report);
    let mut traj = vec![(obs, 0.0, false, false)];
    for t in 0..steps {
        let action = sample_action(&act_space, &mut rng);
        match env.step(&action) {
            Ok(step) => {
                check_obs(&obs_space, &step.obs, &format!("step {t}"), report);
                if !step.reward.is_finite() {
                    report
                        .problems
                        .push(format!("step {t}: reward {} is not finite", step.reward));
                }
                let done = step.done();
                traj.push((step.obs, step.reward, step.terminated, step.truncated));
                if done {
                    report.episodes += 1;
                    let (obs, _) = env.reset(None);
                    check_obs(
                        &obs_space,
                        &obs,
                        &format!("reset after the episode ending at step {t}"),
                        report,
                    );
                    traj.push((obs, 0.0, false, false));
                }
            }
            Err(e) => {
                report.problems.push(format!(
                    "step {t}: a valid action {action:?} was rejected: {e}"
                ));
                break;
            }
        }
        report.steps += 1;
    }
    traj
}

fn check_obs(space: &Space, obs: &[f64], when: &str, report: &mut CheckReport) {
    if obs.len() != space.flat_dim() {
        report.problems.push(format!(
            "{when}: observation has {} values, the space {} has {}",
            obs.len(),
            space.describe(),
            space.flat_dim()
        ));
    } else if !space.contains_obs(obs) {
        report.problems.push(format!(
            "{when}: observation {obs:?} is outside {} (or not of its dtype)",
            space.describe()
        ));
    }
}

/// Checks the env that `make` builds (called several times: fresh instances must agree).
/// `steps` random steps are taken per rollout; pass enough to see at least one episode end if
/// the env should be checked for reset-after-termination (the report counts the episodes).
/// Other seeds must give other episodes under the same actions; see [`check_env_with`] for envs
/// that are deterministic by design.
pub fn check_env(
    make: &dyn Fn() -> Result<Box<dyn Env>, EnvError>,
    seed: u64,
    steps: usize,
) -> Result<CheckReport, EnvError> {
    check_env_with(make, seed, steps, true)
}

/// [`check_env`], with `seed_matters = false` for an env whose episodes do not depend on the
/// seed by design (Atari `NoFrameskip-v4`: ALE with no sticky actions is deterministic, which is
/// why the DQN stack adds random no-ops). The seeded-determinism checks still run.
pub fn check_env_with(
    make: &dyn Fn() -> Result<Box<dyn Env>, EnvError>,
    seed: u64,
    steps: usize,
    seed_matters: bool,
) -> Result<CheckReport, EnvError> {
    let mut report = CheckReport::default();

    // Stepping before reset is an error, not a panic.
    let mut fresh = make()?;
    let action = sample_action(fresh.action_space(), &mut EnvRng::seed_from_u64(seed));
    if fresh.step(&action).is_ok() {
        report
            .problems
            .push("step() before reset() succeeded; it should return EnvError::NotReset".into());
    }

    // Two fresh instances, same seed, same actions: the same trajectory, bit for bit.
    let mut a = make()?;
    let first = rollout(a.as_mut(), seed, steps, &mut report);
    let mut b = make()?;
    let mut quiet = CheckReport::default();
    let second = rollout(b.as_mut(), seed, steps, &mut quiet);
    if first != second {
        let at = first
            .iter()
            .zip(&second)
            .position(|(x, y)| x != y)
            .unwrap_or(first.len().min(second.len()));
        report.problems.push(format!("same seed {seed}, same actions, different trajectories (first difference at transition {at})"));
    }
    // Re-seeding the used instance reproduces the trajectory too.
    let mut quiet = CheckReport::default();
    if rollout(a.as_mut(), seed, steps, &mut quiet) != first {
        report.problems.push(format!(
            "reset(Some({seed})) on a used env did not reproduce the seeded trajectory"
        ));
    }
    // Other seeds give other episodes under the same actions (every registered env is random:
    // its start state, its dynamics or, for MinAtar, its sticky actions).
    let opening = |env: &mut dyn Env, env_seed: u64| {
        let mut actions = EnvRng::seed_from_u64(seed ^ 0xac7);
        let space = env.action_space().clone();
        let mut obs = vec![env.reset(Some(env_seed)).0];
        for _ in 0..50 {
            match env.step(&sample_action(&space, &mut actions)) {
                Ok(step) if !step.done() => obs.push(step.obs),
                _ => break,
            }
        }
        obs
    };
    let base = opening(b.as_mut(), seed);
    if seed_matters && (1..=8).all(|k| opening(b.as_mut(), seed.wrapping_add(k)) == base) {
        report.problems.push(format!(
            "seeds {seed} to {} all gave the same episode under the same actions (is the seed used?)",
            seed.wrapping_add(8)
        ));
    }

    // Bad actions are errors, not panics.
    b.reset(Some(seed));
    let bad: Vec<Action> = match b.action_space() {
        Space::Box(bx) => vec![
            Action::Continuous(vec![0.0; bx.flat_dim() + 1]),
            Action::Discrete(0),
            Action::Continuous(vec![f64::NAN; bx.flat_dim()]),
        ],
        Space::Discrete { n } => vec![Action::Discrete(*n), Action::Continuous(vec![0.0])],
    };
    for action in bad {
        if b.step(&action).is_ok() {
            report
                .problems
                .push(format!("the invalid action {action:?} was accepted"));
        }
    }
    Ok(report)
}
