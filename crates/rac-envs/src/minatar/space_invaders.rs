//! MinAtar SpaceInvaders: a cannon on the bottom row shoots (cooldown 5 frames) at a 4x6 block
//! of aliens that marches sideways and steps down at the walls. +1 per alien hit. The alien
//! nearest the cannon's column shoots every 10 frames. The episode ends when an alien bullet or
//! an alien reaches the cannon, or the block reaches the bottom row. A cleared block comes back,
//! and with difficulty ramping it moves faster (every 12 frames at first, down to every 6).
//! Channels: cannon, alien, alien_left, alien_right (the block's direction), friendly bullet,
//! enemy bullet.

use super::actions::{FIRE, LEFT, NOOP, RIGHT};
use super::{Game, Grid, SIZE};
use crate::seeding::EnvRng;

const LAST: usize = SIZE - 1;
pub const SHOT_COOL_DOWN: i32 = 5;
pub const ENEMY_MOVE_INTERVAL: i32 = 12;
pub const ENEMY_SHOT_INTERVAL: i32 = 10;

type Map = [[bool; SIZE]; SIZE];

/// Rows shifted down by one, the bottom row wrapping to the top (NumPy's `roll(m, 1, axis=0)`).
fn roll_down(m: &Map) -> Map {
    std::array::from_fn(|r| m[(r + LAST) % SIZE])
}

fn count(m: &Map) -> usize {
    m.iter().flatten().filter(|&&b| b).count()
}

/// MinAtar SpaceInvaders' game state.
#[derive(Debug, Clone, PartialEq)]
pub struct SpaceInvaders {
    /// Difficulty ramping on.
    pub ramping: bool,
    /// The cannon's column.
    pub pos: usize,
    /// The cannon's bullets, `[row][col]`.
    pub friendly_bullets: Map,
    /// The aliens' bullets, `[row][col]`.
    pub enemy_bullets: Map,
    /// The aliens, `[row][col]`.
    pub aliens: Map,
    /// -1 left, +1 right.
    pub alien_dir: i32,
    /// Most frames between moves of the alien block (12, ramping down to 6).
    pub enemy_move_interval: i32,
    /// Frames to the block's next move.
    pub alien_move_timer: i32,
    /// Frames to the next alien shot.
    pub alien_shot_timer: i32,
    /// Speed-ups so far.
    pub ramp_index: i32,
    /// Frames until the cannon may fire again.
    pub shot_timer: i32,
    /// The episode has ended.
    pub terminal: bool,
}

/// Rows 0-3, columns 2-7.
fn block() -> Map {
    std::array::from_fn(|r| std::array::from_fn(|c| r < 4 && (2..8).contains(&c)))
}

impl Default for SpaceInvaders {
    fn default() -> Self {
        SpaceInvaders {
            ramping: true,
            pos: 5,
            friendly_bullets: [[false; SIZE]; SIZE],
            enemy_bullets: [[false; SIZE]; SIZE],
            aliens: block(),
            alien_dir: -1,
            enemy_move_interval: ENEMY_MOVE_INTERVAL,
            alien_move_timer: ENEMY_MOVE_INTERVAL,
            alien_shot_timer: ENEMY_SHOT_INTERVAL,
            ramp_index: 0,
            shot_timer: 0,
            terminal: false,
        }
    }
}

impl SpaceInvaders {
    fn column_has_alien(&self, c: usize) -> bool {
        self.aliens.iter().any(|row| row[c])
    }

    /// The lowest alien of the column nearest the cannon (ties: the left column).
    fn nearest_alien(&self) -> Option<(usize, usize)> {
        let mut columns: Vec<usize> = (0..SIZE).collect();
        columns.sort_by_key(|&c| c.abs_diff(self.pos));
        let c = columns.into_iter().find(|&c| self.column_has_alien(c))?;
        let r = (0..SIZE).rev().find(|&r| self.aliens[r][c])?;
        Some((r, c))
    }

    fn move_aliens(&mut self) {
        self.alien_move_timer = (count(&self.aliens) as i32).min(self.enemy_move_interval);
        let at_wall = (self.column_has_alien(0) && self.alien_dir < 0)
            || (self.column_has_alien(LAST) && self.alien_dir > 0);
        if at_wall {
            self.alien_dir = -self.alien_dir;
            if self.aliens[LAST].iter().any(|&b| b) {
                self.terminal = true;
            }
            self.aliens = roll_down(&self.aliens);
        } else {
            let shift = self.alien_dir;
            let old = self.aliens;
            self.aliens = std::array::from_fn(|r| {
                std::array::from_fn(|c| old[r][(c as i32 - shift).rem_euclid(SIZE as i32) as usize])
            });
        }
        if self.aliens[LAST][self.pos] {
            self.terminal = true;
        }
    }
}

impl Game for SpaceInvaders {
    const NAME: &'static str = "SpaceInvaders";
    const CHANNELS: usize = 6;
    const MINIMAL_ACTIONS: &'static [usize] = &[NOOP, LEFT, RIGHT, FIRE];

    fn reset(&mut self, _rng: &mut EnvRng) {
        *self = SpaceInvaders {
            ramping: self.ramping,
            ..SpaceInvaders::default()
        };
    }

