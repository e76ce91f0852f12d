//! The critics against Monte Carlo returns on the evaluation episodes (the over-estimation plot
//! of Fujimoto et al., 2018, TD3): for each state `s_t` of a greedy episode, the critics'
//! `Q(s_t, a_t) = min_i Q_i(s_t, a_t)` at the action taken, against the discounted return that
//! followed, `G_t = sum_{k >= 0} gamma^k r_{t+k}`. Logged as `eval/q_estimate` (the mean Q),
//! `eval/mc_return` (the mean G) and `eval/q_bias` (their difference).
//!
//! Two things set the bias apart from 0 even for a perfect critic, and a reader must allow for
//! them: the critics learn the regularized value of the *sampling* policy (their Q holds
//! `lambda` times the future `H_phi`, up to `lambda max H_phi / (1 - gamma)`), while `G` is the
//! plain return of the *greedy* one. The trend over training and the comparison between runs of
//! the same setting are what it is for (a bias that grows without bound is over-estimation).
//!
//! A segment is one of the learner's episodes: it ends where the learner's transitions end (a
//! terminal state, a lost life in an Atari stack) or where the evaluation stopped (a time limit,
//! the step cap). After a terminal state `G_t` is exact; where the segment was cut, the rewards
//! past the cut are missing, so only the states at least `ln(0.01) / ln(gamma)` steps before the
//! cut count (where the missing tail weighs at most 1% of a constant reward stream).

use burn::tensor::Device;
use rac_agent::learner::agent::Agent;
use rac_envs::Action;

/// Rows per forward pass of the critics: a segment holds at most this many observations at a
/// time (256 Atari frames stacks are ~29 MB; a whole 27000-step episode would be ~3 GB).
const CHUNK: usize = 256;

/// The weight of the missing tail past a cut below which a state's `G_t` counts.
const TAIL: f64 = 0.01;

/// What one evaluation found: means over every counted state of every segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QBias {
    /// Mean `min_i Q_i(s_t, a_t)`.
    pub q_estimate: f64,
    /// Mean `G_t`.
    pub mc_return: f64,
    /// How many states counted.
    pub states: usize,
}

impl QBias {
    /// `q_estimate - mc_return`.
    pub fn bias(&self) -> f64 {
        self.q_estimate - self.mc_return
    }
}

/// `G_t = r_t + gamma G_{t+1}` for every `t`, with `G_T = 0` past the last reward.
pub fn discounted_returns(rewards: &[f64], gamma: f64) -> Vec<f64> {
    let mut g = vec![0.0; rewards.len()];
    let mut acc = 0.0;
    for (t, &r) in rewards.iter().enumerate().rev() {
        acc = r + gamma * acc;
        g[t] = acc;
    }
    g
}

/// How many leading states of a segment of `len` steps have a usable `G_t`: all of them after a
/// terminal state; after a cut, those at least `ln(TAIL) / ln(gamma)` steps before it (none for
/// `gamma = 1`, all for `gamma = 0`).
pub fn counted_states(len: usize, terminated: bool, gamma: f64) -> usize {
    if terminated || gamma <= 0.0 {
        return len;
    }
    if gamma >= 1.0 {
        return 0;
    }
    let horizon = (TAIL.ln() / gamma.ln()).ceil() as usize;
    len.saturating_sub(horizon)
}

/// One segment as the evaluation plays it: the critics' `Q(s_t, a_t)` of its steps so far and
/// their rewards. Observations wait in a buffer of at most [`CHUNK`] rows, which goes through
/// the critics when full, so memory stays bounded however long the episode.
#[derive(Debug, Default)]
pub struct Segment {
    obs: Vec<f32>,
    actions: Vec<f32>,
    q: Vec<f64>,
    rewards: Vec<f64>,
}

impl Segment {
    /// Records one step: the observation it acted on, the action and the reward.
    pub fn push(
        &mut self,
        obs: &[f64],
        act: &Action,
        reward: f64,
        learner: &dyn Agent,
        dev: &Device,
    ) {
        self.obs.extend(obs.iter().map(|&x| x as f32));
        match act {
            Action::Continuous(a) => self.actions.extend(a.iter().map(|&x| x as f32)),
            Action::Discrete(i) => self.actions.push(*i as f32),
        }
        self.rewards.push(reward);
        if self.rewards.len() - self.q.len() == CHUNK {
            self.flush(learner, dev);
        }
    }

    /// The waiting rows through the critics.
    fn flush(&mut self, learner: &dyn Agent, dev: &Device) {
        if self.rewards.len() > self.q.len() {
            self.q
                .extend(learner.q_values(&self.obs, &self.actions, dev));
            self.obs.clear();
            self.actions.clear();
        }
    }
}

/// A finished segment's sums of Q and G over its counted states.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SegmentSums {
    q: f64,
    g: f64,
    states: usize,
}

impl Segment {
    /// Ends the segment (`terminated`: at a terminal state): its counted states' sums, and the
    /// segment cleared for the next one.
    pub fn finish(
        &mut self,
        terminated: bool,
        gamma: f64,
        learner: &dyn Agent,
        dev: &Device,
    ) -> SegmentSums {
        self.flush(learner, dev);
        let counted = counted_states(self.rewards.len(), terminated, gamma);
        let mut sums = SegmentSums::default();
        if counted > 0 {
            let g = discounted_returns(&self.rewards, gamma);
            sums = SegmentSums {
                q: self.q[..counted].iter().sum::<f64>(),
                g: g[..counted].iter().sum::<f64>(),
                states: counted,
            };
        }
        *self = Segment::default();
        sums
    }
}

