//! Textbook loss coefficients of the fittings a port is made of, each on the velocity of its
//! small end: Rennels & Hudson (*Pipe Flow*, 2012, chapters 10-11) for contractions and
//! diffusers, Borda-Carnot for a sudden expansion. They are what a designer adds up by hand, and
//! what the loss budget sets beside each region of a solved port.

/// Rennels (2012) sharp-edged contraction loss on the small-pipe velocity, `beta = d / D`:
/// `K = 0.0696 (1 - beta^5) lambda^2 + (lambda - 1)^2`,
/// `lambda = 1 + 0.622 (1 - 0.215 beta^2 - 0.785 beta^5)`.
pub fn rennels_contraction(beta: f64) -> f64 {
    bevelled_contraction(beta, 0.0, 180.0)
}

/// Rennels (2012) bevelled contraction on the small-pipe velocity: `beta = d / D`, a straight
/// bevel taking the fraction `c_b` in [0, 1] of the radial step `(D - d) / 2` at the included
/// angle `angle_deg` (a full cone has `c_b = 1`, a square edge `c_b = 0`):
/// `K = 0.0696 [1 + C_B (sin(a/2) - 1)] (1 - beta^5) lambda^2 + (lambda - 1)^2`,
/// `lambda = 1 + 0.622 [1 + C_B ((a/180)^0.8 - 1)] (1 - 0.215 beta^2 - 0.785 beta^5)`.
pub fn bevelled_contraction(beta: f64, c_b: f64, angle_deg: f64) -> f64 {
    let half = 0.5 * angle_deg.to_radians();
    let lambda = 1.0
        + 0.622
            * (1.0 + c_b * ((angle_deg / 180.0).powf(0.8) - 1.0))
            * (1.0 - 0.215 * beta.powi(2) - 0.785 * beta.powi(5));
    0.0696 * (1.0 + c_b * (half.sin() - 1.0)) * (1.0 - beta.powi(5)) * lambda * lambda
        + (lambda - 1.0).powi(2)
}

/// Rennels (2012, eqs. 11.1-11.5) conical diffuser loss on the small-pipe velocity: `beta = d / D`,
/// included angle `angle_deg` in (0, 180], Darcy friction factor `f` of the small pipe. It holds
/// the whole loss from the small pipe to developed flow in the large one.
pub fn conical_diffuser(beta: f64, angle_deg: f64, f: f64) -> f64 {
    let half = 0.5 * angle_deg.to_radians();
    let b2 = beta * beta;
    let b4 = b2 * b2;
    let expansion = (1.0 - b2).powi(2);
    let friction = f * (1.0 - b4) / (8.0 * half.sin());
    if angle_deg <= 20.0 {
        8.30 * half.tan().powf(1.75) * expansion + friction
    } else if angle_deg <= 60.0 {
        let base = 1.366
            * (2.0 * std::f64::consts::PI * (angle_deg - 15.0) / 180.0)
                .sin()
                .sqrt()
            - 0.170;
        let small = if beta < 0.5 {
            3.28 * (0.0625 - b4) * ((angle_deg - 20.0) / 40.0).sqrt()
        } else {
            0.0
        };
        (base - small) * expansion + friction
    } else {
        let wide = ((angle_deg - 60.0) / 120.0).sqrt();
        let k = if beta < 0.5 {
            1.205 - 3.28 * (0.0625 - b4) - 12.8 * b4 * b2 * wide
        } else {
            1.205 - 0.20 * wide
        };
        k * expansion
    }
}

/// Borda-Carnot sudden-expansion loss on the small-pipe velocity, `sigma = (d / D)^2`.
pub fn borda_carnot(sigma: f64) -> f64 {
    (1.0 - sigma).powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wall_estimate::colebrook_smooth;

    #[test]
    fn rennels_gives_the_textbook_half_for_a_large_area_ratio() {
        // beta -> 0 (a pipe entrance from a large reservoir): 0.0696 * 1.622^2 + 0.622^2 = 0.570.
        assert!((rennels_contraction(0.0) - 0.5700).abs() < 1e-3);
    }

    #[test]
    fn the_bevelled_contraction_is_the_published_value_and_square_at_no_bevel() {
        // fluids (C. Bell), contraction_beveled(Di1=0.5, Di2=0.1, l=0.07, angle=120) = 0.40946469:
        // C_B = l/d 2 beta tan(a/2) / (1 - beta).
        let (beta, angle) = (0.2, 120.0f64);
        let c_b = 0.7 * 2.0 * beta * (0.5 * angle.to_radians()).tan() / (1.0 - beta);
        assert!((bevelled_contraction(beta, c_b, angle) - 0.409_464_694).abs() < 1e-8);
        // No bevel is the square edge, whatever its angle.
        for beta in [0.1f64, 0.4, 0.7] {
            let square = 0.0696
                * (1.0 - beta.powi(5))
                * (1.0 + 0.622 * (1.0 - 0.215 * beta * beta - 0.785 * beta.powi(5))).powi(2)
                + (0.622 * (1.0 - 0.215 * beta * beta - 0.785 * beta.powi(5))).powi(2);
            assert!((bevelled_contraction(beta, 0.0, 30.0) - square).abs() < 1e-12);
        }
    }

    #[test]
    fn the_conical_diffuser_is_the_published_value_and_borda_carnot_when_sudden() {
        // fluids, diffuser_conical(Di1=1/3, Di2=1, angle=50, Re=1e6) = 0.80277211 (Clamond's
        // solution of the Colebrook equation for the friction factor, as colebrook_smooth's).
        let k = conical_diffuser(1.0 / 3.0, 50.0, colebrook_smooth(1e6));
        assert!((k - 0.802_772_11).abs() < 1e-4, "{k}");
        // A 180-degree "cone" onto a far larger pipe is the sudden expansion of Borda-Carnot.
        assert!((conical_diffuser(1e-3, 180.0, 0.02) - borda_carnot(1e-6)).abs() < 1e-5);
        // A shallow cone recovers most of the dynamic pressure: below Borda-Carnot.
        assert!(conical_diffuser(0.5, 8.0, 0.02) < 0.3 * borda_carnot(0.25));
    }
}
