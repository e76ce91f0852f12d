//! Combinators that keep Assumption 1 (Propositions 1 and 2): positive weighted sums and the
//! pointwise minimum.

use burn::tensor::Tensor;

use super::{number, ClosedForm, ParamError, Regularizer, SharedRegularizer};

/// `phi = sum_i w_i phi_i` with `w_i >= 0` and at least one `w_i > 0` (Proposition 1).
///
/// Proposition 2: the sum can be sparse only if every term with `w_i > 0` can
/// (`f'(0) = sum_i w_i f_i'(0)` is finite iff every such `f_i'(0)` is).
#[derive(Debug, Clone)]
pub struct WeightedSum {
    terms: Vec<(f64, SharedRegularizer)>,
}

impl WeightedSum {
    /// Builds the sum; errors on a negative or non-finite weight, or when all weights are 0.
    pub fn new(terms: Vec<(f64, SharedRegularizer)>) -> Result<Self, ParamError> {
        for (w, _) in &terms {
            super::check_param(
                "weighted sum",
                "weight",
                *w,
                *w >= 0.0,
                "weights must be >= 0",
            )?;
        }
        let total: f64 = terms.iter().map(|(w, _)| w).sum();
        super::check_param(
            "weighted sum",
            "sum of weights",
            total,
            total > 0.0,
            "at least one weight must be > 0",
        )?;
        Ok(Self { terms })
    }
    /// The `(w_i, phi_i)` terms, zero weights included.
    pub fn terms(&self) -> &[(f64, SharedRegularizer)] {
        &self.terms
    }
    fn active(&self) -> impl Iterator<Item = &(f64, SharedRegularizer)> {
        self.terms.iter().filter(|(w, _)| *w > 0.0)
    }
    fn combine(&self, each: impl Fn(&dyn Regularizer) -> f64) -> f64 {
        self.active().map(|(w, r)| w * each(r.as_ref())).sum()
    }
    fn combine_tensor(&self, each: impl Fn(&dyn Regularizer) -> Tensor<1>) -> Tensor<1> {
        self.active()
            .map(|(w, r)| each(r.as_ref()).mul_scalar(*w))
            .reduce(|a, b| a + b)
            .expect("WeightedSum::new guarantees an active term")
    }
}

impl Regularizer for WeightedSum {
    fn name(&self) -> String {
        let parts: Vec<String> = self
            .terms
            .iter()
            .map(|(w, r)| format!("{}*{}", number(*w), r.name()))
            .collect();
        parts.join(" + ")
    }
    fn phi(&self, x: f64) -> f64 {
        self.combine(|r| r.phi(x))
    }
    fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1> {
        self.combine_tensor(|r| r.phi_tensor(x.clone()))
    }
    fn phi_prime(&self, x: f64) -> f64 {
        self.combine(|r| r.phi_prime(x))
    }
    fn f(&self, x: f64) -> f64 {
        self.combine(|r| r.f(x))
    }
    fn f_prime(&self, x: f64) -> f64 {
        self.combine(|r| r.f_prime(x))
    }
    fn f_second(&self, x: f64) -> f64 {
        self.combine(|r| r.f_second(x))
    }
    fn f_prime_at_zero(&self) -> f64 {
        self.combine(|r| r.f_prime_at_zero())
    }
    /// A single active term `w * phi` keeps its closed form with the weight folded into it.
    fn closed_form(&self) -> ClosedForm {
        let mut active = self.active();
        match (active.next(), active.next()) {
            (Some((w, r)), None) => match r.closed_form() {
                ClosedForm::Softmax { scale } => ClosedForm::Softmax { scale: scale * w },
                ClosedForm::Sparsemax { k } => ClosedForm::Sparsemax { k: k * w },
                ClosedForm::Entmax { k, q } => ClosedForm::Entmax { k: k * w, q },
                ClosedForm::None => ClosedForm::None,
            },
            _ => ClosedForm::None,
        }
    }
    fn f_tensor(&self, p: Tensor<1>) -> Tensor<1> {
        self.combine_tensor(|r| r.f_tensor(p.clone()))
    }
    fn phi_from_log_prob(&self, log_p: Tensor<1>) -> Tensor<1> {
        self.combine_tensor(|r| r.phi_from_log_prob(log_p.clone()))
    }
    /// The weighted sum of the parts' extensions (a shannon part stays `-ln x`).
    fn phi_density(&self, x: f64) -> f64 {
        self.combine(|r| r.phi_density(x))
    }
    fn phi_density_from_log_prob(&self, log_p: Tensor<1>) -> Tensor<1> {
        self.combine_tensor(|r| r.phi_density_from_log_prob(log_p.clone()))
    }
}

