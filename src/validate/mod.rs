//! `portdamp validate`: the analytic and published reference cases, each a row of
//! (case, quantity, computed, reference, relative error, tolerance, pass).
//!
//! - [`laminar`]: Hagen-Poiseuille, its observed order of accuracy, developing flow K(inf),
//!   mass conservation;
//! - [`womersley`]: laminar oscillating pipe flow against Womersley's impedance at alpha = 1, 5,
//!   20 and (full run) its observed orders in time and space;
//! - [`turbulent`]: developed turbulent pipe friction against Colebrook and the law of the wall;
//! - [`fittings`]: sudden expansions (Borda-Carnot) and contractions (Rennels), conical contraction;
//! - [`fda_nozzle`]: the FDA benchmark nozzle's measured wall pressures and jet lengths (Hariharan
//!   et al. 2011), a cone, a throat and a sudden step in both flow directions;
//! - [`orifice`] (full run): a thin orifice's onsets of nonlinear resistance and reactance in
//!   oscillating flow against the correlation of measured orifice impedance (JASA 60, 1390, 1976);
//! - [`ports`]: the seed study's conclusions on the two seed ports, and (full run) the mesh
//!   refinement study with Richardson extrapolation and the grid-convergence index.
//!
//! `--quick` runs every kind of case on coarser meshes and fewer points, in a few minutes.

pub mod battery;
pub mod end_correction;
pub mod fda_nozzle;
pub mod fittings;
pub mod laminar;
pub mod measure;
pub mod orifice;
pub mod ports;
pub mod turbulent;
pub mod womersley;

use serde::Serialize;

/// The model the measured nozzle and the refined fittings hold to their tolerances (k-omega SST,
/// the one that meets them); the k-epsilon treatments run beside it and are reported.
pub const CHECKED_MODEL: &str = "k-omega-sst";

/// One validated quantity.
#[derive(Debug, Clone, Serialize)]
pub struct Check {
    /// Case name.
    pub case: String,
    /// Quantity compared.
    pub quantity: String,
    /// portdamp's value.
    pub computed: f64,
    /// The independent reference value.
    pub reference: f64,
    /// `(computed - reference) / reference`.
    pub relative_error: f64,
    /// Allowed |relative error| (0 for an inequality).
    pub tolerance: f64,
    /// What is checked: `relative` (|rel. err| <= tolerance), `at-most` or `at-least` (the
    /// computed value against `reference` as a bound).
    pub kind: CheckKind,
    /// Whether the comparison holds.
    pub pass: bool,
    /// False for a reported comparison: a model's documented deficit or a published figure known
    /// only roughly, shown beside the reference and never failing the run.
    pub required: bool,
    /// Where the reference comes from, or what an inequality means.
    pub note: String,
}

/// The comparison a check makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CheckKind {
    /// `|computed / reference - 1| <= tolerance`.
    Relative,
    /// `computed <= reference`.
    AtMost,
    /// `computed >= reference`.
    AtLeast,
}

impl Check {
    /// A check `|computed / reference - 1| <= tolerance`.
    pub fn relative(
        case: &str,
        quantity: &str,
        computed: f64,
        reference: f64,
        tolerance: f64,
        note: &str,
    ) -> Check {
        let relative_error = (computed - reference) / reference;
        Check {
            case: case.to_string(),
            quantity: quantity.to_string(),
            computed,
            reference,
            relative_error,
            tolerance,
            kind: CheckKind::Relative,
            pass: relative_error.abs() <= tolerance,
            required: true,
            note: note.to_string(),
        }
    }

    /// The same comparison, reported beside its reference instead of required (`why`: the
    /// documented reason, appended to the note).
    pub fn reported(self, why: &str) -> Check {
        Check {
            required: false,
            note: format!("{}; reported, not required: {why}", self.note),
            ..self
        }
    }

    /// A check that a solve converged: a failed one is a FAIL row, not an abort of the suite.
    pub fn converged(case: &str, ok: bool) -> Check {
        Check::bound(
            case,
            "solve converged (1 = yes)",
            if ok { 1.0 } else { 0.0 },
            1.0,
            false,
            "residuals, extrapolated or settled integrals",
        )
    }

    /// A check `computed <= bound` (`upper`) or `computed >= bound` (not `upper`).
    pub fn bound(
        case: &str,
        quantity: &str,
        computed: f64,
        bound: f64,
        upper: bool,
        note: &str,
    ) -> Check {
        Check {
            case: case.to_string(),
            quantity: quantity.to_string(),
            computed,
            reference: bound,
            relative_error: if bound != 0.0 {
                (computed - bound) / bound
            } else {
                computed - bound
            },
            tolerance: 0.0,
            kind: if upper {
                CheckKind::AtMost
            } else {
                CheckKind::AtLeast
            },
            pass: if upper {
                computed <= bound
            } else {
                computed >= bound
            },
            required: true,
            note: note.to_string(),
        }
    }
}

/// `validation.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// True for `--quick`.
    pub quick: bool,
    /// All checks.
    pub checks: Vec<Check>,
    /// Extra figures (refinement study, convergence of the seed ports).
    pub notes: Vec<String>,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
}

impl Report {
    /// True when every required check passed.
    pub fn passed(&self) -> bool {
        self.checks.iter().all(|c| c.pass || !c.required)
    }

