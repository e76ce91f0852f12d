//! A safe handle on one Arcade Learning Environment 0.6.0 instance (the C API of `ale-sys`).
//! This is the only file of rac with `unsafe`: every call goes through a live, owned pointer.
//!
//! ALE 0.6 calls `exit(1)` on a missing or unsupported ROM instead of returning an error, so
//! [`Ale::load`] checks both before it hands the path to the library (see `roms.rs`).

use crate::env::EnvError;
use std::collections::HashMap;
use std::ffi::CString;
use std::os::raw::c_int;
use std::path::Path;
use std::ptr::NonNull;
use std::sync::Once;

/// Height of the usual Atari 2600 screen; a few games have a taller one (see
/// [`Ale::screen_dims`]).
pub const SCREEN_HEIGHT: usize = 210;
/// Width of the usual Atari 2600 screen.
pub const SCREEN_WIDTH: usize = 160;
/// The 2600's RAM in bytes.
pub const RAM_SIZE: usize = 128;

/// One emulator. Not shared between threads; it may move between them (each instance owns its
/// own emulator state).
pub struct Ale {
    ptr: NonNull<ale_sys::ALEInterface>,
    sticky_action_prob: f32,
    /// System states (emulator + random generator) right after loading with a seed: see
    /// [`Ale::reseed`].
    loaded: HashMap<i32, NonNull<ale_sys::ALEState>>,
}

/// At most this many seeds keep a snapshot.
const MAX_SNAPSHOTS: usize = 64;

// SAFETY: an `ALEInterface` owns its console, settings and random generator; nothing of it is
// reachable from another handle, and `&mut self` serializes every mutating call.
unsafe impl Send for Ale {}

impl Drop for Ale {
    fn drop(&mut self) {
        // SAFETY: the states came from cloneSystemState and the pointer from ALE_new; each is
        // deleted once.
        unsafe {
            for state in self.loaded.values() {
                ale_sys::deleteState(state.as_ptr());
            }
            ale_sys::ALE_del(self.ptr.as_ptr())
        }
    }
}

fn c_string(s: &str) -> CString {
    CString::new(s).expect("ALE setting names and paths have no NUL byte")
}

impl Ale {
    /// Loads `rom` (which must exist and be a game ALE 0.6 supports: checked by the caller)
    /// with the emulator's random seed and sticky-action probability. ALE's own frame skip
    /// stays 1 and its frame limit off: rac's env counts frames itself.
    pub fn load(rom: &Path, seed: i32, sticky_action_prob: f32) -> Result<Self, EnvError> {
        static QUIET: Once = Once::new();
        // SAFETY: a global logger switch (0 info, 1 warning, 2 error), set before any instance.
        QUIET.call_once(|| unsafe { ale_sys::setLoggerMode(2) });
        let path = rom.to_str().ok_or_else(|| EnvError::Unsupported {
            env: rom.display().to_string(),
            what: "a ROM path that is not UTF-8".into(),
        })?;
        // SAFETY: ALE_new returns a fresh instance or null.
        let ptr =
            NonNull::new(unsafe { ale_sys::ALE_new() }).ok_or_else(|| EnvError::Unsupported {
                env: path.to_string(),
                what: "creating an ALE instance (ALE_new returned null)".into(),
            })?;
        let mut ale = Ale {
            ptr,
            sticky_action_prob,
            loaded: HashMap::new(),
        };
        ale.set_int("random_seed", seed);
        ale.set_float("repeat_action_probability", sticky_action_prob);
        ale.set_int("frame_skip", 1);
        ale.set_int("max_num_frames_per_episode", 0);
        ale.load_rom(path);
        Ok(ale)
    }

    /// Re-seeds the emulator: ALE reads `random_seed` when a ROM is loaded, so this reloads it
    /// (as ale-py's `seed_game` + `load_game` do). Loading takes ~0.2 s in ALE 0.6 (it rebuilds
    /// its colour tables), so without sticky actions the state right after a load is kept per
    /// seed and restored on the next reseed with that seed (the same emulator and random
    /// state). With sticky actions it always reloads: ALE keeps the last action outside the
    /// saved state, and a fresh load forgets it.
    pub fn reseed(&mut self, rom: &Path, seed: i32) {
        if let Some(state) = self.loaded.get(&seed) {
            // SAFETY: a live state of this instance's loaded ROM.
            unsafe { ale_sys::restoreSystemState(self.raw(), state.as_ptr()) };
            return;
        }
        self.set_int("random_seed", seed);
        self.load_rom(rom.to_str().expect("checked UTF-8 in Ale::load"));
        if self.sticky_action_prob == 0.0 && self.loaded.len() < MAX_SNAPSHOTS {
            // SAFETY: live instance with a ROM loaded; the state is deleted in Drop.
            if let Some(state) = NonNull::new(unsafe { ale_sys::cloneSystemState(self.raw()) }) {
                self.loaded.insert(seed, state);
            }
        }
    }

