//! The agent's building blocks against closed forms and numerical references: the tanh-Gaussian
//! log-density (direct formula and numerical integration), Polyak averaging at tau = 0, 1/2, 1,
//! and the losses against hand-computed values, including the SAC equivalence for shannon.

use burn::module::Module;
use burn::tensor::{Device, Tensor};
use rac_agent::continuous::actor::{tanh_gaussian_log_prob, TanhGaussianActor};
use rac_agent::continuous::critic::TwinQ;
use rac_agent::continuous::losses::{actor_loss, critic_loss, critic_target, discount};
use rac_agent::nets::init::hold;
use rac_agent::optim::polyak::polyak_update;
use rac_core::{parse_spec, DensityPhi};

fn values<const D: usize>(t: Tensor<D>) -> Vec<f64> {
    t.into_data().convert::<f64>().try_to_vec::<f64>().unwrap()
}

fn t1(xs: &[f64], dev: &Device) -> Tensor<1> {
    let xs: Vec<f32> = xs.iter().map(|&x| x as f32).collect();
    Tensor::from_floats(xs.as_slice(), dev)
}

fn col(xs: &[f64], dev: &Device) -> Tensor<2> {
    t1(xs, dev).reshape([xs.len() as i32, 1])
}

/// log of N(u; mean, s) / (1 - tanh(u)^2), in f64.
fn direct_log_prob(u: f64, mean: f64, log_std: f64) -> f64 {
    let s = log_std.exp();
    let z = (u - mean) / s;
    -0.5 * z * z - log_std - 0.5 * (2.0 * std::f64::consts::PI).ln() - (1.0 - u.tanh().powi(2)).ln()
}

#[test]
fn tanh_gaussian_log_prob_matches_the_direct_formula() {
    let _generator = hold();
    let dev = Device::flex();
    let us = [-3.0, -1.0, -0.2, 0.0, 0.5, 2.5];
    for &(mean, log_std) in &[(0.0, 0.0), (0.7, -1.0), (-1.5, 0.5)] {
        let got = values(tanh_gaussian_log_prob(
            col(&us, &dev),
            col(&[mean; 6], &dev),
            col(&[log_std; 6], &dev),
        ));
        for (u, g) in us.iter().zip(got) {
            let want = direct_log_prob(*u, mean, log_std);
            assert!(
                (g - want).abs() < 1e-4 * (1.0 + want.abs()),
                "u={u} mean={mean} log_std={log_std}: {g} vs {want} (tol 1e-4 rel, f32)"
            );
        }
    }
}

#[test]
fn tanh_gaussian_density_integrates_to_one() {
    let _generator = hold();
    // integral over a in (-1, 1) of pi(a) da = integral over u of pi(tanh u) (1 - tanh^2 u) du.
    let dev = Device::flex();
    for &(mean, log_std) in &[(0.0, 0.0), (1.2, -0.5), (-0.4, 0.8)] {
        let (lo, hi, n) = (
            mean - 12.0 * f64::exp(log_std),
            mean + 12.0 * f64::exp(log_std),
            4001,
        );
        let du = (hi - lo) / (n - 1) as f64;
        let us: Vec<f64> = (0..n).map(|i| lo + i as f64 * du).collect();
        let lp = values(tanh_gaussian_log_prob(
            col(&us, &dev),
            col(&vec![mean; n], &dev),
            col(&vec![log_std; n], &dev),
        ));
        let mass: f64 = us
            .iter()
            .zip(&lp)
            .map(|(u, l)| l.exp() * (1.0 - u.tanh().powi(2)) * du)
            .sum();
        assert!(
            (mass - 1.0).abs() < 1e-3,
            "mean={mean} log_std={log_std}: mass {mass} (tol 1e-3)"
        );
    }
}

#[test]
fn actor_samples_are_squashed_and_log_probs_finite_at_the_edges() {
    let _generator = hold();
    let dev = Device::flex();
    let actor = TanhGaussianActor::new(3, 2, &[16, 16], &dev);
    let obs = Tensor::<2>::from_floats([[0.1f32, -0.2, 0.3], [1e3, -1e3, 5e2]], &dev);
    // Huge noise saturates tanh: the stable log-Jacobian keeps log pi finite.
    let eps = Tensor::<2>::from_floats([[30.0f32, -30.0], [0.0, 1.0]], &dev);
    let sample = actor.sample_with(obs.clone(), eps);
    assert!(values(sample.action)
        .iter()
        .all(|a| (-1.0..=1.0).contains(a)));
    assert!(values(sample.log_prob).iter().all(|l| l.is_finite()));
    assert!(values(actor.deterministic(obs))
        .iter()
        .all(|a| a.abs() <= 1.0));
}

