//! MinAtar Seaquest: a submarine shoots enemy fish and subs (+1 each; subs shoot back), rescues
//! divers (up to 6) and must surface before its oxygen (200 frames) runs out. Surfacing with no
//! diver ends the episode; with 6 it scores `oxygen * 10 / 200` and resets the divers; each
//! surfacing refills the oxygen, uses one diver and, with difficulty ramping, speeds up the
//! enemies (spawning each time, moving every other time). Touching an enemy or an enemy bullet
//! ends the episode. The package's quirks are kept: after a 6-diver surfacing the diver count
//! is -1 (so the next empty surfacing is not fatal), and a sub removed this frame may still fire
//! once (its bullet leaves the screen or hits at once).
//! Channels: sub_front, sub_back, friendly_bullet, trail, enemy_bullet, enemy_fish, enemy_sub,
//! oxygen_gauge, diver_gauge, diver.

use super::actions::{DOWN, FIRE, LEFT, NOOP, RIGHT, UP};
use super::{Game, Grid, SIZE};
use crate::seeding::EnvRng;
use rand::Rng;

const LAST: i32 = SIZE as i32 - 1;
pub const MAX_OXYGEN: i32 = 200;
pub const INIT_SPAWN_SPEED: i32 = 20;
pub const DIVER_SPAWN_SPEED: i32 = 30;
pub const INIT_MOVE_INTERVAL: i32 = 5;
pub const SHOT_COOL_DOWN: i32 = 5;
pub const ENEMY_SHOT_INTERVAL: i32 = 10;
pub const DIVER_MOVE_INTERVAL: i32 = 5;

/// A bullet: column, row, direction (true: right).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bullet {
    pub x: i32,
    pub y: i32,
    pub right: bool,
}

/// A fish, a sub or a diver: position, direction, frames to its next move, and for subs the
/// frames to their next shot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mover {
    pub x: i32,
    pub y: i32,
    pub right: bool,
    pub move_timer: i32,
    pub shot_timer: i32,
}

impl Mover {
    fn step(&mut self) {
        self.x += if self.right { 1 } else { -1 };
    }
    fn off_screen(&self) -> bool {
        !(0..=LAST).contains(&self.x)
    }
}

/// MinAtar Seaquest's game state.
#[derive(Debug, Clone, PartialEq)]
pub struct Seaquest {
    /// Difficulty ramping on.
    pub ramping: bool,
    /// Oxygen left, in frames (200 when full).
    pub oxygen: i32,
    /// Divers on board (at most 6; each surfacing uses one, so -1 after a 6-diver surfacing).
    pub diver_count: i32,
    /// Sub column.
    pub sub_x: i32,
    /// Sub row (0 is the surface).
    pub sub_y: i32,
    /// Facing right.
    pub sub_or: bool,
    /// The sub's bullets.
    pub f_bullets: Vec<Bullet>,
    /// Enemy subs' bullets.
    pub e_bullets: Vec<Bullet>,
    /// Enemy fish.
    pub e_fish: Vec<Mover>,
    /// Enemy subs.
    pub e_subs: Vec<Mover>,
    /// Divers to rescue.
    pub divers: Vec<Mover>,
    /// Frames between enemy spawns.
    pub e_spawn_speed: i32,
    /// Frames to the next enemy spawn.
    pub e_spawn_timer: i32,
    /// Frames to the next diver spawn.
    pub d_spawn_timer: i32,
    /// Frames between enemy moves.
    pub move_speed: i32,
    /// Speed-ups so far (moves speed up on every other one).
    pub ramp_index: i32,
    /// Frames until the sub may fire again.
    pub shot_timer: i32,
    /// The sub has surfaced and not dived since.
    pub surface: bool,
    /// The episode has ended.
    pub terminal: bool,
}

impl Default for Seaquest {
    fn default() -> Self {
        Seaquest {
            ramping: true,
            oxygen: MAX_OXYGEN,
            diver_count: 0,
            sub_x: 5,
            sub_y: 0,
            sub_or: false,
            f_bullets: Vec::new(),
            e_bullets: Vec::new(),
            e_fish: Vec::new(),
            e_subs: Vec::new(),
            divers: Vec::new(),
            e_spawn_speed: INIT_SPAWN_SPEED,
            e_spawn_timer: INIT_SPAWN_SPEED,
            d_spawn_timer: DIVER_SPAWN_SPEED,
            move_speed: INIT_MOVE_INTERVAL,
            ramp_index: 0,
            shot_timer: 0,
            surface: true,
            terminal: false,
        }
    }
}

