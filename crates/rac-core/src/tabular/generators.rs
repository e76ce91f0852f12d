//! The two numerical environments of Section 5.1 and Appendix H.1.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::TabularMdp;

/// Settings of the random MDP (Appendix H.1). Defaults: 50 states, 10 actions, gamma 0.99,
/// entries zeroed with probability 0.95.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomMdpConfig {
    /// Number of states `|S|`.
    pub n_states: usize,
    /// Number of actions `|A|`.
    pub n_actions: usize,
    /// Discount factor gamma.
    pub gamma: f64,
    /// Probability that an entry of `P[s][a][s']` is zeroed before normalizing.
    pub zero_probability: f64,
}

impl Default for RandomMdpConfig {
    fn default() -> Self {
        Self {
            n_states: 50,
            n_actions: 10,
            gamma: 0.99,
            zero_probability: 0.95,
        }
    }
}

/// The random MDP of Appendix H.1: each `P[s][a][s']` is drawn from U[0, 1] and zeroed with
/// probability `zero_probability`; a row left empty gets one entry U(0, 1] at a uniformly drawn
/// `s'` so that it is never empty; rows are then normalized. Rewards are U[0, 1]. Seeded
/// (ChaCha8): the same seed gives the same MDP on every platform.
pub fn random_mdp(config: RandomMdpConfig, seed: u64) -> TabularMdp {
    let RandomMdpConfig {
        n_states,
        n_actions,
        gamma,
        zero_probability,
    } = config;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let transitions = (0..n_states)
        .map(|_| {
            (0..n_actions)
                .map(|_| {
                    let mut row: Vec<f64> = (0..n_states)
                        .map(|_| {
                            let v: f64 = rng.random();
                            if rng.random::<f64>() < zero_probability {
                                0.0
                            } else {
                                v
                            }
                        })
                        .collect();
                    if row.iter().all(|p| *p == 0.0) {
                        let next = rng.random_range(0..n_states);
                        row[next] = 1.0 - rng.random::<f64>();
                    }
                    let total: f64 = row.iter().sum();
                    row.iter_mut().for_each(|p| *p /= total);
                    row
                })
                .collect()
        })
        .collect();
    let rewards = (0..n_states)
        .map(|_| (0..n_actions).map(|_| rng.random()).collect())
        .collect();
    TabularMdp::new(gamma, transitions, rewards).expect("the generator builds a valid MDP")
}

/// The gridworld's actions, in index order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GridAction {
    /// Column `y - 1`.
    Left = 0,
    /// Column `y + 1`.
    Right = 1,
    /// Row `x - 1`.
    Up = 2,
    /// Row `x + 1`.
    Down = 3,
}

impl GridAction {
    /// All four actions, in index order.
    pub const ALL: [GridAction; 4] = [Self::Left, Self::Right, Self::Up, Self::Down];
    /// `(d_row, d_col)`.
    fn delta(self) -> (i64, i64) {
        match self {
            Self::Left => (0, -1),
            Self::Right => (0, 1),
            Self::Up => (-1, 0),
            Self::Down => (1, 0),
        }
    }
}

/// The state index of cell `(x, y)` of the `(2N-1) x (2N-1)` gridworld, `x` the row and `y` the
/// column, both in `[-(N-1), N-1]`: row-major, `(x + N - 1) (2N - 1) + (y + N - 1)`.
pub fn gridworld_state(n: usize, x: i64, y: i64) -> usize {
    let m = n as i64 - 1;
    assert!(
        x.abs() <= m && y.abs() <= m,
        "cell ({x}, {y}) is outside the grid"
    );
    ((x + m) * (2 * m + 1) + (y + m)) as usize
}

/// The `(2N-1) x (2N-1)` gridworld of Appendix H.1 (`N = 5`: 81 states), 4 deterministic
/// actions (left, right, up, down; see [`GridAction`]), discount `gamma`.
///
/// - Walls: an action that would leave the grid keeps the agent where it is, reward 0.
/// - Corners `(±(N-1), ±(N-1))`: a move that enters a corner earns reward 1 (the paper's
///   "reward 1 on reaching a corner"); from a corner every action returns the agent to the
///   origin `(0, 0)` with reward 0, i.e. the episode restarts where the paper initializes it.
///   (So all actions are equal at a corner, and staying in a corner earns nothing more.)
/// - Every other move: reward 0.
pub fn gridworld(n: usize, gamma: f64) -> TabularMdp {
    assert!(n >= 2, "the gridworld needs N >= 2");
    let m = n as i64 - 1;
    let side = (2 * m + 1) as usize;
    let n_states = side * side;
    let is_corner = |x: i64, y: i64| x.abs() == m && y.abs() == m;
    let mut transitions = vec![vec![vec![0.0; n_states]; 4]; n_states];
    let mut rewards = vec![vec![0.0; 4]; n_states];
    for x in -m..=m {
        for y in -m..=m {
            let s = gridworld_state(n, x, y);
            for action in GridAction::ALL {
                let a = action as usize;
                if is_corner(x, y) {
                    transitions[s][a][gridworld_state(n, 0, 0)] = 1.0;
                    continue;
                }
                let (dx, dy) = action.delta();
                let (nx, ny) = (x + dx, y + dy);
                let (nx, ny) = if nx.abs() > m || ny.abs() > m {
                    (x, y)
                } else {
                    (nx, ny)
                };
                transitions[s][a][gridworld_state(n, nx, ny)] = 1.0;
                if is_corner(nx, ny) {
                    rewards[s][a] = 1.0;
                }
            }
        }
    }
    TabularMdp::new(gamma, transitions, rewards).expect("the gridworld is a valid MDP")
}