/// Sums of Q and G over the counted states of the segments seen so far.
#[derive(Debug, Default)]
pub struct QBiasSums {
    q: f64,
    g: f64,
    states: usize,
}

impl QBiasSums {
    /// Adds a finished segment's sums (none if no state of it counted).
    pub fn include(&mut self, seg: &SegmentSums) {
        if seg.states > 0 {
            self.q += seg.q;
            self.g += seg.g;
            self.states += seg.states;
        }
    }

    /// The means, or `None` if no state counted.
    pub fn finish(&self) -> Option<QBias> {
        (self.states > 0).then(|| QBias {
            q_estimate: self.q / self.states as f64,
            mc_return: self.g / self.states as f64,
            states: self.states,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::parse_regularizer;
    use crate::train::session::learner::make_agent;
    use rac_agent::continuous::RacConfig;
    use rac_agent::learner::temperature::LambdaSetting;
    use rac_envs::{BoxSpace, DType, Space};

    #[test]
    fn the_means_are_the_critics_and_the_returns_of_the_counted_states() {
        let dev = Device::flex();
        let learner = make_agent(
            &Space::Box(BoxSpace::uniform(-1.0, 1.0, &[2], DType::Float64)),
            &Space::Discrete { n: 3 },
            parse_regularizer("tsallis").unwrap(),
            LambdaSetting::Fixed(0.1),
            RacConfig {
                hidden: vec![8],
                ..RacConfig::default()
            },
            &dev.clone().autodiff(),
            0,
        );
        let obs = |t: usize| vec![0.1 * t as f64, -0.2 * t as f64];
        let segment = |len: usize| {
            let mut seg = Segment::default();
            for t in 0..len {
                seg.push(
                    &obs(t),
                    &Action::Discrete(t % 3),
                    1.0 + t as f64,
                    learner.as_ref(),
                    &dev,
                );
            }
            seg
        };
        let q = |t: usize| {
            let o: Vec<f32> = obs(t).iter().map(|&x| x as f32).collect();
            learner.q_values(&o, &[(t % 3) as f32], &dev)[0]
        };
        let mut sums = QBiasSums::default();
        // A terminated segment of 3 steps counts all 3 (gamma 0.5: G = 2.75, 3.5, 3 for rewards
        // 1, 2, 3); a cut one of 9 counts 9 - 7 = 2 (ln 0.01 / ln 0.5 = 6.6, 7 steps of margin).
        sums.include(&segment(3).finish(true, 0.5, learner.as_ref(), &dev));
        let mut cut = segment(9);
        sums.include(&cut.finish(false, 0.5, learner.as_ref(), &dev));
        assert!(cut.rewards.is_empty(), "the segment is cleared");
        let g_cut = discounted_returns(&(1..=9).map(f64::from).collect::<Vec<_>>(), 0.5);
        let bias = sums.finish().unwrap();
        assert_eq!(bias.states, 5);
        let want_g = (2.75 + 3.5 + 3.0 + g_cut[0] + g_cut[1]) / 5.0;
        let want_q = (q(0) + q(1) + q(2) + q(0) + q(1)) / 5.0;
        assert!(
            (bias.mc_return - want_g).abs() < 1e-12,
            "{bias:?} vs G {want_g}"
        );
        assert!(
            (bias.q_estimate - want_q).abs() < 1e-9,
            "{bias:?} vs Q {want_q}"
        );
        assert!((bias.bias() - (want_q - want_g)).abs() < 1e-9);
        assert_eq!(QBiasSums::default().finish(), None);

        // A terminated segment longer than a chunk (3 flushes of 256 rows and a rest): the
        // same means as every state through the critics one by one.
        let n = 3 * CHUNK + 17;
        let mut long = QBiasSums::default();
        long.include(&segment(n).finish(true, 0.99, learner.as_ref(), &dev));
        let g = discounted_returns(&(0..n).map(|t| 1.0 + t as f64).collect::<Vec<_>>(), 0.99);
        let bias = long.finish().unwrap();
        let want_q = (0..n).map(q).sum::<f64>() / n as f64;
        assert_eq!(bias.states, n);
        assert!(
            (bias.q_estimate - want_q).abs() < 1e-9,
            "{bias:?} vs Q {want_q}"
        );
        assert!((bias.mc_return - g.iter().sum::<f64>() / n as f64).abs() < 1e-9);
    }

    #[test]
    fn discounted_returns_match_the_sum_by_hand() {
        // G_2 = 3, G_1 = 2 + 0.5 * 3 = 3.5, G_0 = 1 + 0.5 * 3.5 = 2.75.
        assert_eq!(
            discounted_returns(&[1.0, 2.0, 3.0], 0.5),
            vec![2.75, 3.5, 3.0]
        );
        assert!(discounted_returns(&[], 0.9).is_empty());
    }

    #[test]
    fn a_cut_segment_counts_only_the_states_whose_missing_tail_is_small() {
        // gamma 0.99: ln(0.01) / ln(0.99) = 458.2, so 459 steps of margin.
        assert_eq!(counted_states(500, false, 0.99), 41);
        assert_eq!(counted_states(400, false, 0.99), 0);
        assert_eq!(counted_states(500, true, 0.99), 500);
        assert_eq!(counted_states(7, false, 0.0), 7);
        assert_eq!(counted_states(7, false, 1.0), 0);
        // The margin leaves a tail weight gamma^459 <= 0.01.
        assert!(0.99f64.powi(459) <= TAIL && 0.99f64.powi(458) > TAIL);
    }
}
