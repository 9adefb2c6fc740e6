//! The configuration-dependent inertia of the articulated body and its derivative along
//! the group: the per-body `J_i` (eq. 45) and `K_i` (eqs. 40, 46), the assembled `J_g`
//! (eq. 54), `K_g` (eq. 55), `L_g = K_g - 1/2 K_g^T` (eqs. 57, 64) and the co-adjoint
//! matrix `ad*_xi` (eq. 56); also the kinetic and potential energy and the momenta.
//!
//! # Derivation (see `docs/equations/danaus-dynamics.md`)
//!
//! A mass element at `nu` in F_i sits at `x + R (mu_i + Q_i nu)` and moves with
//! `v = x_dot - R hat(mu_i + Q_i nu) Omega - R Q_i hat(nu) Omega_i = A(nu) xi_i`, so
//! `T_i = 1/2 int |v|^2 dm = 1/2 xi_i^T J_i xi_i` with `J_i = int A^T A dm`. With
//! `a = Q_i nu_i`, `c = mu_i + a`:
//!
//! ```text
//! J_i = [ m I            -m R hat(c)                          -m R Q hat(nu)          ]
//!       [ m hat(c) R^T   -m(hat(mu)^2 + hat(mu)hat(a) + hat(a)hat(mu)) + Q J Q^T
//!                                                             Q J - m hat(mu) Q hat(nu) ]
//!       [ m hat(nu) Q^T R^T   J Q^T - m hat(nu) Q^T hat(mu)   J                        ]
//! ```
//!
//! `K_i(xi) chi = d/de J_{g exp(e chi)} xi |_{e=0}` (eq. 40), column blocks for
//! `chi = (0, eta, zeta)` (the first column block vanishes: `J_i` does not depend on x),
//! with `y = R^T x_dot`:
//!
//! ```text
//! K_12 = -m R hat(Omega x c + Q (Omega_i x nu))
//! K_13 =  m R (-hat(Omega) Q hat(nu) + Q hat(hat(nu) Omega_i))
//! K_22 =  m hat(c) hat(y)
//! K_23 =  m hat(y) Q hat(nu) - Q hat(J Q^T Omega) + Q J hat(Q^T Omega)
//!         - m hat(mu) hat(Omega) Q hat(nu) - m hat(hat(mu) Omega) Q hat(nu)
//!         - Q hat(J Omega_i) + m hat(mu) Q hat(hat(nu) Omega_i)
//! K_32 =  m hat(nu) Q^T hat(y)
//! K_33 =  m hat(nu) hat(Q^T y) + J hat(Q^T Omega) - m hat(nu) hat(Q^T hat(mu) Omega)
//! ```
//!
//! The tests check `J_g` against kinetic energies summed over mass elements and `K_g`
//! against central finite differences of `J_g` along every group direction.

use danaus_lie::so3::hat;
use danaus_lie::{Mat3, Vec3};

use nalgebra::{SMatrix, SVector};

use crate::config::{Configuration, Link, Mat9, Mat15, Vec15, Velocity};
use crate::mass::{MassModel, RigidLink};

/// The five distinct 3x3 blocks of one body's inertia `J_i` (eq. 45); the others follow by
/// symmetry (`J_21 = J_12^T`, ...).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkInertia {
    /// `J_11 = m_i I` (scalar `m_i`).
    pub mass: f64,
    /// `J_12 = -m_i R hat(mu_i + Q_i nu_i)`.
    pub j12: Mat3,
    /// `J_13 = -m_i R Q_i hat(nu_i)`.
    pub j13: Mat3,
    /// `J_22`, the body's inertia about the thorax mass centre, in F_B.
    pub j22: Mat3,
    /// `J_23 = Q_i J_i - m_i hat(mu_i) Q_i hat(nu_i)`.
    pub j23: Mat3,
    /// `J_33 = J_i`, the inertia about the joint in F_i.
    pub j33: Mat3,
}

impl LinkInertia {
    /// The blocks of `J_i(R, Q_i)` (eq. 45) for one hinged body.
    #[inline]
    pub fn new(link: &RigidLink, r: &Mat3, q: &Mat3) -> Self {
        let m = link.mass;
        let f = LinkFrame::new(link, q);
        Self {
            mass: m,
            j12: f.j12(r, m),
            j13: f.j13(r, m),
            j22: f.j22(link),
            j23: f.j23(link),
            j33: link.inertia,
        }
    }

