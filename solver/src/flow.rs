//! The flow state a solve carries from iteration to iteration (or time step to time step), and
//! the residuals of one iteration.

use crate::field::Field;

/// The flow state: velocity, pressure and face mass fluxes.
#[derive(Debug, Clone)]
pub struct Flow {
    /// Velocity components (u_z, u_r), m/s.
    pub u: [Field; 2],
    /// Static pressure (kinematic pressure times density), Pa.
    pub p: Field,
    /// Face mass flux, kg/s per radian, out of the owner.
    pub phi: Vec<f64>,
    /// Turbulence kinetic energy (m^2/s^2) after a turbulent solve. The momentum equation carries
    /// the isotropic Reynolds stress `2/3 rho k` inside `p` (as OpenFOAM's kinematic pressure
    /// does), so the mean static pressure is `p - 2/3 rho k`; see [`Flow::static_pressure_offset`].
    pub k: Option<Field>,
}

impl Flow {
    /// `2/3 rho k` on boundary face `b` (index `f - n_internal`), Pa; 0 in laminar flow.
    pub fn static_pressure_offset(&self, rho: f64, b: usize) -> f64 {
        self.k
            .as_ref()
            .map_or(0.0, |k| 2.0 / 3.0 * rho * k.boundary[b])
    }

    /// Copies `k` into `self.k`, reusing its buffers after the first call.
    pub fn sync_k(&mut self, k: &Field) {
        match &mut self.k {
            Some(own) if own.internal.len() == k.internal.len() => {
                own.internal.copy_from_slice(&k.internal);
                own.boundary.copy_from_slice(&k.boundary);
            }
            _ => self.k = Some(k.clone()),
        }
    }

    /// `2/3 rho k` in cell `c`, Pa; 0 in laminar flow.
    pub fn static_pressure_offset_cell(&self, rho: f64, c: usize) -> f64 {
        self.k
            .as_ref()
            .map_or(0.0, |k| 2.0 / 3.0 * rho * k.internal[c])
    }
}

/// Normalised residuals of one outer iteration.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Residuals {
    /// Outer iteration, from 1.
    pub iteration: usize,
    /// Axial momentum.
    pub u_z: f64,
    /// Radial momentum.
    pub u_r: f64,
    /// Continuity: sum of cell mass imbalances of the predicted fluxes over the inlet mass flux.
    pub continuity: f64,
    /// The turbulence model's equations, in its order (k-epsilon: k, epsilon; none in laminar
    /// flow).
    pub turbulence: Vec<f64>,
}

impl std::fmt::Display for Residuals {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "u_z {:.2e}, u_r {:.2e}, continuity {:.2e}",
            self.u_z, self.u_r, self.continuity
        )?;
        for (i, r) in self.turbulence.iter().enumerate() {
            let sep = if i == 0 { ", turbulence" } else { " /" };
            write!(f, "{sep} {r:.2e}")?;
        }
        Ok(())
    }
}

impl Residuals {
    /// The largest residual.
    pub fn max(&self) -> f64 {
        self.transport().max(self.continuity)
    }

    /// The largest residual but continuity's (momentum and turbulence).
    pub fn transport(&self) -> f64 {
        self.turbulence
            .iter()
            .fold(self.u_z.max(self.u_r), |m, &r| m.max(r))
    }
}

/// The old time levels a time-accurate step reads: index 0 is level n, index 1 level n-1 (equal
/// to level n on the first step, which the backward scheme then takes as implicit Euler would not:
/// the first step is made with Euler).
#[derive(Debug, Clone)]
pub struct TimeLevels {
    /// Cell velocity per level and component (u_z, u_r), m/s.
    pub u: [[Vec<f64>; 2]; 2],
    /// Face mass flux per level, kg/s per radian.
    pub phi: [Vec<f64>; 2],
    /// `rho ubar_f . S_f` of the level's velocity per internal face, kg/s per radian.
    pub interp: [Vec<f64>; 2],
    /// Per level, the cell values of each of the turbulence model's fields in turbulent flow.
    pub turbulence: Option<[Vec<Vec<f64>>; 2]>,
}
