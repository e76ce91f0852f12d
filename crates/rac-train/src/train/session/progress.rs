//! The progress bar on stderr (indicatif): position, steps/s, the last episode return and the
//! last evaluation. Drawn only when stderr is a terminal; status lines (evaluations, resume,
//! interruption) are printed either way.

use indicatif::{ProgressBar, ProgressStyle};

pub struct Progress {
    bar: ProgressBar,
    last_episode: Option<f64>,
    last_eval: Option<f64>,
    sps: f64,
}

impl Progress {
    /// A bar over steps `1..=total`, starting after `done` steps (a resumed run).
    pub fn new(done: usize, total: usize) -> Self {
        let bar = ProgressBar::new(total as u64);
        bar.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:30}] {pos}/{len} eta {eta} {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar.set_position(done as u64);
        bar.reset_eta();
        Progress {
            bar,
            last_episode: None,
            last_eval: None,
            sps: 0.0,
        }
    }

    /// Records a finished training episode's return.
    pub fn episode(&mut self, ret: f64) {
        self.last_episode = Some(ret);
        self.refresh();
    }

    /// Records an evaluation's mean return and prints `line`.
    pub fn eval(&mut self, mean: f64, line: &str) {
        self.last_eval = Some(mean);
        self.refresh();
        self.println(line);
    }

    /// The loop finished step `t`, running at `sps` steps/s.
    pub fn step(&mut self, t: usize, sps: f64) {
        if t.is_multiple_of(64) {
            self.sps = sps;
            self.bar.set_position(t as u64);
            self.refresh();
        }
    }

    /// Prints a status line above the bar (or plainly when there is no bar).
    pub fn println(&self, line: &str) {
        if self.bar.is_hidden() {
            crate::note!("{line}");
        } else {
            self.bar.println(line);
        }
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }

    fn refresh(&self) {
        let show = |v: Option<f64>| v.map_or("-".to_string(), |r| format!("{r:.1}"));
        self.bar.set_message(format!(
            "{:.0} steps/s | episode {} | eval {}",
            self.sps,
            show(self.last_episode),
            show(self.last_eval)
        ));
    }
}
