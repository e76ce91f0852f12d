//! `save_buffer`: whether checkpoints hold the replay buffer.

use serde::{Deserialize, Serialize};

/// Checkpoints hold the replay buffer when it is at most this many bytes (`auto`).
pub const AUTO_LIMIT_BYTES: usize = 2_000_000_000;

/// Whether a checkpoint holds the replay buffer: `auto` (when the buffer's storage is at most
/// `AUTO_LIMIT_BYTES`, 2 GB: every MuJoCo and classic-control run, not a 1e6 Atari buffer),
/// `always` or `never`. Without it a resumed run refills the buffer, so it goes on but not as
/// the uninterrupted run would have. `true` and `false` are read as `always` and `never`
/// (config files written before `auto` existed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", try_from = "Spelling")]
pub enum SaveBuffer {
    /// When the buffer's storage is at most 2 GB.
    #[default]
    Auto,
    /// Always, whatever its size.
    Always,
    /// Never.
    Never,
}

/// How `save_buffer` may be written in a file: a word or a boolean.
#[derive(Deserialize)]
#[serde(untagged)]
enum Spelling {
    Flag(bool),
    Word(String),
}

impl TryFrom<Spelling> for SaveBuffer {
    type Error = String;
    fn try_from(s: Spelling) -> Result<Self, String> {
        match s {
            Spelling::Flag(true) => Ok(SaveBuffer::Always),
            Spelling::Flag(false) => Ok(SaveBuffer::Never),
            Spelling::Word(w) => w.parse(),
        }
    }
}

impl std::str::FromStr for SaveBuffer {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text.trim() {
            "auto" => Ok(SaveBuffer::Auto),
            "always" | "true" => Ok(SaveBuffer::Always),
            "never" | "false" => Ok(SaveBuffer::Never),
            t => Err(format!(
                "save_buffer '{t}' is not one of auto, always, never"
            )),
        }
    }
}

impl std::fmt::Display for SaveBuffer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SaveBuffer::Auto => "auto",
            SaveBuffer::Always => "always",
            SaveBuffer::Never => "never",
        })
    }
}

impl SaveBuffer {
    /// Whether a buffer whose storage takes `bytes` goes into the checkpoints.
    pub fn saves(self, bytes: usize) -> bool {
        match self {
            SaveBuffer::Auto => bytes <= AUTO_LIMIT_BYTES,
            SaveBuffer::Always => true,
            SaveBuffer::Never => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_and_booleans_parse_and_auto_stops_at_2_gb() {
        for (text, want) in [
            ("\"auto\"", SaveBuffer::Auto),
            ("\"always\"", SaveBuffer::Always),
            ("\"never\"", SaveBuffer::Never),
            ("true", SaveBuffer::Always),
            ("false", SaveBuffer::Never),
        ] {
            assert_eq!(serde_json::from_str::<SaveBuffer>(text).unwrap(), want);
        }
        assert!(serde_json::from_str::<SaveBuffer>("\"sometimes\"")
            .unwrap_err()
            .to_string()
            .contains("not one of auto, always, never"));
        assert_eq!(
            serde_json::to_string(&SaveBuffer::Auto).unwrap(),
            "\"auto\""
        );
        assert!(SaveBuffer::Auto.saves(AUTO_LIMIT_BYTES));
        assert!(!SaveBuffer::Auto.saves(AUTO_LIMIT_BYTES + 1));
        assert!(SaveBuffer::Always.saves(usize::MAX) && !SaveBuffer::Never.saves(0));
    }
}
