//! A laminar sudden port (Re_port ~ 230): it converges, conserves mass, and its reported wall
//! forces close the axial momentum balance of the whole domain (an independent check of the
//! force and pressure integrals): F_walls = sum_planes (p A) - (momentum out - momentum in).

mod common;
use common::*;
use geometry::PatchKind;
use portdamp::pipeline;
use solver::report;

#[test]
fn laminar_sudden_port_converges_and_closes_the_momentum_balance() {
    let case = case("port-laminar.toml");
    assert!(case.port_reynolds(case.flow.velocity.unwrap()) > 100.0);
    let s = pipeline::solve(&case, case.flow.velocity.unwrap(), |_| {}).unwrap();
    assert!(s.summary.converged, "{:?}", s.summary.final_residuals);
    assert!(s.summary.dp_total_pa > 0.0 && s.summary.force_z_n > 0.0);
    assert!(s.summary.max_mass_imbalance < 1e-8);
    let (m, f) = (&s.solver.mesh, &s.solution.flow);
    let planes = report::plane_pressure_force_z(m, f, PatchKind::Inlet)
        + report::plane_pressure_force_z(m, f, PatchKind::Outlet);
    let momentum = report::momentum_flux_z(m, f, PatchKind::Inlet)
        + report::momentum_flux_z(m, f, PatchKind::Outlet);
    let walls = s.summary.force_z_n + s.summary.sleeve_force_z_n;
    // Viscous normal stresses on the two planes are left out: they are O(mu U / L) small.
    assert!(
        rel(walls, planes - momentum).abs() < 0.01,
        "walls {walls} N, planes - momentum {} N",
        planes - momentum
    );
}

#[test]
fn reverse_flow_of_a_symmetric_port_flips_every_sign() {
    let case = case("port-laminar.toml");
    let v = case.flow.velocity.unwrap();
    let fwd = pipeline::solve(&case, v, |_| {}).unwrap().summary;
    let rev = pipeline::solve(&case, -v, |_| {}).unwrap().summary;
    assert!(rel(rev.force_z_n, -fwd.force_z_n).abs() < 1e-9);
    assert!(rel(rev.dp_total_pa, -fwd.dp_total_pa).abs() < 1e-9);
    assert!(rel(rev.damping_n_s_m, fwd.damping_n_s_m).abs() < 1e-9);
}
