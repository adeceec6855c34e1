//! The seed's absorber systems of appendices A (1 DOF), B (2 DOF) and C (3 DOF).
//!
//! With `q = R/r` and `mu = m_B (1 - q) q - I_G / r^2` (the lever of [`Lever`]):
//!
//! - A (A.11): `m_1` on `k_1`, `c_1` and the lever to ground;
//!   `M = m_1 + m_B (1 - q)^2 + I_G/r^2`, `K = k_1`, `C = c_1`.
//! - B (B.13-B.15): `m_1 -k_1,c_1- m_2 -k_2,c_2- ground`, the lever between `m_2` and ground.
//! - C (C.16-C.18): `m_1 -k_1,c_1- m_2 -k_2,c_2- m_3 -k_3,c_3- ground`, the lever between `m_2`
//!   (lower end, `1 - q`) and `m_3` (upper end, `q`).
//!
//! The absorber is the spring/damper pair in parallel with the lever: element 0 (`k_1`, `c_1`) in A,
//! element 1 (`k_2`, `c_2`) in B and C. Its isolation frequency (A.22, B.24, C.25) is
//! `f_a = sqrt(-k / mu) / 2 pi`. Element `i` of the stiffness and damping lists is `k_{i+1}`,
//! `c_{i+1}`; the stiffness may be complex, `k (1 + i eta)`.

use nalgebra::Complex;

use crate::assembly::ModelBuilder;
use crate::error::DynamicsError;
use crate::lever::Lever;
use crate::model::{LinearModel, Node, C64};

/// Which of the seed's systems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum SeedSystem {
    /// Appendix A: one DOF.
    OneDof,
    /// Appendix B: two DOF.
    TwoDof,
    /// Appendix C: three DOF.
    ThreeDof,
}

impl SeedSystem {
    /// The system with `dof` DOF (1, 2 or 3).
    pub fn from_dof_count(dof: usize) -> Result<Self, DynamicsError> {
        match dof {
            1 => Ok(SeedSystem::OneDof),
            2 => Ok(SeedSystem::TwoDof),
            3 => Ok(SeedSystem::ThreeDof),
            _ => Err(DynamicsError::range("dof", dof, "must be 1, 2 or 3")),
        }
    }

    /// Number of DOF.
    pub fn dof_count(self) -> usize {
        match self {
            SeedSystem::OneDof => 1,
            SeedSystem::TwoDof => 2,
            SeedSystem::ThreeDof => 3,
        }
    }

    /// Index of the absorber's spring/damper element (`k_1, c_1` in A; `k_2, c_2` in B and C).
    pub fn absorber_element(self) -> usize {
        match self {
            SeedSystem::OneDof => 0,
            SeedSystem::TwoDof | SeedSystem::ThreeDof => 1,
        }
    }

    /// The nodes of element `i` (spring `k_{i+1}`, damper `c_{i+1}`): a chain ending on the ground.
    pub fn element_nodes(self, element: usize) -> (Node, Node) {
        let last = self.dof_count() - 1;
        let far = if element >= last {
            Node::Ground
        } else {
            Node::Dof(element + 1)
        };
        (Node::Dof(element), far)
    }

    /// The nodes the absorber's damper spans; its velocity amplitude is `w |X_a - X_b|`.
    pub fn damper_nodes(self) -> (Node, Node) {
        self.element_nodes(self.absorber_element())
    }

    /// The lever's (lower, upper) nodes.
    pub fn lever_nodes(self) -> (Node, Node) {
        match self {
            SeedSystem::OneDof => (Node::Dof(0), Node::Ground),
            SeedSystem::TwoDof => (Node::Dof(1), Node::Ground),
            SeedSystem::ThreeDof => (Node::Dof(1), Node::Dof(2)),
        }
    }
}

/// Parameters of one of the seed's absorber systems.
#[derive(Debug, Clone, PartialEq)]
pub struct AbsorberSystem {
    system: SeedSystem,
    masses_kg: Vec<f64>,
    stiffness_n_m: Vec<C64>,
    damping_n_s_m: Vec<f64>,
    lever: Lever,
}

