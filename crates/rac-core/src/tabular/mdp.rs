//! The tabular MDP `(P[S][A][S'], r[S][A], gamma)` and its JSON form.

use serde::{Deserialize, Serialize};

/// A finite MDP with transition probabilities `P[s][a][s']`, rewards `r[s][a]` and discount
/// `gamma` in `[0, 1)`.
///
/// JSON form: `{"gamma": g, "transitions": [S][A][S'], "rewards": [S][A]}`.
#[derive(Debug, Clone, PartialEq)]
pub struct TabularMdp {
    n_states: usize,
    n_actions: usize,
    gamma: f64,
    /// Row-major `[s][a][s']`.
    transitions: Vec<f64>,
    /// Row-major `[s][a]`.
    rewards: Vec<f64>,
}

/// Why an MDP (or its JSON) was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MdpError {
    /// The JSON does not parse into the expected form (the parser's message).
    #[error("the MDP file is not valid JSON of the form {{\"gamma\": g, \"transitions\": [S][A][S'], \"rewards\": [S][A]}}: {0}")]
    Json(String),
    /// No states or no actions.
    #[error("the MDP has no states or no actions")]
    Empty,
    /// `gamma` is outside `[0, 1)` (the value given).
    #[error("gamma must be in [0, 1), got {0}")]
    Gamma(f64),
    /// A list of the wrong length.
    #[error("ragged shape: {what} has length {got}, expected {expected} (shapes are transitions [S][A][S'] and rewards [S][A])")]
    Ragged {
        /// Which list (e.g. `transitions[3]`).
        what: String,
        /// Length it must have.
        expected: usize,
        /// Length it has.
        got: usize,
    },
    /// A transition probability that is negative or not finite.
    #[error("transitions[{s}][{a}][{next}] = {value} is negative or not finite")]
    BadProbability {
        /// State `s`.
        s: usize,
        /// Action `a`.
        a: usize,
        /// Next state `s'`.
        next: usize,
        /// The value `P(s'|s, a)`.
        value: f64,
    },
    /// A transition row `P(.|s, a)` that does not sum to 1 (within 1e-9).
    #[error("transitions[{s}][{a}] sums to {sum}, not 1 (within 1e-9)")]
    RowSum {
        /// State `s`.
        s: usize,
        /// Action `a`.
        a: usize,
        /// `sum_s' P(s'|s, a)`.
        sum: f64,
    },
    /// A reward that is not finite.
    #[error("rewards[{s}][{a}] = {value} is not finite")]
    BadReward {
        /// State `s`.
        s: usize,
        /// Action `a`.
        a: usize,
        /// The value `r(s, a)`.
        value: f64,
    },
    /// Rewards so large for this `gamma` that values (up to `max |r| / (1 - gamma)`) leave
    /// the floating-point range.
    #[error("rewards up to |r| = {r_max:e} with gamma = {gamma} give values up to {bound:.3e} (max |r| / (1 - gamma)), beyond the {VALUE_LIMIT:e} that the solvers compute with: scale the rewards down")]
    ValueOverflow {
        /// `max |r(s, a)|`.
        r_max: f64,
        /// The discount.
        gamma: f64,
        /// `max |r| / (1 - gamma)`.
        bound: f64,
    },
}

/// The largest `max |r| / (1 - gamma)` an MDP may have: far below `f64::MAX`, so that the
/// regularizer's term, sums over states and the linear solves of policy evaluation stay finite.
pub const VALUE_LIMIT: f64 = 1e300;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MdpJson {
    gamma: f64,
    transitions: Vec<Vec<Vec<f64>>>,
    rewards: Vec<Vec<f64>>,
}

