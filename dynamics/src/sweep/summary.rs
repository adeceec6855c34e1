//! Post-processing of a sweep: natural and isolation frequencies (fixed points with a measured
//! spring), the notch and its floor, resonance peaks, and table-range warnings.

use std::f64::consts::PI;

use super::result::{FrfSweep, Notch, NotchFloor, OutsideTable, Peak, SweepWarning};
use super::SweepOptions;
use crate::absorber::AbsorberSystem;
use crate::error::DynamicsError;
use crate::interp::TableRange;
use crate::modal::{frequency_fixed_point, isolation_frequency_hz, normal_modes};
use crate::model::C64;

/// Natural and isolation frequencies, notch, peaks and range warnings.
pub(super) fn summarise(
    system: &AbsorberSystem,
    options: &SweepOptions,
    out: &mut FrfSweep,
) -> Result<(), DynamicsError> {
    let element = system.system().absorber_element();
    let nominal = normal_modes(&system.model()?)?.frequency_hz;
    let mu = system.lever().coupling_kg();
    match options.spring {
        None => {
            out.natural_frequencies_hz = nominal;
            match system.isolation_frequency_hz() {
                Ok(fa) => out.isolation_frequency_hz = Some(fa),
                Err(e) => out.warnings.push(SweepWarning::NoIsolationFrequency {
                    message: e.to_string(),
                }),
            }
        }
        Some(spring) => {
            let with_k = |f: f64| {
                let k = C64::new(spring.at(f).stiffness_n_m, 0.0);
                system.clone().with_complex_stiffness(element, k)
            };
            for (mode, &start) in nominal.iter().enumerate() {
                let (f, ok) = frequency_fixed_point(start, |f| {
                    Ok(normal_modes(&with_k(f)?.model()?)?.frequency_hz[mode])
                })?;
                out.natural_frequencies_hz.push(f);
                if !ok {
                    out.warnings.push(SweepWarning::FixedPointNotConverged {
                        what: format!("natural frequency {mode}"),
                    });
                }
            }
            let start =
                spring.at(0.5 * (spring.frequency_range_hz().0 + spring.frequency_range_hz().1));
            match isolation_frequency_hz(start.stiffness_n_m, mu) {
                Err(e) => out.warnings.push(SweepWarning::NoIsolationFrequency {
                    message: e.to_string(),
                }),
                Ok(f_start) => {
                    let (fa, ok) = frequency_fixed_point(f_start, |f| {
                        isolation_frequency_hz(spring.at(f).stiffness_n_m, mu)
                    })?;
                    out.isolation_frequency_hz = Some(fa);
                    if !ok {
                        out.warnings.push(SweepWarning::FixedPointNotConverged {
                            what: "isolation frequency".to_string(),
                        });
                    }
                }
            }
        }
    }
    out.notch = find_notch(out);
    out.peaks = find_peaks(out);
    if let Some(spring) = options.spring {
        let (lo, hi) = spring.frequency_range_hz();
        out.spring_table_range_hz = Some((lo, hi));
        let outside = |f: f64| !(lo..=hi).contains(&f);
        let mut flag = |what: &str, f: Option<f64>| {
            let hit = f.filter(|&f| outside(f));
            if let Some(f) = hit {
                out.warnings.push(SweepWarning::ExtrapolatedSpring {
                    what: what.to_string(),
                    frequency_hz: f,
                    table_range_hz: (lo, hi),
                });
            }
            hit.is_some()
        };
        let fa = out.isolation_frequency_hz;
        let notch = out.notch.map(|n| n.frequency_hz);
        out.isolation_on_extrapolated_spring = flag("isolation frequency", fa);
        out.notch_on_extrapolated_spring = flag("notch", notch);
    }
    if let (Some(&a), Some(&b)) = (out.frequency_hz.first(), out.frequency_hz.last()) {
        if let Some(fa) = out
            .isolation_frequency_hz
            .filter(|fa| !(a..=b).contains(fa))
        {
            out.warnings.push(SweepWarning::IsolationOutsideRange {
                isolation_hz: fa,
                range_hz: (a, b),
            });
        }
        if out.notch.is_none() {
            out.warnings
                .push(SweepWarning::NoNotch { range_hz: (a, b) });
        }
    }
    range_warnings(options, out);
    Ok(())
}

