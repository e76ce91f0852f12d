//! The discrete head and losses (Appendix H.2) against hand-computed values: rows sum to 1,
//! exact zeros are reachable and the all-zero case falls back to the softmax; the exact-
//! expectation target and policy loss, with `pi = 0` entries contributing nothing; for shannon
//! they are SAC-discrete's formulas.

use burn::tensor::{Device, Tensor};
use rac_agent::continuous::RacConfig;
use rac_agent::discrete::{
    discrete_actor_loss, discrete_critic_target, relu_leaky_backward, DiscreteActor, DiscreteBatch,
    DiscreteRac, RELU_BACKWARD_LEAK,
};
use rac_agent::learner::losses::discount;
use rac_agent::nets::init::{hold, seeded};
use rac_core::parse_spec;

fn values<const D: usize>(t: Tensor<D>) -> Vec<f64> {
    t.into_data().convert::<f64>().try_to_vec::<f64>().unwrap()
}

fn t2(rows: &[[f64; 3]], dev: &Device) -> Tensor<2> {
    let flat: Vec<f32> = rows.iter().flatten().map(|&x| x as f32).collect();
    Tensor::<1>::from_floats(flat.as_slice(), dev).reshape([rows.len() as i32, 3])
}

fn t1(xs: &[f64], dev: &Device) -> Tensor<1> {
    let xs: Vec<f32> = xs.iter().map(|&x| x as f32).collect();
    Tensor::from_floats(xs.as_slice(), dev)
}

#[test]
fn the_sparse_head_gives_distributions_with_exact_zeros() {
    let _generator = hold();
    let dev = Device::flex();
    dev.seed(3);
    let actor = DiscreteActor::new(&[4], 6, &[32], true, &dev);
    // Large inputs, so that the ReLU branch's pre-activation (bias +1) is often below 0.
    let obs = Tensor::<2>::random(
        [256, 4],
        burn::tensor::Distribution::Normal(0.0, 10.0),
        &dev,
    );
    let p = values(actor.probs(obs));
    let mut zeros = 0;
    for row in p.chunks(6) {
        let sum: f64 = row.iter().sum();
        assert!((sum - 1.0).abs() < 1e-5, "row sums to {sum} (tol 1e-5)");
        assert!(row.iter().all(|&x| (0.0..=1.0).contains(&x)));
        zeros += row.iter().filter(|&&x| x == 0.0).count();
    }
    assert!(zeros > 100, "only {zeros} zero entries in 256 x 6");
}

#[test]
fn the_relu_branch_is_a_relu_forward_with_a_leaky_backward() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    let z = Tensor::<1>::from_floats([-2.0, -0.5, 0.5, 3.0], &dev)
        .reshape([1, 4])
        .require_grad();
    let y = relu_leaky_backward(z.clone());
    assert_eq!(
        values(y.clone().inner()),
        vec![0.0, 0.0, 0.5, 3.0],
        "exact ReLU values"
    );
    let grads = y.sum().backward();
    let g = values(z.grad(&grads).unwrap());
    let leak = RELU_BACKWARD_LEAK;
    for (got, want) in g.iter().zip([leak, leak, 1.0, 1.0]) {
        assert!((got - want).abs() < 1e-7, "gradient {g:?} (tol 1e-7)");
    }
}

