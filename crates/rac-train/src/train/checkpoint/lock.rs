//! `RUN_DIR/rac.lock`: one process at a time trains in a run directory, also across containers
//! and hosts that share the directory (a cluster's shared storage).
//!
//! The lock names its holder where it lives: `{"pid", "host", "boot_id", "pid_ns", "start"}`
//! (the pid, the host name, the kernel's boot id, the pid namespace of `/proc/self/ns/pid` and
//! the process's start time in clock ticks since boot, field 22 of `/proc/PID/stat`). Whether
//! the holder is alive can be told only from the same host, boot and pid namespace: there, a
//! holder whose pid is gone, or now belongs to another process (another start time), is dead
//! and its lock is taken over. From anywhere else the holder's life cannot be seen, so the lock
//! is refused, and the message names the holder and how to clear a lock known to be stale. A
//! lock in the older bare-pid format is judged by its pid on this machine, as before.

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The holder of a lock, as `rac.lock` records it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Holder {
    pub pid: u32,
    pub host: String,
    pub boot_id: String,
    pub pid_ns: String,
    /// Start time in clock ticks since boot (`None` where `/proc` has no stat).
    pub start: Option<u64>,
}

fn trimmed(path: &str) -> String {
    std::fs::read_to_string(path)
        .map(|s| s.trim().to_string())
        .unwrap_or_default()
}

/// Field 22 (`starttime`) of `/proc/PID/stat`, after the `)` that ends the command name.
fn start_time(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    let rest = &stat[stat.rfind(')')? + 1..];
    rest.split_whitespace().nth(19)?.parse().ok()
}

impl Holder {
    /// This process.
    pub fn me() -> Self {
        let pid = std::process::id();
        Holder {
            pid,
            host: trimmed("/proc/sys/kernel/hostname"),
            boot_id: trimmed("/proc/sys/kernel/random/boot_id"),
            pid_ns: std::fs::read_link("/proc/self/ns/pid")
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            start: start_time(pid),
        }
    }

    /// Whether this process can see `self` (same host, boot and pid namespace).
    fn visible_from(&self, me: &Holder) -> bool {
        self.host == me.host && self.boot_id == me.boot_id && self.pid_ns == me.pid_ns
    }

    fn describe(&self) -> String {
        format!(
            "pid {} on host {} (pid namespace {})",
            self.pid, self.host, self.pid_ns
        )
    }
}

/// What a lock file says of its holder.
enum Verdict {
    /// Gone: take the lock over; the reason, for the note.
    Stale(String),
    /// Alive, or not known to be dead: refuse, with the message.
    Held(String),
    /// Not a lock rac-train wrote: refuse, with the message.
    Foreign(String),
}

/// The error of a run directory that another rac-train holds (alive, or not known to be dead):
/// the run is being trained elsewhere. A sweep or population that meets it leaves the run to
/// that process instead of counting it as failed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct Busy(pub String);

/// Why `dir` is held by another rac-train ([`Busy`]'s message), or `None` where nobody holds it
/// (no lock, or a stale one that a run would take over). Only reads.
pub fn held_elsewhere(dir: &Path) -> Option<String> {
    let text = crate::train::checkpoint::read_bounded(&dir.join("rac.lock"), 4096).ok()?;
    match judge(&text, dir, &Holder::me()) {
        Verdict::Held(why) => Some(why),
        Verdict::Stale(_) | Verdict::Foreign(_) => None,
    }
}

fn judge(text: &str, dir: &Path, me: &Holder) -> Verdict {
    let path = dir.join("rac.lock");
    let clear = format!(
        "if you are sure no rac-train trains in {} any more, remove {} by hand",
        dir.display(),
        path.display()
    );
    if let Ok(h) = serde_json::from_str::<Holder>(text) {
        if h.pid == me.pid && h.visible_from(me) {
            return Verdict::Stale("left by this process".into());
        }
        if !h.host.is_empty() && h.host == me.host && h.boot_id != me.boot_id {
            return Verdict::Stale(format!(
                "{} from before this host's last boot",
                h.describe()
            ));
        }
        if !h.visible_from(me) {
            return Verdict::Held(format!(
                "another rac-train ({}) holds {}; from here (host {}, pid namespace {}) it cannot \
                 be told whether it still runs: wait for it, or, {clear}",
                h.describe(),
                dir.display(),
                me.host,
                me.pid_ns
            ));
        }
        return match start_time(h.pid) {
            None => Verdict::Stale(format!("{}, which is gone", h.describe())),
            Some(t) if h.start.is_some_and(|s| s != t) => Verdict::Stale(format!(
                "{}, now the pid of another process (it started later)",
                h.describe()
            )),
            Some(_) => Verdict::Held(format!(
                "another rac-train ({}) is training in {}: wait for it, or stop it first (a lock \
                 it left behind when killed is taken over)",
                h.describe(),
                dir.display()
            )),
        };
    }
    // The older format: a bare pid, judged on this machine.
    match text.trim().parse::<u32>() {
        Ok(pid) if pid != me.pid && Path::new(&format!("/proc/{pid}")).exists() => {
            Verdict::Held(format!(
                "{} names pid {pid}, which is alive here (an older rac-train's lock, or another \
                 program's pid since): wait for it, or, {clear}",
                path.display()
            ))
        }
        Ok(pid) => Verdict::Stale(format!("pid {pid}, which is gone")),
        Err(_) => Verdict::Foreign(format!(
            "{} is not a lock rac-train wrote (it holds {:?}): {clear}",
            path.display(),
            text.chars().take(60).collect::<String>()
        )),
    }
}

