//! The figure set of `frenet run`: the applied torque drawn where it differs from the commanded
//! (torque limits and an actuator model), and only there.

use clap::Parser;
use frenet_cli::{Cli, run};

fn frenet_run(scenario: &str, out: &std::path::Path) {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(scenario);
    let args = [
        "frenet",
        "run",
        &file.display().to_string(),
        "--out",
        &out.display().to_string(),
        "--duration",
        "0.3",
        "-q",
    ];
    let cli = Cli::try_parse_from(args).unwrap();
    assert_eq!(run(cli, &mut Vec::new()).unwrap(), 0);
}

#[test]
fn applied_torque_is_drawn_only_where_it_differs_from_the_commanded() {
    let dir = std::env::temp_dir().join(format!("frenet-figures-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    frenet_run("paper-experiment-like.toml", &dir.join("exp"));
    frenet_run("paper-helix.toml", &dir.join("ideal"));
    let svg = |run: &str| std::fs::read_to_string(dir.join(run).join("u_large.svg")).unwrap();
    // One "applied" legend entry per panel plus the title.
    assert_eq!(svg("exp").matches("applied").count(), 5);
    assert_eq!(svg("ideal").matches("applied").count(), 0);
    for f in ["q_large.png", "q_small.png", "progress.png"] {
        assert!(dir.join("ideal").join(f).is_file(), "{f}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
