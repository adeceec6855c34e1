//! `UEqn`: the momentum predictor's matrix and what the pressure corrector reads off it
//! (OpenFOAM's `UEqn.A()`, `UEqn.H()`, the Rhie-Chow `flux`).
//!
//! The predictor assembles the momentum equations of [`crate::momentum`] with the current
//! pressure, adds the iteration's inertia (implicit under-relaxation, a pseudo-time term, or
//! both) and solves for the predicted velocity. The corrector then needs `a_P` (for `D = V /
//! a_P` and SIMPLEC's `D^c`), and the share of `a_P` the inertia added, for the Rhie-Chow
//! consistency term that keeps the converged answer independent of relaxation and time step
//! (Majumdar 1988; OpenFOAM's `ddtCorr`).

use crate::field::Field;
use crate::flow::TimeLevels;
use crate::fvmesh::FvMesh;
use crate::matrix::FvVectorMatrix;
use crate::momentum::{self, MomentumInputs};
use crate::pressure::{self, RhieChowInputs};
use crate::settings::PressureCoupling;
use crate::terms::ddt::{ddt, TimeScheme};
use geometry::{R, Z};

/// The inertia added to the momentum equation of one iteration.
#[derive(Debug, Clone, Copy)]
pub enum Inertia<'a> {
    /// Steady SIMPLE(C): implicit under-relaxation by `alpha` (Patankar).
    Relaxed {
        /// Momentum relaxation factor in (0, 1].
        alpha: f64,
    },
    /// Pseudo-transient continuation: an implicit Euler term whose local step makes each cell's
    /// exchange rate `a_P dt / (rho V)` equal `courant` (local time stepping), without relaxation.
    PseudoTime {
        /// Local Courant number, > 0.
        courant: f64,
    },
    /// A time-accurate step of `dt_s` from `levels`, the outer (PIMPLE) iteration relaxed by
    /// `alpha` (1 on the final one, where the relaxation leaves no trace).
    Transient {
        /// Time step, s.
        dt_s: f64,
        /// Backward-difference formula.
        scheme: TimeScheme,
        /// Outer-iteration relaxation in (0, 1].
        alpha: f64,
        /// The old time levels.
        levels: &'a TimeLevels,
    },
}

/// The assembled momentum predictor.
#[derive(Debug, Clone)]
pub struct UEqn {
    /// The equations of (u_z, u_r), with the inertia.
    pub matrix: FvVectorMatrix,
    /// `a_P` of the axial equation before the inertia was added.
    a_steady: Vec<f64>,
    /// `a_P` of the axial equation with the time derivative but before relaxation.
    a_unrelaxed: Vec<f64>,
    /// `rho V / dt` per cell of a time-accurate step (empty otherwise), kg/s per radian.
    time_rate: Vec<f64>,
    /// Per internal face, `-sum_l c_l (phi_l - rho ubar_l . S)` over the old levels l = n, n-1:
    /// the old fluxes' departure from their interpolated velocities (OpenFOAM's `ddtCorr`).
    time_flux: Vec<f64>,
}

impl UEqn {
    /// An empty predictor on `mesh`.
    pub fn new(mesh: &FvMesh) -> UEqn {
        UEqn {
            matrix: FvVectorMatrix::zeros(mesh),
            a_steady: vec![0.0; mesh.n_cells()],
            a_unrelaxed: vec![0.0; mesh.n_cells()],
            time_rate: Vec::new(),
            time_flux: Vec::new(),
        }
    }

    /// Assembles the momentum equations of `inputs` and adds `inertia` about the current velocity
    /// (`rho` in kg/m^3 for a time step's `rho V / dt`).
    pub fn assemble(&mut self, mesh: &FvMesh, inputs: &MomentumInputs, inertia: Inertia, rho: f64) {
        momentum::assemble(mesh, inputs, &mut self.matrix);
        self.a_steady.copy_from_slice(&self.matrix.diag[Z]);
        self.time_rate.clear();
        self.time_flux.clear();
        let u = [&inputs.u[Z].internal[..], &inputs.u[R].internal[..]];
        let m = &mut self.matrix;
        match inertia {
            Inertia::Relaxed { alpha } => {
                self.a_unrelaxed.copy_from_slice(&self.a_steady);
                m.relax(alpha, u);
            }
            Inertia::PseudoTime { courant } => {
                // The pseudo-time level is the iterate itself: its inertia is relaxation's kind.
                let rate: Vec<f64> = self.a_steady.iter().map(|a| a / courant).collect();
                for c in [Z, R] {
                    ddt(
                        &mut m.diag[c],
                        &mut m.source[c],
                        &rate,
                        TimeScheme::Euler,
                        [u[c], u[c]],
                    );
                }
                self.a_unrelaxed.copy_from_slice(&self.a_steady);
            }
            Inertia::Transient {
                dt_s,
                scheme,
                alpha,
                levels,
            } => {
                let g = &mesh.mesh;
                self.time_rate = (0..g.n_cells())
                    .map(|i| rho * g.cell_volume[i] / dt_s)
                    .collect();
                for c in [Z, R] {
                    let old = [&levels.u[0][c][..], &levels.u[1][c][..]];
                    ddt(
                        &mut m.diag[c],
                        &mut m.source[c],
                        &self.time_rate,
                        scheme,
                        old,
                    );
                }
                self.a_unrelaxed.copy_from_slice(&m.diag[Z]);
                m.relax(alpha, u);
                let [_, c1, c2] = scheme.coefficients();
                self.time_flux = (0..mesh.n_internal())
                    .map(|f| {
                        let departure = |l: usize| levels.phi[l][f] - levels.interp[l][f];
                        -c1 * departure(0) - if c2 != 0.0 { c2 * departure(1) } else { 0.0 }
                    })
                    .collect();
            }
        }
    }