    /// The full symmetric 9x9 `J_i` (eq. 45), acting on `(x_dot, Omega, Omega_i)`.
    pub fn matrix(&self) -> Mat9 {
        let mut j = Mat9::zeros();
        j.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Mat3::identity() * self.mass));
        put_sym(&mut j, 0, 3, &self.j12);
        put_sym(&mut j, 0, 6, &self.j13);
        j.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.j22);
        put_sym(&mut j, 3, 6, &self.j23);
        j.fixed_view_mut::<3, 3>(6, 6).copy_from(&self.j33);
        j
    }
}

/// What the blocks of one body's `J_i` (eq. 45) are built from at `Q_i`: formed once per
/// evaluation and shared by [`LinkInertia::new`] and the products `K_i xi` of
/// [`InertiaTerms::leading_rows`].
struct LinkFrame<'a> {
    /// `Q_i`.
    q: &'a Mat3,
    /// `a = Q_i nu_i`, the mass centre from the joint in F_B.
    a: Vec3,
    /// `c = mu_i + Q_i nu_i`, the mass centre from the thorax mass centre in F_B.
    c: Vec3,
    /// `Q_i hat(nu_i)`.
    q_nu_hat: Mat3,
}

impl<'a> LinkFrame<'a> {
    #[inline(always)]
    fn new(link: &RigidLink, q: &'a Mat3) -> Self {
        let a = q * link.centre_of_mass;
        Self {
            q,
            a,
            c: link.joint + a,
            q_nu_hat: q * hat(&link.centre_of_mass),
        }
    }

    /// `J_12 = -m R hat(c)`.
    #[inline(always)]
    fn j12(&self, r: &Mat3, m: f64) -> Mat3 {
        -(r * hat(&self.c)) * m
    }

    /// `J_13 = -m R Q hat(nu)`.
    #[inline(always)]
    fn j13(&self, r: &Mat3, m: f64) -> Mat3 {
        -(r * self.q_nu_hat) * m
    }

    /// `J_22 = -m (hat(mu)^2 + hat(mu) hat(a) + hat(a) hat(mu)) + Q J Q^T`.
    #[inline(always)]
    fn j22(&self, link: &RigidLink) -> Mat3 {
        let mu_hat = hat(&link.joint);
        let a_hat = hat(&self.a);
        -(mu_hat * mu_hat + mu_hat * a_hat + a_hat * mu_hat) * link.mass
            + self.q * link.inertia * self.q.transpose()
    }

    /// `J_23 = Q J - m hat(mu) Q hat(nu)`.
    #[inline(always)]
    fn j23(&self, link: &RigidLink) -> Mat3 {
        self.q * link.inertia - hat(&link.joint) * self.q_nu_hat * link.mass
    }
}

/// The six non-zero 3x3 blocks of one body's `K_i(R, Q_i, xi)` (eqs. 40, 46). Rows are the
/// momentum components `(x, Omega, Omega_i)`, columns the group directions
/// `(x, R, Q_i)`; the `x` column block is zero because `J_i` does not depend on `x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkInertiaDerivative {
    /// `K_12`: change of the linear momentum as `R` turns.
    pub k12: Mat3,
    /// `K_13`: change of the linear momentum as `Q_i` turns.
    pub k13: Mat3,
    /// `K_22`: change of the `Omega`-momentum as `R` turns.
    pub k22: Mat3,
    /// `K_23`: change of the `Omega`-momentum as `Q_i` turns.
    pub k23: Mat3,
    /// `K_32`: change of the `Omega_i`-momentum as `R` turns.
    pub k32: Mat3,
    /// `K_33`: change of the `Omega_i`-momentum as `Q_i` turns.
    pub k33: Mat3,
}