impl AbsorberSystem {
    /// Validated parameters: `m_i > 0`, `k_i >= 0`, `c_i >= 0`, all finite, one per DOF.
    pub fn new(
        system: SeedSystem,
        masses_kg: &[f64],
        stiffness_n_m: &[f64],
        damping_n_s_m: &[f64],
        lever: Lever,
    ) -> Result<Self, DynamicsError> {
        let n = system.dof_count();
        for (key, len) in [
            ("masses_kg", masses_kg.len()),
            ("stiffness_n_m", stiffness_n_m.len()),
            ("damping_n_s_m", damping_n_s_m.len()),
        ] {
            if len != n {
                let allowed = format!("must have {n} values (one per DOF)");
                return Err(DynamicsError::range(key, format!("{len} values"), &allowed));
            }
        }
        for (index, &mass_kg) in masses_kg.iter().enumerate() {
            if !(mass_kg.is_finite() && mass_kg > 0.0) {
                return Err(DynamicsError::NonPositiveMass { index, mass_kg });
            }
        }
        lever.validate()?;
        let mut out = AbsorberSystem {
            system,
            masses_kg: masses_kg.to_vec(),
            stiffness_n_m: vec![C64::new(0.0, 0.0); n],
            damping_n_s_m: vec![0.0; n],
            lever,
        };
        for i in 0..n {
            out = out
                .with_complex_stiffness(i, Complex::new(stiffness_n_m[i], 0.0))?
                .with_damping(i, damping_n_s_m[i])?;
        }
        Ok(out)
    }

    /// Replace `k_{element+1}` by a complex stiffness `k' + i k''` (`k' >= 0`, `k'' >= 0`).
    pub fn with_complex_stiffness(
        mut self,
        element: usize,
        stiffness_n_m: C64,
    ) -> Result<Self, DynamicsError> {
        let key = format!("stiffness_n_m[{element}]");
        self.check_element(element, &key)?;
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        if !(ok(stiffness_n_m.re) && ok(stiffness_n_m.im)) {
            return Err(DynamicsError::range(
                &key,
                stiffness_n_m,
                "real and imaginary parts must be finite and >= 0",
            ));
        }
        self.stiffness_n_m[element] = stiffness_n_m;
        Ok(self)
    }

    /// Replace `c_{element+1}` (finite, >= 0).
    pub fn with_damping(
        mut self,
        element: usize,
        damping_n_s_m: f64,
    ) -> Result<Self, DynamicsError> {
        let key = format!("damping_n_s_m[{element}]");
        self.check_element(element, &key)?;
        if !(damping_n_s_m.is_finite() && damping_n_s_m >= 0.0) {
            return Err(DynamicsError::range(
                &key,
                damping_n_s_m,
                "must be finite and >= 0",
            ));
        }
        self.damping_n_s_m[element] = damping_n_s_m;
        Ok(self)
    }

    /// Replace the lever's mass `m_B` (finite, > 0): the port fluid's mass of an equivalent
    /// length from oscillating flow.
    pub fn with_lever_mass(mut self, mass_kg: f64) -> Result<Self, DynamicsError> {
        self.lever.mass_kg = mass_kg;
        self.lever.validate()?;
        Ok(self)
    }

    fn check_element(&self, element: usize, key: &str) -> Result<(), DynamicsError> {
        let n = self.system.dof_count();
        if element < n {
            Ok(())
        } else {
            let allowed = format!("element index must be < {n}");
            Err(DynamicsError::range(key, element, &allowed))
        }
    }

    /// Which system.
    pub fn system(&self) -> SeedSystem {
        self.system
    }

    /// `m_1 .. m_n`.
    pub fn masses_kg(&self) -> &[f64] {
        &self.masses_kg
    }

    /// `k_1 .. k_n` (complex).
    pub fn stiffness_n_m(&self) -> &[C64] {
        &self.stiffness_n_m
    }

    /// `c_1 .. c_n`.
    pub fn damping_n_s_m(&self) -> &[f64] {
        &self.damping_n_s_m
    }

    /// The absorber lever.
    pub fn lever(&self) -> &Lever {
        &self.lever
    }

    /// The absorber's (complex) spring.
    pub fn absorber_stiffness_n_m(&self) -> C64 {
        self.stiffness_n_m[self.system.absorber_element()]
    }

    /// The absorber's damper.
    pub fn absorber_damping_n_s_m(&self) -> f64 {
        self.damping_n_s_m[self.system.absorber_element()]
    }

    /// Assemble `M`, `C`, `K` and the ground row (A.11, B.13-B.15, C.16-C.18).
    pub fn model(&self) -> Result<LinearModel, DynamicsError> {
        let s = self.system;
        let mut b = ModelBuilder::new(s.dof_count());
        for (i, &m) in self.masses_kg.iter().enumerate() {
            b = b.mass(i, m)?;
        }
        for i in 0..s.dof_count() {
            let (p, q) = s.element_nodes(i);
            b = b
                .spring(p, q, self.stiffness_n_m[i])?
                .damper(p, q, self.damping_n_s_m[i])?;
        }
        let (lower, upper) = s.lever_nodes();
        b.lever(lower, upper, &self.lever)?.build()
    }

    /// Undamped isolation frequency `f_a = sqrt(-Re k / mu) / 2 pi` (A.22, B.24, C.25).
    pub fn isolation_frequency_hz(&self) -> Result<f64, DynamicsError> {
        crate::modal::isolation_frequency_hz(
            self.absorber_stiffness_n_m().re,
            self.lever.coupling_kg(),
        )
    }
}
