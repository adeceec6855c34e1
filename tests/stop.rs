//! The extrapolated stop on designer ports it was not tuned on (battery seed 18; the stop's
//! constants come from seed 16): an answer that stopped on its estimated remaining change lies
//! within `solver.integral_tolerance` of the same point converged far past it.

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
        for model in [BatteryModel::Laminar, BatteryModel::KEpsilon] {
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
