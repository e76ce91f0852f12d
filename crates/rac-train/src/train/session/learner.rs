//! The agent the loop drives: continuous (tanh-Gaussian) or discrete (Appendix H.2) RAC, chosen
//! by the env's action space, behind the one [`Agent`] trait; and the loop's own part of acting
//! (the warm-up's uniform actions, the env's form of an action).

use burn::tensor::Device;
use rac_agent::continuous::{ContinuousRac, RacConfig};
use rac_agent::discrete::DiscreteRac;
use rac_agent::learner::agent::Agent;
use rac_agent::learner::temperature::LambdaSetting;
use rac_core::SharedRegularizer;
use rac_envs::{Action, Space};
use rand::Rng;

pub use rac_agent::learner::agent::Mode;

/// The learner for `action_space` (a `Box` in [-1, 1] after `RescaleAction`, or `Discrete`),
/// its networks initialized from `seed`; a discrete agent on `[H, W, C]` grid observations gets
/// MinAtar's CNN.
///
/// The networks are built under [`rac_agent::nets::init::seeded`], so that learners built at the
/// same time on several threads (a population's members) each get the networks of their own
/// seed.
pub fn make_agent(
    obs_space: &Space,
    action_space: &Space,
    reg: SharedRegularizer,
    lambda: LambdaSetting,
    config: RacConfig,
    dev: &Device,
    seed: u64,
) -> Box<dyn Agent> {
    let obs_shape = match obs_space {
        Space::Box(b) => b.shape.clone(),
        Space::Discrete { .. } => vec![1],
    };
    rac_agent::nets::init::seeded(dev, seed, || -> Box<dyn Agent> {
        match action_space {
            Space::Discrete { n } => {
                Box::new(DiscreteRac::new(&obs_shape, *n, reg, lambda, config, dev))
            }
            Space::Box(b) => Box::new(ContinuousRac::new(
                obs_space.flat_dim(),
                b.flat_dim(),
                reg,
                lambda,
                config,
                dev,
            )),
        }
    })
}

/// Values stored per action in the replay buffer (the index for discrete actions).
pub fn stored_action_dim(action_space: &Space) -> usize {
    action_space.flat_dim()
}

/// A uniformly random action (the warm-up before learning starts).
pub fn random_action(action_space: &Space, rng: &mut impl Rng) -> Action {
    match action_space {
        Space::Discrete { n } => Action::Discrete(rng.random_range(0..*n)),
        Space::Box(b) => Action::Continuous(
            (0..b.flat_dim())
                .map(|_| rng.random_range(-1.0..1.0))
                .collect(),
        ),
    }
}
