//! The default seed cases run with the device's closed reservoirs: both end planes are end plugs
//! moving with the sleeve, through which the fluid passes at the uniform velocity U with no radial
//! velocity (the source study's ends, appendix E). Checked on the embedded cases of `portdamp run`
//! by what the solved flow must satisfy, against independent references: the mass flux through
//! every end face is rho U S_z; the axial momentum balance of the closed domain holds (the in- and
//! outflow momentum fluxes cancel, so the wall forces equal the end planes' pressure difference
//! times their area); and the sudden port's outlet loss lies well above Borda-Carnot's, as the
//! study found ("clearly much more than predicted analytically ... the proximity of the boundary").

mod common;
use common::rel;
use geometry::PatchKind;
use portdamp::case::{Case, EndsKind};
use portdamp::cases::EMBEDDED;
use portdamp::pipeline;
use portdamp::validate::measure::borda_carnot;
use solver::report;
use std::f64::consts::PI;

fn parse(text: &str) -> Case {
    Case::from_toml(text).expect("embedded seed case")
}

#[test]
fn embedded_seed_ports_end_in_plugs_that_pass_the_flow_at_u() {
    let v = 0.05;
    for (file, text) in EMBEDDED {
        let case = parse(text);
        assert_eq!(case.flow.ends, EndsKind::Closed, "{file}");
        let s = pipeline::solve(&case, v, |_| {}).expect("seed solve");
        assert!(s.summary.converged, "{}: {:?}", case.name, s.summary);
        assert_eq!(s.summary.ends, "closed");
        let (m, f) = (&s.solver.mesh, &s.solution.flow);
        let g = &m.mesh;
        let rho = case.fluid.density_kg_m3;
        let ni = m.n_internal();
        for kind in [PatchKind::Inlet, PatchKind::Outlet] {
            let patch = g.patch(kind).expect("end patch");
            for face in patch.faces() {
                // Outward area vector: -z on the inlet plug, +z on the outlet plug.
                let expected = rho * v * g.face_area_vector[face][geometry::Z];
                assert!(
                    (f.phi[face] - expected).abs() <= 1e-12 * expected.abs(),
                    "{kind:?} face {face}: flux {} against rho U S_z {expected}",
                    f.phi[face]
                );
                assert_eq!(f.u[geometry::R].boundary[face - ni], 0.0);
            }
        }
        // Both plugs cover the sleeve bore: the mass flow is rho U pi D^2 / 4 in and out.
        let area = PI * case.inlet_diameter_m.powi(2) / 4.0;
        assert!(rel(s.summary.mass_flow_kg_s, rho * v * area).abs() < 1e-12);
        // Closed domain: equal momentum in and out, so the fluid's axial force on port and sleeve
        // walls is the plug planes' pressure force (viscous normal stresses on the plugs, of order
        // mu_eff dU/dz, are left out: the tolerance is 1 %).
        let planes = report::plane_pressure_force_z(m, f, PatchKind::Inlet)
            + report::plane_pressure_force_z(m, f, PatchKind::Outlet);
        let momentum = report::momentum_flux_z(m, f, PatchKind::Inlet)
            + report::momentum_flux_z(m, f, PatchKind::Outlet);
        assert!(
            momentum.abs() < 1e-9 * planes.abs(),
            "momentum {momentum} N"
        );
        let walls = s.summary.force_z_n + s.summary.sleeve_force_z_n;
        assert!(
            rel(walls, planes).abs() < 0.01,
            "{}: walls {walls} N, planes {planes} N",
            case.name
        );
    }
}

#[test]
fn sudden_seed_outlet_loss_lies_well_above_borda_carnot() {
    let case = parse(EMBEDDED[0].1);
    let v = 0.05;
    let s = pipeline::solve(&case, v, |_| {})
        .expect("seed solve")
        .summary;
    let sigma = (case.port_diameter_m / case.inlet_diameter_m).powi(2);
    let borda =
        borda_carnot(sigma) * 0.5 * case.fluid.density_kg_m3 * case.port_velocity(v).powi(2);
    // With the plug 2.7 mm behind the exit the jet turns into a thin radial gap: at least twice
    // Borda-Carnot. The open outlet (a pressure plane there) gives a tenth of it instead.
    assert!(
        s.dp_outlet_pa > 2.0 * borda,
        "dp_outlet {} Pa, Borda-Carnot {borda} Pa",
        s.dp_outlet_pa
    );
    let mut open = case.clone();
    open.flow.ends = EndsKind::Open;
    let o = pipeline::solve(&open, v, |_| {})
        .expect("open solve")
        .summary;
    assert!(o.dp_outlet_pa < borda, "open outlet: {} Pa", o.dp_outlet_pa);
}