impl TabularMdp {
    /// Builds and checks an MDP: non-empty, `gamma` in `[0, 1)`, consistent shapes, finite
    /// non-negative probabilities whose rows sum to 1 within 1e-9, finite rewards with
    /// `max |r| / (1 - gamma)` at most [`VALUE_LIMIT`].
    pub fn new(
        gamma: f64,
        transitions: Vec<Vec<Vec<f64>>>,
        rewards: Vec<Vec<f64>>,
    ) -> Result<Self, MdpError> {
        let n_states = transitions.len();
        let n_actions = transitions.first().map_or(0, Vec::len);
        if n_states == 0 || n_actions == 0 {
            return Err(MdpError::Empty);
        }
        if !(0.0..1.0).contains(&gamma) {
            return Err(MdpError::Gamma(gamma));
        }
        let ragged = |what: String, expected: usize, got: usize| {
            if expected == got {
                Ok(())
            } else {
                Err(MdpError::Ragged {
                    what,
                    expected,
                    got,
                })
            }
        };
        for (s, row) in transitions.iter().enumerate() {
            ragged(format!("transitions[{s}]"), n_actions, row.len())?;
        }
        ragged("rewards".into(), n_states, rewards.len())?;
        let mut flat_p = Vec::with_capacity(n_states * n_actions * n_states);
        let mut flat_r = Vec::with_capacity(n_states * n_actions);
        for (s, (row, rew)) in transitions.iter().zip(&rewards).enumerate() {
            ragged(format!("rewards[{s}]"), n_actions, rew.len())?;
            for (a, probs) in row.iter().enumerate() {
                ragged(format!("transitions[{s}][{a}]"), n_states, probs.len())?;
                if let Some((next, &value)) = probs
                    .iter()
                    .enumerate()
                    .find(|(_, p)| !(p.is_finite() && **p >= 0.0))
                {
                    return Err(MdpError::BadProbability { s, a, next, value });
                }
                let sum: f64 = probs.iter().sum();
                if (sum - 1.0).abs() > 1e-9 {
                    return Err(MdpError::RowSum { s, a, sum });
                }
                flat_p.extend_from_slice(probs);
                if !rew[a].is_finite() {
                    return Err(MdpError::BadReward {
                        s,
                        a,
                        value: rew[a],
                    });
                }
                flat_r.push(rew[a]);
            }
        }
        let r_max = flat_r.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        let bound = r_max / (1.0 - gamma);
        if bound > VALUE_LIMIT {
            return Err(MdpError::ValueOverflow {
                r_max,
                gamma,
                bound,
            });
        }
        Ok(Self {
            n_states,
            n_actions,
            gamma,
            transitions: flat_p,
            rewards: flat_r,
        })
    }

    /// Parses and checks the JSON form.
    pub fn from_json(text: &str) -> Result<Self, MdpError> {
        let raw: MdpJson = serde_json::from_str(text).map_err(|e| MdpError::Json(e.to_string()))?;
        Self::new(raw.gamma, raw.transitions, raw.rewards)
    }

    /// The JSON form (round-trips through [`from_json`](Self::from_json) exactly).
    pub fn to_json(&self) -> String {
        let raw = MdpJson {
            gamma: self.gamma,
            transitions: (0..self.n_states)
                .map(|s| (0..self.n_actions).map(|a| self.p(s, a).to_vec()).collect())
                .collect(),
            rewards: self
                .rewards
                .chunks(self.n_actions)
                .map(<[f64]>::to_vec)
                .collect(),
        };
        serde_json::to_string(&raw).expect("an MDP always serializes")
    }

    /// Number of states `|S|`.
    pub fn n_states(&self) -> usize {
        self.n_states
    }
    /// Number of actions `|A|`.
    pub fn n_actions(&self) -> usize {
        self.n_actions
    }
    /// Discount factor gamma.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
    /// `P(. | s, a)`.
    pub fn p(&self, s: usize, a: usize) -> &[f64] {
        let start = (s * self.n_actions + a) * self.n_states;
        &self.transitions[start..start + self.n_states]
    }
    /// `r(s, a)`.
    pub fn r(&self, s: usize, a: usize) -> f64 {
        self.rewards[s * self.n_actions + a]
    }
    /// All rewards, row-major `[s][a]`.
    pub fn rewards(&self) -> &[f64] {
        &self.rewards
    }
}
