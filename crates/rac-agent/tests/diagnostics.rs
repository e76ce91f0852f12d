//! The diagnostics of an update (`rac_agent::learner::diagnostics`) against values computed here from the
//! same networks: the discrete policy's entropy, `max pi`, the critics' spread, the twin gap, the
//! TD error against the critic target, and gradient norms that are finite and positive. Asking
//! for them leaves the update bit for bit the same, and an update not asked measures nothing.

use burn::module::Module;
use burn::tensor::{Device, Tensor};
use rac_agent::continuous::{ContinuousRac, RacConfig};
use rac_agent::discrete::{discrete_critic_target, DiscreteRac};
use rac_agent::learner::agent::Learner;
use rac_agent::learner::losses::discount;
use rac_agent::nets::init::{hold, seeded};
use rac_core::parse_spec;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

mod support;
use rac_agent::learner::agent::HostRows;
use support::data;

fn values<const D: usize>(t: Tensor<D>) -> Vec<f64> {
    t.into_data().convert::<f64>().try_to_vec::<f64>().unwrap()
}

fn discrete(reg: &str, dev: &Device) -> DiscreteRac {
    let config = RacConfig {
        hidden: vec![16, 16],
        ..RacConfig::default()
    };
    seeded(dev, 7, || {
        DiscreteRac::new(&[4], 3, parse_spec(reg).unwrap(), 0.1, config, dev)
    })
}

#[test]
fn the_discrete_diagnostics_are_the_values_of_the_networks_before_the_step() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    let plain = dev.clone().inner();
    let data = data(16);
    let b = 16;
    for reg in ["shannon", "tsallis"] {
        let mut rac = discrete(reg, &dev);
        // The values the diagnostics must report, from the networks before the update.
        let obs = Tensor::<1>::from_floats(data.obs.as_slice(), &plain).reshape([b as i32, 4]);
        let next =
            Tensor::<1>::from_floats(data.next_obs.as_slice(), &plain).reshape([b as i32, 4]);
        let p = values(rac.state.actor.valid_probs(obs.clone()));
        let q = values(rac.state.critic.valid().min_q(obs.clone()));
        let (q1, q2) = rac.state.critic.valid().forward(obs);
        let (q1, q2) = (values(q1), values(q2));
        let y = values(discrete_critic_target(
            Tensor::from_floats(data.reward.as_slice(), &plain),
            discount(
                Tensor::from_floats(data.terminated.as_slice(), &plain),
                0.99,
            ),
            rac.state.actor.valid_probs(next.clone()),
            rac.state.critic_target.min_q(next),
            rac.reg.as_ref(),
            0.1,
        ));
        let rows = |v: &[f64]| v.chunks(3).map(|r| r.to_vec()).collect::<Vec<_>>();
        let (p, q, q1, q2) = (rows(&p), rows(&q), rows(&q1), rows(&q2));
        let mean = |f: &dyn Fn(usize) -> f64| (0..b).map(f).sum::<f64>() / b as f64;
        let entropy = mean(&|i| {
            -p[i]
                .iter()
                .filter(|&&x| x > 0.0)
                .map(|x| x * x.ln())
                .sum::<f64>()
        });
        let max_prob = mean(&|i| p[i].iter().cloned().fold(0.0, f64::max));
        let spread = mean(&|i| {
            let (lo, hi) = q[i]
                .iter()
                .fold((f64::MAX, f64::MIN), |(l, h), &x| (l.min(x), h.max(x)));
            hi - lo
        });
        let a = |i: usize| data.action[i] as usize;
        let twin_gap = mean(&|i| (q1[i][a(i)] - q2[i][a(i)]).abs());
        let td = mean(&|i| 0.5 * ((q1[i][a(i)] - y[i]).abs() + (q2[i][a(i)] - y[i]).abs()));
        let target = mean(&|i| y[i]);

        let mut rng = ChaCha8Rng::seed_from_u64(0);
        rac.request_diagnostics();
        let m = Learner::update(&mut rac, data.batch().into(), &dev, &mut rng).unwrap();
        let d = m.diagnostics;
        // f32 networks against f64 sums here: 1e-4 relative.
        let close = |name: &str, got: Option<f64>, want: f64| {
            let got = got.unwrap_or_else(|| panic!("{reg}: {name} not measured"));
            assert!(
                (got - want).abs() <= 1e-4 * (1.0 + want.abs()),
                "{reg}: {name} {got} vs {want} (tol 1e-4 relative)"
            );
        };
        close("entropy", d.entropy, entropy);
        close("max_prob", d.max_prob, max_prob);
        close("q_spread", d.q_spread, spread);
        close("twin_gap", d.twin_gap, twin_gap);
        close("td_error", d.td_error, td);
        close("target_mean", d.target_mean, target);
        for (name, norm) in [("critic", d.critic_grad_norm), ("actor", d.actor_grad_norm)] {
            let norm = norm.unwrap();
            assert!(
                norm.is_finite() && norm > 0.0,
                "{reg}: {name} gradient norm {norm}"
            );
        }
        // The next update was not asked: nothing measured.
        let m = Learner::update(&mut rac, data.batch().into(), &dev, &mut rng).unwrap();
        assert!(
            m.diagnostics.named().is_empty(),
            "{reg}: {:?}",
            m.diagnostics
        );
    }
}

#[test]
fn asking_for_diagnostics_leaves_the_updates_bit_for_bit_the_same() {
    let _generator = hold();
    let dev = Device::flex().autodiff();
    let plain = dev.clone().inner();
    let rows = data(32);
    let probe = Tensor::<1>::from_floats(rows.obs.as_slice(), &plain).reshape([32, 4]);
    // Discrete (tsallis: the sparse head) and continuous, 5 updates each, diagnostics on every
    // update of one learner and on none of the other.
    let mut finals = Vec::new();
    for diagnose in [false, true] {
        let mut rac = discrete("tsallis", &dev);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..5 {
            if diagnose {
                rac.request_diagnostics();
            }
            Learner::update(&mut rac, rows.batch().into(), &dev, &mut rng).unwrap();
        }
        let q = values(rac.state.critic.valid().min_q(probe.clone()));
        finals.push((values(rac.state.actor.valid_probs(probe.clone())), q));
    }
    assert_eq!(
        finals[0], finals[1],
        "discrete: diagnostics changed the update"
    );

    let continuous = HostRows {
        action: (0..64).map(|k| (k as f32 * 0.71).sin() * 0.9).collect(),
        ..data(32)
    };
    let mut finals = Vec::new();
    for diagnose in [false, true] {
        let config = RacConfig {
            hidden: vec![16, 16],
            ..RacConfig::default()
        };
        let mut rac = seeded(&dev, 11, || {
            ContinuousRac::new(4, 2, parse_spec("exp").unwrap(), 0.1, config, &dev)
        });
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let mut last = None;
        for _ in 0..5 {
            if diagnose {
                rac.request_diagnostics();
            }
            last =
                Some(Learner::update(&mut rac, continuous.batch().into(), &dev, &mut rng).unwrap());
        }
        let d = last.unwrap().diagnostics;
        assert_eq!(d.entropy.is_some(), diagnose);
        assert_eq!(d.critic_grad_norm.is_some(), diagnose);
        let a = Tensor::<1>::from_floats(&continuous.action[..64], &plain).reshape([32, 2]);
        finals.push(values(rac.state.critic.valid().min_q(probe.clone(), a)));
    }
    assert_eq!(
        finals[0], finals[1],
        "continuous: diagnostics changed the update"
    );
}
