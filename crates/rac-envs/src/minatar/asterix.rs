//! MinAtar Asterix: the player moves in rows 1 to 8; enemies and gold (one third of the spawns)
//! enter rows 1 to 8 from either side and cross the screen. Gold is +1, an enemy ends the
//! episode. Spawns come every `spawn_speed` frames and things move every `move_speed` frames;
//! with difficulty ramping both speed up every 100 frames (spawning each time, moving every other
//! time) down to one frame. Channels: player, enemy, trail, gold.

use super::actions::{DOWN, LEFT, NOOP, RIGHT, UP};
use super::{Game, Grid, SIZE};
use crate::seeding::EnvRng;
use rand::Rng;

const LAST: i32 = SIZE as i32 - 1;
pub const RAMP_INTERVAL: i32 = 100;
pub const INIT_SPAWN_SPEED: i32 = 10;
pub const INIT_MOVE_INTERVAL: i32 = 5;

/// An enemy or a gold piece: column, row, direction (true: moving right), gold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Entity {
    pub x: i32,
    pub y: i32,
    pub right: bool,
    pub gold: bool,
}

/// MinAtar Asterix's game state.
#[derive(Debug, Clone, PartialEq)]
pub struct Asterix {
    /// Difficulty ramping on.
    pub ramping: bool,
    /// Player column.
    pub player_x: i32,
    /// Player row (1 to 8).
    pub player_y: i32,
    /// One slot per row 1..=8.
    pub entities: [Option<Entity>; 8],
    /// Frames between spawns.
    pub spawn_speed: i32,
    /// Frames to the next spawn.
    pub spawn_timer: i32,
    /// Frames between moves of the enemies and gold.
    pub move_speed: i32,
    /// Frames to the next move.
    pub move_timer: i32,
    /// Frames to the next speed-up.
    pub ramp_timer: i32,
    /// Speed-ups so far (moves speed up on every other one).
    pub ramp_index: i32,
    /// An enemy has hit the player.
    pub terminal: bool,
}

impl Default for Asterix {
    fn default() -> Self {
        Asterix {
            ramping: true,
            player_x: 5,
            player_y: 5,
            entities: [None; 8],
            spawn_speed: INIT_SPAWN_SPEED,
            spawn_timer: INIT_SPAWN_SPEED,
            move_speed: INIT_MOVE_INTERVAL,
            move_timer: INIT_MOVE_INTERVAL,
            ramp_timer: RAMP_INTERVAL,
            ramp_index: 0,
            terminal: false,
        }
    }
}

impl Asterix {
    /// A new entity in a random free row, entering from a random side (nothing if all are taken).
    fn spawn(&mut self, rng: &mut EnvRng) {
        let right = rng.random::<f64>() < 0.5;
        let gold = rng.random::<f64>() < 1.0 / 3.0;
        let free: Vec<usize> = (0..8).filter(|&i| self.entities[i].is_none()).collect();
        if free.is_empty() {
            return;
        }
        let slot = free[rng.random_range(0..free.len())];
        self.entities[slot] = Some(Entity {
            x: if right { 0 } else { LAST },
            y: slot as i32 + 1,
            right,
            gold,
        });
    }

    /// Gold on the player's cell is collected (+1), an enemy ends the episode.
    fn collide(&mut self, i: usize, reward: &mut f64) {
        if let Some(e) = self.entities[i] {
            if (e.x, e.y) == (self.player_x, self.player_y) {
                if e.gold {
                    self.entities[i] = None;
                    *reward += 1.0;
                } else {
                    self.terminal = true;
                }
            }
        }
    }
}

impl Game for Asterix {
    const NAME: &'static str = "Asterix";
    const CHANNELS: usize = 4;
    const MINIMAL_ACTIONS: &'static [usize] = &[NOOP, LEFT, UP, RIGHT, DOWN];

    fn reset(&mut self, _rng: &mut EnvRng) {
        *self = Asterix {
            ramping: self.ramping,
            ..Asterix::default()
        };
    }

