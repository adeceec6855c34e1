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

#[test]
fn a_state_mapped_onto_another_mesh_conserves_mass_and_converges_to_the_same_answer() {
    // The laminar seed port (Re_port 233, one steady solution) solved on its default mesh, then
    // started on a finer mesh of the same outline from that state mapped and scaled to 1.5 times
    // the speed: the projected start conserves mass in every cell to the potential solve's
    // 1e-10, and the solve from it converges to the cold start's answer on that mesh within
    // integral_tolerance (1e-3), as a steady laminar flow must.
    let text = std::fs::read_to_string(format!(
        "{}/cases/port-laminar.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let coarse = portdamp::case::Case::from_toml(&text).unwrap();
    let fine =
        portdamp::case::Case::from_toml(&format!("{text}\n[mesh]\nradial_cells = 24\n")).unwrap();
    let v = 0.0002;
    let neighbour = pipeline::solve(&coarse, v, |_| {}).unwrap();
    let (mut solver, _) = pipeline::build_solver(&fine, 1.5 * v).unwrap();
    assert_ne!(solver.mesh.n_cells(), neighbour.solver.mesh.n_cells());
    let flow = solver
        .mapped_start(&neighbour.solver.mesh, &neighbour.solution.flow, None, 1.5)
        .unwrap();
    let imbalance = report::max_mass_imbalance(&solver.mesh, &flow);
    assert!(imbalance < 1e-10, "{imbalance:e}");
    let cold = pipeline::solve(&fine, 1.5 * v, |_| {}).unwrap().summary;
    let mapped = pipeline::solve_from(&fine, 1.5 * v, Some(&neighbour), |_| {})
        .unwrap()
        .summary;
    assert_eq!(mapped.started_from_m_s, Some(v));
    assert!(cold.converged && mapped.converged);
    for (a, b) in [
        (mapped.dp_total_pa, cold.dp_total_pa),
        (mapped.force_z_n, cold.force_z_n),
    ] {
        assert!(rel(a, b).abs() < 1e-3, "mapped {a} against cold {b}");
    }
}