fn find_notch(out: &FrfSweep) -> Option<Notch> {
    let t = &out.force_transmissibility.magnitude;
    let minima: Vec<usize> = (1..t.len().saturating_sub(1))
        .filter(|&i| t[i] < t[i - 1] && t[i] <= t[i + 1])
        .collect();
    let f = &out.frequency_hz;
    let index = match out.isolation_frequency_hz {
        Some(fa) => minima
            .iter()
            .copied()
            .min_by(|&a, &b| (f[a] - fa).abs().total_cmp(&(f[b] - fa).abs())),
        None => minima
            .iter()
            .copied()
            .min_by(|&a, &b| t[a].total_cmp(&t[b])),
    }?;
    let spring_loss_n_m = out.absorber_stiffness_n_m[index] * out.absorber_loss_factor[index];
    let damper_loss_n_m = 2.0 * PI * f[index] * out.absorber_damping_n_s_m[index];
    Some(Notch {
        index,
        frequency_hz: f[index],
        force_transmissibility: t[index],
        receptance_11_m_n: out.receptance[0].magnitude[index],
        spring_loss_n_m,
        damper_loss_n_m,
        floor: if spring_loss_n_m > damper_loss_n_m {
            NotchFloor::Spring
        } else {
            NotchFloor::Damper
        },
    })
}

fn find_peaks(out: &FrfSweep) -> Vec<Peak> {
    let mut peaks = Vec::new();
    for (dof, curve) in out.receptance.iter().enumerate() {
        let a = &curve.magnitude;
        for i in 1..a.len().saturating_sub(1) {
            if a[i] > a[i - 1] && a[i] >= a[i + 1] {
                peaks.push(Peak {
                    dof,
                    frequency_hz: out.frequency_hz[i],
                    magnitude_m_n: a[i],
                });
            }
        }
    }
    peaks
}

fn range_warnings(options: &SweepOptions, out: &mut FrfSweep) {
    let outside = |flags: &[TableRange]| -> Vec<usize> {
        (0..flags.len())
            .filter(|&i| flags[i].is_outside())
            .collect()
    };
    let f = &out.frequency_hz;
    let spring = outside(&out.spring_range);
    if let (Some(&a), Some(&b)) = (spring.first(), spring.last()) {
        out.warnings.push(SweepWarning::SpringOutOfRange {
            points: spring.len(),
            first_hz: f[a],
            last_hz: f[b],
        });
    }
    let damper = outside(&out.damper_range);
    if let (Some(&a), Some(&b), Some(d)) = (damper.first(), damper.last(), options.damper) {
        let (v, flags) = (&out.damper_velocity_amplitude_m_s, &out.damper_range);
        let on = |range: TableRange| damper.iter().copied().filter(move |&i| flags[i] == range);
        let at = |i: usize, end: f64| OutsideTable {
            amplitude_m_s: v[i],
            frequency_hz: f[i],
            table_end_m_s: end,
        };
        // The furthest outside on each side, against the table's end at its own frequency.
        let below = on(TableRange::Below)
            .min_by(|&i, &j| v[i].total_cmp(&v[j]))
            .map(|i| at(i, d.speed_range_m_s(f[i]).0));
        let above = on(TableRange::Above)
            .max_by(|&i, &j| v[i].total_cmp(&v[j]))
            .map(|i| at(i, d.speed_range_m_s(f[i]).1));
        let (first_hz, last_hz) = (f[a], f[b]);
        out.warnings.push(SweepWarning::DamperVelocityOutOfRange {
            points: damper.len(),
            first_hz,
            last_hz,
            below,
            above,
            table_range_m_s: d.speed_range_m_s(last_hz),
            range_moves: d.speed_range_m_s(first_hz) != d.speed_range_m_s(last_hz),
        });
    }
}
