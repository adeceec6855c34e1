//! Files of an FRF sweep: `frf.csv`, `summary.json` and log-magnitude plots in the style of the
//! seed's figures A.3-A.4, B.3-B.5 and C.3-C.6.

use super::{write_atomic, write_json};
use dynamics::FrfSweep;
use serde::Serialize;
use std::path::Path;

/// `summary.json` of an FRF sweep.
#[derive(Debug, Clone, Serialize)]
pub struct FrfSummary {
    /// Undamped natural frequencies, ascending, Hz.
    pub natural_frequencies_hz: Vec<f64>,
    /// Isolation (anti-resonance) frequency, Hz, if real.
    pub isolation_frequency_hz: Option<f64>,
    /// The notch: frequency, depth |F_o/F_0| and which loss sets its floor.
    pub notch: Option<dynamics::sweep::Notch>,
    /// Notch depth |F_o / F_0| at the notch (also inside `notch`), or null.
    pub notch_depth: Option<f64>,
    /// Resonance peaks of every |alpha_i1|.
    pub peaks: Vec<dynamics::sweep::Peak>,
    /// Frequencies where the self-consistent damper iteration failed.
    pub failures: Vec<String>,
    /// Warnings (table ranges, fixed points).
    pub warnings: Vec<String>,
    /// The measured spring's frequency range, Hz (null without a spring table); outside it the
    /// table's end values stand in.
    pub spring_table_range_hz: Option<(f64, f64)>,
    /// True when the isolation frequency rests on extrapolated spring data.
    pub isolation_on_extrapolated_spring: bool,
    /// True when the notch rests on extrapolated spring data.
    pub notch_on_extrapolated_spring: bool,
    /// Force amplitude F_0, N.
    pub force_amplitude_n: f64,
    /// Undamped mode shapes (one list per mode, in natural-frequency order, scaled to a largest
    /// component of 1) of the system with its nominal springs.
    pub mode_shapes: Vec<Vec<f64>>,
}

/// The summary of `sweep` at force amplitude `f0`.
pub fn summary(sweep: &FrfSweep, f0: f64) -> FrfSummary {
    FrfSummary {
        natural_frequencies_hz: sweep.natural_frequencies_hz.clone(),
        isolation_frequency_hz: sweep.isolation_frequency_hz,
        notch: sweep.notch,
        notch_depth: sweep.notch.map(|n| n.force_transmissibility),
        peaks: sweep.peaks.clone(),
        failures: sweep
            .failures
            .iter()
            .map(|f| format!("{} Hz: {}", f.frequency_hz, f.message))
            .collect(),
        warnings: sweep.warnings.iter().map(|w| w.to_string()).collect(),
        spring_table_range_hz: sweep.spring_table_range_hz,
        isolation_on_extrapolated_spring: sweep.isolation_on_extrapolated_spring,
        notch_on_extrapolated_spring: sweep.notch_on_extrapolated_spring,
        force_amplitude_n: f0,
        mode_shapes: Vec::new(),
    }
}

/// Writes `frf.csv`: frequency, `alpha{i}1_mag` (m/N) and `alpha{i}1_phase_deg` for every DOF,
/// for 3 DOF the displacement transmissibilities `T31_mag`, `T32_mag` (C.22),
/// `force_transmissibility_mag` and `_phase_deg`, the absorber damper actually used (N s/m), its velocity
/// amplitude (m/s) and the lever's port-fluid mass `m_B` (kg; from an oscillating-flow map it follows `L_eq`).
pub fn write_csv(path: &Path, s: &FrfSweep) -> anyhow::Result<()> {
    let n = s.receptance.len();
    let mut head: Vec<String> = vec!["frequency_hz".to_string()];
    for i in 1..=n {
        head.push(format!("alpha{i}1_mag"));
        head.push(format!("alpha{i}1_phase_deg"));
    }
    let three = n == 3;
    if three {
        head.extend(["T31_mag".to_string(), "T32_mag".to_string()]);
    }
    head.extend([
        "force_transmissibility_mag".to_string(),
        "force_transmissibility_phase_deg".to_string(),
        "absorber_damping_n_s_m".to_string(),
        "damper_velocity_amplitude_m_s".to_string(),
        "port_mass_kg".to_string(),
    ]);
    let mut text = head.join(",");
    text.push('\n');
    for (k, f) in s.frequency_hz.iter().enumerate() {
        let mut row = vec![*f];
        for r in &s.receptance {
            row.push(r.magnitude[k]);
            row.push(r.phase_rad[k].to_degrees());
        }
        if three {
            // C.22 with the force on mass 1: T_31 = |X_3 / X_1|, T_32 = |X_3 / X_2|.
            let m = |i: usize| s.receptance[i].magnitude[k];
            row.push(m(2) / m(0));
            row.push(m(2) / m(1));
        }
        row.push(s.force_transmissibility.magnitude[k]);
        row.push(s.force_transmissibility.phase_rad[k].to_degrees());
        row.push(s.absorber_damping_n_s_m.get(k).copied().unwrap_or(0.0));
        row.push(
            s.damper_velocity_amplitude_m_s
                .get(k)
                .copied()
                .unwrap_or(0.0),
        );
        row.push(s.port_mass_kg.get(k).copied().unwrap_or(f64::NAN));
        if row.iter().any(|v| !v.is_finite()) {
            anyhow::bail!("non-finite FRF value at {f} Hz: {row:?}");
        }
        text.push_str(
            &row.iter()
                .map(|v| format!("{v:.10e}"))
                .collect::<Vec<_>>()
                .join(","),
        );
        text.push('\n');
    }
    write_atomic(path, text.as_bytes())
}

/// Writes `frf.csv` and `summary.json` of `sweep` into `out`, with the system's `mode_shapes`.
pub fn write(
    out: &Path,
    sweep: &FrfSweep,
    f0: f64,
    mode_shapes: Vec<Vec<f64>>,
) -> anyhow::Result<FrfSummary> {
    write_csv(&out.join("frf.csv"), sweep)?;
    let mut s = summary(sweep, f0);
    s.mode_shapes = mode_shapes;
    write_json(&out.join("summary.json"), &s)?;
    Ok(s)
}