    fn act(&mut self, action: usize, rng: &mut EnvRng) -> (f64, bool) {
        if self.terminal {
            return (0.0, true);
        }
        let mut reward = 0.0;
        if self.spawn_timer == 0 {
            self.spawn(rng);
            self.spawn_timer = self.spawn_speed;
        }
        match action {
            LEFT => self.player_x = (self.player_x - 1).max(0),
            RIGHT => self.player_x = (self.player_x + 1).min(LAST),
            UP => self.player_y = (self.player_y - 1).max(1),
            DOWN => self.player_y = (self.player_y + 1).min(8),
            _ => {}
        }
        for i in 0..8 {
            self.collide(i, &mut reward);
        }
        if self.move_timer == 0 {
            self.move_timer = self.move_speed;
            for i in 0..8 {
                if let Some(e) = self.entities[i].as_mut() {
                    e.x += if e.right { 1 } else { -1 };
                    if !(0..=LAST).contains(&e.x) {
                        self.entities[i] = None;
                    }
                }
                self.collide(i, &mut reward);
            }
        }
        self.spawn_timer -= 1;
        self.move_timer -= 1;
        if self.ramping && (self.spawn_speed > 1 || self.move_speed > 1) {
            if self.ramp_timer >= 0 {
                self.ramp_timer -= 1;
            } else {
                if self.move_speed > 1 && self.ramp_index % 2 == 1 {
                    self.move_speed -= 1;
                }
                if self.spawn_speed > 1 {
                    self.spawn_speed -= 1;
                }
                self.ramp_index += 1;
                self.ramp_timer = RAMP_INTERVAL;
            }
        }
        (reward, self.terminal)
    }

    fn draw(&self, grid: &mut Grid) {
        grid.set(self.player_y as usize, self.player_x as usize, 0);
        for e in self.entities.iter().flatten() {
            grid.set(e.y as usize, e.x as usize, if e.gold { 3 } else { 1 });
            let back = e.x + if e.right { -1 } else { 1 };
            if (0..=LAST).contains(&back) {
                grid.set(e.y as usize, back as usize, 2);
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
    fn gold_scores_and_an_enemy_ends_the_episode() {
        let mut g = Asterix::default();
        g.entities[4] = Some(Entity {
            x: 6,
            y: 5,
            right: false,
            gold: true,
        });
        assert_eq!(
            g.act(RIGHT, &mut rng()),
            (1.0, false),
            "the player steps onto the gold"
        );
        assert!(g.entities[4].is_none());
        g.entities[2] = Some(Entity {
            x: 6,
            y: 3,
            right: false,
            gold: false,
        });
        g.act(UP, &mut rng());
        assert_eq!(
            g.act(UP, &mut rng()),
            (0.0, true),
            "an enemy on the player's cell"
        );
    }

    #[test]
    fn entities_move_every_move_speed_frames_and_leave_the_screen() {
        let mut g = Asterix {
            spawn_timer: 1000,
            ..Asterix::default()
        };
        g.entities[0] = Some(Entity {
            x: 9,
            y: 1,
            right: true,
            gold: false,
        });
        g.entities[7] = Some(Entity {
            x: 3,
            y: 8,
            right: false,
            gold: false,
        });
        for _ in 0..5 {
            g.act(NOOP, &mut rng()); // move_timer 5 -> 0
        }
        assert_eq!(g.entities[7].unwrap().x, 3);
        g.act(NOOP, &mut rng());
        assert_eq!(g.entities[7].unwrap().x, 2);
        assert!(g.entities[0].is_none(), "moved past the right edge");
    }

    #[test]
    fn spawns_fill_free_rows_only_and_the_difficulty_ramps() {
        let mut g = Asterix::default();
        let mut r = rng();
        g.entities = [Some(Entity {
            x: 0,
            y: 1,
            right: true,
            gold: false,
        }); 8];
        let full = g.entities;
        g.spawn(&mut r);
        assert_eq!(g.entities, full, "no free row: no spawn");
        let mut g = Asterix {
            player_y: 1,
            ..Asterix::default()
        };
        for _ in 0..(RAMP_INTERVAL + 2) {
            g.entities = [None; 8]; // keep the player safe
            g.act(NOOP, &mut r);
        }
        assert_eq!((g.spawn_speed, g.move_speed, g.ramp_index), (9, 5, 1));
    }
}
