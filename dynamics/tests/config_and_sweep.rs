//! The model-file schema (parsed from the documented TOML) and full sweeps built from it: the
//! figure B.3 notch at 1 rad/s, peaks at the natural frequencies, and a hydraulic absorber on the
//! appendix G spring whose notch floor the spring's loss factor sets.

use std::f64::consts::PI;

use dynamics::sweep::NotchFloor;
use dynamics::{
    frf_sweep, AbsorberSystem, DampingMethod, DampingTable, FrequencyGrid, HydraulicPort,
    ModelFile, PortDamper, SeedSystem, SpringTable, SweepOptions,
};

const MODEL_TOML: &str = r#"
[model]
dof = 2                        # 1, 2 or 3
masses_kg = [1.0, 1.0]         # m1 .. mn
stiffness_n_m = [1.0, 1.0]     # k1 .. kn
damping_n_s_m = [0.0, 0.01]    # c1 .. cn
[model.absorber]
mass_kg = 0.5                  # m_B
inertia_kg_m2 = 0.0            # I_G
ratio = 2.0                    # R/r
r_m = 1.0                      # r
[frequency]
start_hz = 0.01
stop_hz = 1.0
points = 2000
force_amplitude_n = 1.0        # F_0 on mass 1
"#;

fn model_file() -> ModelFile {
    toml::from_str(MODEL_TOML).unwrap()
}

#[test]
fn documented_model_file_parses_and_validates() {
    let file = model_file();
    assert_eq!(file.model.dof, 2);
    assert_eq!(file.model.damping_n_s_m, vec![0.0, 0.01]);
    assert_eq!(file.model.absorber.ratio, 2.0);
    assert_eq!(file.frequency.points, 2000);
    file.validate().unwrap();
    let sys = file.system().unwrap();
    assert_eq!(sys.system(), SeedSystem::TwoDof);
}

fn error_of(edit: impl FnOnce(&mut ModelFile)) -> String {
    let mut file = model_file();
    edit(&mut file);
    file.validate().unwrap_err().to_string()
}

#[test]
fn validation_names_key_value_and_range() {
    assert_eq!(
        error_of(|f| f.model.masses_kg[1] = -1.0),
        "model.masses_kg[1] = -1: must be in [1e-12, 1e12]"
    );
    // A value far beyond any absorber is refused before its square overflows in the model.
    assert_eq!(
        error_of(|f| f.model.stiffness_n_m[0] = 8.3e187),
        "model.stiffness_n_m[0] = 8.3e187: must be in [1e-12, 1e12]"
    );
    assert_eq!(
        error_of(|f| f.model.dof = 4),
        "model.dof = 4: must be 1, 2 or 3"
    );
    assert_eq!(
        error_of(|f| f.model.stiffness_n_m = vec![1.0]),
        "model.stiffness_n_m = 1 entries: must have model.dof = 2 entries"
    );
    assert_eq!(
        error_of(|f| f.model.damping_n_s_m[0] = -0.5),
        "model.damping_n_s_m[0] = -0.5: must be in [0, 1e12]"
    );
    assert_eq!(
        error_of(|f| f.model.absorber.r_m = 0.0),
        "model.absorber.r_m = 0: must be > 0"
    );
    assert_eq!(
        error_of(|f| f.frequency.stop_hz = 0.001),
        "frequency.stop_hz = 0.001: must be finite, > frequency.start_hz = 0.01 and at most 1e6"
    );
    assert_eq!(
        error_of(|f| f.frequency.points = 1),
        "frequency.points = 1: must be in [2, 100000]"
    );
    // The bound is what keeps a huge count from an allocation abort (capacity overflow).
    assert_eq!(
        error_of(|f| f.frequency.points = usize::MAX),
        format!("frequency.points = {}: must be in [2, 100000]", usize::MAX)
    );
    assert_eq!(
        error_of(|f| f.frequency.force_amplitude_n = 0.0),
        "frequency.force_amplitude_n = 0: must be > 0"
    );
    let unknown = MODEL_TOML.replace("points = 2000", "points = 2000\nspacing = \"log\"");
    assert!(toml::from_str::<ModelFile>(&unknown).is_err());
}

