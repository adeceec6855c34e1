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

#[test]
fn reverse_flow_of_an_asymmetric_port_equals_the_mirrored_port_forward() {
    // Sudden inlet + conical outlet at -v is the conical inlet + sudden outlet at +v, mirrored.
    let cone = geometry::PortEnd::Cone {
        half_angle_deg: 30.0,
        mouth_diameter_m: 0.066,
    };
    let sudden = geometry::PortEnd::Sudden;
    let mut a = case("port-laminar.toml");
    a.outline = geometry::Outline::port(0.16, 0.022, 0.205, 0.0027, 0.0027, sudden, cone).unwrap();
    let mut b = a.clone();
    b.outline = geometry::Outline::port(0.16, 0.022, 0.205, 0.0027, 0.0027, cone, sudden).unwrap();
    let v = a.flow.velocity.unwrap();
    let rev = pipeline::solve(&a, -v, |_| {}).unwrap().summary;
    let fwd = pipeline::solve(&b, v, |_| {}).unwrap().summary;
    assert!(
        rel(rev.force_z_n, -fwd.force_z_n).abs() < 1e-6,
        "{} vs {}",
        rev.force_z_n,
        fwd.force_z_n
    );
    assert!(rel(rev.dp_total_pa, -fwd.dp_total_pa).abs() < 1e-6);
    // The case's inlet-side loss under reverse flow is the mirrored port's outlet-side loss.
    assert!(
        rel(rev.dp_inlet_pa, -fwd.dp_outlet_pa).abs() < 1e-6
            && rel(rev.dp_outlet_pa, -fwd.dp_inlet_pa).abs() < 1e-6
    );
    // And the port is direction dependent: forward flow through a differs.
    let a_fwd = pipeline::solve(&a, v, |_| {}).unwrap().summary;
    assert!(
        rel(a_fwd.force_z_n, fwd.force_z_n).abs() > 0.01,
        "an asymmetric port loses differently each way"
    );
}
