//! The CFD damping table: parsing and rejection, the force-law fit, and the three equivalent
//! dampings against their analytic values for linear and quadratic laws.

use std::f64::consts::PI;

use dynamics::damping::{DampingRow, DAMPING_CSV_HEADER};
use dynamics::{DampingMethod, DampingTable, DampingTableError, ForceLaw, PortDamper, TableRange};

/// A CSV of the law `F(v)` at the given velocities (pressure columns filled with F / A).
fn csv_of(law: impl Fn(f64) -> f64, velocities: &[f64], converged: &[bool]) -> String {
    let mut s = String::from(DAMPING_CSV_HEADER);
    for (k, &v) in velocities.iter().enumerate() {
        let f = law(v);
        let dp = f / 3.8e-4;
        let ok = converged.get(k).copied().unwrap_or(true);
        s.push_str(&format!(
            "\n{v},{},{},{dp},{f},{},{ok}",
            0.4 * dp,
            0.6 * dp,
            f / v
        ));
    }
    s
}

fn quadratic(cq: f64) -> impl Fn(f64) -> f64 {
    move |v: f64| cq * v * v.abs()
}

#[test]
fn parses_reverse_flow_and_fits_the_law() {
    let law = ForceLaw {
        linear_n_s_m: 2.0,
        quadratic_n_s2_m2: 300.0,
    };
    let v = [0.1, -0.05, 0.02, -0.1, 0.05, 0.005];
    let table = DampingTable::from_csv(&csv_of(|v| law.force_n(v), &v, &[])).unwrap();
    let sorted: Vec<f64> = table.rows().iter().map(|r| r.velocity_m_s).collect();
    assert_eq!(sorted, vec![-0.1, -0.05, 0.005, 0.02, 0.05, 0.1]);
    let fit = table.fit().unwrap();
    assert!((fit.law.linear_n_s_m - 2.0).abs() < 1e-8);
    assert!((fit.law.quadratic_n_s2_m2 - 300.0).abs() < 1e-6);
    assert!(fit.r_squared > 1.0 - 1e-12);
    assert_eq!(table.speed_range_m_s(), (0.05, 0.1));
}

#[test]
fn noisy_table_has_r_squared_below_one() {
    let v = [0.01, 0.02, 0.04, 0.06, 0.08, 0.1];
    let wobble = [1.03, 0.97, 1.02, 0.99, 1.01, 0.98];
    let f: Vec<f64> = v
        .iter()
        .zip(wobble)
        .map(|(v, w)| 100.0 * v * v * w)
        .collect();
    let fit = dynamics::damping::fit_force_law(&v, &f).unwrap();
    // Independent: r^2 from its definition with the fitted coefficients.
    let mean = f.iter().sum::<f64>() / 6.0;
    let ss_tot: f64 = f.iter().map(|x| (x - mean).powi(2)).sum();
    let ss_res: f64 = v
        .iter()
        .zip(&f)
        .map(|(v, f)| (f - fit.law.force_n(*v)).powi(2))
        .sum();
    assert!((fit.r_squared - (1.0 - ss_res / ss_tot)).abs() < 1e-12);
    assert!(fit.r_squared < 1.0 && fit.r_squared > 0.99);
}

#[test]
fn unconverged_rows_are_rejected_or_skipped_with_a_report() {
    let v = [0.01, 0.02, 0.05, 0.1];
    let text = csv_of(quadratic(100.0), &v, &[true, false, true, true]);
    let err = DampingTable::from_csv(&text).unwrap_err();
    assert_eq!(
        err,
        DampingTableError::Unconverged {
            row: 2,
            velocity_m_s: 0.02
        }
    );
    assert_eq!(
        err.to_string(),
        "damping table row 2 (velocity_m_s = 0.02) has converged = false"
    );
    let (table, skipped) = DampingTable::from_csv_skipping_unconverged(&text).unwrap();
    assert_eq!(table.rows().len(), 3);
    assert_eq!(skipped.len(), 1);
    assert_eq!((skipped[0].row, skipped[0].velocity_m_s), (2, 0.02));
}

