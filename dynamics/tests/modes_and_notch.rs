//! Natural frequencies and the isolation notch: the eigenproblem against the FRF peaks and the
//! closed-form characteristic polynomial, the computed notch against A.22, B.24 and C.25, and the
//! seed's figure B.3 (notch at omega = 1 rad/s).
//!
//! The notch at `f_a` is a zero of the force transmissibility (A.20, B.22) and, in the 3-DOF model,
//! of `alpha_31` and `T_32` (C.23). It is *not* a zero of `alpha_11` in models A and B: A.16 has no
//! zero at all and B.25's numerator vanishes at `sqrt((k_1 + k_2) / M_22)` instead
//! (see `two_dof_alpha_11_antiresonance_is_b25_numerator`).

use std::f64::consts::PI;

use dynamics::frf::{force_transmissibility, receptance};
use dynamics::{normal_modes, AbsorberSystem, Lever, LinearModel, SeedSystem, C64};

fn golden_min(mut f: impl FnMut(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    while (b - a).abs() > 1e-13 * (a.abs() + b.abs()) {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

/// Grid scan of `h` on `[lo, hi]`, then golden-section refinement of each interior local minimum.
fn refined_minima(h: impl Fn(f64) -> f64, lo: f64, hi: f64, points: usize) -> Vec<f64> {
    let w: Vec<f64> = (0..points)
        .map(|i| lo + (hi - lo) * i as f64 / (points - 1) as f64)
        .collect();
    let v: Vec<f64> = w.iter().map(|&x| h(x)).collect();
    (1..points - 1)
        .filter(|&i| v[i] < v[i - 1] && v[i] <= v[i + 1])
        .map(|i| golden_min(&h, w[i - 1], w[i + 1]))
        .collect()
}

/// The minimum with the lowest value.
fn deepest(h: impl Fn(f64) -> f64, minima: Vec<f64>) -> f64 {
    minima
        .into_iter()
        .min_by(|a, b| h(*a).total_cmp(&h(*b)))
        .expect("at least one local minimum")
}

fn lever(mb: f64, ig: f64, q: f64, r: f64) -> Lever {
    Lever {
        mass_kg: mb,
        inertia_kg_m2: ig,
        ratio: q,
        r_m: r,
    }
}

/// Figure B.3: c1 = 0, c2 = 0.01, m_B = 0.5, m1 = m2 = k1 = k2 = 1, R/r = 2, I_G = 0.
fn figure_b3() -> AbsorberSystem {
    AbsorberSystem::new(
        SeedSystem::TwoDof,
        &[1.0, 1.0],
        &[1.0, 1.0],
        &[0.0, 0.01],
        lever(0.5, 0.0, 2.0, 1.0),
    )
    .unwrap()
}

#[test]
fn figure_b3_notch_is_at_one_rad_s() {
    let model = figure_b3().model().unwrap();
    let t = |w: f64| force_transmissibility(&model, w, 0).unwrap().norm();
    let minima = refined_minima(t, 0.1, 3.0, 3000);
    assert_eq!(minima.len(), 1, "one notch, found {minima:?}");
    assert!(
        (minima[0] - 1.0).abs() < 1e-3,
        "notch at {} rad/s",
        minima[0]
    );
    // B.24: f_a = sqrt(-k2 / (m_B (1 - 2) 2)) / 2 pi = 1 / 2 pi Hz.
    let fa = figure_b3().isolation_frequency_hz().unwrap();
    assert!((fa * 2.0 * PI - 1.0).abs() < 1e-14);
}

/// With zero absorber damping the transmissibility zero is exactly at f_a (A.22, B.24, C.25).
#[test]
fn undamped_notch_lies_at_the_isolation_frequency() {
    let cases = [
        (
            SeedSystem::OneDof,
            vec![2.0],
            vec![3.0],
            vec![0.0],
            lever(0.3, 0.02, 3.0, 0.5),
        ),
        (
            SeedSystem::TwoDof,
            vec![1.5, 0.7],
            vec![2.0, 1.2],
            vec![0.05, 0.0],
            lever(0.4, 0.01, 2.5, 0.8),
        ),
        (
            SeedSystem::ThreeDof,
            vec![1.0, 0.8, 1.3],
            vec![1.0, 1.5, 2.0],
            vec![0.02, 0.0, 0.03],
            lever(0.5, 0.05, 2.2, 1.1),
        ),
    ];
    for (system, m, k, c, lv) in cases {
        let sys = AbsorberSystem::new(system, &m, &k, &c, lv).unwrap();
        let model = sys.model().unwrap();
        let wa = 2.0 * PI * sys.isolation_frequency_hz().unwrap();
        // Independent: A.22 with the lever terms written out.
        let kabs = k[system.absorber_element()];
        let mu = lv.mass_kg * (1.0 - lv.ratio) * lv.ratio - lv.inertia_kg_m2 / lv.r_m.powi(2);
        assert!((wa - (-kabs / mu).sqrt()).abs() < 1e-12 * wa);
        let t = |w: f64| force_transmissibility(&model, w, 0).unwrap().norm();
        let notch = deepest(t, refined_minima(t, 0.5 * wa, 1.5 * wa, 2001));
        assert!(
            (notch - wa).abs() < 1e-6 * wa,
            "{system:?}: {notch} vs {wa}"
        );
        if system == SeedSystem::ThreeDof {
            let a31 = |w: f64| receptance(&model, w, 2, 0).unwrap().norm();
            let notch = deepest(a31, refined_minima(a31, 0.5 * wa, 1.5 * wa, 2001));
            assert!(
                (notch - wa).abs() < 1e-6 * wa,
                "alpha_31 notch {notch} vs {wa}"
            );
        }
    }
}

#[test]
fn two_dof_alpha_11_antiresonance_is_b25_numerator() {
    let sys = AbsorberSystem::new(
        SeedSystem::TwoDof,
        &[1.0, 1.0],
        &[1.0, 1.0],
        &[0.0, 0.0],
        lever(0.5, 0.0, 2.0, 1.0),
    )
    .unwrap();
    let model = sys.model().unwrap();
    let a11 = |w: f64| receptance(&model, w, 0, 0).unwrap().norm();
    let notch = refined_minima(a11, 0.2, 3.0, 2801);
    // B.25 numerator: -w^2 (m2 + m_B (1 - R/r)^2) + k1 + k2 = 0 -> w^2 = 2 / 1.5.
    assert_eq!(notch.len(), 1);
    assert!((notch[0] - (2.0f64 / 1.5).sqrt()).abs() < 1e-6, "{notch:?}");
}

#[test]
fn two_dof_natural_frequencies_solve_the_characteristic_polynomial() {
    // det(K - w^2 M) = 0: m1 M22 w^4 - (m1 (k1 + k2) + M22 k1) w^2 + k1 k2 = 0.
    let (m1, m2, k1, k2) = (1.3, 0.9, 2.0, 3.5);
    let lv = lever(0.4, 0.03, 2.5, 0.7);
    let sys =
        AbsorberSystem::new(SeedSystem::TwoDof, &[m1, m2], &[k1, k2], &[0.0, 0.0], lv).unwrap();
    let m22 = m2 + lv.mass_kg * (1.0 - lv.ratio).powi(2) + lv.inertia_kg_m2 / lv.r_m.powi(2);
    let (a, b, c) = (m1 * m22, -(m1 * (k1 + k2) + m22 * k1), k1 * k2);
    let disc = (b * b - 4.0 * a * c).sqrt();
    let want = [
        ((-b - disc) / (2.0 * a)).sqrt(),
        ((-b + disc) / (2.0 * a)).sqrt(),
    ];
    let modes = normal_modes(&sys.model().unwrap()).unwrap();
    for (got, want) in modes.omega_rad_s.iter().zip(want) {
        assert!((got - want).abs() < 1e-12 * want, "{got} vs {want}");
    }
}

#[test]
fn mode_shapes_are_mass_normalised_eigenvectors() {
    let sys = AbsorberSystem::new(
        SeedSystem::ThreeDof,
        &[1.0, 2.0, 0.5],
        &[3.0, 1.0, 2.0],
        &[0.0; 3],
        lever(0.6, 0.1, 3.0, 0.9),
    )
    .unwrap();
    let model = sys.model().unwrap();
    let modes = normal_modes(&model).unwrap();
    let m = model.mass_kg();
    let k = model.stiffness_n_m().map(|z| z.re);
    let v = &modes.shapes;
    let orth = v.transpose() * m * v;
    let spectral = v.transpose() * &k * v;
    for r in 0..3 {
        for s in 0..3 {
            let id = if r == s { 1.0 } else { 0.0 };
            assert!((orth[(r, s)] - id).abs() < 1e-12);
            let w2 = if r == s {
                modes.omega_rad_s[r].powi(2)
            } else {
                0.0
            };
            assert!((spectral[(r, s)] - w2).abs() < 1e-11 * (1.0 + w2));
        }
    }
}

/// Lightly damped: the local maxima of |alpha_11| lie at the undamped natural frequencies.
#[test]
fn natural_frequencies_match_frf_peaks() {
    let cases = [
        (SeedSystem::OneDof, vec![2.0], vec![3.0]),
        (SeedSystem::TwoDof, vec![1.0, 1.0], vec![1.0, 1.0]),
        (
            SeedSystem::ThreeDof,
            vec![1.0, 1.0, 1.0],
            vec![1.0, 1.0, 1.0],
        ),
    ];
    for (system, m, k) in cases {
        let c = vec![1e-5; m.len()];
        let sys = AbsorberSystem::new(system, &m, &k, &c, lever(0.5, 0.0, 2.0, 1.0)).unwrap();
        let model: LinearModel = sys.model().unwrap();
        let modes = normal_modes(&model).unwrap();
        let top = 1.5 * modes.omega_rad_s.last().copied().unwrap();
        let neg_a11 = |w: f64| -receptance(&model, w, 0, 0).unwrap().norm();
        let peaks = refined_minima(neg_a11, 0.01, top, 60_001);
        assert_eq!(peaks.len(), m.len(), "{system:?}: peaks {peaks:?}");
        for (p, w) in peaks.iter().zip(&modes.omega_rad_s) {
            assert!((p - w).abs() < 1e-6 * w, "{system:?}: peak {p} vs mode {w}");
        }
    }
}

#[test]
fn complex_stiffness_leaves_modes_on_the_storage_part() {
    let sys = AbsorberSystem::new(
        SeedSystem::OneDof,
        &[2.0],
        &[8.0],
        &[0.0],
        lever(0.0, 0.0, 0.0, 1.0),
    )
    .unwrap()
    .with_complex_stiffness(0, C64::new(8.0, 4.0))
    .unwrap();
    let modes = normal_modes(&sys.model().unwrap()).unwrap();
    assert!((modes.omega_rad_s[0] - 2.0).abs() < 1e-14);
}

#[test]
fn lever_without_real_isolation_frequency_is_a_typed_error() {
    // R/r = 0.5: mu = m_B 0.5 0.5 > 0, no real root of k + w^2 mu.
    let sys = AbsorberSystem::new(
        SeedSystem::OneDof,
        &[1.0],
        &[1.0],
        &[0.0],
        lever(0.5, 0.0, 0.5, 1.0),
    )
    .unwrap();
    match sys.isolation_frequency_hz() {
        Err(dynamics::DynamicsError::NoRealIsolationFrequency {
            stiffness_n_m,
            coupling_kg,
        }) => {
            assert_eq!(stiffness_n_m, 1.0);
            assert!((coupling_kg - 0.125).abs() < 1e-15);
        }
        other => panic!("expected NoRealIsolationFrequency, got {other:?}"),
    }
}
