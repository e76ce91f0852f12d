//! MinAtar Breakout: a paddle on the bottom row bounces a ball that breaks three rows of bricks
//! (+1 each); when all are gone three new rows appear once the ball next reaches the bottom row.
//! The ball moves only diagonally; a wall or a brick reflects it, the paddle sends it back to
//! the side of the paddle it hit. The episode ends when the ball reaches the bottom row past the
//! paddle. Channels: paddle, ball, trail (the ball's previous cell), brick.

use super::actions::{LEFT, NOOP, RIGHT};
use super::{Game, Grid, SIZE};
use crate::seeding::EnvRng;
use rand::Rng;

const LAST: i32 = SIZE as i32 - 1;

/// Diagonal directions: 0 up-left, 1 up-right, 2 down-right, 3 down-left.
const STEP: [(i32, i32); 4] = [(-1, -1), (1, -1), (1, 1), (-1, 1)];
/// Reflection off a side wall, off the ceiling / a brick / the paddle's centre, and off the
/// paddle's edge (the ball goes back the way it came).
const FLIP_X: [usize; 4] = [1, 0, 3, 2];
const FLIP_Y: [usize; 4] = [3, 2, 1, 0];
const REVERSE: [usize; 4] = [2, 3, 0, 1];

/// MinAtar Breakout's game state.
#[derive(Debug, Clone, PartialEq)]
pub struct Breakout {
    /// Ball column.
    pub ball_x: i32,
    /// Ball row.
    pub ball_y: i32,
    /// Index into the diagonal directions (0 up-left, 1 up-right, 2 down-right, 3 down-left).
    pub ball_dir: usize,
    /// The paddle's column (it lives on the bottom row).
    pub paddle: i32,
    /// `bricks[row][col]`.
    pub bricks: [[bool; SIZE]; SIZE],
    /// Whether the ball hit a brick on the previous frame (then a second hit scores nothing).
    pub strike: bool,
    /// Ball column on the previous frame (the trail).
    pub last_x: i32,
    /// Ball row on the previous frame (the trail).
    pub last_y: i32,
    /// The ball has passed the paddle.
    pub terminal: bool,
}

impl Default for Breakout {
    fn default() -> Self {
        let mut game = Breakout {
            ball_x: 0,
            ball_y: 3,
            ball_dir: 2,
            paddle: 4,
            bricks: [[false; SIZE]; SIZE],
            strike: false,
            last_x: 0,
            last_y: 3,
            terminal: false,
        };
        game.refill();
        game
    }
}

impl Breakout {
    /// Rows 1 to 3 full of bricks.
    fn refill(&mut self) {
        for row in &mut self.bricks[1..4] {
            *row = [true; SIZE];
        }
    }

    fn brick(&mut self, x: i32, y: i32) -> &mut bool {
        &mut self.bricks[y as usize][x as usize]
    }
}

impl Game for Breakout {
    const NAME: &'static str = "Breakout";
    const CHANNELS: usize = 4;
    const MINIMAL_ACTIONS: &'static [usize] = &[NOOP, LEFT, RIGHT];

    fn reset(&mut self, rng: &mut EnvRng) {
        *self = Breakout::default();
        // The ball starts at row 3 in a top corner, heading down and inwards.
        let (x, dir) = if rng.random_range(0..2) == 0 {
            (0, 2)
        } else {
            (LAST, 3)
        };
        (self.ball_x, self.ball_dir, self.last_x) = (x, dir, x);
    }

    fn act(&mut self, action: usize, _rng: &mut EnvRng) -> (f64, bool) {
        if self.terminal {
            return (0.0, true);
        }
        match action {
            LEFT => self.paddle = (self.paddle - 1).max(0),
            RIGHT => self.paddle = (self.paddle + 1).min(LAST),
            _ => {}
        }
        (self.last_x, self.last_y) = (self.ball_x, self.ball_y);
        let (dx, dy) = STEP[self.ball_dir];
        let (mut x, mut y) = (self.ball_x + dx, self.ball_y + dy);
        let mut reward = 0.0;
        let mut hit_brick = false;
        if !(0..=LAST).contains(&x) {
            x = x.clamp(0, LAST);
            self.ball_dir = FLIP_X[self.ball_dir];
        }
        if y < 0 {
            y = 0;
            self.ball_dir = FLIP_Y[self.ball_dir];
        } else if *self.brick(x, y) {
            hit_brick = true;
            if !self.strike {
                reward += 1.0;
                self.strike = true;
                *self.brick(x, y) = false;
                y = self.last_y;
                self.ball_dir = FLIP_Y[self.ball_dir];
            }
        } else if y == LAST {
            if self.bricks.iter().flatten().all(|b| !b) {
                self.refill();
            }
            if self.ball_x == self.paddle {
                self.ball_dir = FLIP_Y[self.ball_dir];
                y = self.last_y;
            } else if x == self.paddle {
                self.ball_dir = REVERSE[self.ball_dir];
                y = self.last_y;
            } else {
                self.terminal = true;
            }
        }
        if !hit_brick {
            self.strike = false;
        }
        (self.ball_x, self.ball_y) = (x, y);
        (reward, self.terminal)
    }

