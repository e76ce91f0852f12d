//! The MuJoCo engine shared by the locomotion tasks: Gymnasium's `MujocoEnv` (`mujoco_env.py`).

use super::assets::model_path;
use super::task::{ResetNoise, Task};
use crate::env::{continuous_action, Action, Env, EnvError, EnvState, Info, Obs, Step};
use crate::seeding::Seeder;
use crate::spaces::{BoxSpace, DType, Space};
use mujoco_rs::prelude::{MjData, MjModel};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use std::sync::Arc;

/// MuJoCo appends every warning to `MUJOCO_LOG.TXT` in the working directory (Gymnasium's
/// half_cheetah.xml triggers a harmless `settotalmass` deprecation warning); keep the console
/// message (stderr) and drop the file.
fn quiet_log_file() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let config = mujoco_rs::prelude::log_config().with_logto_file(false);
        // SAFETY: runs once, before this crate loads its first model; rac's envs reach MuJoCo
        // only through `MujocoEnv::new`, which passes here first, so no other thread reads the
        // configuration while it is written.
        unsafe { mujoco_rs::prelude::set_log_config(config) };
    });
}

/// A MuJoCo locomotion env: `step` sets `ctrl = action`, runs `frame_skip` `mj_step`s, then
/// `mj_rnePostConstraint` (for `cfrc_ext`), and computes observation, reward and termination with
/// the [`Task`]'s rules; `dt = timestep * frame_skip`.
pub struct MujocoEnv {
    task: Task,
    data: MjData<Arc<MjModel>>,
    init_qpos: Vec<f64>,
    dt: f64,
    seeder: Seeder,
    obs_space: Space,
    act_space: Space,
    was_reset: bool,
}

impl MujocoEnv {
    /// Loads the task's model from Gymnasium's XML (see [`super::assets_dir`]).
    pub fn new(task: Task) -> Result<Self, EnvError> {
        quiet_log_file();
        let path = model_path(task.xml)?;
        let model = MjModel::from_xml(&path).map_err(|e| {
            EnvError::Mujoco(format!("MuJoCo could not load {}: {e}", path.display()))
        })?;
        let model = Arc::new(model);
        let ffi = model.ffi();
        let (nq, nv, nu, nbody) = (
            ffi.nq as usize,
            ffi.nv as usize,
            ffi.nu as usize,
            ffi.nbody as usize,
        );
        let dt = ffi.opt.timestep * task.frame_skip as f64;
        let init_qpos = model.qpos0().to_vec();
        // Gymnasium: Box(low=ctrlrange[:, 0], high=ctrlrange[:, 1], dtype=float32).
        let f32_exact = |x: f64| f64::from(x as f32);
        let (low, high): (Vec<f64>, Vec<f64>) = model
            .actuator_ctrlrange()
            .iter()
            .map(|r| (f32_exact(r[0]), f32_exact(r[1])))
            .unzip();
        let contact_dim = if task.contact.is_some() {
            (nbody - 1) * 6
        } else {
            0
        };
        let obs_dim = nq - task.skipped_qpos + nv + contact_dim;
        debug_assert_eq!(low.len(), nu);
        let data = MjData::new(model);
        Ok(MujocoEnv {
            obs_space: Space::Box(BoxSpace::uniform(
                f64::NEG_INFINITY,
                f64::INFINITY,
                &[obs_dim],
                DType::Float64,
            )),
            act_space: Space::Box(BoxSpace::from_bounds(low, high, DType::Float32)),
            task,
            data,
            init_qpos,
            dt,
            seeder: Seeder::default(),
            was_reset: false,
        })
    }

    /// The task this env runs.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// `timestep * frame_skip`, the time one env step covers.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// `(qpos, qvel)` of the current state.
    pub fn state(&self) -> (Vec<f64>, Vec<f64>) {
        (self.data.qpos().to_vec(), self.data.qvel().to_vec())
    }

    fn observation(&self) -> Obs {
        self.task
            .observation(self.data.qpos(), self.data.qvel(), self.data.cfrc_ext())
    }

