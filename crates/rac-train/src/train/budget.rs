//! Sizing the replay buffer for a run: byte storage for byte observations, and a clear error
//! before allocating a buffer the machine cannot hold (all of it is written at allocation, so
//! an oversized one would otherwise be killed by the OOM killer, or swap, at step 0).

use anyhow::{bail, Result};
use rac_agent::replay::{DeviceRows, ReplayBuffer};
use rac_envs::{DType, Space};

/// `MemAvailable` of `/proc/meminfo`, in bytes (`None` where there is no such file).
fn available_memory() -> Option<usize> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: usize = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Whether observations of `space` are integers in 0..=255 (stored one byte per value).
pub fn byte_observations(space: &Space) -> bool {
    match space {
        Space::Box(b) => {
            matches!(b.dtype, DType::Uint8 | DType::Bool)
                && b.low.iter().all(|&l| l >= 0.0)
                && b.high.iter().all(|&h| h <= 255.0)
        }
        Space::Discrete { .. } => false,
    }
}

/// A buffer of `capacity` transitions for observations of `obs_space`, or an error naming the
/// memory it needs and the fix when that is more than 90% of the available memory.
pub fn buffer_for_space(
    capacity: usize,
    obs_space: &Space,
    act_dim: usize,
) -> Result<ReplayBuffer> {
    let obs_dim = obs_space.flat_dim();
    let bytes = byte_observations(obs_space);
    let need = ReplayBuffer::bytes_for(capacity, obs_dim, act_dim, bytes);
    if let Some(free) = available_memory() {
        if need as f64 > 0.9 * free as f64 {
            let per = ReplayBuffer::bytes_for(1, obs_dim, act_dim, bytes);
            bail!(
                    "the replay buffer of {capacity} transitions needs {:.1} GB ({per} bytes each) and this machine \
                     has {:.1} GB available: lower buffer_size, e.g. --buffer-size {}",
                    need as f64 / 1e9,
                    free as f64 / 1e9,
                    (free / 2 / per.max(1)).max(1)
                );
        }
    }
    Ok(ReplayBuffer::with_obs_storage(
        capacity, obs_dim, act_dim, bytes,
    ))
}

/// Refuses a device copy of the replay buffer (`replay = "device"`) on a CPU backend, whose
/// "device" is this machine's memory, when the buffer of `capacity` transitions and its copy
/// together need more than 90% of the available memory, naming the fix; checked before either
/// is allocated. (A GPU's memory is not known here: a copy that does not fit there fails when
/// it is made, at step 0.)
pub fn check_device_copy(capacity: usize, obs_space: &Space, act_dim: usize) -> Result<()> {
    let obs_dim = obs_space.flat_dim();
    let host = ReplayBuffer::bytes_for(capacity, obs_dim, act_dim, byte_observations(obs_space));
    let copy = DeviceRows::bytes_for(capacity, obs_dim, act_dim);
    if let Some(free) = available_memory() {
        if (host + copy) as f64 > 0.9 * free as f64 {
            bail!(
                "replay = device keeps a second copy of the replay buffer in this machine's \
                 memory on a CPU backend: {:.1} GB with the buffer, and {:.1} GB are available; \
                 pass --replay host or a smaller --buffer-size",
                (host + copy) as f64 / 1e9,
                free as f64 / 1e9
            );
        }
    }
    Ok(())
}

/// The bytes of the replay buffer a run of `config` allocates in this machine's memory, its
/// device copy included on a CPU backend (it makes the env to learn the spaces).
pub fn run_buffer_bytes(config: &crate::train::RunConfig) -> Result<usize> {
    let env = crate::train::session::env::make_env(&config.env)?;
    let capacity = config.buffer_capacity();
    let (obs, act_dim) = (env.observation_space(), env.action_space().flat_dim());
    let host = ReplayBuffer::bytes_for(capacity, obs.flat_dim(), act_dim, byte_observations(obs));
    let copy = config.replay.replay() == rac_agent::learner::config::Placement::Device
        && config.device.is_cpu();
    Ok(host
        + if copy {
            DeviceRows::bytes_for(capacity, obs.flat_dim(), act_dim)
        } else {
            0
        })
}

/// Refuses a population whose members trained at once (the `jobs` largest buffers of
/// `configs`) need more than 90% of the available memory, naming the total and the fixes,
/// before any member allocates.
pub fn check_population_memory(configs: &[&crate::train::RunConfig], jobs: usize) -> Result<()> {
    let mut sizes = configs
        .iter()
        .map(|c| run_buffer_bytes(c))
        .collect::<Result<Vec<_>>>()?;
    sizes.sort_unstable_by(|a, b| b.cmp(a));
    let at_once = jobs.clamp(1, sizes.len().max(1));
    let need: usize = sizes.iter().take(at_once).sum();
    if let Some(free) = available_memory() {
        if need as f64 > 0.9 * free as f64 {
            bail!(
                "the {at_once} members trained at once need {:.1} GB of replay buffers and this \
                 machine has {:.1} GB available: pass a smaller --jobs or --buffer-size",
                need as f64 / 1e9,
                free as f64 / 1e9
            );
        }
    }
    Ok(())
}

/// Refuses networks whose weights this machine cannot hold, before any is allocated (an
/// oversized `--hidden` would otherwise allocate for a minute and then abort, leaving its lock).
/// The estimate, in f32: the actor (an MLP `obs -> hidden -> 2 act`) with its two Adam moments,
/// and the twin critics (`obs + act -> hidden -> 1`) with their targets and two moments each,
/// `4 (3 P_actor + 8 P_critic)` bytes; refused above 90% of the available memory.
pub fn check_network_memory(obs_dim: usize, act_dim: usize, hidden: &[usize]) -> Result<()> {
    let mlp = |input: usize, output: usize| -> f64 {
        let sizes: Vec<f64> = std::iter::once(input)
            .chain(hidden.iter().copied())
            .chain(std::iter::once(output))
            .map(|s| s as f64)
            .collect();
        sizes.windows(2).map(|w| w[0] * w[1] + w[1]).sum()
    };
    let need = 4.0 * (3.0 * mlp(obs_dim, 2 * act_dim) + 8.0 * mlp(obs_dim + act_dim, 1));
    if let Some(free) = available_memory() {
        if need > 0.9 * free as f64 {
            bail!(
                "networks with hidden = {hidden:?} need about {:.1} GB for their weights, targets \
                 and Adam moments and this machine has {:.1} GB available: use smaller layers, \
                 e.g. --hidden 256,256",
                need / 1e9,
                free as f64 / 1e9
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rac_envs::BoxSpace;

    #[test]
    fn byte_spaces_get_byte_storage_and_huge_buffers_an_error() {
        let frames = Space::Box(BoxSpace::uniform(0.0, 255.0, &[84, 84, 4], DType::Uint8));
        let floats = Space::Box(BoxSpace::uniform(-1.0, 1.0, &[3], DType::Float32));
        assert!(byte_observations(&frames) && !byte_observations(&floats));
        let buf = buffer_for_space(10, &frames, 1).unwrap();
        assert_eq!(buf.bytes(), 10 * (2 * 28224 + 4 * 3));
        let msg = buffer_for_space(1 << 40, &frames, 1)
            .err()
            .expect("no machine has 60 PB")
            .to_string();
        assert!(
            msg.contains("lower buffer_size, e.g. --buffer-size"),
            "{msg}"
        );
    }
}
