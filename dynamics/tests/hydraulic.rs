//! The hydraulic absorber's geometry against the hand calculation in the team's design notes
//! (`../shared/design/PHYSICS.md` beside the checkout, "A seed-consistent default geometry"; the
//! port volume is the seed's table F.2):
//! D = 0.160 m, d = 0.022 m, L = 0.205 m, rho = 1000 kg/m^3 gives q = (160/22)^2 = 52.89,
//! m_B = 1000 pi 0.011^2 0.205 = 0.0779 kg, m_eff = m_B q (q - 1) = 214 kg and, at k = 3.4 MN/m,
//! f_a = sqrt(3.4e6 / 214) / 2 pi = 20.1 Hz.

use std::f64::consts::PI;

use dynamics::frf::force_transmissibility;
use dynamics::{AbsorberSystem, DynamicsError, HydraulicPort, SeedSystem};

fn port() -> HydraulicPort {
    HydraulicPort {
        reservoir_diameter_m: 0.160,
        port_diameter_m: 0.022,
        port_length_m: 0.205,
        density_kg_m3: 1000.0,
    }
}

#[test]
fn hand_calculation_of_the_seed_consistent_port() {
    let p = port();
    assert!(
        (p.area_ratio() - 52.89).abs() < 0.005,
        "q = {}",
        p.area_ratio()
    );
    assert!((p.port_fluid_mass_kg() - 0.0779).abs() < 5e-5);
    assert!((p.effective_mass_kg() - 214.0).abs() < 0.5);
    let fa = p.isolation_frequency_hz(3.4e6).unwrap();
    assert!((fa - 20.1).abs() < 0.05, "f_a = {fa}");
    // Port volume of table F.2: 0.078 L.
    assert!((p.port_area_m2() * p.port_length_m * 1e3 - 0.078).abs() < 0.0005);
    let lever = p.lever().unwrap();
    assert_eq!(lever.inertia_kg_m2, 0.0);
    assert!((lever.effective_mass_kg() - p.effective_mass_kg()).abs() < 1e-9);
}

/// The port on the 1-DOF seed system notches at the same f_a; on the 3-DOF system (port body on
/// m_2, sleeve on m_3) too.
#[test]
fn hydraulic_lever_notches_at_its_isolation_frequency() {
    let lever = port().lever().unwrap();
    let fa = port().isolation_frequency_hz(3.4e6).unwrap();
    let one = AbsorberSystem::new(SeedSystem::OneDof, &[15.28], &[3.4e6], &[0.0], lever).unwrap();
    assert!((one.isolation_frequency_hz().unwrap() - fa).abs() < 1e-12 * fa);
    let three = AbsorberSystem::new(
        SeedSystem::ThreeDof,
        &[100.0, 15.28, 50.0],
        &[1e6, 3.4e6, 5e6],
        &[10.0, 0.0, 10.0],
        lever,
    )
    .unwrap();
    for sys in [one, three] {
        let model = sys.model().unwrap();
        let wa = 2.0 * PI * fa;
        let t = |w: f64| force_transmissibility(&model, w, 0).unwrap().norm();
        // The numerator vanishes at w_a: |T| there is far below its neighbours.
        assert!(t(wa) < 1e-9 * t(0.99 * wa), "{:?}", sys.system());
        assert!(t(wa) < 1e-9 * t(1.01 * wa), "{:?}", sys.system());
    }
}

#[test]
fn bad_geometry_names_the_key() {
    let mut p = port();
    p.reservoir_diameter_m = 0.02;
    match p.lever() {
        Err(DynamicsError::OutOfRange { key, .. }) => assert_eq!(key, "reservoir_diameter_m"),
        other => panic!("{other:?}"),
    }
    let mut p = port();
    p.density_kg_m3 = -1.0;
    let err = p.lever().unwrap_err();
    assert_eq!(
        err.to_string(),
        "density_kg_m3 = -1: must be in [1, 100000]"
    );
}
