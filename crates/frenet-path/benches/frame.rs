//! Cost of one Serret–Frenet frame evaluation (S, κ, τ) on the helix, a formula and a spline.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use frenet_path::{PathSpec, parse_path_toml};

fn path(text: &str) -> frenet_path::Path {
    parse_path_toml(text, std::path::Path::new("bench.toml"))
        .unwrap()
        .build()
        .unwrap()
}

fn frames(c: &mut Criterion) {
    let helix = PathSpec::paper_helix().build().unwrap();
    let formula = path(
        "[path]\ntype = \"formula\"\nx = \"a*cos(t)\"\ny = \"a*sin(t)\"\nz = \"b*t\"\nt0 = 0\nt1 = 12.566370614359172\nparams = { a = 0.5, b = 0.05 }\n",
    );
    let spline = path(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/paths/spline-helix.toml"
        ))
        .unwrap(),
    );
    for (name, p) in [
        ("helix", &helix),
        ("formula", &formula),
        ("spline", &spline),
    ] {
        let len = p.domain().s_end.min(6.0);
        let mut i = 0u32;
        c.bench_function(&format!("frame/{name}"), |b| {
            b.iter(|| {
                i = i.wrapping_add(1);
                let s = len * f64::from(i % 1000) / 1000.0;
                let f = p.frame(black_box(s));
                black_box((f.s_mat(), f.kappa, f.tau))
            })
        });
    }
}

criterion_group!(benches, frames);
criterion_main!(benches);
