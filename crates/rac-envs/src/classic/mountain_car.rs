//! `MountainCarContinuous-v0` (gymnasium/envs/classic_control/continuous_mountain_car.py).

use super::{py_square, to_f32};
use crate::env::{
    classic_state, continuous_action, Action, Env, EnvError, EnvState, Info, Obs, Step,
};
use crate::numpy::nep50::{Kind, Scalar};
use crate::seeding::Seeder;
use crate::spaces::{BoxSpace, DType, Space};
use rand::Rng;

const MIN_POSITION: f64 = -1.2;
const MAX_POSITION: f64 = 0.6;
const MAX_SPEED: f64 = 0.07;
const GOAL_POSITION: f64 = 0.45;
const GOAL_VELOCITY: f64 = 0.0;
const POWER: f64 = 0.0015;

/// Drive an underpowered car up a hill. State `(position, velocity)`, action a force in
/// `[-1, 1]` (clipped by the env), reward `100 * reached - 0.1 a^2`; terminates at
/// `position >= 0.45`, `velocity >= 0`.
///
/// Gymnasium stores the state as `float32` after every step (but `float64` after reset) and
/// then mixes it with Python floats, so parts of a step run in float32 under NumPy's promotion
/// rules; [`crate::numpy::nep50`] reproduces them, so traces match Gymnasium's to the last bit.
pub struct MountainCarContinuous {
    state: Option<[f64; 2]>,
    /// The NumPy type of the state's elements: float32 after a step, float64 after a reset.
    state_kind: Kind,
    seeder: Seeder,
    obs_space: Space,
    act_space: Space,
}

default_from_new!(MountainCarContinuous);

impl MountainCarContinuous {
    /// An unseeded env; `reset` starts the first episode.
    pub fn new() -> Self {
        MountainCarContinuous {
            state: None,
            state_kind: Kind::F64,
            seeder: Seeder::default(),
            obs_space: Space::Box(BoxSpace::from_bounds(
                vec![to_f32(MIN_POSITION), to_f32(-MAX_SPEED)],
                vec![to_f32(MAX_POSITION), to_f32(MAX_SPEED)],
                DType::Float32,
            )),
            act_space: Space::Box(BoxSpace::uniform(-1.0, 1.0, &[1], DType::Float32)),
        }
    }

    fn obs(s: [f64; 2]) -> Obs {
        vec![to_f32(s[0]), to_f32(s[1])]
    }
}

impl Env for MountainCarContinuous {
    id_and_spaces!("MountainCarContinuous-v0");
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        let rng = self.seeder.reset(seed);
        let s = [rng.random_range(-0.6..-0.4), 0.0];
        self.state = Some(s);
        self.state_kind = Kind::F64;
        (Self::obs(s), Info::default())
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        let [position, velocity] = self
            .state
            .ok_or_else(|| EnvError::NotReset(self.id().into()))?;
        let a = continuous_action(self.id(), &self.act_space, action)?[0];
        // The step of continuous_mountain_car.py, line by line, with NumPy's scalar types.
        let py = Scalar::py;
        let action0 = Scalar::new(a, Kind::F64);
        let mut position = Scalar::new(position, self.state_kind);
        let mut velocity = Scalar::new(velocity, self.state_kind);
        let force = action0.py_max(py(-1.0)).py_min(py(1.0));
        let cos = py(py(3.0).mul(position).value.cos());
        velocity = velocity.add(force.mul(py(POWER)).sub(py(0.0025).mul(cos)));
        if velocity.gt(py(MAX_SPEED)) {
            velocity = py(MAX_SPEED);
        }
        if velocity.lt(py(-MAX_SPEED)) {
            velocity = py(-MAX_SPEED);
        }
        position = position.add(velocity);
        if position.gt(py(MAX_POSITION)) {
            position = py(MAX_POSITION);
        }
        if position.lt(py(MIN_POSITION)) {
            position = py(MIN_POSITION);
        }
        if position.eq(py(MIN_POSITION)) && velocity.lt(py(0.0)) {
            velocity = py(0.0);
        }
        let terminated = position.ge(py(GOAL_POSITION)) && velocity.ge(py(GOAL_VELOCITY));
        let reward = if terminated { 100.0 } else { 0.0 } - py_square(a) * 0.1;
        let s = [to_f32(position.value), to_f32(velocity.value)];
        self.state = Some(s);
        self.state_kind = Kind::F32;
        Ok(Step {
            obs: Self::obs(s),
            reward,
            terminated,
            truncated: false,
            info: Info::default(),
        })
    }
    /// Sets `(position, velocity)` as a float64 state, like `env.unwrapped.state = np.array(...)`.
    fn set_state(&mut self, state: &EnvState) -> Result<Obs, EnvError> {
        let s = classic_state(self.id(), state, 2)?;
        let s = [s[0], s[1]];
        self.state = Some(s);
        self.state_kind = Kind::F64;
        Ok(Self::obs(s))
    }
    fn max_episode_steps(&self) -> Option<usize> {
        Some(999)
    }
}
