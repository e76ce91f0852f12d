//! Atari ROMs: which games ALE 0.6 knows, and where their files are.
//!
//! The ROM files come from the `ale-py` wheel on PyPI (`ale_py/roms/<game>.bin`, snake_case
//! names); `bash scripts/setup.sh` copies them into `.ale/roms` of the checkout. They are never
//! committed. ALE 0.6 picks a game's rules by the file name, and exits the process on a name it
//! does not know, so a game is checked against [`ALE_06_GAMES`] before it is loaded.

use crate::env::EnvError;
use crate::suggest::nearest;
use std::path::PathBuf;

/// Overrides the folder holding the `<game>.bin` ROM files.
pub const ROMS_ENV_VAR: &str = "RAC_ALE_ROMS";

/// The games ALE 0.6.0 has rules for (the `rom()` names of its `src/games/supported`). Newer
/// ale-py wheels ship ROMs of more games (e.g. `pacman`, `et`); ALE 0.6 cannot play those.
pub const ALE_06_GAMES: &[&str] = &[
    "adventure",
    "air_raid",
    "alien",
    "amidar",
    "assault",
    "asterix",
    "asteroids",
    "atlantis",
    "bank_heist",
    "battle_zone",
    "beam_rider",
    "berzerk",
    "bowling",
    "boxing",
    "breakout",
    "carnival",
    "centipede",
    "chopper_command",
    "crazy_climber",
    "defender",
    "demon_attack",
    "donkey_kong",
    "double_dunk",
    "elevator_action",
    "enduro",
    "fishing_derby",
    "freeway",
    "frogger",
    "frostbite",
    "galaxian",
    "gopher",
    "gravitar",
    "hero",
    "ice_hockey",
    "jamesbond",
    "journey_escape",
    "kaboom",
    "kangaroo",
    "keystone_kapers",
    "king_kong",
    "koolaid",
    "krull",
    "kung_fu_master",
    "laser_gates",
    "lost_luggage",
    "montezuma_revenge",
    "mr_do",
    "ms_pacman",
    "name_this_game",
    "phoenix",
    "pitfall",
    "pong",
    "pooyan",
    "private_eye",
    "qbert",
    "riverraid",
    "road_runner",
    "robotank",
    "seaquest",
    "sir_lancelot",
    "skiing",
    "solaris",
    "space_invaders",
    "star_gunner",
    "tennis",
    "tetris",
    "time_pilot",
    "trondead",
    "turmoil",
    "tutankham",
    "up_n_down",
    "venture",
    "video_pinball",
    "wizard_of_wor",
    "yars_revenge",
    "zaxxon",
];

/// The ROM folder: `$RAC_ALE_ROMS` if set, else `<checkout>/.ale/roms`.
pub fn roms_dir() -> PathBuf {
    std::env::var_os(ROMS_ENV_VAR)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../.ale/roms"))
}

/// A game's id name as Gymnasium spells it: `ms_pacman` -> `MsPacman` (ale-py's
/// `rom_id_to_name`).
pub fn game_name(rom: &str) -> String {
    rom.split('_')
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|f| f.to_ascii_uppercase().to_string() + &c.as_str().to_ascii_lowercase())
                .unwrap_or_default()
        })
        .collect()
}

/// The ROM id of a game name (`MsPacman`, `ms_pacman`, `mspacman`, any case), if ALE 0.6 knows
/// the game.
pub fn rom_id(name: &str) -> Option<&'static str> {
    let squash = |s: &str| s.replace('_', "").to_ascii_lowercase();
    let wanted = squash(name);
    ALE_06_GAMES.iter().copied().find(|g| squash(g) == wanted)
}

/// The path of a game's ROM, or an error that says what is missing and how to get it.
pub fn rom_path(name: &str) -> Result<PathBuf, EnvError> {
    let Some(rom) = rom_id(name) else {
        let names: Vec<String> = ALE_06_GAMES.iter().map(|g| game_name(g)).collect();
        let hint = nearest(name, names.iter().map(String::as_str))
            .map_or(String::new(), |n| format!(" (did you mean '{n}'?)"));
        return Err(EnvError::Unsupported {
            env: name.to_string(),
            what: format!(
                "Atari through ALE 0.6: it has no rules for this game{hint}. Games: {}",
                names.join(", ")
            ),
        });
    };
    let dir = roms_dir();
    let path = dir.join(format!("{rom}.bin"));
    if path.is_file() {
        Ok(path)
    } else {
        Err(EnvError::Unsupported {
            env: game_name(rom),
            what: format!(
                "running without its ROM: {} is missing. Run `bash scripts/setup.sh` (it installs the \
                 ale-py wheel and copies its ROMs into .ale/roms), or point {ROMS_ENV_VAR} at a folder of \
                 <game>.bin files",
                path.display()
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_as_ale_py_spells_them() {
        assert_eq!(ALE_06_GAMES.len(), 76);
        assert_eq!(game_name("ms_pacman"), "MsPacman");
        assert_eq!(game_name("breakout"), "Breakout");
        assert_eq!(game_name("montezuma_revenge"), "MontezumaRevenge");
        for g in ALE_06_GAMES {
            assert_eq!(rom_id(&game_name(g)), Some(*g));
        }
        assert_eq!(rom_id("SPACE_invaders"), Some("space_invaders"));
        assert_eq!(rom_id("Pacman"), None);
    }

    #[test]
    fn unknown_games_name_the_nearest_one() {
        let msg = rom_path("Breakot").unwrap_err().to_string();
        assert!(msg.contains("did you mean 'Breakout'"), "{msg}");
        assert!(msg.contains("Seaquest"), "{msg}");
    }
}
