//! Why a replay buffer could not be built or read back.

use std::path::PathBuf;

/// A replay buffer's error; each message names the problem and the fix.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// A device copy's row indices go up as `f32`, exact up to `max`.
    #[error(
        "replay = device holds at most {max} transitions (its row indices go to the device as \
         f32) and the buffer has {capacity}: pass --replay host or a --buffer-size of at most \
         {max}"
    )]
    DeviceCapacity {
        /// The buffer's capacity.
        capacity: usize,
        /// The most a device copy holds.
        max: usize,
    },
    /// A file of the saved buffer could not be written or read.
    #[error("{what} {}: {source}", path.display())]
    File {
        /// What failed: `cannot create`, `cannot write`, `cannot read` or `cannot open`.
        what: &'static str,
        /// The file.
        path: PathBuf,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// `buffer.bin` ends before the rows its header promises.
    #[error("{} is truncated: {source}", path.display())]
    Truncated {
        /// The file.
        path: PathBuf,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// `buffer.json` is not a buffer header.
    #[error("{} is not a replay buffer header: {source}", path.display())]
    Header {
        /// The file.
        path: PathBuf,
        /// The error.
        #[source]
        source: serde_json::Error,
    },
    /// The saved buffer's shape is not this buffer's.
    #[error("the saved replay buffer {saved} does not fit this run's {mine} (another env?)")]
    Mismatch {
        /// The saved header.
        saved: String,
        /// This buffer's.
        mine: String,
    },
}

impl ReplayError {
    /// A `File` error of `path`, for `map_err`.
    pub(crate) fn file(
        what: &'static str,
        path: &std::path::Path,
    ) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.to_path_buf();
        move |source| ReplayError::File { what, path, source }
    }
}