impl LinkInertiaDerivative {
    /// The blocks of `K_i` (eq. 40: the left-trivialised derivative of `J_i xi` along the
    /// group), derived in the module documentation.
    #[inline]
    pub fn new(
        link: &RigidLink,
        r: &Mat3,
        q: &Mat3,
        x_dot: &Vec3,
        omega: &Vec3,
        omega_i: &Vec3,
    ) -> Self {
        let m = link.mass;
        let mu = &link.joint;
        let nu = &link.centre_of_mass;
        let jl = &link.inertia;
        let nu_hat = hat(nu);
        let c = mu + q * nu;
        let q_nu_hat = q * nu_hat;
        let nu_x_wi = nu.cross(omega_i);
        let k12 = -(r * hat(&(omega.cross(&c) + q * omega_i.cross(nu)))) * m;
        let k13 = r * (-hat(omega) * q_nu_hat + q * hat(&nu_x_wi)) * m;
        let mu_hat = hat(mu);
        let c_hat = hat(&c);
        let y = r.transpose() * x_dot;
        let y_hat = hat(&y);
        let qt = q.transpose();
        let qt_omega = qt * omega;
        let qt_omega_hat = hat(&qt_omega);
        let mu_x_w = mu.cross(omega);
        let qj = q * jl;
        let k22 = c_hat * y_hat * m;
        let k23 = (y_hat * q_nu_hat - mu_hat * hat(omega) * q_nu_hat - hat(&mu_x_w) * q_nu_hat
            + mu_hat * q * hat(&nu_x_wi))
            * m
            - q * hat(&(jl * qt_omega))
            + qj * qt_omega_hat
            - q * hat(&(jl * omega_i));
        let k32 = nu_hat * qt * y_hat * m;
        let k33 = (nu_hat * hat(&(qt * y)) - nu_hat * hat(&(qt * mu_x_w))) * m + jl * qt_omega_hat;
        Self {
            k12,
            k13,
            k22,
            k23,
            k32,
            k33,
        }
    }

    /// The full 9x9 `K_i` (eq. 46), acting on a group direction `(chi_x, eta, zeta)`.
    pub fn matrix(&self) -> Mat9 {
        let mut k = Mat9::zeros();
        k.fixed_view_mut::<3, 3>(0, 3).copy_from(&self.k12);
        k.fixed_view_mut::<3, 3>(0, 6).copy_from(&self.k13);
        k.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.k22);
        k.fixed_view_mut::<3, 3>(3, 6).copy_from(&self.k23);
        k.fixed_view_mut::<3, 3>(6, 3).copy_from(&self.k32);
        k.fixed_view_mut::<3, 3>(6, 6).copy_from(&self.k33);
        k
    }
}

/// Writes `b` at `(i, j)` and `b^T` at `(j, i)`.
#[inline]
fn put_sym<const N: usize>(m: &mut nalgebra::SMatrix<f64, N, N>, i: usize, j: usize, b: &Mat3) {
    m.fixed_view_mut::<3, 3>(i, j).copy_from(b);
    m.fixed_view_mut::<3, 3>(j, i).copy_from(&b.transpose());
}

/// The hinged body of a [`MassModel`] for a [`Link`].
#[inline]
pub fn rigid_link(mass: &MassModel, link: Link) -> &RigidLink {
    match link {
        Link::RightWing => &mass.right_wing,
        Link::LeftWing => &mass.left_wing,
        Link::Abdomen => &mass.abdomen,
    }
}

/// The per-body blocks of `J_i` (eq. 45) for the three links at `g`.
#[inline]
pub fn link_inertias(mass: &MassModel, g: &Configuration) -> [LinkInertia; 3] {
    Link::ALL.map(|l| LinkInertia::new(rigid_link(mass, l), &g.r, g.q(l)))
}

/// The per-body blocks of `K_i` (eqs. 40, 46) for the three links at `(g, xi)`.
#[inline]
pub fn link_inertia_derivatives(
    mass: &MassModel,
    g: &Configuration,
    xi: &Velocity,
) -> [LinkInertiaDerivative; 3] {
    Link::ALL.map(|l| {
        LinkInertiaDerivative::new(
            rigid_link(mass, l),
            &g.r,
            g.q(l),
            &xi.x_dot,
            &xi.omega,
            xi.omega_link(l),
        )
    })
}

/// The inertia `J_g` of the whole vehicle (eq. 54), 15x15, symmetric positive definite.
pub fn inertia_matrix(mass: &MassModel, g: &Configuration) -> Mat15 {
    assemble_inertia(mass, &link_inertias(mass, g))
}

