//! The oscillating-flow map as the absorber's damper and tuning mass: a map holding one
//! `c_eq = c0` and one `L_eq = L0` everywhere must give exactly the linear system with the damper
//! `c0` and the lever mass `rho A_d L0`, whose notch sits at `f_a = sqrt(k / (m_B q (q - 1))) / 2 pi`
//! (A.22 with `m_B = rho A_d L0`).

use std::f64::consts::PI;

use dynamics::{
    frf_sweep, AbsorberSystem, FrequencyGrid, HydraulicPort, OscillationMap, OscillationPoint,
    SeedSystem, SweepOptions,
};

fn port(length_m: f64) -> HydraulicPort {
    HydraulicPort {
        reservoir_diameter_m: 0.160,
        port_diameter_m: 0.022,
        port_length_m: length_m,
        density_kg_m3: 1000.0,
    }
}

fn uniform_map(c0: f64, l0: f64) -> OscillationMap {
    let mut points = Vec::new();
    for f in [5.0, 10.0, 20.0, 40.0] {
        for x in [1e-5, 1e-4, 1e-3] {
            points.push(OscillationPoint {
                frequency_hz: f,
                amplitude_m: x,
                c_eq_n_s_m: c0,
                equivalent_length_m: l0,
            });
        }
    }
    OscillationMap::new(&points, port(0.205)).unwrap()
}

#[test]
fn a_uniform_map_is_the_linear_system_with_its_damper_and_lever_mass() {
    let (c0, l0, k) = (400.0, 0.27, 3.4e6);
    let base = AbsorberSystem::new(
        SeedSystem::OneDof,
        &[15.28],
        &[k],
        &[0.0],
        port(0.205).lever().unwrap(),
    )
    .unwrap();
    let grid = FrequencyGrid {
        start_hz: 5.0,
        stop_hz: 40.0,
        points: 701,
    };
    let map = uniform_map(c0, l0);
    let with_map = frf_sweep(
        &base,
        &grid,
        &SweepOptions {
            damper: Some(&map),
            ..SweepOptions::linear(100.0)
        },
    )
    .unwrap();
    let m_b = 1000.0 * port(0.205).port_area_m2() * l0;
    let linear = base
        .clone()
        .with_damping(0, c0)
        .unwrap()
        .with_lever_mass(m_b)
        .unwrap();
    let reference = frf_sweep(&linear, &grid, &SweepOptions::linear(100.0)).unwrap();
    for (a, b) in with_map
        .force_transmissibility
        .magnitude
        .iter()
        .zip(&reference.force_transmissibility.magnitude)
    {
        assert!((a / b - 1.0).abs() < 1e-12, "{a} vs {b}");
    }
    assert!(with_map
        .port_mass_kg
        .iter()
        .all(|m| (m / m_b - 1.0).abs() < 1e-12));
    let q = port(0.205).area_ratio();
    let fa = (k / (m_b * q * (q - 1.0))).sqrt() / (2.0 * PI);
    let notch = with_map.notch.as_ref().unwrap().frequency_hz;
    assert!(
        (notch - fa).abs() <= 0.05 + 1e-9,
        "notch {notch} Hz, f_a {fa} Hz"
    );
}
