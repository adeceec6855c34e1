//! SIMPLEC (Van Doormaal & Raithby 1984), the segregated predictor-corrector of OpenFOAM's
//! simpleFoam and, with a time step's inertia, of its pimpleFoam: the momentum predictor
//! (`UEqn.H`), the pressure corrector with Rhie-Chow fluxes (`pEqn.H`), then the turbulence
//! model's correction. `coupling = "SIMPLE"` keeps the steps and takes Patankar's `D = V / a_P`
//! with a relaxed pressure instead.

use super::{OuterStep, PressureVelocity};
use crate::error::SolverError;
use crate::flow::{Flow, Residuals};
use crate::simple::{finite, SimpleSolver};
use crate::turbulence::TurbulenceTime;
use crate::u_eqn::Inertia;

/// The segregated SIMPLE-family outer iteration.
#[derive(Debug, Clone, Copy, Default)]
pub struct Simplec;

impl PressureVelocity for Simplec {
    fn name(&self) -> &'static str {
        "SIMPLEC"
    }

    fn outer_iteration(
        &self,
        solver: &mut SimpleSolver,
        flow: &mut Flow,
        step: &OuterStep,
    ) -> Result<Residuals, SolverError> {
        let iteration = step.iteration;
        let [u_z, u_r] = solver.momentum_predictor(flow, iteration, step.inertia)?;
        let continuity = solver.pressure_corrector(flow, iteration)?;
        if !step.turbulence {
            // The next predictor takes the gradients of this iteration's velocity.
            solver.grad_u = None;
            let equations = solver
                .turbulence
                .as_ref()
                .map_or(0, |m| m.equations().len());
            return finite(flow, iteration).map(|_| Residuals {
                iteration,
                u_z,
                u_r,
                continuity,
                turbulence: vec![0.0; equations],
            });
        }
        // A time step's rho V / dt, for the turbulence fields as for the momentum (steady: none).
        let rate: Vec<f64> = match step.inertia {
            Inertia::Transient { dt_s, levels, .. } if levels.turbulence.is_some() => {
                let rho = solver.fluid.density_kg_m3;
                let volume = &solver.mesh.mesh.cell_volume;
                volume.iter().map(|v| rho * v / dt_s).collect()
            }
            _ => Vec::new(),
        };
        // Per transported field, its levels n and n-1.
        let old: Vec<[&[f64]; 2]> = match step.inertia {
            Inertia::Transient { levels, .. } => {
                levels.turbulence.as_ref().map_or(Vec::new(), |t| {
                    t[0].iter()
                        .zip(&t[1])
                        .map(|(n, n1)| [&n[..], &n1[..]])
                        .collect()
                })
            }
            _ => Vec::new(),
        };
        let time = match step.inertia {
            Inertia::Transient { scheme, levels, .. } if levels.turbulence.is_some() => {
                Some(TurbulenceTime {
                    rate: &rate,
                    scheme,
                    old: &old,
                })
            }
            _ => None,
        };
        let turbulence = solver.correct_turbulence(flow, iteration, step.relax_turbulence, time)?;
        finite(flow, iteration)?;
        Ok(Residuals {
            iteration,
            u_z,
            u_r,
            continuity,
            turbulence,
        })
    }
}
