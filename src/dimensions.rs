//! Dimensions a unit slip gives: a case written in millimetres (a 160 m sleeve) meshes and
//! solves without complaint, so a case whose sizes or port Reynolds number lie far outside what
//! portdamp is validated for is refused, naming the likely slip, unless `--accept-dimensions`.

use crate::case::{bad, CaseError};
use std::sync::atomic::{AtomicBool, Ordering};

/// Diameters validated on span the FDA nozzle's 4 mm throat (FDA benchmark, Hariharan et al.
/// 2011) to the 0.2 m reservoir of `cases/thin-orifice.toml`; far outside is a factor 10 beyond.
pub const DIAMETER_RANGE_M: [f64; 2] = [4e-4, 2.0];

/// The longest validated domain is the 0.4 m pipe of `cases/pipe-laminar.toml`; 25 times it.
pub const AXIAL_LENGTH_MAX_M: f64 = 10.0;

/// Reservoir gaps validated on reach 0.3 D (the designer battery's deepest) and the orifice's
/// 0.25 D; a gap of more than 10 D is a reservoir, not a gap, or a slip.
pub const GAP_MAX_RESERVOIR_DIAMETERS: f64 = 10.0;

/// Port Reynolds numbers validated on reach about 1.2e5 (the seed ports at 0.1 m/s, the
/// battery's 1e5); 100 times beyond is far outside every RANS check the project holds.
pub const PORT_REYNOLDS_MAX: f64 = 1e7;

/// Set once from the command line (`--accept-dimensions`) before any case is read.
static ACCEPT: AtomicBool = AtomicBool::new(false);

/// Solve implausible dimensions as given (`--accept-dimensions`).
pub fn accept_implausible(accept: bool) {
    ACCEPT.store(accept, Ordering::Relaxed);
}

/// The sizes a case gives, by key.
pub struct Sizes<'a> {
    /// Every diameter.
    pub diameters_m: &'a [(&'a str, f64)],
    /// Every axial length, the gaps among them.
    pub lengths_m: &'a [(&'a str, f64)],
    /// The reservoir gaps (also in `lengths_m`).
    pub gaps_m: &'a [(&'a str, f64)],
    /// Reservoir (or pipe) diameter, when given.
    pub reservoir_diameter_m: Option<f64>,
}

/// The port flow of a case at its fastest velocity.
pub struct PortFlow<'a> {
    /// The key and |value| of the largest reservoir velocity, m/s.
    pub velocity: (&'a str, f64),
    /// Reservoir (or pipe) diameter.
    pub reservoir_diameter_m: f64,
    /// Narrowest bore diameter.
    pub port_diameter_m: f64,
    /// Density.
    pub density_kg_m3: f64,
    /// Dynamic viscosity.
    pub viscosity_pa_s: f64,
}

const ACCEPT_HINT: &str = "give --accept-dimensions to solve it as it is";

/// "; if it is in millimetres, write ..." for a value a millimetre slip may have given.
fn millimetres(v: f64) -> String {
    if v > 1.0 {
        format!("; if it is in millimetres, write {:?} m", v / 1000.0)
    } else {
        String::new()
    }
}

/// Refuses `dims` where a size lies far outside the validated range, unless
/// [`accept_implausible`] was set. Run before the geometry's own checks, so that a slip in one
/// key is named as a slip and not as a bore wider than its sleeve.
pub fn check_sizes(dims: &Sizes) -> Result<(), CaseError> {
    if ACCEPT.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mm = millimetres;
    let [lo, hi] = DIAMETER_RANGE_M;
    for &(key, d) in dims.diameters_m {
        if !(lo..=hi).contains(&d) {
            return Err(bad(
                key,
                d,
                &format!(
                    "a diameter of {d} m is far outside the {} mm to {hi} m portdamp is validated \
                     for{}; {ACCEPT_HINT}",
                    lo * 1e3,
                    mm(d)
                ),
            ));
        }
    }
    for &(key, l) in dims.lengths_m {
        if l > AXIAL_LENGTH_MAX_M {
            return Err(bad(
                key,
                l,
                &format!(
                    "a length of {l} m is far beyond the {AXIAL_LENGTH_MAX_M} m portdamp is \
                     validated for{}; {ACCEPT_HINT}",
                    mm(l)
                ),
            ));
        }
    }
    let big_d = dims.reservoir_diameter_m.filter(|d| *d > 0.0);
    for (&(key, gap), big_d) in dims.gaps_m.iter().filter_map(|g| big_d.map(|d| (g, d))) {
        let depth = gap / big_d;
        if depth > GAP_MAX_RESERVOIR_DIAMETERS {
            return Err(bad(
                key,
                gap,
                &format!(
                    "a reservoir gap of {depth:.1} reservoir diameters is far beyond the \
                     {GAP_MAX_RESERVOIR_DIAMETERS} portdamp is validated for{}; {ACCEPT_HINT}",
                    mm(gap)
                ),
            ));
        }
    }
    Ok(())
}

/// Refuses a port Reynolds number far above the validated range, unless
/// [`accept_implausible`] was set.
pub fn check_port_flow(flow: &PortFlow) -> Result<(), CaseError> {
    if ACCEPT.load(Ordering::Relaxed) {
        return Ok(());
    }
    let (key, v) = flow.velocity;
    let port_velocity = v * (flow.reservoir_diameter_m / flow.port_diameter_m).powi(2);
    let re = flow.density_kg_m3 * port_velocity * flow.port_diameter_m / flow.viscosity_pa_s;
    if re > PORT_REYNOLDS_MAX {
        return Err(bad(
            key,
            v,
            &format!(
                "the port Reynolds number rho U_port d / mu = {re:.3e} is far above the \
                 {PORT_REYNOLDS_MAX:e} portdamp is validated for (a velocity in mm/s, a length \
                 in mm or a viscosity in mPa s?); {ACCEPT_HINT}"
            ),
        ));
    }
    Ok(())
}