#[test]
fn discrete_losses_match_hand_computed_values() {
    let _generator = hold();
    let dev = Device::flex();
    let (gamma, lambda) = (0.9, 0.5);
    let probs = [[0.5, 0.5, 0.0], [1.0, 0.0, 0.0]];
    let q = [[1.0, 3.0, 100.0], [2.0, -1.0, 7.0]];
    let (reward, terminated) = ([1.0, 0.0], [0.0, 0.0]);
    let shannon = parse_spec("shannon").unwrap();
    let y = values(discrete_critic_target(
        t1(&reward, &dev),
        discount(t1(&terminated, &dev), gamma),
        t2(&probs, &dev),
        t2(&q, &dev),
        shannon.as_ref(),
        lambda,
    ));
    // SAC-discrete: y = r + gamma sum_a pi (Q - lambda log pi); the pi = 0 action adds nothing.
    let sac0 = 1.0 + 0.9 * (0.5 * (1.0 - 0.5 * 0.5f64.ln()) + 0.5 * (3.0 - 0.5 * 0.5f64.ln()));
    let sac1 = 0.0 + 0.9 * (1.0 * (2.0 - 0.0));
    assert!(
        (y[0] - sac0).abs() < 1e-5 && (y[1] - sac1).abs() < 1e-5,
        "{y:?} vs [{sac0}, {sac1}] (tol 1e-5)"
    );
    let loss = values(discrete_actor_loss(
        t2(&probs, &dev),
        t2(&q, &dev),
        shannon.as_ref(),
        lambda,
    ))[0];
    // sum_a pi (lambda log pi - Q), averaged over states.
    let want = ((0.5 * (0.5 * 0.5f64.ln() - 1.0) + 0.5 * (0.5 * 0.5f64.ln() - 3.0)) + (-2.0)) / 2.0;
    assert!(
        (loss - want).abs() < 1e-5,
        "actor loss {loss} vs {want} (tol 1e-5)"
    );
    // Tsallis (k = 1/2, q = 2): f(x) = x (1 - x) / 2.
    let tsallis = parse_spec("tsallis").unwrap();
    let loss = values(discrete_actor_loss(
        t2(&probs, &dev),
        t2(&q, &dev),
        tsallis.as_ref(),
        lambda,
    ))[0];
    let f = |x: f64| x * (1.0 - x) / 2.0;
    let want = ((-lambda * (f(0.5) + f(0.5)) - 2.0) + (-lambda * f(1.0) - 2.0)) / 2.0;
    assert!(
        (loss - want).abs() < 1e-5,
        "tsallis actor loss {loss} vs {want} (tol 1e-5)"
    );
}

#[test]
fn the_discrete_learner_fits_terminal_rewards() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    dev.seed(0);
    for spec in ["shannon", "tsallis", "cos"] {
        let reg = parse_spec(spec).unwrap();
        let config = RacConfig {
            hidden: vec![32, 32],
            lr: 3e-3,
            ..RacConfig::default()
        };
        let mut rac = DiscreteRac::new(&[4], 3, reg, 0.1, config, &dev);
        let b = 64;
        let batch = DiscreteBatch {
            obs: Tensor::random([b, 4], burn::tensor::Distribution::Uniform(-1.0, 1.0), &dev),
            action: Tensor::from_ints(
                (0..b as i64).map(|i| i % 3).collect::<Vec<_>>().as_slice(),
                &dev,
            ),
            reward: Tensor::ones([b], &dev),
            next_obs: Tensor::random([b, 4], burn::tensor::Distribution::Uniform(-1.0, 1.0), &dev),
            terminated: Tensor::ones([b], &dev),
        };
        let first = rac.update(&batch).unwrap();
        let mut last = first;
        for _ in 0..200 {
            last = rac.update(&batch).unwrap();
        }
        assert!(
            (last.q_mean - 1.0).abs() < 0.1,
            "{spec}: Q mean {} (want 1 +- 0.1)",
            last.q_mean
        );
        assert!(
            last.critic_loss < first.critic_loss,
            "{spec}: critic loss {} -> {}",
            first.critic_loss,
            last.critic_loss
        );
    }
}

