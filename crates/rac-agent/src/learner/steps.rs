//! The steps of an update once both losses are finite (Algorithm 1 of the paper; SAC's
//! Algorithm 1, Haarnoja et al. 2018): one Adam step of each network on its loss's gradients,
//! `theta <- theta - lr Adam(grad)`, and the Polyak update of the target critics,
//! `theta_bar <- tau theta + (1 - tau) theta_bar` ([`crate::optim::polyak`]), every
//! `target_update_interval` updates. The lambda step is the temperature's
//! ([`crate::learner::temperature::Temperature::update_tensor`]).

use crate::learner::threads::side_by_side;
use crate::optim::optimizer::Optimizer;
use crate::optim::polyak::polyak_update;
use burn::module::Module;
use burn::optim::GradientsParams;

/// One Adam step of the critics on `L_Q`'s gradients, then, when `tau` is given, the Polyak
/// update of the target critics.
pub(crate) fn critic_step<C: Module>(
    critic: &mut C,
    target: &mut C,
    opt: &mut Optimizer,
    grads: GradientsParams,
    lr: f64,
    tau: Option<f64>,
) {
    *critic = opt.step(lr, critic.clone(), grads);
    if let Some(tau) = tau {
        *target = polyak_update(target.clone(), critic, tau);
    }
}

/// One Adam step of the actor on `J_pi`'s gradients.
pub(crate) fn actor_step<A: Module>(
    actor: &mut A,
    opt: &mut Optimizer,
    grads: GradientsParams,
    lr: f64,
) {
    *actor = opt.step(lr, actor.clone(), grads);
}

/// Both steps of an update side by side: the critics' ([`critic_step`], with Polyak when `tau`
/// is given) on one thread and the actor's ([`actor_step`]) on the other.
pub(crate) fn steps_side_by_side<A: Module, C: Module>(
    (actor, actor_opt, actor_grads): (&mut A, &mut Optimizer, GradientsParams),
    (critic, target, critic_opt, critic_grads): (&mut C, &mut C, &mut Optimizer, GradientsParams),
    lr: f64,
    tau: Option<f64>,
) {
    side_by_side(
        || critic_step(critic, target, critic_opt, critic_grads, lr, tau),
        || actor_step(actor, actor_opt, actor_grads, lr),
    );
}