    fn act(&mut self, action: usize, _rng: &mut EnvRng) -> (f64, bool) {
        if self.terminal {
            return (0.0, true);
        }
        if action == FIRE && self.shot_timer == 0 {
            self.friendly_bullets[LAST][self.pos] = true;
            self.shot_timer = SHOT_COOL_DOWN;
        } else if action == LEFT {
            self.pos = self.pos.saturating_sub(1);
        } else if action == RIGHT {
            self.pos = (self.pos + 1).min(LAST);
        }
        // Friendly bullets go up (leaving at the top), enemy bullets down (leaving at the bottom).
        let f = self.friendly_bullets;
        self.friendly_bullets =
            std::array::from_fn(|r| if r == LAST { [false; SIZE] } else { f[r + 1] });
        let e = self.enemy_bullets;
        self.enemy_bullets = std::array::from_fn(|r| if r == 0 { [false; SIZE] } else { e[r - 1] });
        if self.enemy_bullets[LAST][self.pos] || self.aliens[LAST][self.pos] {
            self.terminal = true;
        }
        if self.alien_move_timer == 0 {
            self.move_aliens();
        }
        if self.alien_shot_timer == 0 {
            self.alien_shot_timer = ENEMY_SHOT_INTERVAL;
            if let Some((r, c)) = self.nearest_alien() {
                self.enemy_bullets[r][c] = true;
            }
        }
        let mut reward = 0.0;
        for r in 0..SIZE {
            for c in 0..SIZE {
                if self.aliens[r][c] && self.friendly_bullets[r][c] {
                    reward += 1.0;
                    self.aliens[r][c] = false;
                    self.friendly_bullets[r][c] = false;
                }
            }
        }
        if self.shot_timer > 0 {
            self.shot_timer -= 1;
        }
        self.alien_move_timer -= 1;
        self.alien_shot_timer -= 1;
        if count(&self.aliens) == 0 {
            if self.enemy_move_interval > 6 && self.ramping {
                self.enemy_move_interval -= 1;
                self.ramp_index += 1;
            }
            self.aliens = block();
        }
        (reward, self.terminal)
    }

    fn draw(&self, grid: &mut Grid) {
        grid.set(LAST, self.pos, 0);
        let direction = if self.alien_dir < 0 { 2 } else { 3 };
        for r in 0..SIZE {
            for c in 0..SIZE {
                if self.aliens[r][c] {
                    grid.set(r, c, 1);
                    grid.set(r, c, direction);
                }
                if self.friendly_bullets[r][c] {
                    grid.set(r, c, 4);
                }
                if self.enemy_bullets[r][c] {
                    grid.set(r, c, 5);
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
    fn a_shot_travels_up_and_kills_the_alien_it_meets() {
        let mut g = SpaceInvaders {
            alien_move_timer: 1000,
            alien_shot_timer: 1000,
            ..SpaceInvaders::default()
        };
        g.pos = 3;
        let mut total = 0.0;
        total += g.act(FIRE, &mut rng()).0;
        assert!(
            g.friendly_bullets[8][3],
            "the shot leaves the cannon's row at once"
        );
        for _ in 0..4 {
            total += g.act(NOOP, &mut rng()).0;
        }
        // Rows 8 -> 4 in four frames, into the block's bottom alien at (3, 3) on the fifth.
        total += g.act(NOOP, &mut rng()).0;
        assert_eq!(total, 1.0);
        assert!(!g.aliens[3][3] && g.aliens[2][3]);
        assert!(
            g.friendly_bullets.iter().flatten().all(|&b| !b),
            "the bullet is spent"
        );
    }

    #[test]
    fn the_block_steps_down_and_turns_at_the_wall() {
        let mut g = SpaceInvaders {
            aliens: [[false; SIZE]; SIZE],
            ..SpaceInvaders::default()
        };
        g.aliens[2][0] = true;
        (g.alien_dir, g.alien_move_timer, g.alien_shot_timer) = (-1, 0, 1000);
        g.act(NOOP, &mut rng());
        assert!(g.aliens[3][0], "one row down");
        assert_eq!(g.alien_dir, 1);
        assert_eq!(g.alien_move_timer, 0, "min(1 alien, 12) - 1");
        g.act(NOOP, &mut rng());
        assert!(g.aliens[3][1], "then to the right");
    }

    #[test]
    fn the_nearest_alien_shoots_and_its_bullet_ends_the_episode() {
        let mut g = SpaceInvaders {
            alien_move_timer: 1000,
            alien_shot_timer: 0,
            ..SpaceInvaders::default()
        };
        g.pos = 0;
        g.act(NOOP, &mut rng());
        // Column 2 is the nearest with aliens; its lowest alien is at row 3.
        assert!(g.enemy_bullets[3][2]);
        g.pos = 2;
        let mut done = false;
        for _ in 0..6 {
            done = g.act(NOOP, &mut rng()).1;
        }
        assert!(done, "the bullet reached the cannon at (9, 2)");
    }

    #[test]
    fn a_cleared_block_comes_back_faster() {
        let mut g = SpaceInvaders {
            alien_move_timer: 1000,
            alien_shot_timer: 1000,
            ..SpaceInvaders::default()
        };
        g.aliens = [[false; SIZE]; SIZE];
        g.aliens[8][5] = true;
        g.friendly_bullets[9][5] = true; // moves up onto the alien this frame
        let (r, _) = g.act(NOOP, &mut rng());
        assert_eq!(r, 1.0);
        assert_eq!(g.aliens, block());
        assert_eq!((g.enemy_move_interval, g.ramp_index), (11, 1));
    }
}
