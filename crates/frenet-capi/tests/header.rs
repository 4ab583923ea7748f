//! include/frenet.h is what cbindgen makes of src/ today (committed so that C and C++ users and
//! reviewers read it without building; regenerated here so that it cannot drift).
//! `FRENET_BLESS=1 cargo test -p frenet-capi --test header` rewrites it.

use std::path::Path;

#[test]
fn the_committed_header_is_cbindgens() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).unwrap();
    let bindings = cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen parses the crate");
    let mut made = Vec::new();
    bindings.write(&mut made);
    let made = String::from_utf8(made).unwrap();
    let file = dir.join("include/frenet.h");
    if std::env::var_os("FRENET_BLESS").is_some() {
        std::fs::write(&file, &made).unwrap();
    }
    let committed = std::fs::read_to_string(&file).unwrap_or_default();
    assert!(
        committed == made,
        "{} differs from what cbindgen makes of src/: regenerate it with \
         FRENET_BLESS=1 cargo test -p frenet-capi --test header",
        file.display()
    );
    // Every entry point is declared, with its doc comment.
    for f in [
        "frenet_last_error",
        "frenet_controller_create",
        "frenet_controller_tick",
        "frenet_controller_signals",
        "frenet_controller_destroy",
        "frenet_guards_create",
        "frenet_guards_check_state",
        "frenet_guards_check_command",
        "frenet_guards_stop_command",
        "frenet_stop_reason_name",
        "frenet_udp_robot_connect",
        "frenet_udp_robot_read",
        "frenet_udp_robot_send_torque",
    ] {
        let at = [" ", "*"]
            .iter()
            .find_map(|p| made.find(&format!("{p}{f}(")))
            .unwrap_or_else(|| panic!("{f} not declared"));
        // Its doc comment ends just before its declaration (no other item in between).
        let doc = made[..at].rfind("*/").expect("a doc comment");
        assert!(
            !made[doc..at].contains(';') && !made[doc..at].contains('}'),
            "{f} has no doc comment"
        );
    }
}
