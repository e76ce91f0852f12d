//! Appending rows to a CSV file of the run directory (`eval.csv`).

use anyhow::{Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

pub struct Csv(std::io::BufWriter<std::fs::File>);

impl Csv {
    /// Opens `path` for appending (a resumed run), or creates it with `header`.
    pub fn open(path: PathBuf, header: &str, append: bool) -> Result<Self> {
        // An empty file (the run was killed before its first row reached the disk, and the
        // header with it) gets its header again, so that no row is read as the header.
        let empty = std::fs::metadata(&path).map_or(true, |m| m.len() == 0);
        if !append || empty {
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

/// Cuts a run's CSV (`eval.csv`, `metrics.csv`: the step is the first field) back to the rows of
/// steps up to `step`, so that a resumed run does not repeat the rows written after its
/// checkpoint. A last row without its line end (the run was cut while writing it) goes too: its
/// numbers may be cut short. Written to a temporary file, then renamed over the old one; a
/// missing file is left missing.
pub fn cut_after(path: &Path, step: usize) -> Result<()> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(());
    };
    let whole = text.rfind('\n').map_or("", |end| &text[..=end]);
    let mut lines = whole.lines();
    let mut kept = String::new();
    if let Some(header) = lines.next() {
        kept.push_str(header);
        kept.push('\n');
    }
    for line in lines {
        let row_step = line.split(',').next().and_then(|s| s.parse::<usize>().ok());
        if row_step.is_some_and(|s| s <= step) {
            kept.push_str(line);
            kept.push('\n');
        }
    }
    if kept.len() == text.len() {
        return Ok(());
    }
    let tmp = path.with_extension("csv.tmp");
    std::fs::write(&tmp, kept).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot replace {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cut_after_keeps_the_header_and_the_rows_up_to_the_step() {
        let dir = crate::scratch::Scratch::new("csv_cut");
        let path = dir.join("eval.csv");
        std::fs::write(
            &path,
            "step,mean_return,std_return\n100,1,0\n200,2,0\n300,3,0\n",
        )
        .unwrap();
        cut_after(&path, 200).unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "step,mean_return,std_return\n100,1,0\n200,2,0\n"
        );
        // A row cut mid-write (no line end) is dropped, whatever its step reads.
        std::fs::write(&path, "step,mean_return,std_return\n100,1,0\n20").unwrap();
        cut_after(&path, 200).unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "step,mean_return,std_return\n100,1,0\n"
        );
        cut_after(&dir.join("missing.csv"), 5).unwrap();
        assert!(!dir.join("missing.csv").exists());
    }

    #[test]
    fn an_empty_file_opened_to_append_gets_its_header() {
        let dir = crate::scratch::Scratch::new("csv_empty");
        let path = dir.join("eval.csv");
        std::fs::write(&path, "").unwrap();
        let mut csv = Csv::open(path.clone(), "step,mean_return", true).unwrap();
        csv.row(format_args!("100,1")).unwrap();
        drop(csv);
        let mut csv = Csv::open(path.clone(), "step,mean_return", true).unwrap();
        csv.row(format_args!("200,2")).unwrap();
        drop(csv);
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "step,mean_return\n100,1\n200,2\n"
        );
    }
}
