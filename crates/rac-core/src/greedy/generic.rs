//! The exact generic greedy step: any regularizer, including `min` and user ones.

use super::{check_input, mu_bracket, smoothed_value, GreedyError, GreedyStep};
use crate::regularizer::Regularizer;

/// Solves Theorem 1 for any regularizer: `mu` is the root of
/// `h(mu) = sum_a max{g((mu - q_a)/lambda), 0} - 1` (Lemma 1: `h` is continuous and strictly
/// decreasing where it is positive), found by Newton's method safeguarded by bisection inside
/// the tightened bracket of Lemma 1 (`mu_bracket`), with
/// `h'(mu) = sum_{a in support} 1 / (lambda f''(pi(a)))`; the inner `g` is the regularizer's
/// (closed form, or safeguarded Newton on `f'`). Stops when `|h(mu)| <= 1e-14` or the bracket
/// is below `1e-13 (1 + |mu|)`; the policy is then renormalized (a change below 1e-13).
pub fn greedy_generic(
    reg: &(impl Regularizer + ?Sized),
    q: &[f64],
    lambda: f64,
) -> Result<GreedyStep, GreedyError> {
    check_input(q, lambda)?;
    if q.len() == 1 {
        return Ok(GreedyStep {
            policy: vec![1.0],
            mu: q[0] + lambda * reg.f_prime(1.0),
            value: q[0] + lambda * reg.f(1.0),
        });
    }
    let policy_at =
        |mu: f64| -> Vec<f64> { q.iter().map(|qa| reg.g((mu - qa) / lambda)).collect() };
    let (mut lo, mut hi) = mu_bracket(|x| reg.f_prime(x), q, lambda);
    let mut mu = 0.5 * (lo + hi);
    for _ in 0..200 {
        let policy = policy_at(mu);
        let h = policy.iter().sum::<f64>() - 1.0;
        if h.abs() <= 1e-14 {
            break;
        }
        if h > 0.0 {
            lo = mu;
        } else {
            hi = mu;
        }
        if hi - lo <= 1e-13 * (1.0 + mu.abs()) {
            mu = 0.5 * (lo + hi);
            break;
        }
        let slope: f64 = policy
            .iter()
            .filter(|p| **p > 0.0 && **p < 1.0)
            .map(|p| 1.0 / (lambda * reg.f_second(*p)))
            .sum();
        let newton = mu - h / slope;
        mu = if slope.is_finite() && slope < 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    let mut policy = policy_at(mu);
    let total: f64 = policy.iter().sum();
    policy.iter_mut().for_each(|p| *p /= total);
    let value = smoothed_value(reg, q, &policy, lambda);
    Ok(GreedyStep { policy, mu, value })
}
