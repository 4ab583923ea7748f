//! Random serial chains and a tiny seeded PRNG, for tests and benchmarks.

use std::fmt::Write;

use crate::model::Model;

/// The splitmix64 generator (Steele, Lea, Flood 2014): small, fast, seeded, reproducible.
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// A vector of `n` values uniform in [lo, hi).
    pub fn vector(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }
}

/// `count` random joint states (q ∈ [−2, 2) rad, q̇ ∈ [−1, 1) rad/s, τ or q̈ ∈ [−5, 5)) for an
/// `n`-joint arm, from `seed`: the inputs the benchmarks cycle through.
pub fn random_states(n: usize, count: usize, seed: u64) -> Vec<[Vec<f64>; 3]> {
    let mut rng = SplitMix64::new(seed);
    (0..count)
        .map(|_| {
            [
                rng.vector(n, -2.0, 2.0),
                rng.vector(n, -1.0, 1.0),
                rng.vector(n, -5.0, 5.0),
            ]
        })
        .collect()
}

/// The URDF text of a random serial chain with `n` movable joints (see [`random_chain`]).
pub fn random_chain_urdf(n: usize, seed: u64) -> String {
    let mut rng = SplitMix64::new(seed);
    let mut s = String::new();
    let pi = std::f64::consts::PI;
    let _ = writeln!(s, "<robot name=\"random-chain-{n}-{seed}\">");
    let inertial = |rng: &mut SplitMix64, s: &mut String| {
        let m = rng.uniform(0.5, 3.0);
        let c = [
            rng.uniform(-0.1, 0.1),
            rng.uniform(-0.1, 0.1),
            rng.uniform(-0.1, 0.1),
        ];
        let rpy = [
            rng.uniform(-pi, pi),
            rng.uniform(-pi, pi),
            rng.uniform(-pi, pi),
        ];
        // Second moments σ ≥ 0 along the principal axes give Ixx = σy + σz, … (triangle
        // inequality holds by construction).
        let sg = [
            m * rng.uniform(0.0005, 0.01),
            m * rng.uniform(0.0005, 0.01),
            m * rng.uniform(0.0005, 0.01),
        ];
        let _ = write!(
            s,
            "<inertial><origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><mass value=\"{m}\"/>\
             <inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/></inertial>",
            c[0],
            c[1],
            c[2],
            rpy[0],
            rpy[1],
            rpy[2],
            sg[1] + sg[2],
            sg[0] + sg[2],
            sg[0] + sg[1]
        );
    };
    let origin = |rng: &mut SplitMix64, s: &mut String| {
        let _ = write!(
            s,
            "<origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
            rng.uniform(-0.3, 0.3),
            rng.uniform(-0.3, 0.3),
            rng.uniform(-0.3, 0.3),
            rng.uniform(-pi, pi),
            rng.uniform(-pi, pi),
            rng.uniform(-pi, pi)
        );
    };
    s.push_str("<link name=\"base\">");
    inertial(&mut rng, &mut s);
    s.push_str("</link>\n");
    let mut parent = "base".to_string();
    for k in 0..n {
        let kind = match rng.next_f64() {
            x if x < 0.45 => "revolute",
            x if x < 0.7 => "continuous",
            _ => "prismatic",
        };
        let child = format!("link_{k}");
        let _ = write!(s, "<link name=\"{child}\">");
        inertial(&mut rng, &mut s);
        s.push_str("</link>\n");
        let _ = write!(s, "<joint name=\"joint_{k}\" type=\"{kind}\">");
        origin(&mut rng, &mut s);
        let _ = write!(s, "<parent link=\"{parent}\"/><child link=\"{child}\"/>");
        if rng.next_f64() < 0.3 {
            s.push_str("<axis xyz=\"0 0 1\"/>");
        } else {
            let a = [
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0) + 0.1,
            ];
            let _ = write!(s, "<axis xyz=\"{} {} {}\"/>", a[0], a[1], a[2]);
        }
        s.push_str("<limit lower=\"-3\" upper=\"3\" effort=\"100\" velocity=\"2\"/></joint>\n");
        parent = child;
        // Now and then a massive link on a fixed joint: in the chain, or as a side branch.
        let r = rng.next_f64();
        if r < 0.25 {
            let fixed = format!("fixed_{k}");
            let _ = write!(s, "<link name=\"{fixed}\">");
            inertial(&mut rng, &mut s);
            s.push_str("</link>\n");
            let _ = write!(s, "<joint name=\"fixed_joint_{k}\" type=\"fixed\">");
            origin(&mut rng, &mut s);
            let _ = writeln!(
                s,
                "<parent link=\"{parent}\"/><child link=\"{fixed}\"/></joint>"
            );
            parent = fixed;
        } else if r < 0.45 {
            let side = format!("side_{k}");
            let _ = write!(s, "<link name=\"{side}\">");
            inertial(&mut rng, &mut s);
            s.push_str("</link>\n");
            let _ = write!(s, "<joint name=\"side_joint_{k}\" type=\"fixed\">");
            origin(&mut rng, &mut s);
            let _ = writeln!(
                s,
                "<parent link=\"{parent}\"/><child link=\"{side}\"/></joint>"
            );
        }
    }
    s.push_str("<link name=\"tip\"/>\n<joint name=\"tip_joint\" type=\"fixed\">");
    origin(&mut rng, &mut s);
    let _ = writeln!(
        s,
        "<parent link=\"{parent}\"/><child link=\"tip\"/></joint>"
    );
    s.push_str("</robot>\n");
    s
}

/// A random serial chain with `n ≥ 1` movable joints (revolute, continuous and prismatic, random
/// placements, axes and inertias, some massive links on fixed joints in the chain and on side
/// branches), tip frame `tip`, reproducible from `seed`. Built through the URDF loader.
pub fn random_chain(n: usize, seed: u64) -> Model {
    let xml = random_chain_urdf(n.max(1), seed);
    match Model::from_urdf_str(&xml, Some("tip")) {
        Ok(m) => m,
        // The generator only writes valid chains; a failure here is a bug in this module.
        Err(e) => panic!("random_chain generated an invalid URDF: {e}"),
    }
}
