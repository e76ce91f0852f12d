//! configs/README.md's settings table is the one the settings table generates
//! (`rac_train::train::settings::markdown_table`): a setting added, renamed or given another
//! default in crates/rac-train/src/train/settings/mod.rs fails here until the README says the same.
//! `RAC_BLESS=1 cargo test -p rac-train --test settings_table` rewrites the table.

use rac_train::train::settings::markdown_table;
use std::path::Path;

const BEGIN: &str =
    "<!-- settings table: generated from crates/rac-train/src/train/settings/mod.rs -->\n";
const END: &str = "<!-- end of the settings table -->\n";

#[test]
fn configs_readme_lists_every_setting_with_its_default() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/README.md");
    let text = std::fs::read_to_string(&path).expect("configs/README.md");
    let (Some(i), Some(j)) = (text.find(BEGIN), text.find(END)) else {
        panic!("configs/README.md lost its markers {BEGIN:?} ... {END:?}");
    };
    let table = markdown_table();
    if std::env::var_os("RAC_BLESS").is_some() {
        let new = format!("{}{BEGIN}{table}{}", &text[..i], &text[j..]);
        std::fs::write(&path, new).expect("writable configs/README.md");
        return;
    }
    let have = &text[i + BEGIN.len()..j];
    assert_eq!(
        have, table,
        "configs/README.md's settings table is out of date: run \
         `RAC_BLESS=1 cargo test -p rac-train --test settings_table`"
    );
}
