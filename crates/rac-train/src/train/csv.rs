//! Appending rows to a CSV file of the run directory (`eval.csv`).

use anyhow::{Context, Result};
use std::io::Write;
use std::path::PathBuf;

pub struct Csv(std::io::BufWriter<std::fs::File>);

impl Csv {
    /// Opens `path` for appending (a resumed run), or creates it with `header`.
    pub fn open(path: PathBuf, header: &str, append: bool) -> Result<Self> {
        if !(append && path.exists()) {
            return Self::create(path, header);
        }
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .with_context(|| format!("cannot open {}", path.display()))?;
        Ok(Csv(std::io::BufWriter::new(file)))
    }

    fn create(path: PathBuf, header: &str) -> Result<Self> {
        let file = std::fs::File::create(&path)
            .with_context(|| format!("cannot create {}", path.display()))?;
        let mut w = std::io::BufWriter::new(file);
        writeln!(w, "{header}")?;
        Ok(Csv(w))
    }

    /// Writes one row and flushes it (the file is read while the run goes on).
    pub fn row(&mut self, line: std::fmt::Arguments) -> Result<()> {
        writeln!(self.0, "{line}")?;
        self.0.flush()?;
        Ok(())
    }
}
