//! The self-consistent quadratic port damper: the closed-form amplitude at resonance, convergence
//! over a sweep, the notch filling in as the excitation grows, and reported failures.

use std::f64::consts::PI;

use dynamics::damping::DAMPING_CSV_HEADER;
use dynamics::frf::{foundation_force_n, receptance};
use dynamics::nonlinear::{damper_displacement_m, iterate_damper};
use dynamics::sweep::{FrfSweep, SweepWarning};
use dynamics::{
    frf_sweep, solve_damper, AbsorberSystem, DampingMethod, DampingTable, DynamicsError,
    FrequencyGrid, IterationSettings, Lever, PortDamper, SeedSystem, SweepOptions, TableRange,
};

fn table_of(law: impl Fn(f64) -> f64, velocities: impl IntoIterator<Item = f64>) -> DampingTable {
    let mut s = String::from(DAMPING_CSV_HEADER);
    for v in velocities {
        let f = law(v);
        s.push_str(&format!("\n{v},0,0,0,{f},{},true", f / v));
    }
    DampingTable::from_csv(&s).unwrap()
}

/// Velocities 1e-4 .. 1e3 m/s, log-spaced, both directions.
fn wide_speeds() -> Vec<f64> {
    (0..=140)
        .map(|i| 1e-4 * 10f64.powf(i as f64 / 20.0))
        .flat_map(|v| [v, -v])
        .collect()
}

fn quadratic_damper(cq: f64, method: DampingMethod) -> PortDamper {
    PortDamper::new(table_of(|v| cq * v * v.abs(), wide_speeds()), method).unwrap()
}

fn lever(mb: f64, q: f64) -> Lever {
    Lever {
        mass_kg: mb,
        inertia_kg_m2: 0.0,
        ratio: q,
        r_m: 1.0,
    }
}

/// Figure B.3's system with the absorber damper c_2 left to the port.
fn figure_b3() -> AbsorberSystem {
    AbsorberSystem::new(
        SeedSystem::TwoDof,
        &[1.0, 1.0],
        &[1.0, 1.0],
        &[0.0, 0.0],
        lever(0.5, 2.0),
    )
    .unwrap()
}

/// At the 1-DOF resonance w^2 = k / M, X = F_0 / (i w c), so V = F_0 / c_eq(V) with
/// c_eq = c_lin + (8 / 3 pi) c_quad V: V = (-c_lin + sqrt(c_lin^2 + 4 kappa F_0)) / (2 kappa).
#[test]
fn one_dof_resonance_amplitude_matches_the_closed_form() {
    let (cl, cq, f0) = (2.0, 50.0, 1.0);
    let table = table_of(
        |v| cl * v + cq * v * v.abs(),
        (1..=100).map(|i| 0.005 * i as f64),
    );
    let lv = lever(0.02, 3.0);
    let sys = AbsorberSystem::new(SeedSystem::OneDof, &[2.0], &[8.0], &[0.0], lv).unwrap();
    let m = 2.0 + lv.mass_kg * (1.0 - lv.ratio).powi(2);
    let fr = (8.0 / m).sqrt() / (2.0 * PI);
    let kappa = 8.0 / (3.0 * PI) * cq;
    let want = (-cl + (cl * cl + 4.0 * kappa * f0).sqrt()) / (2.0 * kappa);
    for (method, tol) in [
        (DampingMethod::DescribingFunction, 1e-9),
        (DampingMethod::EnergyIntegral, 1e-3),
    ] {
        let damper = PortDamper::new(table.clone(), method).unwrap();
        let s = solve_damper(&sys, fr, f0, &damper, &IterationSettings::default(), None).unwrap();
        assert!(
            (s.velocity_amplitude_m_s - want).abs() < tol * want,
            "{method:?}: V = {} vs {want}",
            s.velocity_amplitude_m_s
        );
        assert_eq!(s.range, TableRange::Inside);
        assert!(
            s.iterations < 100,
            "{method:?}: {} iterations",
            s.iterations
        );
    }
}

