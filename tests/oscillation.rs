//! Oscillating flow: the periodic solve against Womersley's analytic pipe impedance, its observed
//! orders of accuracy, and the oscillate command's limits and files.

use portdamp::validate::womersley;

#[test]
fn womersley_impedance_within_one_percent_at_alpha_1_5_20() {
    for alpha in [1.0, 5.0, 20.0] {
        let (z, exact, _, repeating) = womersley::run(alpha, 16, 64).unwrap();
        assert!(repeating, "alpha {alpha}: the cycles did not repeat");
        let magnitude = z.norm() / exact.norm() - 1.0;
        let phase = z.arg() / exact.arg() - 1.0;
        assert!(
            magnitude.abs() < 0.01 && phase.abs() < 0.01,
            "alpha {alpha}: |Z| off by {magnitude:.2e}, arg Z by {phase:.2e}"
        );
    }
}

#[test]
fn womersley_impedance_converges_at_second_order_in_time_and_space() {
    for c in womersley::order_checks().unwrap() {
        assert!(
            c.pass,
            "{}: {} = {:.3} (formal 2)",
            c.case, c.quantity, c.computed
        );
    }
}