    /// `a_P` per cell of the axial equation, with the inertia (the radial one adds the hoop term).
    pub fn a(&self) -> &[f64] {
        &self.matrix.diag[Z]
    }

    /// `H(u)_c = b_c - sum_N a_N u_N,c` per cell and component: what is left of the equation
    /// without its diagonal, so that the equation reads `a_P u_P = H(u)`.
    pub fn h(&self, mesh: &FvMesh, u: &[Field; 2]) -> [Vec<f64>; 2] {
        std::array::from_fn(|c| self.matrix.component(c).h_operator(mesh, &u[c].internal))
    }

    /// `D = V / a_P` per cell, m^3 s/kg.
    pub fn r_a(&self, mesh: &FvMesh) -> Vec<f64> {
        let g = &mesh.mesh;
        (0..g.n_cells())
            .map(|i| g.cell_volume[i] / self.a()[i])
            .collect()
    }

    /// The coefficient of the pressure correction: `D` (SIMPLE) or SIMPLEC's `D^c = V / (a_P -
    /// sum |a_N|)` (Van Doormaal & Raithby 1984), never above `V` over the inertia's share of
    /// `a_P`. The bounded convection keeps `a_P >= sum |a_N|` before the inertia in every cell but
    /// those that pass flow out through a fixed-value face (the outlet end plug): their convective
    /// outflow takes the face value, so it is not on their diagonal, and `a_P - sum |a_N|` may be
    /// near zero or below. The bound keeps the correction's operator SPD there and its step finite.
    pub fn r_at(&self, mesh: &FvMesh, coupling: PressureCoupling) -> Vec<f64> {
        match coupling {
            PressureCoupling::Simple => self.r_a(mesh),
            PressureCoupling::Simplec => {
                let g = &mesh.mesh;
                let off = self.matrix.sum_abs_off_diagonal(mesh);
                let a = self.a();
                (0..g.n_cells())
                    .map(|i| {
                        let denominator = (a[i] - off[i]).max(a[i] - self.a_steady[i]);
                        g.cell_volume[i] / denominator
                    })
                    .collect()
            }
        }
    }

    /// The share of `a_P` that refers to the previous iterate: `1 - a_steady / a_P` for
    /// relaxation and pseudo time (`1 - alpha` when relaxed), `1 - alpha` of a time step: the
    /// weight of the previous flux in the Rhie-Chow consistency term.
    pub fn iterate_share(&self) -> Vec<f64> {
        let reference = if self.time_rate.is_empty() {
            &self.a_steady
        } else {
            &self.a_unrelaxed
        };
        self.a()
            .iter()
            .zip(reference)
            .map(|(a, a0)| 1.0 - a0 / a)
            .collect()
    }

    /// The Rhie-Chow face mass flux of the predicted velocity (see [`pressure::rhie_chow_flux`]),
    /// with the old time levels' consistency term of a time-accurate step.
    pub fn flux(&self, mesh: &FvMesh, x: &FluxInputs) -> Vec<f64> {
        let rau = self.r_a(mesh);
        let inertia = self.iterate_share();
        let mut phi = pressure::rhie_chow_flux(
            mesh,
            &RhieChowInputs {
                rho: x.rho,
                u: x.u,
                p: x.p,
                grad_p: x.grad_p,
                rau: &rau,
                inertia: &inertia,
                previous: x.previous,
                pressure_driven: x.pressure_driven,
            },
        );
        if !self.time_flux.is_empty() {
            let a = self.a();
            for (f, o, n) in mesh.internal_faces() {
                let share = mesh.interpolate(f, self.time_rate[o] / a[o], self.time_rate[n] / a[n]);
                phi[f] += share * self.time_flux[f];
            }
        }
        phi
    }
}

