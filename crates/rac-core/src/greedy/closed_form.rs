//! Closed forms of the greedy step (Theorem 1) for shannon and Tsallis regularizers.

use super::{check_input, mu_bracket, GreedyError, GreedyStep};
use crate::regularizer::{Regularizer, Tsallis};

/// Shannon, `phi(x) = -ln x` with temperature `lambda`: `pi = softmax(q / lambda)`,
/// `T_lambda = lambda logsumexp(q / lambda)`, `mu = T_lambda - lambda` (from
/// `q_a + lambda (-ln pi_a - 1) = mu`).
///
/// Theorem 2: every probability is positive. Where `exp((q_a - q_max)/lambda)` underflows in
/// `f64` (below ~1e-308) the probability is floored at `f64::MIN_POSITIVE` instead of 0, so a
/// softmax policy is never reported sparse.
pub fn softmax_step(q: &[f64], lambda: f64) -> Result<GreedyStep, GreedyError> {
    check_input(q, lambda)?;
    let q_max = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let weights: Vec<f64> = q.iter().map(|qa| ((qa - q_max) / lambda).exp()).collect();
    let total: f64 = weights.iter().sum();
    let value = q_max + lambda * total.ln();
    Ok(GreedyStep {
        policy: weights
            .iter()
            .map(|w| (w / total).max(f64::MIN_POSITIVE))
            .collect(),
        mu: value - lambda,
        value,
    })
}

/// Tsallis with `q = 2`, `phi(x) = k (1 - x)`: with `z = q / (2 k lambda)`, `pi = sparsemax(z)
/// = max(z - tau, 0)` where `tau` is found by sorting (Martins and Astudillo, 2016; the closed
/// form of Lee et al., 2018, quoted in Appendix F); `mu = k lambda (1 + 2 tau)`.
pub fn sparsemax_step(q: &[f64], lambda: f64, k: f64) -> Result<GreedyStep, GreedyError> {
    check_input(q, lambda)?;
    let scale = 2.0 * k * lambda;
    let z: Vec<f64> = q.iter().map(|qa| qa / scale).collect();
    let mut sorted = z.clone();
    sorted.sort_by(|a, b| b.total_cmp(a));
    let (mut cumsum, mut tau) = (0.0, 0.0);
    for (i, zi) in sorted.iter().enumerate() {
        cumsum += zi;
        let candidate = (cumsum - 1.0) / (i + 1) as f64;
        if zi - candidate > 0.0 {
            tau = candidate;
        } else {
            break;
        }
    }
    let policy: Vec<f64> = z.iter().map(|zi| (zi - tau).max(0.0)).collect();
    let reg = Tsallis::new(k, 2.0).expect("k > 0 is checked by the regularizer");
    let value = super::smoothed_value(&reg, q, &policy, lambda);
    Ok(GreedyStep {
        policy,
        mu: k * lambda * (1.0 + 2.0 * tau),
        value,
    })
}

/// General Tsallis `phi(x) = k/(q-1) (1 - x^(q-1))`: the entmax bisection (Blondel et al.,
/// 2019; Peters et al., 2019): bisection on `mu` with the closed-form
/// `g(y) = ((1 - y (q-1)/k) / q)^(1/(q-1))`, run until the bracket stops shrinking
/// (width <= 1e-15 (1 + |mu|)).
pub fn entmax_bisection(
    q: &[f64],
    lambda: f64,
    k: f64,
    index: f64,
) -> Result<GreedyStep, GreedyError> {
    check_input(q, lambda)?;
    let reg = Tsallis::new(k, index).expect("entmax is built from a valid Tsallis");
    let pi_of = |mu: f64| -> Vec<f64> { q.iter().map(|qa| reg.g((mu - qa) / lambda)).collect() };
    let (mut lo, mut hi) = mu_bracket(|x| reg.f_prime(x), q, lambda);
    for _ in 0..300 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi || hi - lo <= 1e-15 * (1.0 + mid.abs()) {
            break;
        }
        if pi_of(mid).iter().sum::<f64>() > 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mu = 0.5 * (lo + hi);
    let mut policy = pi_of(mu);
    let total: f64 = policy.iter().sum();
    policy.iter_mut().for_each(|p| *p /= total);
    let value = super::smoothed_value(&reg, q, &policy, lambda);
    Ok(GreedyStep { policy, mu, value })
}