    /// The x coordinate whose change gives the forward velocity.
    fn x_position(&self) -> f64 {
        match self.task.velocity_body {
            Some(body) => self.data.xpos()[body][0],
            None => self.data.qpos()[0],
        }
    }

    /// Gymnasium's `set_state`: copy qpos and qvel, then `mj_forward`.
    fn write_state(&mut self, qpos: &[f64], qvel: &[f64]) {
        self.data.qpos_mut().copy_from_slice(qpos);
        self.data.qvel_mut().copy_from_slice(qvel);
        self.data.forward();
    }

    fn reset_info(&self) -> Info {
        Info {
            x_position: Some(self.data.qpos()[0]),
            ..Info::default()
        }
    }
}

impl Env for MujocoEnv {
    fn id(&self) -> &str {
        self.task.id
    }
    fn observation_space(&self) -> &Space {
        &self.obs_space
    }
    fn action_space(&self) -> &Space {
        &self.act_space
    }

    /// `mj_resetData`, then `reset_model`: `init_qpos`/`init_qvel` plus the task's reset noise.
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        self.data.reset();
        let s = self.task.reset_noise_scale;
        let rng = self.seeder.reset(seed);
        let qpos: Vec<f64> = self
            .init_qpos
            .iter()
            .map(|q| q + rng.random_range(-s..s))
            .collect();
        let nv = self.data.qvel().len();
        let qvel: Vec<f64> = match self.task.reset_noise {
            ResetNoise::Uniform => (0..nv).map(|_| rng.random_range(-s..s)).collect(),
            ResetNoise::UniformQposNormalQvel => (0..nv)
                .map(|_| s * <StandardNormal as Distribution<f64>>::sample(&StandardNormal, rng))
                .collect(),
        };
        self.write_state(&qpos, &qvel);
        self.was_reset = true;
        (self.observation(), self.reset_info())
    }

    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        if !self.was_reset {
            return Err(EnvError::NotReset(self.id().into()));
        }
        let a = continuous_action(self.task.id, &self.act_space, action)?;
        let x_before = self.x_position();
        self.data.ctrl_mut().copy_from_slice(a);
        for _ in 0..self.task.frame_skip {
            self.data.step();
        }
        self.data.rne_post_constraint();
        let x_after = self.x_position();
        let x_velocity = (x_after - x_before) / self.dt;
        let obs = self.observation();
        let healthy = self.task.is_healthy(self.data.qpos(), self.data.qvel());
        let (reward, terms) = self
            .task
            .reward(x_velocity, healthy, a, self.data.cfrc_ext());
        let terminated = !healthy;
        let info = Info {
            x_position: Some(self.data.qpos()[0]),
            x_velocity: Some(x_velocity),
            reward_terms: Some(terms),
            ..Info::default()
        };
        Ok(Step {
            obs,
            reward,
            terminated,
            truncated: false,
            info,
        })
    }

    /// Sets `qpos` (length nq) and `qvel` (length nv), then `mj_forward`, as Gymnasium's
    /// `env.unwrapped.set_state(qpos, qvel)` does.
    fn set_state(&mut self, state: &EnvState) -> Result<Obs, EnvError> {
        let (nq, nv) = (self.data.qpos().len(), self.data.qvel().len());
        match state {
            EnvState::Mujoco { qpos, qvel }
                if qpos.len() == nq
                    && qvel.len() == nv
                    && qpos.iter().chain(qvel).all(|v| v.is_finite()) =>
            {
                self.write_state(qpos, qvel);
                self.was_reset = true;
                Ok(self.observation())
            }
            EnvState::Mujoco { qpos, qvel } => Err(EnvError::InvalidState {
                env: self.id().into(),
                reason: format!(
                    "expected {nq} finite qpos and {nv} finite qvel values, got {} and {}",
                    qpos.len(),
                    qvel.len()
                ),
            }),
            EnvState::Classic { .. } => Err(EnvError::InvalidState {
                env: self.id().into(),
                reason: format!(
                    "{} is a MuJoCo env: give {{\"qpos\": [{nq} values], \"qvel\": [{nv} values]}}",
                    self.id()
                ),
            }),
        }
    }

    fn max_episode_steps(&self) -> Option<usize> {
        Some(1000)
    }
}
