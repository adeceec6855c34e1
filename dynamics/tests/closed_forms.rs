//! The matrix receptances and transmissibilities against the seed's closed forms, transcribed
//! term by term from the LaTeX of appendices A-C (A.16, A.20, B.18, B.22, B.25, C.23), for random
//! parameter sets including hysteretic springs `k (1 + i eta)`.

use dynamics::frf::{displacement_transmissibility, force_transmissibility, receptance};
use dynamics::{AbsorberSystem, Lever, SeedSystem, C64};
use proptest::prelude::*;

const TOL: f64 = 1e-10;

fn rel(a: C64, b: C64) -> f64 {
    (a - b).norm() / b.norm()
}

fn i() -> C64 {
    C64::new(0.0, 1.0)
}

/// Random parameters of one system: masses, complex stiffnesses, damping, lever, omega.
#[derive(Debug, Clone)]
struct Params {
    m: [f64; 3],
    k: [C64; 3],
    c: [f64; 3],
    mb: f64,
    ig: f64,
    q: f64,
    r: f64,
    w: f64,
}

fn params() -> impl Strategy<Value = Params> {
    (
        prop::array::uniform3(0.2..5.0f64),
        prop::array::uniform3(0.2..5.0f64),
        prop::array::uniform3(0.0..0.6f64),
        prop::array::uniform3(0.05..2.0f64),
        (
            0.0..2.0f64,
            0.0..0.5f64,
            -3.0..5.0f64,
            0.5..2.0f64,
            0.1..3.0f64,
        ),
    )
        .prop_map(|(m, k, eta, c, (mb, ig, q, r, w))| Params {
            m,
            k: [0, 1, 2].map(|j| C64::new(k[j], k[j] * eta[j])),
            c,
            mb,
            ig,
            q,
            r,
            w,
        })
}

fn system(p: &Params, s: SeedSystem) -> AbsorberSystem {
    let n = s.dof_count();
    let lever = Lever {
        mass_kg: p.mb,
        inertia_kg_m2: p.ig,
        ratio: p.q,
        r_m: p.r,
    };
    let re: Vec<f64> = p.k[..n].iter().map(|k| k.re).collect();
    let mut sys = AbsorberSystem::new(s, &p.m[..n], &re, &p.c[..n], lever).unwrap();
    for (j, &k) in p.k[..n].iter().enumerate() {
        sys = sys.with_complex_stiffness(j, k).unwrap();
    }
    sys
}

/// `m_b (1 - R/r)^2 + I_G / r^2`.
fn lower(p: &Params) -> f64 {
    p.mb * (1.0 - p.q).powi(2) + p.ig / (p.r * p.r)
}

/// `m_b (1 - R/r) R/r - I_G / r^2`.
fn coupling(p: &Params) -> f64 {
    p.mb * (1.0 - p.q) * p.q - p.ig / (p.r * p.r)
}

/// B.18/B.25's determinant, as printed in B.18 and B.25: `... - (i w c_1 + k_1)^2`.
fn det_b(p: &Params) -> C64 {
    let (w, [m1, m2, _], [k1, k2, _], [c1, c2, _]) = (p.w, p.m, p.k, p.c);
    let a11 = -w * w * m1 + i() * w * c1 + k1;
    let a22 = -w * w * (m2 + lower(p)) + i() * w * (c1 + c2) + k1 + k2;
    a11 * a22 - (i() * w * c1 + k1).powi(2)
}

