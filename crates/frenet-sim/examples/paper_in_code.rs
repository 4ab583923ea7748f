//! The paper's case study (section 5) built in code, without a scenario file: the helix of
//! eq. (19), the Gen3 at q0 of eq. (20), eq. (14) feeding λ-tracking (eqs. 16–18).
//! `cargo run --release -p frenet-sim --example paper_in_code`

use std::sync::Arc;

use frenet_control::{Cascade, KinematicController, KinematicStage, LambdaTracking};
use frenet_path::{Handedness, Helix, Path, ProfileSpec};
use frenet_robot::Model;
use frenet_sim::SimulationBuilder;
use nalgebra::{DVector, Vector3};

fn main() -> anyhow::Result<()> {
    let model = Model::builtin("kinova-gen3")?;
    let helix = Helix::new(0.5, 0.05, Handedness::Right, 0.0);
    let turn = helix.turn_length();
    let path = Path::from_curve(
        Box::new(helix),
        &ProfileSpec::Constant { s_dot: 0.25 },
        Some(turn),
    )?;
    let kinematic = KinematicStage::new(
        KinematicController::paper(Vector3::repeat(50.0)),
        Vector3::zeros(),
        Vector3::zeros(),
        7,
    );
    let law = LambdaTracking {
        k_p: DVector::from_element(7, 5.0),
        k_d: DVector::from_element(7, 5.0),
        lambda: 0.1,
        k_max: None,
    };
    let q0_deg = [-1.34, 87.65, -3.02, 108.60, -1.54, -106.32, -87.16];
    let q0: Vec<f64> = q0_deg.iter().map(|d: &f64| d.to_radians()).collect();
    let mut sim = SimulationBuilder::new(
        model,
        Arc::new(path),
        Box::new(Cascade::new(kinematic, law, 1.0)),
    )
    .q0(&q0)
    .build()?;
    let r = sim.run(false, &mut |_| {});
    let peak = format!("{:.4}", r.metrics.e_d_norm.peak * 1e3);
    let after1 = r.metrics.e_d_norm.after(1.0).and_then(|w| w.max);
    let after1 = format!("{:.4}", after1.unwrap_or(f64::NAN) * 1e3);
    let k_end = r.metrics.signal("K").map_or(f64::NAN, |k| k.end);
    let k_end = format!("{k_end:.4}");
    println!("termination          {}", r.termination);
    println!(
        "peak ‖e_d‖           {peak} mm at t = {:.3} s",
        r.metrics.e_d_norm.peak_time
    );
    println!("max ‖e_d‖ after 1 s  {after1} mm");
    println!("K at the end         {k_end}");
    anyhow::ensure!(r.termination.is_completed(), "the paper case must complete");
    // The digits `frenet run` prints for the scenario file (README): the same case, built here.
    anyhow::ensure!(
        (peak.as_str(), after1.as_str(), k_end.as_str()) == ("15.8785", "0.7149", "23.8601"),
        "expected the paper case's 15.8785 mm, 0.7149 mm and K 23.8601"
    );
    Ok(())
}
