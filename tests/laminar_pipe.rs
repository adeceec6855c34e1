//! Laminar pipe flow against closed forms: Hagen-Poiseuille (pressure gradient `32 mu U / d^2`,
//! centreline velocity `2 U`), its observed order of accuracy under refinement, and the
//! incremental pressure drop of developing flow from a uniform inlet (Shah & London 1978:
//! K(inf) = 1.25; Chen 1973: 1.20 + 38/Re).

mod common;
use common::*;
use portdamp::case::InletKind;
use portdamp::pipeline;

#[test]
fn hagen_poiseuille_gradient_and_centreline_velocity() {
    let case = case("pipe-laminar.toml");
    let u = case.flow.velocity.unwrap();
    let s = pipeline::solve(&case, u, |_| {}).unwrap();
    assert!(s.summary.converged);
    let (d, mu, l) = (0.010, 1.0e-3, 0.400);
    let exact = 32.0 * mu * u / (d * d);
    // Entrance length ~0.06 Re d = 60 mm: the last half of the 400 mm pipe is developed.
    let dpdz = -axis_pressure_gradient(&s, 0.5 * l, 0.9 * l).unwrap();
    assert!(rel(dpdz, exact).abs() < 0.01, "dp/dz {dpdz} vs {exact}");
    let cells = axis_cells(&s);
    let (_, r, _, uc) = cells.iter().copied().find(|c| c.0 > 0.85 * l).unwrap();
    // The axis cell sits at r, where the parabola gives 2U(1 - (r/R)^2), within 0.5 % of 2U.
    assert!(r / (d / 2.0) < 0.07);
    assert!(
        rel(uc, 2.0 * u).abs() < 0.01,
        "centreline {uc} vs {}",
        2.0 * u
    );
}

/// The Anderson-accelerated outer iteration converges to the same Hagen-Poiseuille flow: its
/// combination of earlier iterates keeps continuity (the coefficients sum to one) and the fixed
/// point is SIMPLEC's own.
#[test]
fn anderson_acceleration_reaches_hagen_poiseuille() {
    let mut case = case("pipe-laminar.toml");
    case.solver.anderson_depth = 5;
    case.solver.steady_start = Some(solver::SteadyStart::Relaxed);
    let u = case.flow.velocity.unwrap();
    let s = pipeline::solve(&case, u, |_| {}).unwrap();
    assert!(s.summary.converged);
    let exact = 32.0 * 1.0e-3 * u / (0.010f64 * 0.010);
    let dpdz = -axis_pressure_gradient(&s, 0.2, 0.36).unwrap();
    assert!(rel(dpdz, exact).abs() < 0.01, "dp/dz {dpdz} vs {exact}");
}

/// Relative error of the developed pressure gradient with `n` radial cells, parabolic inlet.
fn poiseuille_error(n: usize) -> f64 {
    let mut case = case("pipe-laminar.toml");
    case.flow.inlet = InletKind::Parabolic;
    case.outline = geometry::Outline::pipe(0.01, 0.06).unwrap();
    case.mesh.radial_cells = n;
    case.mesh.aspect_ratio = 8.0; // refined alike in z and r
    case.solver.tolerance = 1e-9;
    case.solver.max_iterations = 5000;
    let u = case.flow.velocity.unwrap();
    let s = pipeline::solve(&case, u, |_| {}).unwrap();
    assert!(s.summary.converged, "n = {n}");
    let exact = 32.0 * 1.0e-3 * u / (0.01f64 * 0.01);
    rel(-axis_pressure_gradient(&s, 0.015, 0.045).unwrap(), exact).abs()
}

#[test]
fn poiseuille_pressure_gradient_converges_at_second_order() {
    let e: Vec<f64> = [8, 16, 32].into_iter().map(poiseuille_error).collect();
    let orders = [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()];
    eprintln!("errors {e:?}, observed orders {orders:?}");
    assert!(
        orders[1] >= 1.8 && orders[0] >= 1.8,
        "errors {e:?}, orders {orders:?}"
    );
}

#[test]
fn developing_flow_incremental_pressure_drop_at_re_1000() {
    let mut case = case("pipe-laminar.toml");
    let (d, l) = (0.01, 1.2); // 120 d: entrance length 0.06 Re d = 60 d
    case.outline = geometry::Outline::pipe(d, l).unwrap();
    case.mesh.aspect_ratio = 20.0;
    case.mesh.wall_grading = 3.0;
    let u = 0.1; // Re = 1000
    let s = pipeline::solve(&case, u, |_| {}).unwrap();
    assert!(s.summary.converged);
    let q = 0.5 * 1000.0 * u * u;
    let friction = 64.0 / 1000.0 * l / d;
    let k_inf = s.summary.dp_static_pa / q - friction;
    let chen = 1.20 + 38.0 / 1000.0;
    eprintln!("K(inf) = {k_inf} (Shah & London 1.25, Chen {chen})");
    assert!(rel(k_inf, 1.25).abs() < 0.10, "K(inf) {k_inf}");
}

#[test]
fn mass_is_conserved_after_the_final_correction() {
    let case = case("pipe-laminar.toml");
    let s = pipeline::solve(&case, 0.01, |_| {}).unwrap();
    assert!(
        s.summary.max_mass_imbalance < 1e-8,
        "{}",
        s.summary.max_mass_imbalance
    );
}
