//! The env checker over every registered env (like running Gymnasium's `check_env` on each), plus
//! the registry's contract: the spaces Gymnasium declares, time limits, and errors for bad names.

use rac_envs::checker::check_env;
use rac_envs::registry::{available, find};
use rac_envs::{make, make_unwrapped, DType, Env, Space};

#[test]
fn every_registered_env_passes_the_checker() {
    // The Atari games have their own checker test (tests/atari.rs, feature `atari`).
    for spec in available().filter(|s| !s.needs_atari) {
        let make_env = || make(spec.id);
        // Enough random steps for several episodes of the short ones, one time-limit
        // truncation of the 200-step Pendulum and one 2501-frame MinAtar Freeway episode.
        let report = check_env(&make_env, 7, 2600).unwrap_or_else(|e| panic!("{}: {e}", spec.id));
        assert!(
            report.problems.is_empty(),
            "{}: {:#?}",
            spec.id,
            report.problems
        );
        assert!(
            report.episodes >= 1,
            "{}: no episode ended in {} steps",
            spec.id,
            report.steps
        );
        eprintln!(
            "{}: {} steps, {} episodes, no problems",
            spec.id, report.steps, report.episodes
        );
    }
}

/// (id, observation shape, observation dtype, action space as Gymnasium prints it).
fn gymnasium_spaces() -> Vec<(&'static str, usize, DType, &'static str)> {
    let mut v = vec![
        (
            "Pendulum-v1",
            3,
            DType::Float32,
            "Box(-2, 2, (1,), float32)",
        ),
        ("CartPole-v1", 4, DType::Float32, "Discrete(2)"),
        (
            "MountainCarContinuous-v0",
            2,
            DType::Float32,
            "Box(-1, 1, (1,), float32)",
        ),
    ];
    if cfg!(feature = "mujoco") {
        v.extend([
            ("Hopper-v5", 11, DType::Float64, "Box(-1, 1, (3,), float32)"),
            (
                "Walker2d-v5",
                17,
                DType::Float64,
                "Box(-1, 1, (6,), float32)",
            ),
            (
                "HalfCheetah-v5",
                17,
                DType::Float64,
                "Box(-1, 1, (6,), float32)",
            ),
            ("Ant-v5", 105, DType::Float64, "Box(-1, 1, (8,), float32)"),
        ]);
    }
    v
}

#[test]
fn spaces_are_gymnasiums() {
    for (id, dim, dtype, action) in gymnasium_spaces() {
        let env = make_unwrapped(id).unwrap();
        let Space::Box(obs) = env.observation_space() else {
            panic!("{id}: observation space is not a Box")
        };
        assert_eq!(
            (obs.shape.as_slice(), obs.dtype),
            (&[dim][..], dtype),
            "{id}"
        );
        assert_eq!(env.action_space().describe(), action, "{id}");
    }
}

#[test]
fn make_applies_the_time_limit_and_unwrapped_does_not() {
    let spec = find("Pendulum").unwrap();
    let mut env = make("Pendulum").unwrap();
    assert_eq!(env.max_episode_steps(), Some(200));
    env.reset(Some(0));
    let action = rac_envs::Action::Continuous(vec![0.0]);
    for t in 1..=spec.max_episode_steps.unwrap() {
        let step = env.step(&action).unwrap();
        assert_eq!(step.truncated, t == 200, "step {t}");
        assert!(!step.terminated);
    }
    let mut raw = make_unwrapped("Pendulum").unwrap();
    raw.reset(Some(0));
    for _ in 0..250 {
        assert!(!raw.step(&action).unwrap().truncated);
    }
}

#[test]
fn unknown_names_list_the_known_envs_with_the_nearest_match() {
    let msg = make("Hoppr-v5").err().expect("an error").to_string();
    assert!(
        msg.contains("unknown environment 'Hoppr-v5'") && msg.contains("did you mean 'Hopper-v5'"),
        "{msg}"
    );
    for spec in rac_envs::ENV_SPECS {
        assert!(msg.contains(spec.id), "{msg} lacks {}", spec.id);
    }
    assert!(
        msg.contains("<Game>NoFrameskip-v4") && msg.contains("Breakout, "),
        "{msg}"
    );
}

#[test]
fn wrong_state_shapes_are_errors() {
    let mut env = make_unwrapped("CartPole").unwrap();
    env.reset(Some(0));
    let bad = rac_envs::EnvState::Classic {
        state: vec![0.0; 3],
    };
    assert!(env
        .set_state(&bad)
        .unwrap_err()
        .to_string()
        .contains("expected 4 finite values"));
    let mujoco_state = rac_envs::EnvState::Mujoco {
        qpos: vec![0.0],
        qvel: vec![0.0],
    };
    assert!(env.set_state(&mujoco_state).is_err());
}
