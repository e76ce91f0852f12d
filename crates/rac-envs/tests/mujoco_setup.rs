//! MuJoCo's installation: the pinned library version, and the error for missing model files.
//! (Its own test binary: it changes an environment variable that other tests read.)

#[cfg(feature = "mujoco")]
#[test]
fn mujoco_is_the_pinned_version_and_missing_models_name_the_fix() {
    assert_eq!(rac_envs::mujoco::mujoco_version(), "3.17.0");
    // A wrong asset folder gives the setup command, not a crash.
    let saved = std::env::var_os(rac_envs::mujoco::ASSETS_ENV_VAR);
    // SAFETY: the only test in this binary, so no other thread reads the environment.
    unsafe { std::env::set_var(rac_envs::mujoco::ASSETS_ENV_VAR, "/nonexistent/rac-assets") };
    let err = rac_envs::make("Hopper")
        .err()
        .expect("missing model file")
        .to_string();
    match saved {
        Some(v) => unsafe { std::env::set_var(rac_envs::mujoco::ASSETS_ENV_VAR, v) },
        None => unsafe { std::env::remove_var(rac_envs::mujoco::ASSETS_ENV_VAR) },
    }
    assert!(
        err.contains("hopper.xml") && err.contains("bash scripts/setup.sh"),
        "{err}"
    );
}
