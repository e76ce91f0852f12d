//! Reading a run's TensorBoard event files back (the files [`crate::train::logs::events`] writes): their
//! records (TFRecord framing, both CRCs checked; a record cut off by a kill, or one whose CRC
//! does not match, ends the file there), their scalars, and cutting them back to a
//! checkpoint's step as the CSVs are cut (`csv::cut_after`), so that a resumed run's
//! curves do not hold the stretch between the checkpoint and the stop twice: each file is
//! written again (a temporary file renamed over it) without the events of later steps.

use crate::train::logs::events::{masked_crc32c, EVENT_FILE_PREFIX};
use anyhow::{Context, Result};
use std::path::Path;

/// The records of a TFRecord file (each with its framing), up to the first incomplete or
/// corrupt one.
pub(super) fn records(bytes: &[u8]) -> Vec<&[u8]> {
    let mut out = Vec::new();
    let mut rest = bytes;
    while rest.len() >= 12 {
        let len_bytes = &rest[..8];
        let len = u64::from_le_bytes(len_bytes.try_into().expect("8 bytes")) as usize;
        let len_crc = u32::from_le_bytes(rest[8..12].try_into().expect("4 bytes"));
        if masked_crc32c(len_bytes) != len_crc || rest.len() < 16 + len {
            break;
        }
        let data = &rest[12..12 + len];
        let crc = u32::from_le_bytes(rest[12 + len..16 + len].try_into().expect("4 bytes"));
        if masked_crc32c(data) != crc {
            break;
        }
        out.push(&rest[..16 + len]);
        rest = &rest[16 + len..];
    }
    out
}

/// A protobuf varint at the start of `b`: its value and length.
fn read_varint(b: &[u8]) -> Option<(u64, usize)> {
    let mut v = 0u64;
    for (i, &byte) in b.iter().enumerate().take(10) {
        v |= u64::from(byte & 0x7f) << (7 * i);
        if byte & 0x80 == 0 {
            return Some((v, i + 1));
        }
    }
    None
}

/// A protobuf field's value: a varint, or the bytes of a fixed-width or length-delimited one.
enum Field<'a> {
    Varint(u64),
    Bytes(&'a [u8]),
}

/// The fields of an encoded protobuf message, `(number, value)`, up to the first malformed one.
fn fields(mut m: &[u8]) -> Vec<(u64, Field<'_>)> {
    let mut out = Vec::new();
    while let Some((key, n)) = read_varint(m) {
        m = &m[n..];
        let (value, used) = match key & 7 {
            0 => match read_varint(m) {
                Some((v, n)) => (Field::Varint(v), n),
                None => break,
            },
            1 | 5 => {
                let w = if key & 7 == 1 { 8 } else { 4 };
                match m.get(..w) {
                    Some(b) => (Field::Bytes(b), w),
                    None => break,
                }
            }
            2 => match read_varint(m) {
                Some((len, n)) => match m.get(n..n + len as usize) {
                    Some(b) => (Field::Bytes(b), n + len as usize),
                    None => break,
                },
                None => break,
            },
            _ => break,
        };
        out.push((key >> 3, value));
        m = &m[used..];
    }
    out
}

/// The `step` (field 2) of an encoded `Event`, if it has one.
fn event_step(event: &[u8]) -> Option<u64> {
    fields(event).into_iter().find_map(|(n, v)| match (n, v) {
        (2, Field::Varint(step)) => Some(step),
        _ => None,
    })
}

/// One scalar event as TensorBoard reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarEvent {
    /// The tag, e.g. `train/critic_loss`.
    pub tag: String,
    /// The env step.
    pub step: u64,
    /// The value (TensorBoard's `simple_value`, an `f32`).
    pub value: f32,
}