#[test]
fn quadratic_damper_converges_at_every_frequency_of_a_sweep() {
    let sys = figure_b3();
    let grid = FrequencyGrid {
        start_hz: 0.01,
        stop_hz: 1.0,
        points: 500,
    };
    for method in [
        DampingMethod::DescribingFunction,
        DampingMethod::EnergyIntegral,
    ] {
        let damper = quadratic_damper(0.02, method);
        let mut options = SweepOptions::linear(1.0);
        options.damper = Some(&damper);
        let out = frf_sweep(&sys, &grid, &options).unwrap();
        assert!(out.failures.is_empty(), "{method:?}: {:?}", out.failures);
        for (k, &f) in out.frequency_hz.iter().enumerate() {
            // Independent check of self-consistency: rebuild the linear system with the reported
            // c and recompute the velocity across the damper (m_2 to ground).
            let c = out.absorber_damping_n_s_m[k];
            let model = sys.clone().with_damping(1, c).unwrap().model().unwrap();
            let w = 2.0 * PI * f;
            let v = w * receptance(&model, w, 1, 0).unwrap().norm();
            let reported = out.damper_velocity_amplitude_m_s[k];
            assert!(
                (v - reported).abs() <= 1e-8 * v,
                "{method:?} at {f} Hz: {v} vs {reported}"
            );
            let expect_c = damper.equivalent(v).damping_n_s_m;
            assert!(
                (c - expect_c).abs() <= 1e-8 * expect_c,
                "{method:?} at {f} Hz"
            );
        }
    }
}

/// |F_o / F_0| at f_a for the self-consistent damper.
fn floor_at_fa(sys: &AbsorberSystem, damper: &PortDamper, f0: f64) -> f64 {
    let fa = sys.isolation_frequency_hz().unwrap();
    let s = solve_damper(sys, fa, f0, damper, &IterationSettings::default(), None).unwrap();
    let model = sys
        .clone()
        .with_damping(1, s.damping_n_s_m)
        .unwrap()
        .model()
        .unwrap();
    foundation_force_n(&model, 2.0 * PI * fa, &s.response_m).norm() / f0
}

#[test]
fn notch_fills_in_as_the_excitation_grows() {
    let sys = figure_b3();
    let damper = quadratic_damper(0.02, DampingMethod::DescribingFunction);
    let forces = [0.01, 0.1, 1.0, 10.0];
    let floors: Vec<f64> = forces
        .iter()
        .map(|&f0| floor_at_fa(&sys, &damper, f0))
        .collect();
    for w in floors.windows(2) {
        assert!(w[1] > w[0], "floors {floors:?}");
    }
    // On a grid through the notch: the minimum of |F_o / F_0| rises with F_0 too, as does the
    // minimum of |alpha_31| of the 3-DOF system (its notch at f_a, C.23).
    let grid = FrequencyGrid {
        start_hz: 0.12,
        stop_hz: 0.2,
        points: 801,
    };
    let three = AbsorberSystem::new(
        SeedSystem::ThreeDof,
        &[1.0, 1.0, 1.0],
        &[1.0, 1.0, 1.0],
        &[0.0, 0.0, 0.0],
        lever(0.5, 2.0),
    )
    .unwrap();
    let mut last = (0.0, 0.0);
    for f0 in forces {
        let mut options = SweepOptions::linear(f0);
        options.damper = Some(&damper);
        let two = frf_sweep(&sys, &grid, &options).unwrap();
        assert!(two.failures.is_empty());
        let notch = two.notch.expect("a notch");
        assert!((notch.frequency_hz - 1.0 / (2.0 * PI)).abs() < 0.005);
        let out3 = frf_sweep(&three, &grid, &options).unwrap();
        assert!(out3.failures.is_empty());
        let a31_min = out3.receptance[2]
            .magnitude
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        assert!(notch.force_transmissibility > last.0, "F_0 = {f0}");
        assert!(a31_min > last.1, "F_0 = {f0}");
        last = (notch.force_transmissibility, a31_min);
    }
}