proptest! {
    /// A.16: `X_1 = F_1 / (-w^2 [m_1 + m_b (1 - R/r)^2 + I_G/r^2] + i w c_1 + k_1)`.
    #[test]
    fn one_dof_receptance_is_a16(p in params()) {
        let model = system(&p, SeedSystem::OneDof).model().unwrap();
        let got = receptance(&model, p.w, 0, 0).unwrap();
        let want = 1.0 / (-p.w * p.w * (p.m[0] + lower(&p)) + i() * p.w * p.c[0] + p.k[0]);
        prop_assert!(rel(got, want) < TOL, "got {got}, want {want}");
    }

    /// A.20: `F_o / F_i = (k_1 + i w c_1 + w^2 mu) / (k_1 + i w c_1 - w^2 [m_1 + ...])`.
    #[test]
    fn one_dof_force_transmissibility_is_a20(p in params()) {
        let model = system(&p, SeedSystem::OneDof).model().unwrap();
        let got = force_transmissibility(&model, p.w, 0).unwrap();
        let (w, k1, c1) = (p.w, p.k[0], p.c[0]);
        let want = (k1 + i() * w * c1 + w * w * coupling(&p))
            / (k1 + i() * w * c1 - w * w * (p.m[0] + lower(&p)));
        prop_assert!(rel(got, want) < TOL, "got {got}, want {want}");
    }

    /// B.18: `X_2 / F_1 = (i w c_1 + k_1) / det`.
    #[test]
    fn two_dof_receptance_21_is_b18(p in params()) {
        let model = system(&p, SeedSystem::TwoDof).model().unwrap();
        let got = receptance(&model, p.w, 1, 0).unwrap();
        let want = (i() * p.w * p.c[0] + p.k[0]) / det_b(&p);
        prop_assert!(rel(got, want) < TOL, "got {got}, want {want}");
    }

    /// B.25: `X_1 / F_1 = (-w^2 [m_2 + m_B (1 - R/r)^2 + I_G/r^2] + i w (c_1 + c_2) + k_1 + k_2) / det`.
    #[test]
    fn two_dof_receptance_11_is_b25(p in params()) {
        let model = system(&p, SeedSystem::TwoDof).model().unwrap();
        let got = receptance(&model, p.w, 0, 0).unwrap();
        let w = p.w;
        let a22 = -w * w * (p.m[1] + lower(&p)) + i() * w * (p.c[0] + p.c[1]) + p.k[0] + p.k[1];
        let want = a22 / det_b(&p);
        prop_assert!(rel(got, want) < TOL, "got {got}, want {want}");
        // Reciprocity: alpha_12 = alpha_21.
        let a12 = receptance(&model, w, 0, 1).unwrap();
        let a21 = receptance(&model, w, 1, 0).unwrap();
        prop_assert!(rel(a12, a21) < TOL);
    }

    /// B.22, following the derivation: `F_o / F_1 = (k_2 + i w c_2 + w^2 mu) X_2 / F_1` with X_2/F_1
    /// from B.18. B.22 as printed has `(i w c_1 - k_1)^2` in its denominator where B.18 (the same
    /// determinant a_11 a_22 - a_21 a_12 with a_12 = a_21 = -i w c_1 - k_1) has `(i w c_1 + k_1)^2`:
    /// the printed sign is a typo, and the matrix result matches the derived form, not the printed.
    #[test]
    fn two_dof_force_transmissibility_is_b22_as_derived(p in params()) {
        let model = system(&p, SeedSystem::TwoDof).model().unwrap();
        let got = force_transmissibility(&model, p.w, 0).unwrap();
        let (w, k1, k2, c1, c2) = (p.w, p.k[0], p.k[1], p.c[0], p.c[1]);
        let numerator = (i() * w * c1 + k1) * (k2 + i() * w * c2 + w * w * coupling(&p));
        let want = numerator / det_b(&p);
        prop_assert!(rel(got, want) < TOL, "got {got}, want {want}");
        // The printed denominator differs from the derived one by -4 i w c_1 k_1.
        let a11 = -w * w * p.m[0] + i() * w * c1 + k1;
        let a22 = -w * w * (p.m[1] + lower(&p)) + i() * w * (c1 + c2) + k1 + k2;
        let printed = numerator / (a11 * a22 - (i() * w * c1 - k1).powi(2));
        let gap = (4.0 * w * c1 * k1).norm() / (a11 * a22 - (i() * w * c1 + k1).powi(2)).norm();
        prop_assume!(gap > 1e-6);
        prop_assert!(rel(got, printed) > 1e-8, "the printed B.22 should not match");
    }

    /// C.23: `X_3 / X_2 = (k_2 + i w c_2 + w^2 mu) / (k_2 + k_3 + i w (c_2 + c_3) - w^2 (m_3 + m_B (R/r)^2 + I_G/r^2))`
    /// for a force on m_1 (the third equation of C.20 has no load).
    #[test]
    fn three_dof_transmissibility_32_is_c23(p in params()) {
        let model = system(&p, SeedSystem::ThreeDof).model().unwrap();
        let got = displacement_transmissibility(&model, p.w, 2, 1, 0).unwrap();
        let w = p.w;
        let upper = p.mb * p.q * p.q + p.ig / (p.r * p.r);
        let want = (p.k[1] + i() * w * p.c[1] + w * w * coupling(&p))
            / (p.k[1] + p.k[2] + i() * w * (p.c[1] + p.c[2]) - w * w * (p.m[2] + upper));
        prop_assert!(rel(got, want) < TOL, "got {got}, want {want}");
    }

    /// C.21 with C.16-C.18 written out, inverted by Cramer's rule; the foundation force of model C
    /// goes through k_3 and c_3 only.
    #[test]
    fn three_dof_receptance_is_c21_by_cramer(p in params()) {
        let model = system(&p, SeedSystem::ThreeDof).model().unwrap();
        let w = p.w;
        let (m, k, c) = (p.m, p.k, p.c);
        let mu = coupling(&p);
        let upper = p.mb * p.q * p.q + p.ig / (p.r * p.r);
        let mm = [[m[0], 0.0, 0.0], [0.0, m[1] + lower(&p), mu], [0.0, mu, m[2] + upper]];
        let kk = [[k[0], -k[0], C64::new(0.0, 0.0)], [-k[0], k[0] + k[1], -k[1]],
                  [C64::new(0.0, 0.0), -k[1], k[1] + k[2]]];
        let cc = [[c[0], -c[0], 0.0], [-c[0], c[0] + c[1], -c[1]], [0.0, -c[1], c[1] + c[2]]];
        let z = |r: usize, s: usize| kk[r][s] - w * w * mm[r][s] + i() * w * cc[r][s];
        let minor = |r: usize, s: usize| {
            let rows: Vec<usize> = (0..3).filter(|&x| x != r).collect();
            let cols: Vec<usize> = (0..3).filter(|&x| x != s).collect();
            z(rows[0], cols[0]) * z(rows[1], cols[1]) - z(rows[0], cols[1]) * z(rows[1], cols[0])
        };
        let det = z(0, 0) * minor(0, 0) - z(0, 1) * minor(0, 1) + z(0, 2) * minor(0, 2);
        for r in 0..3 {
            // alpha_r1 = cofactor(1, r) / det.
            let sign = if r % 2 == 0 { 1.0 } else { -1.0 };
            let want = sign * minor(0, r) / det;
            let got = receptance(&model, w, r, 0).unwrap();
            prop_assert!(rel(got, want) < TOL, "alpha_{}1: got {got}, want {want}", r + 1);
        }
        let x3 = receptance(&model, w, 2, 0).unwrap();
        let want = (k[2] + i() * w * c[2]) * x3;
        let got = force_transmissibility(&model, w, 0).unwrap();
        prop_assert!(rel(got, want) < TOL, "got {got}, want {want}");
    }
}