impl Seaquest {
    fn at_sub(&self, x: i32, y: i32) -> bool {
        (x, y) == (self.sub_x, self.sub_y)
    }

    /// A fish or (a third of the time) a sub in a random row 1-8 from a random side, unless
    /// that row holds an enemy going the other way.
    fn spawn_enemy(&mut self, rng: &mut EnvRng) {
        let right = rng.random::<f64>() < 0.5;
        let is_sub = rng.random::<f64>() < 1.0 / 3.0;
        let y = rng.random_range(1..9);
        if self
            .e_subs
            .iter()
            .chain(&self.e_fish)
            .any(|z| z.y == y && z.right != right)
        {
            return;
        }
        let enemy = Mover {
            x: if right { 0 } else { LAST },
            y,
            right,
            move_timer: self.move_speed,
            shot_timer: ENEMY_SHOT_INTERVAL,
        };
        if is_sub {
            self.e_subs.push(enemy);
        } else {
            self.e_fish.push(enemy);
        }
    }

    fn spawn_diver(&mut self, rng: &mut EnvRng) {
        let right = rng.random::<f64>() < 0.5;
        let y = rng.random_range(1..9);
        self.divers.push(Mover {
            x: if right { 0 } else { LAST },
            y,
            right,
            move_timer: DIVER_MOVE_INTERVAL,
            shot_timer: 0,
        });
    }

    /// The friendly bullet on `(x, y)`, if any (the first in the list, as the package finds it).
    fn bullet_at(&self, x: i32, y: i32) -> Option<usize> {
        self.f_bullets.iter().position(|b| (b.x, b.y) == (x, y))
    }

    fn move_friendly_bullets(&mut self, reward: &mut f64) {
        for i in (0..self.f_bullets.len()).rev() {
            let b = &mut self.f_bullets[i];
            b.x += if b.right { 1 } else { -1 };
            let (x, y) = (b.x, b.y);
            if !(0..=LAST).contains(&x) {
                self.f_bullets.remove(i);
            } else if let Some(j) = self.e_fish.iter().position(|f| (f.x, f.y) == (x, y)) {
                self.e_fish.remove(j);
                self.f_bullets.remove(i);
                *reward += 1.0;
            } else if let Some(j) = self.e_subs.iter().position(|s| (s.x, s.y) == (x, y)) {
                self.e_subs.remove(j);
                self.f_bullets.remove(i);
                *reward += 1.0;
            }
        }
    }

    fn move_divers(&mut self) {
        for i in (0..self.divers.len()).rev() {
            let mut d = self.divers[i];
            if self.at_sub(d.x, d.y) && self.diver_count < 6 {
                self.divers.remove(i);
                self.diver_count += 1;
            } else if d.move_timer == 0 {
                d.move_timer = DIVER_MOVE_INTERVAL;
                d.step();
                if d.off_screen() {
                    self.divers.remove(i);
                } else if self.at_sub(d.x, d.y) && self.diver_count < 6 {
                    self.divers.remove(i);
                    self.diver_count += 1;
                } else {
                    self.divers[i] = d;
                }
            } else {
                self.divers[i].move_timer -= 1;
            }
        }
    }

    /// Moves the fish (`subs = false`) or the subs; subs also shoot, even one removed this frame.
    fn move_enemies(&mut self, subs: bool, reward: &mut f64) {
        let len = if subs {
            self.e_subs.len()
        } else {
            self.e_fish.len()
        };
        for i in (0..len).rev() {
            let mut e = if subs { self.e_subs[i] } else { self.e_fish[i] };
            let mut removed = false;
            if self.at_sub(e.x, e.y) {
                self.terminal = true;
            }
            if e.move_timer == 0 {
                e.move_timer = self.move_speed;
                e.step();
                if e.off_screen() {
                    removed = true;
                } else if self.at_sub(e.x, e.y) {
                    self.terminal = true;
                } else if let Some(j) = self.bullet_at(e.x, e.y) {
                    self.f_bullets.remove(j);
                    *reward += 1.0;
                    removed = true;
                }
            } else {
                e.move_timer -= 1;
            }
            if subs {
                if e.shot_timer == 0 {
                    e.shot_timer = ENEMY_SHOT_INTERVAL;
                    self.e_bullets.push(Bullet {
                        x: e.x,
                        y: e.y,
                        right: e.right,
                    });
                } else {
                    e.shot_timer -= 1;
                }
            }
            let list = if subs {
                &mut self.e_subs
            } else {
                &mut self.e_fish
            };
            if removed {
                list.remove(i);
            } else {
                list[i] = e;
            }
        }
    }

