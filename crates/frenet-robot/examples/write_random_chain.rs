//! Writes the URDF of a seeded random chain, for the Pinocchio golden-data script:
//! `cargo run -p frenet-robot --example write_random_chain -- 7 42 > tests/data/random_chain_7_42.urdf`

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(7);
    let seed: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(42);
    print!("{}", frenet_robot::testing::random_chain_urdf(n, seed));
}