#[test]
fn polyak_update_interpolates_parameters() {
    let _generator = hold();
    let dev = Device::flex();
    let online = TwinQ::new(3, 1, &[8], &dev);
    let target = TwinQ::new(3, 1, &[8], &dev);
    let (obs, act) = (
        Tensor::<2>::ones([4, 3], &dev),
        Tensor::<2>::ones([4, 1], &dev).mul_scalar(0.5),
    );
    let q = |m: &TwinQ| values(m.forward(obs.clone(), act.clone()).0);
    let (q_online, q_target) = (q(&online), q(&target));
    let same = polyak_update(target.clone(), &online, 0.0);
    assert_eq!(q(&same), q_target, "tau = 0 leaves the target unchanged");
    let copy = polyak_update(target.clone(), &online, 1.0);
    for (a, b) in q(&copy).iter().zip(&q_online) {
        assert!(
            (a - b).abs() < 1e-6,
            "tau = 1 copies: {a} vs {b} (tol 1e-6)"
        );
    }
    // With one hidden layer Q is not linear in the parameters, so compare parameters directly.
    let half = polyak_update(target.clone(), &online, 0.5);
    let flat = |m: TwinQ| -> Vec<f64> { m.into_record_flat() };
    let (h, o, t) = (flat(half), flat(online), flat(target));
    for ((h, o), t) in h.iter().zip(&o).zip(&t) {
        assert!(
            (h - 0.5 * (o + t)).abs() < 1e-6,
            "tau = 1/2 averages (tol 1e-6)"
        );
    }
}

/// Every float parameter of a module, flattened in visiting order.
trait Flat {
    fn into_record_flat(self) -> Vec<f64>;
}

impl<M: Module> Flat for M {
    fn into_record_flat(self) -> Vec<f64> {
        struct V(Vec<f64>);
        impl burn::module::ModuleVisitor for V {
            fn visit_float<const D: usize>(&mut self, p: &burn::module::Param<Tensor<D>>) {
                self.0.extend(
                    p.val()
                        .into_data()
                        .convert::<f64>()
                        .try_to_vec::<f64>()
                        .unwrap(),
                );
            }
        }
        let mut v = V(Vec::new());
        self.visit(&mut v);
        v.0
    }
}

#[test]
fn losses_match_hand_computed_values_and_shannon_is_sac() {
    let _generator = hold();
    let dev = Device::flex();
    let (gamma, lambda) = (0.99, 0.2);
    let reward = [1.0, -0.5, 0.25];
    let terminated = [0.0, 1.0, 0.0];
    let next_q_min = [2.0, 3.0, -1.0];
    let next_log_prob = [-1.5, 0.3, 2.0];
    let shannon = parse_spec("shannon").unwrap();
    let y = values(critic_target(
        t1(&reward, &dev),
        discount(t1(&terminated, &dev), gamma),
        t1(&next_q_min, &dev),
        t1(&next_log_prob, &dev),
        &DensityPhi::from(shannon.clone()),
        lambda,
    ));
    for i in 0..3 {
        // SAC: y = r + gamma (1 - d) (min Qbar - alpha log pi), alpha = lambda.
        let sac =
            reward[i] + gamma * (1.0 - terminated[i]) * (next_q_min[i] - lambda * next_log_prob[i]);
        assert!(
            (y[i] - sac).abs() < 1e-5,
            "target {i}: {} vs SAC {sac} (tol 1e-5, f32)",
            y[i]
        );
    }
    let (q1, q2) = ([1.0, 2.0, 0.0], [1.5, 1.0, -0.5]);
    let loss = values(critic_loss(t1(&q1, &dev), t1(&q2, &dev), t1(&y, &dev)))[0];
    let want: f64 = (0..3)
        .map(|i| (q1[i] - y[i]).powi(2) + (q2[i] - y[i]).powi(2))
        .sum::<f64>()
        / 3.0;
    assert!(
        (loss - want).abs() < 1e-5,
        "critic loss {loss} vs {want} (tol 1e-5)"
    );
    // Actor: SAC's E[alpha log pi - min Q].
    let (log_prob, q_min) = ([-0.7, 0.1, 1.3], [5.0, -2.0, 0.5]);
    let got = values(actor_loss(
        t1(&log_prob, &dev),
        t1(&q_min, &dev),
        &DensityPhi::from(shannon.clone()),
        lambda,
    ))[0];
    let sac: f64 = (0..3).map(|i| lambda * log_prob[i] - q_min[i]).sum::<f64>() / 3.0;
    assert!(
        (got - sac).abs() < 1e-5,
        "actor loss {got} vs SAC {sac} (tol 1e-5)"
    );
    // Tsallis (k = 1/2, q = 2): phi(x) = (1 - x) / 2 on the density x = exp(log pi).
    let tsallis = parse_spec("tsallis").unwrap();
    let got = values(actor_loss(
        t1(&log_prob, &dev),
        t1(&q_min, &dev),
        &DensityPhi::from(tsallis.clone()),
        lambda,
    ))[0];
    let want: f64 = (0..3)
        .map(|i| -lambda * 0.5 * (1.0 - f64::exp(log_prob[i])) - q_min[i])
        .sum::<f64>()
        / 3.0;
    assert!(
        (got - want).abs() < 1e-5,
        "tsallis actor loss {got} vs {want} (tol 1e-5)"
    );
}
