//! TensorBoard event files, written by rac itself: TFRecord framing (TensorFlow's
//! `record_writer.cc`) around protobuf-encoded `Event` messages (`event.proto`, `summary.proto`).
//! Every write is an `io::Result`, so a full disk or a vanished directory is an error the
//! caller reports, never a panic.
//!
//! A record: `u64 length`, `u32 masked_crc32c(length bytes)`, the data, `u32
//! masked_crc32c(data)`, all little-endian; `masked(c) = ((c >> 15) | (c << 17)) + 0xa282ead8`.
//! The first event of a file holds `file_version = "brain.Event:2"`; a scalar is
//! `Event { wall_time: 1 (double), step: 2 (int64), summary: 5 { value: 1 { tag: 1 (string),
//! simple_value: 2 (float) } } }`.

use std::io::{self, Write};

/// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), the checksum of TFRecords.
pub fn crc32c(data: &[u8]) -> u32 {
    static TABLE: std::sync::OnceLock<[u32; 256]> = std::sync::OnceLock::new();
    let table = TABLE.get_or_init(|| {
        let mut t = [0u32; 256];
        for (i, entry) in t.iter_mut().enumerate() {
            let mut c = i as u32;
            for _ in 0..8 {
                c = if c & 1 == 1 {
                    (c >> 1) ^ 0x82F6_3B78
                } else {
                    c >> 1
                };
            }
            *entry = c;
        }
        t
    });
    !data.iter().fold(!0u32, |c, &b| {
        table[((c ^ u32::from(b)) & 0xff) as usize] ^ (c >> 8)
    })
}

/// TFRecord's masked CRC-32C.
pub fn masked_crc32c(data: &[u8]) -> u32 {
    let c = crc32c(data);
    (c.rotate_right(15)).wrapping_add(0xa282_ead8)
}

/// A protobuf varint.
fn varint(mut v: u64, out: &mut Vec<u8>) {
    while v >= 0x80 {
        out.push((v as u8) | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

/// A length-delimited protobuf field (wire type 2).
fn bytes_field(field: u32, data: &[u8], out: &mut Vec<u8>) {
    varint(u64::from(field << 3 | 2), out);
    varint(data.len() as u64, out);
    out.extend_from_slice(data);
}

/// An `Event` with its `wall_time` and `step`, and `rest` (already encoded fields) after them.
fn event(wall_time: f64, step: u64, rest: &[u8]) -> Vec<u8> {
    let mut e = Vec::with_capacity(24 + rest.len());
    e.push(1 << 3 | 1); // wall_time: double
    e.extend_from_slice(&wall_time.to_le_bytes());
    e.push(2 << 3); // step: int64 varint
    varint(step, &mut e);
    e.extend_from_slice(rest);
    e
}

/// The `summary` field of a scalar event: `Summary { value { tag, simple_value } }`.
fn scalar_summary(tag: &str, value: f32) -> Vec<u8> {
    let mut v = Vec::with_capacity(tag.len() + 8);
    bytes_field(1, tag.as_bytes(), &mut v);
    v.push(2 << 3 | 5); // simple_value: float (fixed32)
    v.extend_from_slice(&value.to_le_bytes());
    let mut summary = Vec::with_capacity(v.len() + 2);
    bytes_field(1, &v, &mut summary);
    let mut field = Vec::with_capacity(summary.len() + 2);
    bytes_field(5, &summary, &mut field);
    field
}

fn now() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// The prefix of TensorBoard event file names (`events.out.tfevents.<secs>.<host>...`).
pub const EVENT_FILE_PREFIX: &str = "events.out.tfevents.";

/// Writes TensorBoard events to `W` (a file of the run directory).
#[derive(Debug)]
pub struct EventWriter<W: Write> {
    out: W,
}

impl<W: Write> EventWriter<W> {
    /// Starts an event file: writes the `file_version` event.
    pub fn new(out: W) -> io::Result<Self> {
        let mut w = EventWriter { out };
        let mut version = Vec::new();
        bytes_field(3, b"brain.Event:2", &mut version);
        w.record(&event(now(), 0, &version))?;
        Ok(w)
    }

    /// One scalar: `value` under `tag` at `step` (TensorBoard stores `f32`).
    pub fn scalar(&mut self, tag: &str, step: u64, value: f32) -> io::Result<()> {
        self.record(&event(now(), step, &scalar_summary(tag, value)))
    }

    /// The writer, with what was written to it.
    pub fn into_inner(self) -> W {
        self.out
    }

    /// Flushes the buffered records to the writer.
    pub fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }

    fn record(&mut self, data: &[u8]) -> io::Result<()> {
        let len = (data.len() as u64).to_le_bytes();
        self.out.write_all(&len)?;
        self.out.write_all(&masked_crc32c(&len).to_le_bytes())?;
        self.out.write_all(data)?;
        self.out.write_all(&masked_crc32c(data).to_le_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32c_matches_its_check_value_and_tfrecord_masking() {
        // The CRC-32C check value (RFC 3720, B.4) and the all-zero vector of 32 bytes.
        assert_eq!(crc32c(b"123456789"), 0xE306_9283);
        assert_eq!(crc32c(&[0u8; 32]), 0x8A91_36AA);
        let c = crc32c(b"123456789");
        assert_eq!(
            masked_crc32c(b"123456789"),
            c.rotate_right(15).wrapping_add(0xa282_ead8)
        );
    }

    #[test]
    fn varints_encode_as_protobuf_does() {
        for (v, want) in [
            (0u64, vec![0u8]),
            (1, vec![1]),
            (300, vec![0xac, 0x02]),
            (1 << 35, vec![0x80, 0x80, 0x80, 0x80, 0x80, 0x01]),
        ] {
            let mut out = Vec::new();
            varint(v, &mut out);
            assert_eq!(out, want, "{v}");
        }
    }

    /// A writer that fails once `room` bytes are written, as a full disk does.
    struct Full {
        room: usize,
    }

    impl Write for Full {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if buf.len() > self.room {
                return Err(io::Error::new(
                    io::ErrorKind::StorageFull,
                    "no space left on device",
                ));
            }
            self.room -= buf.len();
            Ok(buf.len())
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_full_disk_is_an_error_not_a_panic() {
        assert!(EventWriter::new(Full { room: 4 }).is_err());
        let mut w = EventWriter::new(Full { room: 100 }).unwrap();
        let mut failed = false;
        for step in 0..10 {
            if w.scalar("eval/return", step, 1.0).is_err() {
                failed = true;
                break;
            }
        }
        assert!(failed, "the writer ran out of room");
        #[cfg(target_os = "linux")]
        {
            let file = std::fs::OpenOptions::new()
                .write(true)
                .open("/dev/full")
                .unwrap();
            let mut w = EventWriter::new(io::BufWriter::new(file)).unwrap();
            w.scalar("eval/return", 1, 1.0).unwrap(); // buffered
            assert!(w.flush().is_err(), "/dev/full takes no bytes");
        }
    }
}