/// Assembles `J_g` (eq. 54) from the per-body blocks.
pub fn assemble_inertia(mass: &MassModel, blocks: &[LinkInertia; 3]) -> Mat15 {
    let mut j = Mat15::zeros();
    let m = mass.total_mass();
    let mut j12 = Mat3::zeros();
    let mut j22 = mass.thorax_inertia;
    for b in blocks {
        j12 += b.j12;
        j22 += b.j22;
    }
    j.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Mat3::identity() * m));
    put_sym(&mut j, 0, 3, &j12);
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&j22);
    for (link, b) in Link::ALL.iter().zip(blocks.iter()) {
        let o = link.offset();
        put_sym(&mut j, 0, o, &b.j13);
        put_sym(&mut j, 3, o, &b.j23);
        j.fixed_view_mut::<3, 3>(o, o).copy_from(&b.j33);
    }
    j
}

/// The derivative of the inertia `K_g(xi)` (eqs. 40, 55), 15x15: column `k` is the
/// left-trivialised derivative of `J_g xi` along the `k`-th group direction.
pub fn inertia_derivative_matrix(mass: &MassModel, g: &Configuration, xi: &Velocity) -> Mat15 {
    assemble_inertia_derivative(&link_inertia_derivatives(mass, g, xi))
}

/// Assembles `K_g` (eq. 55) from the per-body blocks.
pub fn assemble_inertia_derivative(blocks: &[LinkInertiaDerivative; 3]) -> Mat15 {
    let mut k = Mat15::zeros();
    let mut k12 = Mat3::zeros();
    let mut k22 = Mat3::zeros();
    for b in blocks {
        k12 += b.k12;
        k22 += b.k22;
    }
    k.fixed_view_mut::<3, 3>(0, 3).copy_from(&k12);
    k.fixed_view_mut::<3, 3>(3, 3).copy_from(&k22);
    for (link, b) in Link::ALL.iter().zip(blocks.iter()) {
        let o = link.offset();
        k.fixed_view_mut::<3, 3>(0, o).copy_from(&b.k13);
        k.fixed_view_mut::<3, 3>(3, o).copy_from(&b.k23);
        k.fixed_view_mut::<3, 3>(o, 3).copy_from(&b.k32);
        k.fixed_view_mut::<3, 3>(o, o).copy_from(&b.k33);
    }
    k
}

/// `L_g(xi) = K_g(xi) - 1/2 K_g(xi)^T` (eq. 57; written out in the appendix, eq. 64).
pub fn configuration_coupling_matrix(mass: &MassModel, g: &Configuration, xi: &Velocity) -> Mat15 {
    let k = inertia_derivative_matrix(mass, g, xi);
    k - k.transpose() * 0.5
}

/// The co-adjoint matrix `ad*_xi = diag(0, -hat(Omega), -hat(Omega_R), -hat(Omega_L),
/// -hat(Omega_A))` of eq. (56).
pub fn coadjoint_matrix(xi: &Velocity) -> Mat15 {
    let mut a = Mat15::zeros();
    a.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-hat(&xi.omega)));
    for link in Link::ALL {
        let o = link.offset();
        a.fixed_view_mut::<3, 3>(o, o)
            .copy_from(&(-hat(xi.omega_link(link))));
    }
    a
}

/// `ad*_xi p` (eq. 56) without forming the matrix.
#[inline]
pub fn coadjoint_apply(xi: &Velocity, p: &Vec15) -> Vec15 {
    let mut out = Vec15::zeros();
    let w = xi.omega;
    let pw = p.fixed_rows::<3>(3).into_owned();
    out.fixed_rows_mut::<3>(3).copy_from(&(-w.cross(&pw)));
    for link in Link::ALL {
        let o = link.offset();
        let pi = p.fixed_rows::<3>(o).into_owned();
        out.fixed_rows_mut::<3>(o)
            .copy_from(&(-xi.omega_link(link).cross(&pi)));
    }
    out
}

/// The kinetic energy `T = 1/2 xi^T J_g xi` (eqs. 42, 45, 47).
pub fn kinetic_energy(mass: &MassModel, g: &Configuration, xi: &Velocity) -> f64 {
    let v = xi.to_vector();
    0.5 * v.dot(&(inertia_matrix(mass, g) * v))
}

/// The gravitational potential energy `U` of eq. (48), `g` along `+e3` (NED down), with
/// `U = 0` at `x = 0` for the thorax and `- m_i g e3^T (x + R mu_i + R Q_i nu_i)` per body.
pub fn potential_energy(mass: &MassModel, g: &Configuration, gravity: f64) -> f64 {
    let mut h = mass.thorax_mass * g.x[2];
    for link in Link::ALL {
        let b = rigid_link(mass, link);
        h += b.mass * (g.x + g.r * (b.joint + g.q(link) * b.centre_of_mass))[2];
    }
    -gravity * h
}

