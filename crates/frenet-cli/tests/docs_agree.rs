//! The docs cannot drift from what `frenet run` writes: every summary.json key (top level,
//! termination, metrics, stats) is listed in docs/outputs.md and every key listed there exists,
//! and the number of figures written is the one README.md and docs/outputs.md state.

use std::collections::BTreeSet;
use std::path::Path;

use clap::Parser;
use frenet_cli::{Cli, run};

mod common;

fn repo_file(p: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(p)).unwrap()
}

/// The keys of a JSON object.
fn keys(v: &serde_json::Value) -> BTreeSet<String> {
    v.as_object().unwrap().keys().cloned().collect()
}

/// The quoted keys `"name"` of a line range of the docs' summary.json block.
fn documented(block: &str, start: &str, end: &str) -> BTreeSet<String> {
    let a = block
        .find(start)
        .unwrap_or_else(|| panic!("{start} in docs/outputs.md"));
    let b = a + block[a..]
        .find(end)
        .unwrap_or_else(|| panic!("{end} after {start}"));
    let mut out = BTreeSet::new();
    let text = &block[a + start.len()..b];
    let mut rest = text;
    // Keys at the start of a line (`"bands": [`) or listed as `"a", "b"`.
    while let Some(i) = rest.find('"') {
        let after = &rest[i + 1..];
        let Some(j) = after.find('"') else { break };
        let word = &after[..j];
        if !word.is_empty() && word.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            out.insert(word.to_string());
        }
        rest = &after[j + 1..];
    }
    out
}

#[test]
fn summary_keys_and_figure_count_are_what_the_docs_say() {
    let dir = std::env::temp_dir().join(format!("frenet-docs-agree-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("paper");
    let args = [
        "frenet",
        "run",
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "2",
        "-q",
    ];
    let mut sink = Vec::new();
    assert_eq!(
        run(Cli::try_parse_from(args).unwrap(), &mut sink).unwrap(),
        0
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();

    let docs = repo_file("docs/outputs.md");
    let a = docs.find("## `summary.json`").unwrap();
    let block = &docs[a..a + docs[a..].find("\n```\n\n").unwrap()];
    // The top-level metrics keys: the quoted names that open a line indented by 4 spaces
    // (`    "bands": [`, `    "sigma_min", "sigma_min_time",`).
    let m0 = block.find("\"metrics\": {").unwrap();
    let m1 = block.find("\"stats\"").unwrap();
    let mut documented_metrics = BTreeSet::new();
    for line in block[m0..m1].lines() {
        let Some(body) = line.strip_prefix("    ") else {
            continue;
        };
        if !body.starts_with('"') {
            continue;
        }
        let head = body.split(':').next().unwrap();
        for part in head.split(',') {
            let w = part.trim().trim_matches('"');
            if !w.is_empty() && w.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                documented_metrics.insert(w.to_string());
            }
        }
    }
    assert_eq!(
        keys(&summary["metrics"]),
        documented_metrics,
        "metrics keys written (left) vs listed in docs/outputs.md (right)"
    );
    for (section, start, end) in [
        ("stats", "\"stats\": {", "\n}"),
        ("termination", "\"termination\": {", "\"metrics\""),
    ] {
        let doc = documented(block, start, end);
        for k in keys(&summary[section]) {
            assert!(
                doc.contains(&k),
                "{section}.{k} is written but not in docs/outputs.md"
            );
        }
    }
    for k in keys(&summary) {
        assert!(
            block.contains(&format!("\"{k}\"")),
            "{k} not in docs/outputs.md"
        );
    }
    assert!(block.contains("\"source\""), "scenario.source");

    // The figures: 14 (SVG only by default) for a run of more than 1 s on a 7-joint arm.
    let (pngs, svgs) = (
        common::files_with_extension(&out, "png"),
        common::files_with_extension(&out, "svg"),
    );
    assert_eq!((pngs, svgs), (0, 14), "SVG only by default");
    assert!(
        docs.contains("gives all 14 (14 files by default,\n28 with both)"),
        "docs/outputs.md's count"
    );
    let readme = repo_file("README.md");
    assert!(readme.contains("14 figures"), "README's count");
    assert!(!readme.contains(" 11 figures"), "README's old count");
    let _ = std::fs::remove_dir_all(&dir);
}