#[test]
fn the_discrete_learner_on_minatar_sized_grids_uses_the_cnn_and_fits_a_target() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    dev.seed(2);
    let config = RacConfig {
        hidden: vec![128],
        lr: 1e-3,
        ..RacConfig::default()
    };
    let mut rac = DiscreteRac::new(
        &[10, 10, 4],
        6,
        parse_spec("tsallis").unwrap(),
        0.1,
        config,
        &dev,
    );
    let b = 32;
    let grid = || {
        Tensor::<2>::random(
            [b, 400],
            burn::tensor::Distribution::Uniform(0.0, 1.0),
            &dev,
        )
        .greater_elem(0.8)
        .float()
    };
    let batch = DiscreteBatch {
        obs: grid(),
        action: Tensor::from_ints(
            (0..b as i64).map(|i| i % 6).collect::<Vec<_>>().as_slice(),
            &dev,
        ),
        reward: Tensor::ones([b], &dev),
        next_obs: grid(),
        terminated: Tensor::ones([b], &dev),
    };
    let probs = values(rac.state.actor.probs(batch.obs.clone()).inner());
    assert_eq!(probs.len(), b * 6);
    let mut last = rac.update(&batch).unwrap();
    for _ in 0..150 {
        last = rac.update(&batch).unwrap();
    }
    assert!(
        (last.q_mean - 1.0).abs() < 0.1,
        "Q mean {} (want 1 +- 0.1)",
        last.q_mean
    );
}

/// The sparse head's logit decay: the policy loss is the paper's plus `c E_s[mean_a z_1^2]`
/// (checked on the first update's reported loss, to f32 rounding), it pulls the softmax logits
/// in (their mean square after 100 updates is smaller than without it), and the softmax head
/// of shannon ignores it (bit for bit the same update).
#[test]
fn the_logit_decay_adds_its_term_to_the_sparse_policy_loss_only() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    let b = 32;
    let batch = DiscreteBatch {
        obs: Tensor::random([b, 4], burn::tensor::Distribution::Uniform(-2.0, 2.0), &dev),
        action: Tensor::from_ints(
            (0..b as i64).map(|i| i % 3).collect::<Vec<_>>().as_slice(),
            &dev,
        ),
        reward: Tensor::from_floats(
            (0..b)
                .map(|i| (i % 5) as f32)
                .collect::<Vec<_>>()
                .as_slice(),
            &dev,
        ),
        next_obs: Tensor::random([b, 4], burn::tensor::Distribution::Uniform(-2.0, 2.0), &dev),
        terminated: Tensor::zeros([b], &dev),
    };
    let build = |spec: &str, c: f64| {
        let config = RacConfig {
            hidden: vec![16],
            lr: 1e-2,
            logit_decay: c,
            ..RacConfig::default()
        };
        seeded(&dev, 5, || {
            DiscreteRac::new(&[4], 3, parse_spec(spec).unwrap(), 0.1, config, &dev)
        })
    };
    let square = |rac: &DiscreteRac| {
        let (_, z_1) = rac.state.actor.probs_and_logits(batch.obs.clone());
        let z_1 = values(z_1.expect("the sparse head reports its logits").inner());
        z_1.iter().map(|z| z * z).sum::<f64>() / z_1.len() as f64
    };
    let c = 0.5;
    let (mut plain, mut decayed) = (build("tsallis", 0.0), build("tsallis", c));
    let before = square(&decayed);
    let (l0, l1) = (
        plain.update(&batch).unwrap().actor_loss,
        decayed.update(&batch).unwrap().actor_loss,
    );
    assert!(
        (l1 - l0 - c * before).abs() < 1e-5 * (1.0 + l0.abs()),
        "loss {l1} - {l0} != c * {before} (tol 1e-5 relative)"
    );
    for _ in 0..100 {
        plain.update(&batch).unwrap();
        decayed.update(&batch).unwrap();
    }
    let (free, pulled) = (square(&plain), square(&decayed));
    assert!(
        pulled < free,
        "mean z_1^2 {pulled} with the decay, {free} without"
    );

    let probe = |rac: &DiscreteRac| values(rac.state.actor.probs(batch.obs.clone()).inner());
    let (mut a, mut b) = (build("shannon", 0.0), build("shannon", c));
    assert!(a
        .state
        .actor
        .probs_and_logits(batch.obs.clone())
        .1
        .is_none());
    for _ in 0..5 {
        a.update(&batch).unwrap();
        b.update(&batch).unwrap();
    }
    assert_eq!(
        probe(&a),
        probe(&b),
        "shannon's softmax head has no logit decay"
    );
}