/// The mass centre of the whole vehicle in F_I.
pub fn centre_of_mass(mass: &MassModel, g: &Configuration) -> Vec3 {
    let mut s = g.x * mass.thorax_mass;
    for link in Link::ALL {
        let b = rigid_link(mass, link);
        s += (g.x + g.r * (b.joint + g.q(link) * b.centre_of_mass)) * b.mass;
    }
    s / mass.total_mass()
}

/// The total linear momentum (F_I) and the total angular momentum about the inertial
/// origin (F_I). With `p = J_g xi`: `P = p_x` and `H = x cross P + R p_Omega`, because the
/// `Omega`-row of `J_g xi` is the angular momentum about the thorax mass centre in F_B.
pub fn momentum(mass: &MassModel, g: &Configuration, xi: &Velocity) -> (Vec3, Vec3) {
    let p = inertia_matrix(mass, g) * xi.to_vector();
    let lin = Vec3::new(p[0], p[1], p[2]);
    let ang_b = Vec3::new(p[3], p[4], p[5]);
    (lin, g.x.cross(&lin) + g.r * ang_b)
}

/// Everything the equations of motion need at one `(g, xi)`: `J_g` (eq. 54) and
/// `h = L_g(xi) xi - ad*_xi J_g xi` (the velocity-dependent terms of eq. 57).
#[derive(Debug, Clone, Copy)]
pub struct InertiaTerms {
    /// `J_g` (eq. 54).
    pub j: Mat15,
    /// `L_g(xi) xi - ad*_xi (J_g xi)` (eqs. 56, 57).
    pub h: Vec15,
}

impl InertiaTerms {
    /// Computes `J_g` and the velocity terms from the per-body blocks, without forming
    /// `K_g` (`K_g xi` and `K_g^T xi` are accumulated block by block).
    #[inline]
    pub fn new(mass: &MassModel, g: &Configuration, xi: &Velocity) -> Self {
        let blocks = link_inertias(mass, g);
        let j = assemble_inertia(mass, &blocks);
        let d = link_inertia_derivatives(mass, g, xi);
        let v = xi.to_vector();
        let p = j * v;
        // K xi (rows) and K^T xi (columns), block by block (eq. 55).
        let mut k_xi = Vec15::zeros();
        let mut kt_xi = Vec15::zeros();
        let (xd, w) = (&xi.x_dot, &xi.omega);
        let mut row_x = Vec3::zeros();
        let mut row_w = Vec3::zeros();
        let mut col_w = Vec3::zeros();
        for (link, b) in Link::ALL.iter().zip(d.iter()) {
            let wi = xi.omega_link(*link);
            let o = link.offset();
            row_x += b.k12 * w + b.k13 * wi;
            row_w += b.k22 * w + b.k23 * wi;
            k_xi.fixed_rows_mut::<3>(o)
                .copy_from(&(b.k32 * w + b.k33 * wi));
            col_w += b.k12.tr_mul(xd) + b.k22.tr_mul(w) + b.k32.tr_mul(wi);
            kt_xi
                .fixed_rows_mut::<3>(o)
                .copy_from(&(b.k13.tr_mul(xd) + b.k23.tr_mul(w) + b.k33.tr_mul(wi)));
        }
        k_xi.fixed_rows_mut::<3>(0).copy_from(&row_x);
        k_xi.fixed_rows_mut::<3>(3).copy_from(&row_w);
        kt_xi.fixed_rows_mut::<3>(3).copy_from(&col_w);
        let h = k_xi - kt_xi * 0.5 - coadjoint_apply(xi, &p);
        Self { j, h }
    }

