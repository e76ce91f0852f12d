//! Gymnasium's classic-control environments in pure Rust: the same dynamics, rewards,
//! termination and limits, checked step for step against Gymnasium (tests/differential_classic.rs).
//!
//! Observations are Gymnasium's `float32` arrays, carried as `f64` values that are exact `f32`s;
//! the internal state is `float64`, as in Gymnasium.
//!
//! Each env keeps its spaces in the fields `obs_space` and `act_space`, built once in `new()`;
//! the two macros below write the code that is the same in all of them. They are defined before
//! the `mod` lines so that the env modules can use them.

/// Generates `impl Default for $env` that calls `$env::new()` (the envs take no parameters).
macro_rules! default_from_new {
    ($env:ident) => {
        impl Default for $env {
            fn default() -> Self {
                Self::new()
            }
        }
    };
}

/// Generates, inside `impl Env for ... { ... }`, the id and space getters of an env that keeps
/// its spaces in the fields `obs_space` and `act_space`:
///
/// - `fn id(&self) -> &str` returning the literal `$id`
/// - `fn observation_space(&self) -> &Space` returning `&self.obs_space`
/// - `fn action_space(&self) -> &Space` returning `&self.act_space`
macro_rules! id_and_spaces {
    ($id:literal) => {
        fn id(&self) -> &str {
            $id
        }
        fn observation_space(&self) -> &$crate::spaces::Space {
            &self.obs_space
        }
        fn action_space(&self) -> &$crate::spaces::Space {
            &self.act_space
        }
    };
}

mod cartpole;
mod mountain_car;
mod pendulum;

pub use cartpole::CartPole;
pub use mountain_car::MountainCarContinuous;
pub use pendulum::Pendulum;

/// Rounds to the nearest `f32`, as `np.array(x, dtype=np.float32)` does.
pub(crate) fn to_f32(x: f64) -> f64 {
    f64::from(x as f32)
}

/// Python's `x ** 2` (and `math.pow(x, 2)`): the C library's `pow(x, 2.0)`, which is not always
/// the correctly rounded `x * x` (e.g. 0.7992717661412074). `black_box` keeps LLVM from
/// rewriting the call into a multiplication.
pub(crate) fn py_square(x: f64) -> f64 {
    x.powf(std::hint::black_box(2.0))
}
