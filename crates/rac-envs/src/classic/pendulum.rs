//! `Pendulum-v1` (gymnasium/envs/classic_control/pendulum.py).

use super::{py_square, to_f32};
use crate::env::{
    classic_state, continuous_action, Action, Env, EnvError, EnvState, Info, Obs, Step,
};
use crate::seeding::Seeder;
use crate::spaces::{BoxSpace, DType, Space};
use rand::Rng;
use std::f64::consts::PI;

const MAX_SPEED: f64 = 8.0;
const MAX_TORQUE: f64 = 2.0;
const DT: f64 = 0.05;
const G: f64 = 10.0;
const M: f64 = 1.0;
const L: f64 = 1.0;

/// The inverted pendulum swing-up. State `(theta, theta_dot)`, observation
/// `(cos theta, sin theta, theta_dot)`, action a torque in `[-2, 2]` (clipped by the env),
/// reward `-(normalize(theta)^2 + 0.1 theta_dot^2 + 0.001 u^2)`; never terminates (200-step
/// limit from the registry).
pub struct Pendulum {
    state: Option<[f64; 2]>,
    seeder: Seeder,
    obs_space: Space,
    act_space: Space,
}

default_from_new!(Pendulum);

impl Pendulum {
    /// An unseeded env; `reset` starts the first episode.
    pub fn new() -> Self {
        Pendulum {
            state: None,
            seeder: Seeder::default(),
            obs_space: Space::Box(BoxSpace::from_bounds(
                vec![-1.0, -1.0, -MAX_SPEED],
                vec![1.0, 1.0, MAX_SPEED],
                DType::Float32,
            )),
            act_space: Space::Box(BoxSpace::uniform(
                -MAX_TORQUE,
                MAX_TORQUE,
                &[1],
                DType::Float32,
            )),
        }
    }

    fn obs(&self, [theta, theta_dot]: [f64; 2]) -> Obs {
        vec![to_f32(theta.cos()), to_f32(theta.sin()), to_f32(theta_dot)]
    }
}

/// `((x + pi) % (2 pi)) - pi` with Python's modulo (the result takes the divisor's sign).
fn angle_normalize(x: f64) -> f64 {
    (x + PI).rem_euclid(2.0 * PI) - PI
}

impl Env for Pendulum {
    id_and_spaces!("Pendulum-v1");
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        let rng = self.seeder.reset(seed);
        let s = [rng.random_range(-PI..PI), rng.random_range(-1.0..1.0)];
        self.state = Some(s);
        (self.obs(s), Info::default())
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        let [th, thdot] = self
            .state
            .ok_or_else(|| EnvError::NotReset(self.id().into()))?;
        let u = continuous_action(self.id(), &self.act_space, action)?[0]
            .clamp(-MAX_TORQUE, MAX_TORQUE);
        let costs = py_square(angle_normalize(th)) + 0.1 * py_square(thdot) + 0.001 * py_square(u);
        let new_thdot = thdot + (3.0 * G / (2.0 * L) * th.sin() + 3.0 / (M * L * L) * u) * DT;
        let new_thdot = new_thdot.clamp(-MAX_SPEED, MAX_SPEED);
        let new_th = th + new_thdot * DT;
        let s = [new_th, new_thdot];
        self.state = Some(s);
        Ok(Step {
            obs: self.obs(s),
            reward: -costs,
            terminated: false,
            truncated: false,
            info: Info::default(),
        })
    }
    fn set_state(&mut self, state: &EnvState) -> Result<Obs, EnvError> {
        let s = classic_state(self.id(), state, 2)?;
        let s = [s[0], s[1]];
        self.state = Some(s);
        Ok(self.obs(s))
    }
    fn max_episode_steps(&self) -> Option<usize> {
        Some(200)
    }
}