    /// The table a user reads.
    pub fn table(&self) -> String {
        table(&self.checks)
    }
}

/// The checks as a table, one row each, and the pass and fail counts.
pub fn table(checks: &[Check]) -> String {
    let mut out = format!(
        "{:<34} {:<34} {:>13} {:>16} {:>10} {:>9}  {}\n",
        "case", "quantity", "computed", "reference", "rel. err", "tol", "result"
    );
    for c in checks {
        // An inequality shows its bound with the comparison, and no error or tolerance.
        let (reference, error, tolerance) = match c.kind {
            CheckKind::Relative => (
                format!("{:.5e}", c.reference),
                format!("{:+.4}", c.relative_error),
                format!("{:.3}", c.tolerance),
            ),
            CheckKind::AtMost => (format!("<= {:.5e}", c.reference), "-".into(), "-".into()),
            CheckKind::AtLeast => (format!(">= {:.5e}", c.reference), "-".into(), "-".into()),
        };
        out.push_str(&format!(
            "{:<34} {:<34} {:>13.5e} {:>16} {:>10} {:>9}  {}\n",
            c.case,
            c.quantity,
            c.computed,
            reference,
            error,
            tolerance,
            match (c.required, c.pass) {
                (true, true) => "pass",
                (true, false) => "FAIL",
                (false, true) => "reported: holds",
                (false, false) => "reported: does not hold",
            }
        ));
    }
    let failed = checks.iter().filter(|c| c.required && !c.pass).count();
    let reported = checks.iter().filter(|c| !c.required).count();
    out.push_str(&format!(
        "{} passed, {} failed{}\n",
        checks.len() - failed - reported,
        failed,
        if reported > 0 {
            format!(", {reported} reported beside their references")
        } else {
            String::new()
        }
    ));
    out
}

/// Runs every validation case (`quick`: coarse and short), reporting progress on stderr.
pub fn run(quick: bool, verbose: bool) -> anyhow::Result<Report> {
    let start = std::time::Instant::now();
    let mut checks = Vec::new();
    let mut notes = Vec::new();
    let say = |what: &str| {
        if verbose {
            eprintln!("validate: {what}");
        }
    };
    say("laminar pipe cases");
    checks.extend(laminar::checks(quick)?);
    say("oscillating pipe flow against Womersley");
    checks.extend(womersley::checks(quick)?);
    say("the port's end correction in potential flow");
    checks.extend(end_correction::checks(quick)?);
    if !quick {
        say("oscillating flow through a thin orifice against measured impedance");
        checks.extend(orifice::checks()?);
    }
    say("turbulent pipe friction and law of the wall");
    checks.extend(turbulent::checks(quick)?);
    say("sudden expansions and contractions");
    checks.extend(fittings::checks(quick)?);
    say("FDA nozzle: measured wall pressures and jet lengths");
    let (nozzle_checks, nozzle_notes) =
        fda_nozzle::checks(quick, CHECKED_MODEL, &["k-epsilon-two-layer"])?;
    checks.extend(nozzle_checks);
    notes.extend(nozzle_notes);
    say("seed ports: sudden versus conical");
    let (port_checks, port_notes) = ports::checks(quick)?;
    checks.extend(port_checks);
    notes.extend(port_notes);
    Ok(Report {
        quick,
        checks,
        notes,
        wall_seconds: start.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_inequality_prints_as_one() {
        let rows = [
            Check::bound("case a", "points that diverged", 0.0, 0.0, true, "none"),
            Check::bound("case b", "ratio", 0.37, 0.5, false, "at least half"),
            Check::relative("case c", "dp", 1.02, 1.0, 0.05, "closed form"),
        ];
        let t = table(&rows);
        let lines: Vec<&str> = t.lines().collect();
        assert!(
            lines[1].contains("<= 0.00000e0") && lines[1].contains("pass"),
            "{t}"
        );
        assert!(
            lines[2].contains(">= 5.00000e-1") && lines[2].contains("FAIL"),
            "{t}"
        );
        assert!(
            !lines[2].contains("-0.2600"),
            "an inequality shows no relative error: {t}"
        );
        assert!(
            lines[3].contains("+0.0200") && lines[3].contains("0.050"),
            "{t}"
        );
        assert!(t.ends_with("2 passed, 1 failed\n"), "{t}");
    }

    #[test]
    fn a_reported_comparison_shows_its_outcome_and_never_fails_the_run() {
        // 30 % off a reference whose published spread is 15 %: a FAIL when required, a row that
        // says it does not hold when reported, and the run passes only in the second case.
        let check = Check::relative("contraction", "K", 0.7, 1.0, 0.15, "Rennels (2012)");
        let required = Report {
            quick: true,
            checks: vec![check.clone()],
            notes: Vec::new(),
            wall_seconds: 0.0,
        };
        assert!(!required.passed());
        let reported = Report {
            checks: vec![check.reported("the model's documented deficit")],
            ..required
        };
        assert!(reported.passed());
        let t = reported.table();
        assert!(
            t.contains("reported: does not hold") && t.contains("-0.3000"),
            "{t}"
        );
        assert!(
            t.ends_with("0 passed, 0 failed, 1 reported beside their references\n"),
            "{t}"
        );
        assert!(!reported.checks[0].pass && !reported.checks[0].required);
    }
}
