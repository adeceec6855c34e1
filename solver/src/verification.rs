//! Solution verification on three systematically refined meshes: observed order, Richardson
//! extrapolation and the grid-convergence index (GCI), as in Celik, Ghia, Roache, Freitas,
//! Coleman & Raad, "Procedure for estimation and reporting of uncertainty due to discretization
//! in CFD applications", J. Fluids Eng. 130 (2008) 078001 (the ASME V&V 20 procedure).

use serde::Serialize;

/// Safety factor of the GCI for a three-mesh study (Roache; Celik et al. 2008, eq. 7).
pub const SAFETY_FACTOR: f64 = 1.25;

/// How a quantity behaves from the coarse to the fine mesh, from `R = eps21 / eps32`
/// (Celik et al. 2008, after eq. 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Convergence {
    /// 0 <= R < 1: the change shrinks and keeps its sign.
    Monotone,
    /// -1 < R < 0: the change flips sign between the pairs of meshes and shrinks.
    Oscillatory,
    /// |R| >= 1: the change does not shrink (growing oscillations included, Stern et al. 2001);
    /// no order and no error band can be given.
    Divergent,
}

/// The verification of one quantity on three meshes.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Verification {
    /// The values on the coarse, medium and fine meshes.
    pub values: [f64; 3],
    /// Observed order of accuracy `p`; `None` when it does not exist (divergent, or no change).
    pub observed_order: Option<f64>,
    /// Richardson extrapolation `phi_ext^21` from the two finest meshes.
    pub extrapolated: Option<f64>,
    /// Approximate relative error between the two finest meshes, `|phi1 - phi2| / |phi1|`.
    pub relative_change: f64,
    /// Grid-convergence index of the fine mesh as a fraction (0.012 for 1.2 %).
    pub gci_fine: Option<f64>,
    /// Monotone, oscillatory or divergent.
    pub convergence: Convergence,
}

/// Representative refinement ratio `h_coarse / h_fine` of two 2D meshes of `n_coarse` and
/// `n_fine` cells over the same area: `(N_fine / N_coarse)^(1/2)` (Celik et al. 2008, eq. 1).
pub fn refinement_ratio_2d(n_coarse: usize, n_fine: usize) -> f64 {
    (n_fine as f64 / n_coarse as f64).sqrt()
}

/// Fixed-point iterations of the observed order: the map contracts fast for any ratio of at least 1.3.
const ORDER_ITERATIONS: usize = 200;

/// Verifies one quantity from its `values` on the coarse, medium and fine meshes (phi3, phi2,
/// phi1 in Celik's numbering) and the refinement ratios `r21` (medium to fine) and `r32` (coarse
/// to medium), each > 1.
pub fn verify(values: [f64; 3], r21: f64, r32: f64) -> Verification {
    let [phi3, phi2, phi1] = values;
    let (e32, e21) = (phi3 - phi2, phi2 - phi1);
    let relative_change = if phi1 != 0.0 {
        ((phi1 - phi2) / phi1).abs()
    } else {
        (phi1 - phi2).abs()
    };
    let none = |convergence| Verification {
        values,
        observed_order: None,
        extrapolated: None,
        relative_change,
        gci_fine: None,
        convergence,
    };
    if e21 == 0.0 {
        // No change between the two finest meshes: converged to round-off, no error band needed.
        return Verification {
            extrapolated: Some(phi1),
            gci_fine: Some(0.0),
            ..none(Convergence::Monotone)
        };
    }
    let ratio = e21 / e32;
    if e32 == 0.0 || ratio.abs() >= 1.0 {
        return none(Convergence::Divergent);
    }
    let convergence = if ratio < 0.0 {
        Convergence::Oscillatory
    } else {
        Convergence::Monotone
    };
    // Celik et al. 2008 eqs. 3a-3c: p = |ln|e32/e21| + q(p)| / ln r21, q = ln((r21^p - s)/(r32^p - s)).
    let s = (e32 / e21).signum();
    let log_ratio = (e32 / e21).abs().ln();
    let mut p = log_ratio.abs() / r21.ln();
    for _ in 0..ORDER_ITERATIONS {
        let q = ((r21.powf(p) - s) / (r32.powf(p) - s)).ln();
        let next = (log_ratio + q).abs() / r21.ln();
        if !next.is_finite() {
            return none(Convergence::Divergent);
        }
        let done = (next - p).abs() < 1e-12 * p.max(1.0);
        p = next;
        if done {
            break;
        }
    }
    let rp = r21.powf(p);
    let extrapolated = (rp * phi1 - phi2) / (rp - 1.0);
    Verification {
        values,
        observed_order: Some(p),
        extrapolated: Some(extrapolated),
        relative_change,
        gci_fine: Some(SAFETY_FACTOR * relative_change / (rp - 1.0)),
        convergence,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_the_worked_example_of_celik_et_al_2008() {
        // Table 1, column phi = dimensionless reattachment length: N 18000 / 8000 / 4500,
        // r21 = 1.5, r32 = 1.333, phi 6.063 / 5.972 / 5.863 -> p 1.53, phi_ext 6.1685,
        // e_a21 1.5 %, GCI_fine21 2.2 %.
        let (r21, r32) = (
            refinement_ratio_2d(8000, 18000),
            refinement_ratio_2d(4500, 8000),
        );
        assert!((r21 - 1.5).abs() < 1e-12 && (r32 - 4.0 / 3.0).abs() < 1e-12);
        let v = verify([5.863, 5.972, 6.063], r21, r32);
        assert_eq!(v.convergence, Convergence::Monotone);
        assert!((v.observed_order.unwrap() - 1.53).abs() < 0.005, "{v:?}");
        assert!((v.extrapolated.unwrap() - 6.1685).abs() < 0.0005, "{v:?}");
        assert!((v.relative_change - 0.015).abs() < 0.0005, "{v:?}");
        assert!((v.gci_fine.unwrap() - 0.022).abs() < 0.0005, "{v:?}");
    }

    #[test]
    fn a_second_order_sequence_gives_order_two_and_its_limit() {
        // phi(h) = 1 + h^2 on h = 1, 1/1.5, 1/2.25: exact order 2, limit 1.
        let h = [1.0, 1.0 / 1.5, 1.0 / 2.25];
        let v = verify(h.map(|h: f64| 1.0 + h * h), 1.5, 1.5);
        assert!((v.observed_order.unwrap() - 2.0).abs() < 1e-9, "{v:?}");
        assert!((v.extrapolated.unwrap() - 1.0).abs() < 1e-9, "{v:?}");
        // The fine mesh's true relative error is 0.1975 / 1.1975; the GCI bounds it by Fs.
        let error = (1.0 + h[2] * h[2] - 1.0) / (1.0 + h[2] * h[2]);
        assert!(
            (v.gci_fine.unwrap() - SAFETY_FACTOR * error).abs() < 1e-9,
            "{v:?}"
        );
    }

    #[test]
    fn oscillating_and_growing_changes_are_named() {
        assert_eq!(
            verify([1.0, 1.2, 1.1], 1.5, 1.5).convergence,
            Convergence::Oscillatory
        );
        for growing in [[1.0, 1.1, 1.3], [1.0, 1.01, 0.9]] {
            let d = verify(growing, 1.5, 1.5);
            assert_eq!(d.convergence, Convergence::Divergent, "{growing:?}");
            assert_eq!(d.gci_fine, None);
        }
    }
}
