//! The measured spring of appendix G: the shipped CSV against tables I.3 (k_0) and I.5 (eta_0),
//! smooth interpolation (through the rows, no kink, no overshoot) and clamping, and the typed
//! errors of bad tables.

use dynamics::spring::{SpringRow, SPRING_CSV_HEADER};
use dynamics::{SpringTable, SpringTableError, TableRange, APPENDIX_G_55_SHORE_A};

const CSV: &str = include_str!("../data/spring-55-shore-a.csv");

/// Table I.3 k_0 [MN/m] and table I.5 eta_0, as printed.
const I3_I5: [(f64, f64, f64); 8] = [
    (5.0, 3.05, 0.30),
    (10.0, 3.39, 0.43),
    (15.0, 3.54, 0.49),
    (19.0, 3.63, 0.51),
    (26.0, 4.15, 0.53),
    (30.0, 4.66, 0.56),
    (35.0, 4.50, 0.51),
    (40.0, 5.06, 0.55),
];

#[test]
fn shipped_csv_and_constant_are_appendix_g() {
    let from_csv = SpringTable::from_csv(CSV).unwrap();
    let constant = SpringTable::new(&APPENDIX_G_55_SHORE_A).unwrap();
    assert_eq!(from_csv, constant);
    assert_eq!(SpringTable::appendix_g(), constant);
    for (row, (f, k_mn, eta)) in from_csv.rows().iter().zip(I3_I5) {
        assert_eq!(row.frequency_hz, f);
        assert!((row.stiffness_n_m - k_mn * 1e6).abs() < 1e-6);
        assert_eq!(row.loss_factor, eta);
    }
}

#[test]
fn interpolates_smoothly_without_overshoot_and_flags_outside() {
    let t = SpringTable::appendix_g();
    let rows = t.rows();
    // Through every measured point.
    for r in &rows {
        let s = t.at(r.frequency_hz);
        assert!(
            (s.stiffness_n_m / r.stiffness_n_m - 1.0).abs() < 1e-12,
            "{r:?}"
        );
        assert!((s.loss_factor - r.loss_factor).abs() < 1e-12, "{r:?}");
    }
    // A continuous slope at every interior row (linear interpolation jumps there: at 30 Hz
    // from +128 kN/m/Hz to -32 kN/m/Hz), and no value outside its two neighbours' range.
    let h = 1e-4;
    for w in rows.windows(3) {
        let f = w[1].frequency_hz;
        let k = |f: f64| t.at(f).stiffness_n_m;
        let (left, right) = ((k(f) - k(f - h)) / h, (k(f + h) - k(f)) / h);
        let scale = ((w[2].stiffness_n_m - w[0].stiffness_n_m)
            / (w[2].frequency_hz - w[0].frequency_hz))
            .abs()
            .max(1e3);
        assert!(
            (left - right).abs() < 1e-2 * scale,
            "kink at {f} Hz: {left} vs {right}"
        );
    }
    for w in rows.windows(2) {
        let (lo, hi) = (
            w[0].stiffness_n_m.min(w[1].stiffness_n_m),
            w[0].stiffness_n_m.max(w[1].stiffness_n_m),
        );
        for j in 1..20 {
            let f = w[0].frequency_hz + (w[1].frequency_hz - w[0].frequency_hz) * j as f64 / 20.0;
            let k = t.at(f).stiffness_n_m;
            assert!(k >= lo - 1e-6 && k <= hi + 1e-6, "overshoot at {f} Hz: {k}");
        }
    }
    // A spring whose k and eta are linear in f is interpolated exactly.
    let r = |f: f64| SpringRow {
        frequency_hz: f,
        stiffness_n_m: 1e6 + 2e4 * f,
        loss_factor: 0.1 + 0.01 * f,
    };
    let linear = SpringTable::new(&[r(5.0), r(10.0), r(20.0), r(25.0), r(40.0)]).unwrap();
    let s = linear.at(12.5);
    assert!((s.stiffness_n_m - (1e6 + 2e4 * 12.5)).abs() < 1e-6);
    assert!((s.loss_factor - 0.225).abs() < 1e-12);
    assert_eq!(s.range, TableRange::Inside);
    let z = s.complex_stiffness_n_m();
    assert!((z.im - s.stiffness_n_m * 0.225).abs() < 1e-6);
    let low = t.at(2.0);
    assert_eq!(low.range, TableRange::Below);
    assert_eq!((low.stiffness_n_m, low.loss_factor), (3.05e6, 0.30));
    let high = t.at(60.0);
    assert_eq!(high.range, TableRange::Above);
    assert_eq!((high.stiffness_n_m, high.loss_factor), (5.06e6, 0.55));
}

fn csv(rows: &[&str]) -> String {
    std::iter::once(SPRING_CSV_HEADER)
        .chain(rows.iter().copied())
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn bad_tables_name_the_row_and_value() {
    let r = |f, k, e| SpringRow {
        frequency_hz: f,
        stiffness_n_m: k,
        loss_factor: e,
    };
    assert_eq!(SpringTable::new(&[]), Err(SpringTableError::Empty));
    assert_eq!(
        SpringTable::new(&[r(5.0, 1e6, 0.1), r(5.0, 1e6, 0.1)]),
        Err(SpringTableError::NotIncreasing {
            row: 2,
            frequency_hz: 5.0,
            previous_hz: 5.0
        })
    );
    assert_eq!(
        SpringTable::new(&[r(10.0, 1e6, 0.1), r(5.0, 1e6, 0.1)]),
        Err(SpringTableError::NotIncreasing {
            row: 2,
            frequency_hz: 5.0,
            previous_hz: 10.0
        })
    );
    assert_eq!(
        SpringTable::new(&[r(-1.0, 1e6, 0.1)]),
        Err(SpringTableError::NegativeFrequency {
            row: 1,
            frequency_hz: -1.0
        })
    );
    assert_eq!(
        SpringTable::new(&[r(1.0, 1e6, 0.1), r(2.0, 0.0, 0.1)]),
        Err(SpringTableError::NonPositiveStiffness {
            row: 2,
            stiffness_n_m: 0.0
        })
    );
    assert_eq!(
        SpringTable::new(&[r(1.0, 1e6, -0.1)]),
        Err(SpringTableError::NegativeLossFactor {
            row: 1,
            loss_factor: -0.1
        })
    );
    assert!(matches!(
        SpringTable::new(&[r(1.0, f64::NAN, 0.1)]),
        Err(SpringTableError::NotFinite {
            row: 1,
            column: "stiffness_n_m",
            ..
        })
    ));
}

#[test]
fn bad_csv_is_reported() {
    let err = SpringTable::from_csv("frequency,k,eta\n1,2,3").unwrap_err();
    assert!(matches!(err, SpringTableError::Header { .. }));
    assert_eq!(
        SpringTable::from_csv(&csv(&["5,3e6"])),
        Err(SpringTableError::FieldCount {
            row: 1,
            found: 2,
            expected: 3
        })
    );
    assert_eq!(
        SpringTable::from_csv(&csv(&["5,3e6,0.3", "10,abc,0.4"])),
        Err(SpringTableError::Number {
            row: 2,
            column: "stiffness_n_m",
            text: "abc".into()
        })
    );
    assert_eq!(SpringTable::from_csv(""), Err(SpringTableError::Empty));
    let err = SpringTable::from_csv(&csv(&["5,3e6,0.3", "4,3e6,0.3"])).unwrap_err();
    assert_eq!(
        err.to_string(),
        "spring table row 2: frequency_hz = 4 must exceed the previous row's 5"
    );
}
