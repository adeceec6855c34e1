//! The potential-flow start (`pipeline::starting_flow`): it conserves mass cell by cell, carries
//! the inlet's mass flow through the port bore at the area-ratio speed, and starts k at the
//! inlet intensity of the local speed.

mod common;
use common::*;
use geometry::{PatchKind, R, Z};
use portdamp::pipeline;
use solver::report;
use std::f64::consts::PI;

#[test]
fn potential_flow_start_conserves_mass_and_fills_the_port() {
    // The seed sudden port on the log-law k-epsilon's graded mesh (3 804 cells), where the
    // potential solve's 1e-10 residual bounds every cell's imbalance; the start is the same for
    // every model.
    let text = std::fs::read_to_string(format!(
        "{}/cases/seed-sudden.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let k_epsilon = text.replace("model = \"k-omega-sst\"", "model = \"k-epsilon\"");
    assert_ne!(k_epsilon, text, "the seed's model line");
    let case = portdamp::case::Case::from_toml(&k_epsilon).unwrap();
    let v = 0.05;
    let (mut solver, _) = pipeline::build_solver(&case, v).unwrap();
    let flow = pipeline::starting_flow(&case, &mut solver, v).unwrap();
    let mesh = &solver.mesh;
    let g = &mesh.mesh;
    let imbalance = report::max_mass_imbalance(mesh, &flow);
    assert!(imbalance < 1e-10, "{imbalance:e}");
    let inlet = -report::mass_flow(mesh, &flow, PatchKind::Inlet);
    let outlet = report::mass_flow(mesh, &flow, PatchKind::Outlet);
    let rho = case.fluid.density_kg_m3;
    let d_over_d = 2.0 * case.outline.r_min() / 0.160;
    assert!(rel(inlet, rho * v * PI * 0.08f64.powi(2)).abs() < 1e-12);
    assert!(
        rel(outlet, inlet).abs() < 1e-10,
        "outlet {outlet} vs inlet {inlet}"
    );
    // One layer of cells on the bore's mid-plane: their volume-weighted (r dr dz) axial speed is
    // the bulk speed v (D/d)^2.
    let z_mid = 0.5 * g.cell_centre.iter().map(|c| c[Z]).fold(0.0, f64::max);
    let dz = g
        .cell_centre
        .iter()
        .map(|c| (c[Z] - z_mid).abs())
        .fold(f64::MAX, f64::min);
    let bore: Vec<usize> = (0..g.n_cells())
        .filter(|&c| (g.cell_centre[c][Z] - z_mid).abs() <= dz + 1e-12)
        .collect();
    let volume: f64 = bore.iter().map(|&c| g.cell_volume[c]).sum();
    let uz: f64 = bore
        .iter()
        .map(|&c| flow.u[Z].internal[c] * g.cell_volume[c])
        .sum::<f64>()
        / volume;
    assert!(
        rel(uz, v / d_over_d.powi(2)).abs() < 1e-3,
        "bore speed {uz} m/s vs {}",
        v / d_over_d.powi(2)
    );
    let k = solver.turbulence.as_ref().unwrap().k();
    let i = case.flow.turbulence_intensity;
    let c = bore[bore.len() / 2];
    let speed = flow.u[Z].internal[c].hypot(flow.u[R].internal[c]);
    assert!(rel(k.internal[c], 1.5 * (i * speed).powi(2)).abs() < 1e-12);
}