/// What the Rhie-Chow flux reads besides the matrix.
pub struct FluxInputs<'a> {
    /// Density, kg/m^3.
    pub rho: f64,
    /// Predicted velocity.
    pub u: &'a [Field; 2],
    /// Pressure the predictor used.
    pub p: &'a Field,
    /// Its cell gradient, Pa/m.
    pub grad_p: &'a [[f64; 2]],
    /// The previous corrected flux and its interpolated-velocity part.
    pub previous: Option<(&'a [f64], &'a [f64])>,
    /// Per boundary face: true when the flux floats with a fixed pressure.
    pub pressure_driven: &'a [bool],
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::Condition;
    use crate::settings::ConvectionScheme;
    use geometry::{Mesh, MeshControls, Outline};

    fn pipe() -> FvMesh {
        let o = Outline::pipe(0.02, 0.1).unwrap();
        FvMesh::new(Mesh::build(&o, &MeshControls::default()).unwrap())
    }

    fn equation(mesh: &FvMesh, inertia: Inertia<'_>) -> (UEqn, [Field; 2]) {
        let g = &mesh.mesh;
        let nb = g.n_faces() - g.n_internal();
        let mut u = [
            Field::new(mesh, 0.0, vec![Condition::FixedValue(0.3); nb]),
            Field::new(mesh, 0.0, vec![Condition::ZeroGradient; nb]),
        ];
        for (i, x) in g.cell_centre.iter().enumerate() {
            u[Z].internal[i] = 1.0 + 20.0 * x[Z] * x[R];
            u[R].internal[i] = 5.0 * x[R] * x[Z];
        }
        u[Z].update_boundary(mesh);
        u[R].update_boundary(mesh);
        let grad_u = [
            crate::gradient::green_gauss(mesh, &u[Z]),
            crate::gradient::green_gauss(mesh, &u[R]),
        ];
        // Internal fluxes that do not balance; none through the fixed-value boundary faces (where
        // an outflow takes the boundary's value, not the cell's, and no scheme keeps a_P dominant).
        let phi: Vec<f64> = (0..g.n_faces())
            .map(|f| {
                if f < g.n_internal() {
                    1e-3 * ((f % 7) as f64 - 3.0)
                } else {
                    0.0
                }
            })
            .collect();
        let grad_p = vec![[-3.0, 0.5]; g.n_cells()];
        let mu_face = vec![1e-3; g.n_faces()];
        let mu_cell = vec![1e-3; g.n_cells()];
        let inputs = MomentumInputs {
            phi: &phi,
            u: &u,
            grad_u: [&grad_u[Z], &grad_u[R]],
            grad_p: &grad_p,
            mu_face: &mu_face,
            mu_cell: &mu_cell,
            scheme: ConvectionScheme::Upwind,
        };
        let mut e = UEqn::new(mesh);
        e.assemble(mesh, &inputs, inertia, 1000.0);
        (e, u)
    }

    #[test]
    fn the_equation_reads_a_u_equals_h() {
        // For any velocity the row identity a_P u_P + sum a_N u_N - b = a_P u_P - H holds: H is the
        // matrix's own off-diagonal remainder, checked against the matrix-vector product.
        let mesh = pipe();
        let (e, u) = equation(&mesh, Inertia::Relaxed { alpha: 0.7 });
        let h = e.h(&mesh, &u);
        for c in [Z, R] {
            let mut au = vec![0.0; mesh.n_cells()];
            e.matrix
                .component(c)
                .multiply(&mesh, &u[c].internal, &mut au);
            for i in 0..mesh.n_cells() {
                let residual = au[i] - e.matrix.source[c][i];
                let from_h = e.matrix.diag[c][i] * u[c].internal[i] - h[c][i];
                assert!((residual - from_h).abs() <= 1e-12 * (1.0 + residual.abs()));
            }
        }
    }

    #[test]
    fn relaxation_and_pseudo_time_leave_the_iterate_a_fixed_point() {
        // Both kinds of inertia are zero at the iterate itself: the residual `A u - b` of the
        // relaxed and of the pseudo-time equation equals the plain equation's (alpha = 1), and
        // their inertia shares are 1 - alpha and 1 / (1 + Co).
        let mesh = pipe();
        let (plain, u) = equation(&mesh, Inertia::Relaxed { alpha: 1.0 });
        let (relaxed, _) = equation(&mesh, Inertia::Relaxed { alpha: 0.6 });
        let (pseudo, _) = equation(&mesh, Inertia::PseudoTime { courant: 4.0 });
        let n = mesh.n_cells();
        let residual = |e: &UEqn, c: usize| {
            let mut au = vec![0.0; n];
            e.matrix
                .component(c)
                .multiply(&mesh, &u[c].internal, &mut au);
            (0..n)
                .map(|i| au[i] - e.matrix.source[c][i])
                .collect::<Vec<_>>()
        };
        for c in [Z, R] {
            let r0 = residual(&plain, c);
            for e in [&relaxed, &pseudo] {
                for (a, b) in residual(e, c).iter().zip(&r0) {
                    assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} against {b}");
                }
            }
        }
        assert!(relaxed
            .iterate_share()
            .iter()
            .all(|s| (s - 0.4).abs() < 1e-12));
        assert!(pseudo
            .iterate_share()
            .iter()
            .all(|s| (s - 0.2).abs() < 1e-12));
        // SIMPLEC's denominator is positive in every cell, on fluxes that do not balance.
        for e in [&relaxed, &pseudo] {
            assert!(e
                .r_at(&mesh, PressureCoupling::Simplec)
                .iter()
                .all(|d| d.is_finite() && *d > 0.0));
        }
    }
}
