//! `portdamp validate --quick` is part of the test suite: every analytic and published reference
//! case (laminar and turbulent pipes, expansions, contractions, the seed ports) must pass.

#[test]
fn quick_validation_suite_passes() {
    let report = portdamp::validate::run(true, false).expect("validation cases run");
    let table = report.table();
    eprintln!("{table}");
    for n in &report.notes {
        eprintln!("note: {n}");
    }
    assert!(report.passed(), "validation failed:\n{table}");
}