    fn move_enemy_bullets(&mut self) {
        for i in (0..self.e_bullets.len()).rev() {
            let b = self.e_bullets[i];
            if self.at_sub(b.x, b.y) {
                self.terminal = true;
            }
            let x = b.x + if b.right { 1 } else { -1 };
            if !(0..=LAST).contains(&x) {
                self.e_bullets.remove(i);
            } else {
                self.e_bullets[i].x = x;
                if self.at_sub(x, b.y) {
                    self.terminal = true;
                }
            }
        }
    }

    /// At the surface: the 6-diver bonus, oxygen refilled, one diver used, the ramp.
    fn surface(&mut self) -> f64 {
        self.surface = true;
        let reward = if self.diver_count == 6 {
            self.diver_count = 0;
            f64::from(self.oxygen * 10 / MAX_OXYGEN)
        } else {
            0.0
        };
        self.oxygen = MAX_OXYGEN;
        self.diver_count -= 1;
        if self.ramping && (self.e_spawn_speed > 1 || self.move_speed > 2) {
            if self.move_speed > 2 && self.ramp_index % 2 == 1 {
                self.move_speed -= 1;
            }
            if self.e_spawn_speed > 1 {
                self.e_spawn_speed -= 1;
            }
            self.ramp_index += 1;
        }
        reward
    }
}

impl Game for Seaquest {
    const NAME: &'static str = "Seaquest";
    const CHANNELS: usize = 10;
    const MINIMAL_ACTIONS: &'static [usize] = &[NOOP, LEFT, UP, RIGHT, DOWN, FIRE];

    fn reset(&mut self, _rng: &mut EnvRng) {
        *self = Seaquest {
            ramping: self.ramping,
            ..Seaquest::default()
        };
    }

    fn act(&mut self, action: usize, rng: &mut EnvRng) -> (f64, bool) {
        if self.terminal {
            return (0.0, true);
        }
        let mut reward = 0.0;
        if self.e_spawn_timer == 0 {
            self.spawn_enemy(rng);
            self.e_spawn_timer = self.e_spawn_speed;
        }
        if self.d_spawn_timer == 0 {
            self.spawn_diver(rng);
            self.d_spawn_timer = DIVER_SPAWN_SPEED;
        }
        match action {
            FIRE if self.shot_timer == 0 => {
                self.f_bullets.push(Bullet {
                    x: self.sub_x,
                    y: self.sub_y,
                    right: self.sub_or,
                });
                self.shot_timer = SHOT_COOL_DOWN;
            }
            LEFT => (self.sub_x, self.sub_or) = ((self.sub_x - 1).max(0), false),
            RIGHT => (self.sub_x, self.sub_or) = ((self.sub_x + 1).min(LAST), true),
            UP => self.sub_y = (self.sub_y - 1).max(0),
            DOWN => self.sub_y = (self.sub_y + 1).min(8),
            _ => {}
        }
        self.move_friendly_bullets(&mut reward);
        self.move_divers();
        self.move_enemies(true, &mut reward);
        self.move_enemy_bullets();
        self.move_enemies(false, &mut reward);
        for timer in [
            &mut self.e_spawn_timer,
            &mut self.d_spawn_timer,
            &mut self.shot_timer,
        ] {
            if *timer > 0 {
                *timer -= 1;
            }
        }
        if self.oxygen <= 0 {
            self.terminal = true;
        }
        if self.sub_y > 0 {
            self.oxygen -= 1;
            self.surface = false;
        } else if !self.surface {
            if self.diver_count == 0 {
                self.terminal = true;
            } else {
                reward += self.surface();
            }
        }
        (reward, self.terminal)
    }

