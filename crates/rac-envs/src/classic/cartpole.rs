//! `CartPole-v1` (gymnasium/envs/classic_control/cartpole.py), Euler integrator.

use super::to_f32;
use crate::env::{
    classic_state, discrete_action, Action, Env, EnvError, EnvState, Info, Obs, Step,
};
use crate::seeding::Seeder;
use crate::spaces::{BoxSpace, DType, Space};
use rand::Rng;

const GRAVITY: f64 = 9.8;
const MASS_CART: f64 = 1.0;
const MASS_POLE: f64 = 0.1;
const TOTAL_MASS: f64 = MASS_POLE + MASS_CART;
/// Half the pole's length.
const LENGTH: f64 = 0.5;
const POLE_MASS_LENGTH: f64 = MASS_POLE * LENGTH;
const FORCE_MAG: f64 = 10.0;
const TAU: f64 = 0.02;
const X_THRESHOLD: f64 = 2.4;

/// `12 * 2 * pi / 360`, the pole angle beyond which the episode terminates.
fn theta_threshold() -> f64 {
    12.0 * 2.0 * std::f64::consts::PI / 360.0
}

/// Balance a pole on a cart. State `(x, x_dot, theta, theta_dot)`; actions 0 (push left) and 1
/// (push right); reward 1 per step including the terminating one; terminates when
/// `|x| > 2.4` or `|theta| > 12 degrees`. As in Gymnasium, stepping on after termination gives
/// reward 0 (the "steps beyond terminated" rule).
pub struct CartPole {
    state: Option<[f64; 4]>,
    steps_beyond_terminated: Option<usize>,
    seeder: Seeder,
    obs_space: Space,
    act_space: Space,
}

default_from_new!(CartPole);

impl CartPole {
    /// An unseeded env; `reset` starts the first episode.
    pub fn new() -> Self {
        let high = [
            to_f32(X_THRESHOLD * 2.0),
            f64::INFINITY,
            to_f32(theta_threshold() * 2.0),
            f64::INFINITY,
        ];
        CartPole {
            state: None,
            steps_beyond_terminated: None,
            seeder: Seeder::default(),
            obs_space: Space::Box(BoxSpace::from_bounds(
                high.iter().map(|h| -h).collect(),
                high.to_vec(),
                DType::Float32,
            )),
            act_space: Space::Discrete { n: 2 },
        }
    }
}

impl Env for CartPole {
    id_and_spaces!("CartPole-v1");
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        let rng = self.seeder.reset(seed);
        let s: [f64; 4] = std::array::from_fn(|_| rng.random_range(-0.05..0.05));
        self.state = Some(s);
        self.steps_beyond_terminated = None;
        (s.iter().map(|&v| to_f32(v)).collect(), Info::default())
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        let [x, x_dot, theta, theta_dot] = self
            .state
            .ok_or_else(|| EnvError::NotReset(self.id().into()))?;
        let force = if discrete_action(self.id(), 2, action)? == 1 {
            FORCE_MAG
        } else {
            -FORCE_MAG
        };
        let (costheta, sintheta) = (theta.cos(), theta.sin());
        let temp = (force + POLE_MASS_LENGTH * (theta_dot * theta_dot) * sintheta) / TOTAL_MASS;
        let thetaacc = (GRAVITY * sintheta - costheta * temp)
            / (LENGTH * (4.0 / 3.0 - MASS_POLE * (costheta * costheta) / TOTAL_MASS));
        let xacc = temp - POLE_MASS_LENGTH * thetaacc * costheta / TOTAL_MASS;
        let s = [
            x + TAU * x_dot,
            x_dot + TAU * xacc,
            theta + TAU * theta_dot,
            theta_dot + TAU * thetaacc,
        ];
        self.state = Some(s);
        let th = theta_threshold();
        let terminated = s[0] < -X_THRESHOLD || s[0] > X_THRESHOLD || s[2] < -th || s[2] > th;
        let reward = if !terminated {
            1.0
        } else if let Some(n) = self.steps_beyond_terminated.as_mut() {
            *n += 1;
            0.0
        } else {
            self.steps_beyond_terminated = Some(0);
            1.0
        };
        Ok(Step {
            obs: s.iter().map(|&v| to_f32(v)).collect(),
            reward,
            terminated,
            truncated: false,
            info: Info::default(),
        })
    }
    /// Sets `(x, x_dot, theta, theta_dot)` and clears the steps-beyond-terminated counter.
    fn set_state(&mut self, state: &EnvState) -> Result<Obs, EnvError> {
        let s = classic_state(self.id(), state, 4)?;
        let s = [s[0], s[1], s[2], s[3]];
        self.state = Some(s);
        self.steps_beyond_terminated = None;
        Ok(s.iter().map(|&v| to_f32(v)).collect())
    }
    fn max_episode_steps(&self) -> Option<usize> {
        Some(500)
    }
}
