//! The extrapolated stop and the warm start on designer ports the stop was not tuned on
//! (battery seed 18; the stop's constants come from seed 16): an answer that stopped on its
//! estimated remaining change lies within `solver.integral_tolerance` of the same point converged
//! far past it, from a cold start and from a neighbour's state.

use portdamp::case::Case;
use portdamp::pipeline;
use portdamp::validate::battery::{self, BatteryModel, Point};
use solver::monitor::Convergence;

const SEED: u64 = 18;

/// The reference stop: the integrals' remaining change below 1e-7, far past the default 1e-3.
const TIGHT: &str = "[solver]\nintegral_tolerance = 1e-7\nmax_iterations = 10000\n";

fn relative_change(a: &pipeline::Summary, reference: &pipeline::Summary) -> f64 {
    let dp = (a.dp_total_pa - reference.dp_total_pa).abs() / reference.dp_total_pa.abs();
    let f = (a.force_z_n - reference.force_z_n).abs() / reference.force_z_n.abs();
    dp.max(f)
}

#[test]
fn an_extrapolated_answer_is_within_its_tolerance_of_the_converged_one() {
    let ports = battery::designer_ports(SEED, 3);
    let mut extrapolated = 0;
    for (i, port) in ports.iter().enumerate() {
        for model in [BatteryModel::Laminar, BatteryModel::Rans] {
            let point = Point {
                port: i,
                model,
                reverse: i == 1,
                closed: i != 2,
            };
            let text = port.case_toml(&point);
            let v = port.velocity(&point);
            let solve = |extra: &str| {
                let case = Case::from_toml(&format!("{text}{extra}")).unwrap();
                pipeline::solve(&case, v, |_| {}).unwrap().summary
            };
            let (s, reference) = (solve(""), solve(TIGHT));
            let tolerance = Case::from_toml(&text).unwrap().solver.integral_tolerance;
            assert!(reference.converged, "{} {point:?}", port.name);
            if s.convergence == Convergence::Extrapolated {
                extrapolated += 1;
                let change = relative_change(&s, &reference);
                assert!(
                    change < tolerance,
                    "{} {point:?}: {change:.2e} from the converged answer, estimated {:?}",
                    port.name,
                    s.estimated_remaining_change
                );
                assert!(s.estimated_remaining_change.unwrap() < tolerance);
                assert!(s.iterations < reference.iterations);
            }
        }
    }
    assert!(
        extrapolated >= 4,
        "only {extrapolated} of 6 points stopped extrapolated"
    );
}

#[test]
fn a_point_started_from_its_neighbour_reaches_the_same_answer_sooner() {
    // Port 0 of the seed with k-epsilon at its battery velocity, started from its state at 2/3
    // of that velocity: the same answer within the tolerance, in fewer iterations than cold.
    let ports = battery::designer_ports(SEED, 1);
    let point = Point {
        port: 0,
        model: BatteryModel::Rans,
        reverse: false,
        closed: true,
    };
    let text = ports[0].case_toml(&point);
    let v = ports[0].velocity(&point);
    let case = Case::from_toml(&text).unwrap();
    let neighbour = pipeline::solve(&case, v * 2.0 / 3.0, |_| {}).unwrap();
    assert!(neighbour.summary.converged);
    let warm = pipeline::solve_from(&case, v, Some(&neighbour), |_| {})
        .unwrap()
        .summary;
    let cold = pipeline::solve(&case, v, |_| {}).unwrap().summary;
    let tight = Case::from_toml(&format!("{text}{TIGHT}")).unwrap();
    let reference = pipeline::solve(&tight, v, |_| {}).unwrap().summary;
    assert_eq!(warm.started_from_m_s, Some(neighbour.summary.velocity_m_s));
    assert_eq!(cold.started_from_m_s, None);
    assert!(warm.converged);
    let change = relative_change(&warm, &reference);
    assert!(change < case.solver.integral_tolerance, "{change:.2e}");
    assert!(
        warm.iterations < cold.iterations,
        "warm {} cold {}",
        warm.iterations,
        cold.iterations
    );
    // A neighbour in the other direction is no start: the mirrored mesh is another mesh.
    let reverse = pipeline::solve_from(&case, -v, Some(&neighbour), |_| {})
        .unwrap()
        .summary;
    assert_eq!(reverse.started_from_m_s, None);
}