#[test]
fn non_convergence_is_a_typed_error_and_a_sweep_failure() {
    let sys = figure_b3();
    let damper = quadratic_damper(0.02, DampingMethod::DescribingFunction);
    let settings = IterationSettings {
        relaxation: 0.5,
        relative_tolerance: 1e-15,
        max_iterations: 2,
    };
    match solve_damper(&sys, 0.159, 1.0, &damper, &settings, Some(1e-3)) {
        Err(DynamicsError::NotConverged {
            frequency_hz,
            iterations,
            ..
        }) => {
            assert_eq!(frequency_hz, 0.159);
            assert_eq!(iterations, 2);
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
    let s = iterate_damper(&sys, 0.159, 1.0, &damper, &settings, Some(1e-3)).unwrap();
    assert!(!s.converged);
    let mut options = SweepOptions::linear(1.0);
    options.damper = Some(&damper);
    options.iteration = settings;
    let grid = FrequencyGrid {
        start_hz: 0.1,
        stop_hz: 0.2,
        points: 11,
    };
    let out = frf_sweep(&sys, &grid, &options).unwrap();
    assert!(!out.failures.is_empty());
    assert!(matches!(
        out.failures[0].error,
        DynamicsError::NotConverged { .. }
    ));
    let bad = IterationSettings {
        relaxation: 1.5,
        ..IterationSettings::default()
    };
    assert!(matches!(
        solve_damper(&sys, 0.1, 1.0, &damper, &bad, None),
        Err(DynamicsError::OutOfRange { .. })
    ));
}

/// Figure B3's absorber swept over 0.05-0.3 Hz against a quadratic damping table at `speeds`.
fn sweep_against(speeds: impl IntoIterator<Item = f64>) -> (PortDamper, FrfSweep) {
    let table = table_of(|v| 0.02 * v * v, speeds);
    let damper = PortDamper::new(table, DampingMethod::EnergyIntegral).unwrap();
    let mut options = SweepOptions::linear(10.0);
    options.damper = Some(&damper);
    let grid = FrequencyGrid {
        start_hz: 0.05,
        stop_hz: 0.3,
        points: 51,
    };
    let out = frf_sweep(&figure_b3(), &grid, &options).unwrap();
    (damper, out)
}

#[test]
fn velocity_outside_the_table_is_flagged_not_hidden() {
    let sys = figure_b3();
    let (damper, out) = sweep_against((1..=10).map(|i| 0.001 * i as f64));
    assert!(out.damper_range.iter().all(|r| *r == TableRange::Above));
    assert!(out
        .warnings
        .iter()
        .any(|w| matches!(w, SweepWarning::DamperVelocityOutOfRange { points: 51, .. })));
    // The warning names the value outside, the largest amplitude above the table's top, and
    // not the end of the range that is inside.
    let largest = out
        .damper_velocity_amplitude_m_s
        .iter()
        .fold(0.0f64, |a, v| a.max(*v));
    let w = out
        .warnings
        .iter()
        .find_map(|w| match w {
            SweepWarning::DamperVelocityOutOfRange { below, above, .. } => Some((
                below.is_some(),
                above.map(|o| (o.amplitude_m_s, o.table_end_m_s)),
                w.to_string(),
            )),
            _ => None,
        })
        .unwrap();
    assert_eq!((w.0, w.1), (false, Some((largest, 0.01))));
    assert!(
        w.2.contains(&format!("up to {largest:.3e} m/s at "))
            && w.2.contains("where the range's highest is 1.000e-2")
            // A plain table's range does not move with the frequency: no frequency after it.
            && w.2.contains("the damping table cover, 1.000e-3..1.000e-2 m/s (up to")
            && !w.2.contains("down to"),
        "{}",
        w.2
    );
    // The damper state is also reported by the single-frequency solve.
    let x = solve_damper(
        &sys,
        0.1,
        10.0,
        &damper,
        &IterationSettings::default(),
        None,
    )
    .unwrap();
    assert_eq!(x.range, TableRange::Above);
    let dx = damper_displacement_m(&sys, &x.response_m).norm();
    assert!((2.0 * PI * 0.1 * dx - x.velocity_amplitude_m_s).abs() < 1e-12);
}

#[test]
fn a_velocity_below_the_table_is_named_as_the_smallest_amplitude() {
    // The same absorber against a table that starts far above its damper's speeds: every
    // frequency lies below it, and the warning names the smallest amplitude, not the largest.
    let (_, out) = sweep_against((1..=10).map(|i| 100.0 * i as f64));
    assert!(out.damper_range.iter().all(|r| *r == TableRange::Below));
    let smallest = out
        .damper_velocity_amplitude_m_s
        .iter()
        .fold(f64::INFINITY, |a, v| a.min(*v));
    let w = out
        .warnings
        .iter()
        .find(|w| matches!(w, SweepWarning::DamperVelocityOutOfRange { .. }))
        .unwrap();
    assert!(matches!(
        w,
        SweepWarning::DamperVelocityOutOfRange { below: Some(b), above: None, .. }
            if b.amplitude_m_s == smallest && b.table_end_m_s == 100.0
    ));
    let text = w.to_string();
    assert!(
        text.contains(&format!("down to {smallest:.3e} m/s at "))
            && text.contains("where the range's lowest is 1.000e2"),
        "{text}"
    );
}