/// The scalar events of an event file's bytes, in order (up to a torn or corrupt record).
pub fn scalars(bytes: &[u8]) -> Vec<ScalarEvent> {
    let mut out = Vec::new();
    for record in records(bytes) {
        let event = &record[12..record.len() - 4];
        let step = event_step(event).unwrap_or(0);
        for (n, summary) in fields(event) {
            let (5, Field::Bytes(summary)) = (n, summary) else {
                continue;
            };
            for (n, value) in fields(summary) {
                let (1, Field::Bytes(value)) = (n, value) else {
                    continue;
                };
                let (mut tag, mut simple) = (None, None);
                for (n, f) in fields(value) {
                    match (n, f) {
                        (1, Field::Bytes(b)) => tag = Some(String::from_utf8_lossy(b).into_owned()),
                        (2, Field::Bytes(b)) if b.len() == 4 => {
                            simple = Some(f32::from_le_bytes(b.try_into().expect("4 bytes")))
                        }
                        _ => {}
                    }
                }
                if let (Some(tag), Some(value)) = (tag, simple) {
                    out.push(ScalarEvent { tag, step, value });
                }
            }
        }
    }
    out
}

/// The event files directly in `run_dir`, oldest first (by name: `events.out.tfevents.<secs>.`).
pub fn event_files(run_dir: &Path) -> Result<Vec<std::path::PathBuf>> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(run_dir)
        .with_context(|| format!("cannot list the run directory {}", run_dir.display()))?
    {
        let path = entry?.path();
        let is_events = path
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.starts_with(EVENT_FILE_PREFIX));
        if is_events && path.is_file() {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

/// Cuts every event file of `run_dir` back to the events of steps up to `step` (the
/// `file_version` record, step 0, always stays). Returns how many whole events were dropped
/// (a torn last record goes too).
pub fn cut_event_files(run_dir: &Path, step: usize) -> Result<usize> {
    let mut dropped = 0;
    for path in event_files(run_dir)? {
        let bytes =
            std::fs::read(&path).with_context(|| format!("cannot read {}", path.display()))?;
        let all = records(&bytes);
        let kept: Vec<&[u8]> = all
            .iter()
            .copied()
            .filter(|r| event_step(&r[12..r.len() - 4]).is_none_or(|s| s <= step as u64))
            .collect();
        let kept_bytes: usize = kept.iter().map(|r| r.len()).sum();
        if kept_bytes == bytes.len() {
            continue;
        }
        dropped += all.len() - kept.len();
        let tmp = path.with_extension("cut.tmp");
        std::fs::write(&tmp, kept.concat())
            .and_then(|()| std::fs::rename(&tmp, &path))
            .with_context(|| format!("cannot cut back {}", path.display()))?;
    }
    Ok(dropped)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::train::logs::events::EventWriter;

    #[test]
    fn later_steps_and_a_torn_tail_are_cut_and_earlier_events_kept_bit_for_bit() {
        let dir = crate::scratch::Scratch::new("event-cut");
        let path = dir.join("events.out.tfevents.1.host.1.0");
        let mut w = EventWriter::new(Vec::new()).unwrap();
        for step in [100u64, 200, 300, 128, 70000, 300_000_000_000] {
            w.scalar("train/q_mean", step, step as f32).unwrap();
        }
        let full = w.into_inner();
        let parts = records(&full);
        assert_eq!(parts.len(), 7, "file_version + 6 scalars");
        // A kill in the middle of the last record.
        std::fs::write(&path, &full[..full.len() - 5]).unwrap();
        // 300 and 70000 are dropped (and the torn record, which is not an event).
        assert_eq!(cut_event_files(&dir, 200).unwrap(), 2);
        let back = std::fs::read(&path).unwrap();
        // file_version, 100, 200, 128: the records as they were.
        assert_eq!(back, [parts[0], parts[1], parts[2], parts[4]].concat());
        // Nothing later than the cut: a second cut changes nothing.
        assert_eq!(cut_event_files(&dir, 200).unwrap(), 0);
        assert_eq!(std::fs::read(&path).unwrap(), back);
        assert_eq!(
            event_step(&parts[6][12..parts[6].len() - 4]),
            Some(300_000_000_000)
        );
        let steps: Vec<u64> = scalars(&back).iter().map(|e| e.step).collect();
        assert_eq!(steps, [100, 200, 128]);
        assert_eq!(
            scalars(&full)[5],
            ScalarEvent {
                tag: "train/q_mean".into(),
                step: 300_000_000_000,
                value: 3e11
            }
        );
    }
}