#[test]
fn malformed_tables_are_typed_errors() {
    let header_err = DampingTable::from_csv("velocity,force\n1,2").unwrap_err();
    assert!(matches!(header_err, DampingTableError::Header { .. }));
    let short = format!("{DAMPING_CSV_HEADER}\n0.1,1,2,3,4,5");
    assert!(matches!(
        DampingTable::from_csv(&short),
        Err(DampingTableError::FieldCount {
            row: 1,
            found: 6,
            expected: 7
        })
    ));
    let bad_bool = format!("{DAMPING_CSV_HEADER}\n0.1,1,2,3,4,5,yes");
    assert!(matches!(
        DampingTable::from_csv(&bad_bool),
        Err(DampingTableError::Parse {
            row: 1,
            column: "converged",
            ..
        })
    ));
    let dup = csv_of(quadratic(1.0), &[0.1, 0.2, 0.1], &[]);
    assert_eq!(
        DampingTable::from_csv(&dup),
        Err(DampingTableError::DuplicateVelocity {
            first: 1,
            second: 3,
            velocity_m_s: 0.1
        })
    );
    let one_speed = csv_of(quadratic(1.0), &[0.1, -0.1], &[]);
    assert_eq!(
        DampingTable::from_csv(&one_speed),
        Err(DampingTableError::TooFewRows { rows: 1 })
    );
    let row = DampingRow {
        velocity_m_s: 0.1,
        dp_inlet_pa: f64::NAN,
        dp_outlet_pa: 0.0,
        dp_total_pa: 0.0,
        force_z_n: 1.0,
        damping_n_s_m: 10.0,
        converged: true,
    };
    assert!(matches!(
        DampingTable::new(&[row]),
        Err(DampingTableError::NotFinite {
            row: 1,
            column: "dp_inlet_pa",
            ..
        })
    ));
}

fn damper(law: impl Fn(f64) -> f64, v: &[f64], method: DampingMethod) -> PortDamper {
    PortDamper::new(
        DampingTable::from_csv(&csv_of(law, v, &[])).unwrap(),
        method,
    )
    .unwrap()
}

#[test]
fn linear_table_gives_its_own_damping_by_every_method() {
    let v = [-0.2, -0.05, 0.01, 0.03, 0.1, 0.2];
    for method in [
        DampingMethod::DescribingFunction,
        DampingMethod::EnergyIntegral,
        DampingMethod::SeedLookup,
    ] {
        let d = damper(|v| 7.0 * v, &v, method);
        // Both directions cover 0.05..0.2 m/s; 0.02 is below the reverse branch's data.
        for (amp, range) in [
            (0.02, TableRange::Below),
            (0.07, TableRange::Inside),
            (0.15, TableRange::Inside),
        ] {
            let eq = d.equivalent(amp);
            assert!(
                (eq.damping_n_s_m - 7.0).abs() < 1e-9,
                "{method:?} at {amp}: {eq:?}"
            );
            assert_eq!(eq.range, range);
        }
    }
}

#[test]
fn quadratic_table_energy_integral_tends_to_the_describing_function() {
    let cq = 250.0;
    let v: Vec<f64> = (1..=400).map(|i| 0.0005 * i as f64).collect();
    let energy = damper(quadratic(cq), &v, DampingMethod::EnergyIntegral);
    let describing = damper(quadratic(cq), &v, DampingMethod::DescribingFunction);
    let seed = damper(quadratic(cq), &v, DampingMethod::SeedLookup);
    for amp in [0.01, 0.05, 0.12, 0.2] {
        let analytic = 8.0 / (3.0 * PI) * cq * amp;
        let e = energy.equivalent(amp).damping_n_s_m;
        let d = describing.equivalent(amp).damping_n_s_m;
        let s = seed.equivalent(amp).damping_n_s_m;
        assert!(
            (d - analytic).abs() < 1e-9 * analytic,
            "describing {d} vs {analytic}"
        );
        assert!(
            (e - analytic).abs() < 1e-3 * analytic,
            "energy {e} vs {analytic}"
        );
        // The seed's direct look-up is c(V) = F(V) / V = c_quad V, 3 pi / 8 times the energy value.
        assert!((s - cq * amp).abs() < 1e-9 * cq * amp, "seed {s}");
        assert!((s / d - 3.0 * PI / 8.0).abs() < 1e-9);
    }
}