#[test]
fn sweep_of_the_documented_model_finds_notch_modes_and_peaks() {
    let file = model_file();
    let sys = file.system().unwrap();
    let options = SweepOptions::linear(file.frequency.force_amplitude_n);
    let out = frf_sweep(&sys, &file.grid(), &options).unwrap();
    assert_eq!(out.frequency_hz.len(), 2000);
    assert_eq!(out.receptance.len(), 2);
    assert!(out.failures.is_empty());
    let step = (1.0 - 0.01) / 1999.0;
    let fa = 1.0 / (2.0 * PI);
    assert!((out.isolation_frequency_hz.unwrap() - fa).abs() < 1e-14);
    let notch = out.notch.unwrap();
    assert!((notch.frequency_hz - fa).abs() <= step, "{notch:?}");
    assert_eq!(notch.floor, NotchFloor::Damper);
    // Natural frequencies: w^2 = 1/3 and 2 (1.5 w^4 - 3.5 w^2 + 1 = 0).
    let want = [(1.0f64 / 3.0).sqrt() / (2.0 * PI), 2f64.sqrt() / (2.0 * PI)];
    for (got, want) in out.natural_frequencies_hz.iter().zip(want) {
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }
    let peaks_11: Vec<f64> = out
        .peaks
        .iter()
        .filter(|p| p.dof == 0)
        .map(|p| p.frequency_hz)
        .collect();
    assert_eq!(peaks_11.len(), 2, "{:?}", out.peaks);
    for (p, w) in peaks_11.iter().zip(want) {
        assert!((p - w).abs() <= step, "peak {p} vs {w}");
    }
    // The phase and magnitude columns have the grid's length and the transmissibility is 1 at
    // very low frequency (static load path through the springs).
    assert_eq!(out.force_transmissibility.phase_rad.len(), 2000);
    assert!((out.force_transmissibility.magnitude[0] - 1.0).abs() < 0.01);
}

/// Hydraulic port on the appendix G spring under a 500 kg body: f_a solves
/// f = sqrt(k(f) / m_eff) / 2 pi, the transmissibility at the notch is A.20 with k(f) (1 + i eta(f)),
/// and with eta ~ 0.5 against a small port term the spring sets the notch floor.
#[test]
fn measured_spring_moves_the_isolation_frequency_and_sets_the_floor() {
    let port = HydraulicPort {
        reservoir_diameter_m: 0.160,
        port_diameter_m: 0.022,
        port_length_m: 0.205,
        density_kg_m3: 1000.0,
    };
    let lever = port.lever().unwrap();
    let sys = AbsorberSystem::new(SeedSystem::OneDof, &[500.0], &[3.4e6], &[0.0], lever).unwrap();
    let spring = SpringTable::appendix_g();
    let mut s = String::from(dynamics::damping::DAMPING_CSV_HEADER);
    for v in [0.005, 0.01, 0.02, 0.05, 0.1] {
        let f = 50.0 * v + 2000.0 * v * v;
        s.push_str(&format!("\n{v},0,0,0,{f},{},true", f / v));
    }
    let damper = PortDamper::new(
        DampingTable::from_csv(&s).unwrap(),
        DampingMethod::DescribingFunction,
    )
    .unwrap();
    let mut options = SweepOptions::linear(100.0);
    options.spring = Some(&spring);
    options.damper = Some(&damper);
    let grid = FrequencyGrid {
        start_hz: 1.0,
        stop_hz: 45.0,
        points: 881,
    };
    let out = frf_sweep(&sys, &grid, &options).unwrap();
    assert!(out.failures.is_empty(), "{:?}", out.failures);
    // The fixed point f_a = sqrt(k(f_a) / m_eff) / 2 pi of the measured k(f) (its interpolation
    // is checked in spring.rs), between the 19 and 26 Hz rows.
    let fa = out.isolation_frequency_hz.unwrap();
    assert!(fa > 19.0 && fa < 26.0, "{fa}");
    let k = spring.at(fa).stiffness_n_m;
    let m_eff = 0.0779272 * 52.8926 * 51.8926;
    assert!((fa - (k / m_eff).sqrt() / (2.0 * PI)).abs() < 1e-3, "{fa}");
    // Frequencies below 5 Hz and above 40 Hz lie outside the spring table.
    assert!(out
        .warnings
        .iter()
        .any(|w| matches!(w, dynamics::sweep::SweepWarning::SpringOutOfRange { .. })));
    let notch = out.notch.unwrap();
    // eta ~ 0.5 fills the notch (|T| ~ 0.2) and moves its minimum above f_a.
    assert!(
        notch.frequency_hz > fa && notch.force_transmissibility > 0.1,
        "{notch:?}"
    );
    assert_eq!(notch.floor, NotchFloor::Spring, "{notch:?}");
    // A.20 by hand at the notch frequency (between the 19 and 26 Hz rows), with the spring as
    // measured there.
    let f = notch.frequency_hz;
    assert!(f > 19.0 && f < 26.0);
    let sample = spring.at(f);
    let (kf, eta) = (sample.stiffness_n_m, sample.loss_factor);
    let w = 2.0 * PI * f;
    let c = out.absorber_damping_n_s_m[notch.index];
    let q = (0.160f64 / 0.022).powi(2);
    let mb = 1000.0 * PI * 0.011f64.powi(2) * 0.205;
    let mu = mb * (1.0 - q) * q;
    let m = 500.0 + mb * (1.0 - q).powi(2);
    let kc = dynamics::C64::new(kf, kf * eta + w * c);
    let want = (kc + w * w * mu) / (kc - w * w * m);
    assert!(
        (notch.force_transmissibility - want.norm()).abs() < 1e-6 * want.norm(),
        "{} vs {}",
        notch.force_transmissibility,
        want.norm()
    );
    assert!((notch.spring_loss_n_m - kf * eta).abs() < 1e-6 * kf);
}
