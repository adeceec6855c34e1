//! The geometry battery beyond the seed ports (`portdamp validate --battery` runs all 320
//! points): the generator spans the ranges of ordinary designer ports, and a fast subset of its
//! points gives answers that satisfy what every answer must, with the closed ends and the open
//! outlet, in both directions and with both models.

use portdamp::case::Case;
use portdamp::pipeline;
use portdamp::validate::battery::{self, BatteryModel, DesignerPort, End, Point};
use solver::monitor::Convergence;

#[test]
fn the_generator_draws_the_ports_a_designer_draws() {
    // The ranges of issue 16: sudden ends or 10-60 degree cones, (d/D)^2 0.03-0.35, L/d 2-12,
    // reservoir gaps from 2 % of D, Re_port 100-2000 laminar and 5e3-1e5 turbulent; every port
    // is a valid case file.
    let ports = battery::designer_ports(battery::SEED, battery::PORTS);
    assert_eq!(ports.len(), 40);
    let (mut sudden, mut cones) = (0, 0);
    for p in &ports {
        let beta2 = (p.port_diameter_m / p.reservoir_diameter_m).powi(2);
        assert!(
            (0.03..=0.35).contains(&beta2),
            "{}: area ratio {beta2}",
            p.name
        );
        let l_over_d = p.port_length_m / p.port_diameter_m;
        assert!(
            (2.0..=12.0).contains(&l_over_d),
            "{}: L/d {l_over_d}",
            p.name
        );
        for gap in [p.upstream_length_m, p.downstream_length_m] {
            let g = gap / p.reservoir_diameter_m;
            assert!((0.02..=0.3).contains(&g), "{}: gap {g} D", p.name);
        }
        for end in [p.inlet, p.outlet] {
            match end {
                End::Sudden => sudden += 1,
                End::Cone {
                    half_angle_deg,
                    mouth_diameter_m,
                } => {
                    cones += 1;
                    assert!((10.0..=60.0).contains(&half_angle_deg));
                    assert!(mouth_diameter_m > p.port_diameter_m);
                    assert!(mouth_diameter_m < p.reservoir_diameter_m);
                }
            }
        }
        assert!((100.0..=2000.0).contains(&p.reynolds_laminar));
        assert!((5e3..=1e5).contains(&p.reynolds_turbulent));
        for point in battery::points(std::slice::from_ref(p)) {
            Case::from_toml(&p.case_toml(&point)).expect("a valid case");
        }
    }
    assert!(
        sudden >= 20 && cones >= 30,
        "{sudden} sudden, {cones} coned ends"
    );
}

/// Solves `point` of `port` and checks what any answer must satisfy: a converged or
/// time-averaged kind, mass balanced to the linear solver's tolerance, and a positive loss of
/// total pressure along the flow (the port dissipates energy; a steady flow cannot gain it).
fn check_point(port: &DesignerPort, point: Point) {
    let case = Case::from_toml(&port.case_toml(&point)).unwrap();
    let v = port.velocity(&point);
    let s = pipeline::solve(&case, v, |_| {})
        .unwrap_or_else(|e| panic!("{} {point:?}: {e:#}", port.name))
        .summary;
    assert!(s.converged, "{} {point:?}: {:?}", port.name, s.convergence);
    assert!(
        s.max_mass_imbalance < 1e-6,
        "{} {point:?}: {}",
        port.name,
        s.max_mass_imbalance
    );
    assert!(
        s.dp_total_pa * v.signum() > 0.0,
        "{} {point:?}: dp_total {} Pa at {v} m/s",
        port.name,
        s.dp_total_pa
    );
    if let Some(t) = &s.time_average {
        assert_eq!(s.convergence, Convergence::TimeAveraged);
        for q in [t.dp_total_pa, t.force_z_n] {
            assert!(
                q.min <= q.mean && q.mean <= q.max,
                "{} {point:?}: {q:?}",
                port.name
            );
        }
    }
}

#[test]
fn a_fast_subset_of_the_battery_answers_in_both_directions_with_both_models_and_ends() {
    // Eight points of the committed battery, of every kind, among the quickest of their kind;
    // the full battery and its table are `portdamp validate --battery`. Port 11 with k-epsilon
    // diverged at iteration 34 before the eddy-viscosity cap (one cell's epsilon at its floor);
    // ports 30 and 32 reversed end time-averaged (neither steady algorithm answers there).
    let ports = battery::designer_ports(battery::SEED, battery::PORTS);
    let k_eps = BatteryModel::Rans;
    let laminar = BatteryModel::Laminar;
    let subset = [
        (25, k_eps, true, false),
        (25, k_eps, false, true),
        (26, laminar, false, false),
        (1, laminar, true, true),
        (11, k_eps, true, false),
        (23, laminar, false, false),
        (30, k_eps, false, true),
        (32, laminar, true, true),
    ];
    for (port, model, closed, reverse) in subset {
        let point = Point {
            port,
            model,
            reverse,
            closed,
        };
        check_point(&ports[port], point);
    }
}