/// `phi = min(phi_1, phi_2)` (Proposition 1). At a crossing point `phi` is not differentiable:
/// derivatives there are those of the branch that is smaller just to the right, and the greedy
/// step solves the subgradient condition (the inverse `g` is flat over the jump of `f'`).
#[derive(Debug, Clone)]
pub struct Min {
    a: SharedRegularizer,
    b: SharedRegularizer,
}

impl Min {
    /// `min(a, b)`.
    pub fn new(a: SharedRegularizer, b: SharedRegularizer) -> Self {
        Self { a, b }
    }
    /// The branch that is active at `x`: the smaller one, ties broken by the smaller slope
    /// (which is the smaller one just to the right of `x`).
    fn branch(&self, x: f64) -> &dyn Regularizer {
        let (pa, pb) = (self.a.phi(x), self.b.phi(x));
        let a_wins = if pa == pb {
            self.a.phi_prime(x) <= self.b.phi_prime(x)
        } else {
            pa < pb
        };
        if a_wins {
            self.a.as_ref()
        } else {
            self.b.as_ref()
        }
    }
}

impl Regularizer for Min {
    fn name(&self) -> String {
        format!("min({}, {})", self.a.name(), self.b.name())
    }
    fn phi(&self, x: f64) -> f64 {
        self.a.phi(x).min(self.b.phi(x))
    }
    fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1> {
        self.a.phi_tensor(x.clone()).min_pair(self.b.phi_tensor(x))
    }
    fn phi_prime(&self, x: f64) -> f64 {
        self.branch(x).phi_prime(x)
    }
    fn f(&self, x: f64) -> f64 {
        self.a.f(x).min(self.b.f(x))
    }
    fn f_prime(&self, x: f64) -> f64 {
        if x <= 0.0 {
            return self.f_prime_at_zero();
        }
        self.branch(x).f_prime(x)
    }
    fn f_second(&self, x: f64) -> f64 {
        self.branch(x).f_second(x)
    }
    /// `f'(0) = phi(0+) = min(phi_1(0+), phi_2(0+)) = min(f_1'(0), f_2'(0))`.
    fn f_prime_at_zero(&self) -> f64 {
        self.a.f_prime_at_zero().min(self.b.f_prime_at_zero())
    }
    fn f_tensor(&self, p: Tensor<1>) -> Tensor<1> {
        self.a.f_tensor(p.clone()).min_pair(self.b.f_tensor(p))
    }
    fn phi_from_log_prob(&self, log_p: Tensor<1>) -> Tensor<1> {
        self.a
            .phi_from_log_prob(log_p.clone())
            .min_pair(self.b.phi_from_log_prob(log_p))
    }
    /// The minimum of the parts' extensions (still non-increasing, and `x phi~(x)` is a
    /// minimum of concave functions, so concave).
    fn phi_density(&self, x: f64) -> f64 {
        self.a.phi_density(x).min(self.b.phi_density(x))
    }
    fn phi_density_from_log_prob(&self, log_p: Tensor<1>) -> Tensor<1> {
        self.a
            .phi_density_from_log_prob(log_p.clone())
            .min_pair(self.b.phi_density_from_log_prob(log_p))
    }
}