    /// The first `N` rows of `J_g` and of `h` (the other rows are not formed): for
    /// `N = 3` (eq. 63) only the blocks `J_1*` and `K_1* xi` are computed, for `N = 6`
    /// (eq. 62) also `J_2*`, `K_2* xi` and the `Omega` rows of `K^T xi`; any other `N`
    /// takes the rows of [`InertiaTerms::new`].
    ///
    /// The hot path of (62) and (63): each body's `J_i` intermediates (`Q_i nu_i`,
    /// `mu_i + Q_i nu_i`, `Q_i hat(nu_i)`) are formed once and serve both `J_g` and the
    /// products `K_g xi`, `K_g^T xi` of eq. (55). Of the blocks of eq. (46) only `K_12`
    /// and `K_13` are formed (the rows of (63), unchanged to the bit); `K_22`, `K_23` and
    /// `K_32` enter only through their products with the velocities, taken as cross
    /// products. The tests check the rows against the dense `L_g xi - ad* J_g xi`.
    #[inline]
    pub fn leading_rows<const N: usize>(
        mass: &MassModel,
        g: &Configuration,
        xi: &Velocity,
    ) -> (SMatrix<f64, N, 15>, SVector<f64, N>) {
        if N != 3 && N != 6 {
            let t = Self::new(mass, g, xi);
            return (
                t.j.fixed_rows::<N>(0).into_owned(),
                t.h.fixed_rows::<N>(0).into_owned(),
            );
        }
        let mut j = SMatrix::<f64, N, 15>::zeros();
        let mut h = SVector::<f64, N>::zeros();
        let r = &g.r;
        let w = &xi.omega;
        // y = R^T x_dot, the thorax velocity in F_B.
        let y = r.tr_mul(&xi.x_dot);
        let mut j12 = Mat3::zeros();
        let mut j22 = mass.thorax_inertia;
        // K_1* xi, K_2* xi, and the Omega rows of K^T xi (eq. 55).
        let mut row_x = Vec3::zeros();
        let mut row_w = Vec3::zeros();
        let mut col_w = Vec3::zeros();
        for link in Link::ALL {
            let b = rigid_link(mass, link);
            let (m, mu, nu, jl) = (b.mass, &b.joint, &b.centre_of_mass, &b.inertia);
            let q = g.q(link);
            let wi = xi.omega_link(link);
            let o = link.offset();
            let f = LinkFrame::new(b, q);
            j12 += f.j12(r, m);
            j.fixed_view_mut::<3, 3>(0, o).copy_from(&f.j13(r, m));
            // K_12, K_13 (eq. 46): the linear-momentum rows of K xi and K_12^T x_dot.
            let nu_x_wi = nu.cross(wi);
            let k12 = -(r * hat(&(w.cross(&f.c) + q * wi.cross(nu)))) * m;
            let k13 = r * (-hat(w) * f.q_nu_hat + q * hat(&nu_x_wi)) * m;
            row_x += k12 * w + k13 * wi;
            if N == 6 {
                j22 += f.j22(b);
                j.fixed_view_mut::<3, 3>(3, o).copy_from(&f.j23(b));
                // K_22 Omega + K_23 Omega_i and K_22^T Omega + K_32^T Omega_i, the blocks
                // of eq. (46) applied to the velocities as cross products, with
                // n = Q hat(nu) Omega_i and t = Q hat(nu x Omega_i) Omega_i.
                let n = q * nu_x_wi;
                let t = q * nu_x_wi.cross(wi);
                let qtw = q.tr_mul(w);
                row_w += (f.c.cross(&y.cross(w)) + y.cross(&n)
                    - mu.cross(&w.cross(&n))
                    - mu.cross(w).cross(&n)
                    + mu.cross(&t))
                    * m
                    + q * (jl * qtw.cross(wi) - (jl * qtw).cross(wi) - (jl * wi).cross(wi));
                col_w += k12.tr_mul(&xi.x_dot) + (y.cross(&f.c.cross(w)) + y.cross(&n)) * m;
            }
        }
        j.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Mat3::identity() * mass.total_mass()));
        j.fixed_view_mut::<3, 3>(0, 3).copy_from(&j12);
        // h = K xi - 1/2 K^T xi - ad*_xi J xi: rows 0-2 are K xi alone (the x column block
        // of K and the x block of ad* vanish).
        h.fixed_rows_mut::<3>(0).copy_from(&row_x);
        if N == 6 {
            j.fixed_view_mut::<3, 3>(3, 0).copy_from(&j12.transpose());
            j.fixed_view_mut::<3, 3>(3, 3).copy_from(&j22);
            let p_w = j.fixed_rows::<3>(3) * xi.to_vector();
            h.fixed_rows_mut::<3>(3)
                .copy_from(&(row_w - col_w * 0.5 + w.cross(&p_w)));
        }
        (j, h)
    }
}