    fn raw(&self) -> *mut ale_sys::ALEInterface {
        self.ptr.as_ptr()
    }

    fn load_rom(&mut self, path: &str) {
        let p = c_string(path);
        // SAFETY: live instance, NUL-terminated path of an existing, supported ROM.
        unsafe { ale_sys::loadROM(self.raw(), p.as_ptr()) }
    }

    fn set_int(&mut self, key: &str, value: i32) {
        let k = c_string(key);
        // SAFETY: live instance; the key is one of ALE 0.6's integer settings.
        unsafe { ale_sys::setInt(self.raw(), k.as_ptr(), value as c_int) }
    }

    fn set_float(&mut self, key: &str, value: f32) {
        let k = c_string(key);
        // SAFETY: live instance; the key is one of ALE 0.6's float settings.
        unsafe { ale_sys::setFloat(self.raw(), k.as_ptr(), value) }
    }

    /// One emulator frame under ALE action `action` (0..18); returns the frame's reward.
    pub fn act(&mut self, action: i32) -> i32 {
        // SAFETY: live instance with a ROM loaded; ALE actions are 0..18 (checked by the env).
        unsafe { ale_sys::act(self.raw(), action as c_int) }
    }

    /// The game's own end (ALE 0.6's `game_over` with the frame limit off).
    pub fn game_over(&self) -> bool {
        // SAFETY: live instance with a ROM loaded.
        unsafe { ale_sys::game_over(self.raw()) }
    }

    /// Resets the game (ALE's `reset_game`).
    pub fn reset_game(&mut self) {
        // SAFETY: live instance with a ROM loaded.
        unsafe { ale_sys::reset_game(self.raw()) }
    }

    /// Lives left (ALE's `lives`, 0 if negative).
    pub fn lives(&self) -> u32 {
        // SAFETY: live instance with a ROM loaded.
        unsafe { ale_sys::lives(self.raw()) }.max(0) as u32
    }

    /// Frames since the start of the episode.
    pub fn episode_frame_number(&self) -> usize {
        // SAFETY: live instance with a ROM loaded.
        unsafe { ale_sys::getEpisodeFrameNumber(self.raw()) }.max(0) as usize
    }

    /// The game's minimal action set (ALE action ids).
    pub fn minimal_action_set(&self) -> Vec<i32> {
        // SAFETY: the size call bounds the buffer the fill call writes.
        unsafe {
            let n = ale_sys::getMinimalActionSize(self.raw()).max(0) as usize;
            let mut v = vec![0 as c_int; n];
            ale_sys::getMinimalActionSet(self.raw(), v.as_mut_ptr());
            v
        }
    }

    /// All 18 actions.
    pub fn legal_action_set(&self) -> Vec<i32> {
        // SAFETY: the size call bounds the buffer the fill call writes.
        unsafe {
            let n = ale_sys::getLegalActionSize(self.raw()).max(0) as usize;
            let mut v = vec![0 as c_int; n];
            ale_sys::getLegalActionSet(self.raw(), v.as_mut_ptr());
            v
        }
    }

    /// The game's screen, `(height, width)`: `(210, 160)` for most games.
    pub fn screen_dims(&self) -> (usize, usize) {
        // SAFETY: live instance with a ROM loaded.
        unsafe {
            (
                ale_sys::getScreenHeight(self.raw()).max(0) as usize,
                ale_sys::getScreenWidth(self.raw()).max(0) as usize,
            )
        }
    }

    /// The screen through ALE's grayscale palette, `height * width` bytes, row-major.
    pub fn grayscale_into(&self, out: &mut [u8]) {
        let (h, w) = self.screen_dims();
        assert_eq!(out.len(), h * w, "grayscale buffer of the wrong size");
        // SAFETY: `out` holds exactly width * height bytes.
        unsafe { ale_sys::getScreenGrayscale(self.raw(), out.as_mut_ptr()) }
    }

    /// The screen as RGB, `height * width * 3` bytes, row-major `(row, column, channel)`.
    pub fn rgb_into(&self, out: &mut [u8]) {
        let (h, w) = self.screen_dims();
        assert_eq!(out.len(), h * w * 3, "RGB buffer of the wrong size");
        // SAFETY: `out` holds exactly width * height * 3 bytes.
        unsafe { ale_sys::getScreenRGB(self.raw(), out.as_mut_ptr()) }
    }

    /// The 128 bytes of RAM.
    pub fn ram(&self) -> [u8; RAM_SIZE] {
        let mut ram = [0u8; RAM_SIZE];
        // SAFETY: live instance; the 2600's RAM is 128 bytes (asserted).
        unsafe {
            assert_eq!(ale_sys::getRAMSize(self.raw()) as usize, RAM_SIZE);
            ale_sys::getRAM(self.raw(), ram.as_mut_ptr());
        }
        ram
    }
}
