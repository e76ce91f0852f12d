//! Where Gymnasium's model files are found: `$RAC_MUJOCO_ASSETS`, else the `.mujoco/assets`
//! folder of the checkout that `bash scripts/setup.sh` fills from the `gymnasium` wheel.

use crate::env::EnvError;
use std::path::PathBuf;

/// Overrides the folder holding hopper.xml, walker2d_v5.xml, half_cheetah.xml and ant.xml.
pub const ASSETS_ENV_VAR: &str = "RAC_MUJOCO_ASSETS";

/// The model folder: `$RAC_MUJOCO_ASSETS` if set, else `<checkout>/.mujoco/assets`.
pub fn assets_dir() -> PathBuf {
    std::env::var_os(ASSETS_ENV_VAR)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../.mujoco/assets"))
}

/// The path of one model file, or an error that names the command installing it.
pub fn model_path(file: &str) -> Result<PathBuf, EnvError> {
    let dir = assets_dir();
    let path = dir.join(file);
    if path.is_file() {
        Ok(path)
    } else {
        Err(EnvError::Mujoco(format!(
            "MuJoCo model file {file} not found in {}. Run `bash scripts/setup.sh` (it copies Gymnasium's \
             model files there from the gymnasium wheel), or point {ASSETS_ENV_VAR} at a folder that holds them.",
            dir.display()
        )))
    }
}