/// `RUN_DIR/rac.lock`, held while a run trains there and removed when it ends.
#[derive(Debug)]
pub struct RunLock {
    path: PathBuf,
    /// What this process wrote into it.
    text: String,
    /// The directories `acquire` created, innermost first: removed again at the end if they are
    /// empty, so that a run refused before it wrote anything (a bad device, an unknown env)
    /// leaves no directory behind.
    created: Vec<PathBuf>,
}

impl RunLock {
    /// Takes the lock of `dir` (creating the directory), or says who holds it and how to clear
    /// it (see the module doc).
    pub fn acquire(dir: &Path) -> Result<Self> {
        let created: Vec<PathBuf> = dir
            .ancestors()
            .take_while(|d| !d.as_os_str().is_empty() && !d.exists())
            .map(Path::to_path_buf)
            .collect();
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the run directory {}", dir.display()))?;
        let path = dir.join("rac.lock");
        let me = Holder::me();
        for _ in 0..2 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut file) => {
                    let text = format!("{}\n", serde_json::to_string(&me)?);
                    file.write_all(text.as_bytes())
                        .and_then(|()| file.sync_all())
                        .with_context(|| format!("cannot write {}", path.display()))?;
                    return Ok(RunLock {
                        path,
                        text,
                        created,
                    });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    if !std::fs::metadata(&path).is_ok_and(|m| m.is_file()) {
                        bail!(
                            "{} is not a file (a directory or a device in its place): move it away",
                            path.display()
                        );
                    }
                    let text = crate::train::checkpoint::read_bounded(&path, 4096)?;
                    match judge(&text, dir, &me) {
                        Verdict::Held(why) => return Err(Busy(why).into()),
                        Verdict::Foreign(why) => bail!("{why}"),
                        Verdict::Stale(why) => {
                            crate::note!(
                                "note: {} was left by {why}; taking it over",
                                path.display()
                            );
                            let _ = std::fs::remove_file(&path);
                        }
                    }
                }
                Err(e) => {
                    return Err(e).with_context(|| format!("cannot create {}", path.display()))
                }
            }
        }
        bail!("cannot take the lock {}", path.display())
    }
}

impl RunLock {
    /// Errs unless the lock file is still there with what this process wrote: a run directory
    /// removed (or its lock taken) while the run trained is named, and nothing more is written
    /// there (a write would create the directory again, half a run in it).
    pub fn check_held(&self) -> Result<()> {
        let dir = self.path.parent().unwrap_or(Path::new("."));
        if !dir.is_dir() {
            bail!(
                "{} was removed while this run trained there: stopped without writing into it again (start the run afresh)",
                dir.display()
            );
        }
        match std::fs::read_to_string(&self.path) {
            Ok(text) if text == self.text => Ok(()),
            _ => bail!(
                "{} was taken from this run while it trained (removed or rewritten): stopped without writing into {} again",
                self.path.display(),
                dir.display()
            ),
        }
    }
}

impl Drop for RunLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
        // `remove_dir` removes only empty directories: a run that wrote anything keeps its own.
        for dir in &self.created {
            if std::fs::remove_dir(dir).is_err() {
                break;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_holder_is_judged_only_where_it_can_be_seen() {
        let me = Holder::me();
        let dir = Path::new("/tmp/x");
        // Another pid namespace on this host: not known to be dead, so held.
        let other_ns = Holder {
            pid: 1,
            pid_ns: "pid:[1]".into(),
            ..me.clone()
        };
        let text = serde_json::to_string(&other_ns).unwrap();
        assert!(
            matches!(judge(&text, dir, &me), Verdict::Held(m) if m.contains("cannot be told") && m.contains("remove /tmp/x/rac.lock"))
        );
        // Another host: the same.
        let other_host = Holder {
            host: "node17".into(),
            ..me.clone()
        };
        let text = serde_json::to_string(&other_host).unwrap();
        assert!(matches!(judge(&text, dir, &me), Verdict::Held(m) if m.contains("node17")));
        // This host before its last boot: stale.
        let old_boot = Holder {
            boot_id: "0000".into(),
            ..me.clone()
        };
        let text = serde_json::to_string(&old_boot).unwrap();
        assert!(matches!(judge(&text, dir, &me), Verdict::Stale(_)));
        // A live pid here whose start time differs: the pid was reused, stale.
        let reused = Holder {
            pid: 1,
            start: Some(u64::MAX),
            ..me.clone()
        };
        let text = serde_json::to_string(&reused).unwrap();
        assert!(
            matches!(judge(&text, dir, &me), Verdict::Stale(m) if m.contains("another process"))
        );
        // pid 1 with its real start time: alive, held.
        let init = Holder {
            pid: 1,
            start: start_time(1),
            ..me.clone()
        };
        let text = serde_json::to_string(&init).unwrap();
        assert!(matches!(judge(&text, dir, &me), Verdict::Held(_)));
        // Not a lock at all: refused, with the way out.
        assert!(matches!(judge("hello", dir, &me), Verdict::Foreign(m) if m.contains("remove")));
    }
}