#[test]
fn asymmetric_table_averages_the_two_directions_in_the_energy_integral() {
    // Forward c_q = 100, reverse c_q = 300: c_eq = (8 / 3 pi) (100 + 300) / 2 V.
    let law = |v: f64| {
        if v > 0.0 {
            100.0 * v * v
        } else {
            -300.0 * v * v
        }
    };
    let v: Vec<f64> = (1..=300)
        .flat_map(|i| [0.001 * i as f64, -0.001 * i as f64])
        .collect();
    let d = damper(law, &v, DampingMethod::EnergyIntegral);
    let amp = 0.2;
    let want = 8.0 / (3.0 * PI) * 200.0 * amp;
    let got = d.equivalent(amp).damping_n_s_m;
    assert!((got - want).abs() < 1e-3 * want, "{got} vs {want}");
}

#[test]
fn amplitudes_outside_the_table_are_flagged() {
    let v = [0.01, 0.05, 0.1];
    for method in [
        DampingMethod::DescribingFunction,
        DampingMethod::EnergyIntegral,
        DampingMethod::SeedLookup,
    ] {
        let d = damper(quadratic(100.0), &v, method);
        assert_eq!(d.equivalent(0.2).range, TableRange::Above, "{method:?}");
        assert_eq!(d.equivalent(0.001).range, TableRange::Below, "{method:?}");
        assert_eq!(d.equivalent(0.05).range, TableRange::Inside, "{method:?}");
    }
    // Beyond the table the energy integral continues with the fitted (here exact) law.
    let d = damper(quadratic(100.0), &v, DampingMethod::EnergyIntegral);
    let amp = 0.3;
    let want = 8.0 / (3.0 * PI) * 100.0 * amp;
    let got = d.equivalent(amp).damping_n_s_m;
    assert!((got - want).abs() < 0.02 * want, "{got} vs {want}");
}

#[test]
fn tables_no_port_could_give_are_refused() {
    // A port only dissipates: F_z has the sign of v. Flipping the force's sign is a sign error
    // (it would otherwise clamp to zero damping), refused at the first such row.
    let flipped = csv_of(|v| -quadratic(300.0)(v), &[0.05, 0.1], &[]);
    assert!(matches!(
        DampingTable::from_csv(&flipped),
        Err(DampingTableError::NegativeDamping { row: 1, .. })
    ));
    // Velocities of 1e-300 m/s (v|v| underflows to 0 in the force-law fit) and 1e4 m/s.
    for v in [1e-300, 1e4] {
        let absurd = csv_of(quadratic(300.0), &[v, 0.1], &[]);
        assert!(
            matches!(
                DampingTable::from_csv(&absurd),
                Err(DampingTableError::Speed { row: 1, .. })
            ),
            "{v}"
        );
    }
    // A row at rest: no steady solve gives one, F / v is undefined, and its force would shift
    // the origin of both branches (F(0) = 0 with no flow).
    let header = csv_of(quadratic(300.0), &[0.05, 0.1], &[]);
    let at_rest = format!("{}\n0,0,0,0,1.5,0,true\n", header.trim_end());
    let e = DampingTable::from_csv(&at_rest).unwrap_err();
    assert!(
        matches!(e, DampingTableError::Speed { row: 3, velocity_m_s, .. } if velocity_m_s == 0.0),
        "{e}"
    );
    assert!(e.to_string().contains("row 3"), "{e}");
    // A table whose rows all come from unconverged solves says so, not "too few rows".
    let unconverged = csv_of(quadratic(300.0), &[0.05, 0.1], &[false, false]);
    assert_eq!(
        DampingTable::from_csv_skipping_unconverged(&unconverged).unwrap_err(),
        DampingTableError::AllUnconverged { rows: 2 }
    );
}

#[test]
fn blank_lines_spaces_and_a_byte_order_mark_do_not_count() {
    let plain = csv_of(quadratic(300.0), &[0.05, 0.1], &[]);
    let spaced = format!(
        "\u{feff}{}\n\n",
        plain.replace(',', " , ").replace('\n', "\n\n")
    );
    assert_eq!(
        DampingTable::from_csv(&spaced).unwrap(),
        DampingTable::from_csv(&plain).unwrap()
    );
}