    fn draw(&self, grid: &mut Grid) {
        grid.set(self.ball_y as usize, self.ball_x as usize, 1);
        grid.set(LAST as usize, self.paddle as usize, 0);
        grid.set(self.last_y as usize, self.last_x as usize, 2);
        for (row, bricks) in self.bricks.iter().enumerate() {
            for (col, &b) in bricks.iter().enumerate() {
                if b {
                    grid.set(row, col, 3);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn rng() -> EnvRng {
        EnvRng::seed_from_u64(0)
    }

    #[test]
    fn the_ball_bounces_off_the_side_wall() {
        let mut g = Breakout::default();
        // Moving up-left at the left wall: reflected to up-right, stays in column 0.
        (g.ball_x, g.ball_y, g.ball_dir) = (0, 6, 0);
        g.act(NOOP, &mut rng());
        assert_eq!((g.ball_x, g.ball_y, g.ball_dir), (0, 5, 1));
    }

    #[test]
    fn a_brick_hit_scores_removes_the_brick_and_reflects_the_ball() {
        let mut g = Breakout::default();
        (g.ball_x, g.ball_y, g.ball_dir) = (5, 4, 1); // up-right into row 3
        let (r, done) = g.act(NOOP, &mut rng());
        assert_eq!((r, done), (1.0, false));
        assert!(!g.bricks[3][6], "the brick at (3, 6) is gone");
        assert_eq!(
            (g.ball_x, g.ball_y, g.ball_dir),
            (6, 4, 2),
            "back to row 4, now down-right"
        );
        assert!(g.strike);
    }

    #[test]
    fn the_paddle_returns_the_ball_and_a_miss_ends_the_episode() {
        let mut g = Breakout::default();
        // Ball above the paddle, coming down-right: the paddle's centre reflects it upwards.
        (g.ball_x, g.ball_y, g.ball_dir, g.paddle) = (4, 8, 2, 4);
        assert_eq!(g.act(NOOP, &mut rng()), (0.0, false));
        assert_eq!((g.ball_x, g.ball_y, g.ball_dir), (5, 8, 1));
        // Ball lands where the paddle is (its edge): sent back the way it came.
        (g.ball_x, g.ball_y, g.ball_dir, g.paddle) = (3, 8, 2, 4);
        g.act(NOOP, &mut rng());
        assert_eq!((g.ball_x, g.ball_y, g.ball_dir), (4, 8, 0));
        // A miss.
        (g.ball_x, g.ball_y, g.ball_dir, g.paddle) = (1, 8, 2, 7);
        assert_eq!(g.act(NOOP, &mut rng()), (0.0, true));
        assert_eq!(
            g.act(LEFT, &mut rng()),
            (0.0, true),
            "nothing moves after the end"
        );
        assert_eq!(g.paddle, 7);
    }

    #[test]
    fn the_bricks_come_back_when_the_ball_reaches_the_bottom_with_none_left() {
        let mut g = Breakout {
            bricks: [[false; SIZE]; SIZE],
            ..Breakout::default()
        };
        (g.ball_x, g.ball_y, g.ball_dir, g.paddle) = (4, 8, 2, 4);
        g.act(NOOP, &mut rng());
        assert!(g.bricks[1..4].iter().flatten().all(|&b| b));
        assert!(g.bricks[0].iter().chain(&g.bricks[4]).all(|&b| !b));
    }

    #[test]
    fn the_paddle_moves_and_stops_at_the_walls() {
        let mut g = Breakout::default();
        (g.ball_x, g.ball_y, g.ball_dir) = (5, 5, 0);
        for _ in 0..6 {
            g.act(LEFT, &mut rng());
        }
        assert_eq!(g.paddle, 0);
    }
}
