//! MinAtar Freeway: the chicken (column 4) crosses eight lanes of cars from the bottom row to the
//! top one (+1, back to the bottom, new car speeds). It moves up or down at most every 3 frames;
//! a car on its cell sends it back to the bottom. Each car moves one cell every 1 to 5 frames
//! (its speed), wrapping around; the trail channel of its speed sits behind it. The episode ends
//! after 2500 frames (the game's own limit: the 2501st frame is terminal). Channels: chicken,
//! car, speed1 .. speed5 (trails).

use super::actions::{DOWN, NOOP, UP};
use super::{Game, Grid, SIZE};
use crate::seeding::EnvRng;
use rand::Rng;

const LAST: i32 = SIZE as i32 - 1;
/// Frames between two moves of the chicken.
pub const PLAYER_SPEED: i32 = 3;
/// Frames of an episode.
pub const TIME_LIMIT: i32 = 2500;
/// The chicken's column.
const CHICKEN_X: i32 = 4;

/// A car: column, lane (row 1 to 8), frames until its next move, signed speed (the sign is the
/// direction, the magnitude the frames between moves).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Car {
    pub x: i32,
    pub y: i32,
    pub timer: i32,
    pub speed: i32,
}

/// MinAtar Freeway's game state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Freeway {
    /// The eight cars, one per lane.
    pub cars: Vec<Car>,
    /// The chicken's row.
    pub pos: i32,
    /// Frames until the chicken may move again.
    pub move_timer: i32,
    /// Frames left in the episode.
    pub terminate_timer: i32,
    /// The time limit has run out.
    pub terminal: bool,
}

/// Eight signed speeds: magnitude uniform in 1..=5, direction a fair coin.
fn random_speeds(rng: &mut EnvRng) -> [i32; 8] {
    let magnitudes: [i32; 8] = std::array::from_fn(|_| rng.random_range(1..6));
    let signs: [i32; 8] = std::array::from_fn(|_| if rng.random::<f64>() < 0.5 { -1 } else { 1 });
    std::array::from_fn(|i| magnitudes[i] * signs[i])
}

impl Freeway {
    fn randomize_speeds(&mut self, rng: &mut EnvRng) {
        for (car, s) in self.cars.iter_mut().zip(random_speeds(rng)) {
            (car.timer, car.speed) = (s.abs(), s);
        }
    }

    fn hit(&self, car: &Car) -> bool {
        car.x == CHICKEN_X && car.y == self.pos
    }
}

impl Game for Freeway {
    const NAME: &'static str = "Freeway";
    const CHANNELS: usize = 7;
    const MINIMAL_ACTIONS: &'static [usize] = &[NOOP, UP, DOWN];

    fn reset(&mut self, rng: &mut EnvRng) {
        let speeds = random_speeds(rng);
        *self = Freeway {
            cars: (0..8)
                .map(|i| Car {
                    x: 0,
                    y: i + 1,
                    timer: speeds[i as usize].abs(),
                    speed: speeds[i as usize],
                })
                .collect(),
            pos: LAST,
            move_timer: PLAYER_SPEED,
            terminate_timer: TIME_LIMIT,
            terminal: false,
        };
    }

    fn act(&mut self, action: usize, rng: &mut EnvRng) -> (f64, bool) {
        if self.terminal {
            return (0.0, true);
        }
        let mut reward = 0.0;
        if self.move_timer == 0 && (action == UP || action == DOWN) {
            self.move_timer = PLAYER_SPEED;
            self.pos = if action == UP {
                (self.pos - 1).max(0)
            } else {
                (self.pos + 1).min(LAST)
            };
        }
        if self.pos == 0 {
            reward += 1.0;
            self.randomize_speeds(rng);
            self.pos = LAST;
        }
        for i in 0..self.cars.len() {
            if self.hit(&self.cars[i]) {
                self.pos = LAST;
            }
            let car = &mut self.cars[i];
            if car.timer == 0 {
                car.timer = car.speed.abs();
                car.x += car.speed.signum();
                if car.x < 0 {
                    car.x = LAST;
                } else if car.x > LAST {
                    car.x = 0;
                }
                if self.hit(&self.cars[i]) {
                    self.pos = LAST;
                }
            } else {
                car.timer -= 1;
            }
        }
        if self.move_timer > 0 {
            self.move_timer -= 1;
        }
        self.terminate_timer -= 1;
        if self.terminate_timer < 0 {
            self.terminal = true;
        }
        (reward, self.terminal)
    }

    fn draw(&self, grid: &mut Grid) {
        grid.set(self.pos as usize, CHICKEN_X as usize, 0);
        for car in &self.cars {
            grid.set(car.y as usize, car.x as usize, 1);
            let back = (car.x - car.speed.signum()).rem_euclid(SIZE as i32);
            grid.set(
                car.y as usize,
                back as usize,
                1 + car.speed.unsigned_abs() as usize,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn started() -> (Freeway, EnvRng) {
        let mut rng = EnvRng::seed_from_u64(3);
        let mut g = Freeway::default();
        g.reset(&mut rng);
        (g, rng)
    }

    #[test]
    fn a_car_on_the_chickens_cell_sends_it_back_to_the_bottom() {
        let (mut g, mut rng) = started();
        g.pos = 5;
        g.move_timer = 2; // no move this frame
        g.cars[4] = Car {
            x: 3,
            y: 5,
            timer: 0,
            speed: 1,
        }; // moves onto (row 5, column 4)
        g.act(NOOP, &mut rng);
        assert_eq!(g.pos, LAST);
        assert_eq!((g.cars[4].x, g.cars[4].timer), (4, 1));
    }

    #[test]
    fn reaching_the_top_scores_and_new_speeds_are_drawn() {
        let (mut g, mut rng) = started();
        for car in &mut g.cars {
            car.x = 9; // nowhere near column 4
            car.timer = 10;
        }
        (g.pos, g.move_timer) = (1, 0);
        let (r, _) = g.act(UP, &mut rng);
        assert_eq!((r, g.pos, g.move_timer), (1.0, LAST, PLAYER_SPEED - 1));
        // New speeds: timers restart at |speed| (the parked timers of 10 are gone).
        assert!(g.cars.iter().all(|c| (1..=5).contains(&c.speed.abs())));
        assert!(g
            .cars
            .iter()
            .all(|c| c.timer == c.speed.abs() - 1 || c.timer == c.speed.abs()));
    }

    #[test]
    fn the_chicken_moves_every_third_frame_and_the_episode_lasts_2500_frames() {
        let (mut g, mut rng) = started();
        for car in &mut g.cars {
            car.timer = i32::MAX; // parked
        }
        let mut rows = vec![];
        for _ in 0..7 {
            g.act(UP, &mut rng);
            rows.push(g.pos);
        }
        // move_timer starts at 3: frames 1-3 wait, frame 4 moves, then every third frame.
        assert_eq!(rows, [9, 9, 9, 8, 8, 8, 7]);
        let mut frames = 7;
        while !g.act(NOOP, &mut rng).1 {
            frames += 1;
        }
        assert_eq!(frames + 1, TIME_LIMIT + 1);
    }

    #[test]
    fn trails_sit_behind_the_cars_in_their_speed_channel() {
        let (mut g, _) = started();
        g.cars[0] = Car {
            x: 0,
            y: 1,
            timer: 0,
            speed: -3,
        };
        let mut grid = Grid::new(Freeway::CHANNELS);
        g.draw(&mut grid);
        assert!(
            grid.get(1, 0, 1) && grid.get(1, 1, 4),
            "moving left: trail to the right"
        );
    }
}