    fn draw(&self, grid: &mut Grid) {
        let (x, y) = (self.sub_x as usize, self.sub_y as usize);
        grid.set(y, x, 0);
        let back = if self.sub_or {
            self.sub_x - 1
        } else {
            self.sub_x + 1
        };
        grid.set(y, back.rem_euclid(SIZE as i32) as usize, 1);
        for c in 0..(self.oxygen.max(0) * 10 / MAX_OXYGEN) as usize {
            grid.set(SIZE - 1, c, 7);
        }
        for c in (9 - self.diver_count).max(0)..9 {
            grid.set(SIZE - 1, c as usize, 8);
        }
        for b in &self.f_bullets {
            grid.set(b.y as usize, b.x as usize, 2);
        }
        for b in &self.e_bullets {
            grid.set(b.y as usize, b.x as usize, 4);
        }
        for (movers, channel) in [(&self.e_fish, 5), (&self.e_subs, 6), (&self.divers, 9)] {
            for m in movers {
                grid.set(m.y as usize, m.x as usize, channel);
                let back = m.x + if m.right { -1 } else { 1 };
                if (0..=LAST).contains(&back) {
                    grid.set(m.y as usize, back as usize, 3);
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

    fn quiet() -> Seaquest {
        Seaquest {
            e_spawn_timer: 10_000,
            d_spawn_timer: 10_000,
            ..Seaquest::default()
        }
    }

    fn mover(x: i32, y: i32, right: bool) -> Mover {
        Mover {
            x,
            y,
            right,
            move_timer: 100,
            shot_timer: 100,
        }
    }

    #[test]
    fn a_bullet_kills_a_fish_and_scores() {
        let mut g = quiet();
        (g.sub_x, g.sub_y, g.sub_or) = (3, 4, true);
        g.e_fish.push(mover(5, 4, false));
        assert_eq!(g.act(FIRE, &mut rng()).0, 0.0); // bullet at column 4
        assert_eq!(g.act(NOOP, &mut rng()).0, 1.0); // column 5: the fish
        assert!(g.e_fish.is_empty() && g.f_bullets.is_empty());
    }

    #[test]
    fn a_diver_is_picked_up_and_surfacing_with_one_refills_the_oxygen() {
        let mut g = quiet();
        (g.sub_x, g.sub_y) = (2, 1);
        g.surface = false;
        g.oxygen = 50;
        g.divers.push(mover(2, 1, true)); // on the sub's cell
        g.act(NOOP, &mut rng());
        assert_eq!((g.diver_count, g.divers.len()), (1, 0));
        g.act(UP, &mut rng()); // to the surface
        assert_eq!(
            (g.oxygen, g.diver_count, g.terminal),
            (MAX_OXYGEN, 0, false)
        );
        assert_eq!((g.e_spawn_speed, g.ramp_index), (19, 1));
    }

    #[test]
    fn surfacing_without_a_diver_or_running_out_of_oxygen_ends_the_episode() {
        let mut g = quiet();
        (g.sub_y, g.surface) = (1, false);
        assert_eq!(g.act(UP, &mut rng()), (0.0, true));
        let mut g = quiet();
        (g.sub_y, g.oxygen) = (3, 1);
        assert!(!g.act(NOOP, &mut rng()).1);
        assert_eq!(g.oxygen, 0);
        assert!(g.act(NOOP, &mut rng()).1, "no oxygen left");
    }

    #[test]
    fn six_divers_score_the_oxygen_bonus_and_leave_the_count_at_minus_one() {
        let mut g = quiet();
        (g.sub_y, g.surface, g.diver_count, g.oxygen) = (1, false, 6, 150);
        let (r, done) = g.act(UP, &mut rng());
        assert_eq!((r, done), (7.0, false), "150 * 10 / 200 = 7");
        assert_eq!(g.diver_count, -1, "the package's quirk");
    }

    #[test]
    fn an_enemy_sub_shoots_and_its_bullet_hits() {
        let mut g = quiet();
        (g.sub_x, g.sub_y) = (5, 6);
        g.e_subs.push(Mover {
            x: 2,
            y: 6,
            right: true,
            move_timer: 100,
            shot_timer: 0,
        });
        let mut done = false;
        for _ in 0..3 {
            done = g.act(NOOP, &mut rng()).1;
        }
        // Fired at column 2, moved to 3 at once, then 4, then 5: the player.
        assert!(done);
    }
}
