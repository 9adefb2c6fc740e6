//! The exact spanwise integrals of a [`WingPlanform`] and what follows from them: the
//! morphological parameters of paper section III.A (eqs. 10-17) and the thin-plate mass
//! centre and inertia of section V.A (eqs. 43-44).

use super::{Shape, WingPlanform};
use crate::measured::integrate_segments;
use crate::polynomial::integrate_exact;
use crate::special::ln_beta;
use crate::{Mat3, Vec3};

/// The morphological parameters of paper section III.A, collected for reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingParameters {
    /// Span l (m).
    pub span: f64,
    /// Area S (m^2), eq. (10).
    pub area: f64,
    /// Aspect ratio AR = l^2 / S, eq. (11).
    pub aspect_ratio: f64,
    /// Mean chord c_bar = S / l (m), eq. (12).
    pub mean_chord: f64,
    /// Non-dimensional radii r~_1, r~_2, r~_3 of the moments of area, eq. (15).
    pub r: [f64; 3],
    /// Moments of area S_1, S_2, S_3 (m^3, m^4, m^5), eq. (14).
    pub area_moments: [f64; 3],
    /// Normalised virtual mass v~, eq. (16).
    pub virtual_mass: f64,
    /// Non-dimensional radii r~_1(v), r~_2(v) of the virtual-mass moments, eq. (17).
    pub r_virtual: [f64; 2],
    /// Centre of pressure of a force growing with r^2: S_3 / S_2 = l r~_3^3 / r~_2^2 (m).
    pub centre_of_pressure: f64,
    /// The quantity Table 1 prints as r_cp, l r~_3 / r~_2 (m); it lies beyond the tip.
    pub paper_centre_of_pressure: f64,
}

impl WingPlanform {
    /// The spanwise integral `int_0^l r^k c(r)^n dr`, exact: for a fitted planform by the
    /// Gauss-Legendre rule that is exact for the integrand's degree, for Ellington's planform
    /// by the beta function `l^(k+1) c_bar^n B(n(p-1)+k+1, n(q-1)+1) / B(p,q)^n`, for a
    /// contour by Green's theorem (`n = 1`: the region moment `int int r^k dA`) or the
    /// closed form per linear piece of the chord (`n != 1`), over the wing's extent.
    pub fn chord_integral(&self, k: u32, n: u32) -> f64 {
        let l = self.span;
        match &self.shape {
            Shape::Polynomial { chord, .. } => {
                let degree = k as usize + n as usize * chord.degree();
                let f = |s: f64| s.powi(k as i32) * chord.eval(s).powi(n as i32);
                l.powi(k as i32 + 1) * integrate_exact(f, degree)
            }
            Shape::Measured {
                leading_edge,
                trailing_edge,
            } => integrate_segments(leading_edge, trailing_edge, k, n, |a, b| {
                (a - b).powi(n as i32)
            }),
            Shape::Beta {
                mean_chord,
                p,
                q,
                ln_b,
                ..
            } => {
                let nf = n as f64;
                let a = nf * (p - 1.0) + k as f64 + 1.0;
                let b = nf * (q - 1.0) + 1.0;
                l.powi(k as i32 + 1) * mean_chord.powi(n as i32) * (ln_beta(a, b) - nf * ln_b).exp()
            }
            Shape::Contour(c) if n == 1 => c.region_moment(k, 0),
            Shape::Contour(c) => c.chord_power_integral(k, n),
        }
    }

    /// The spanwise integral `int_0^l r^k (c_LE(r)^n - c_TE(r)^n) dr`, exact. With `n = 1`
    /// it is [`chord_integral`](Self::chord_integral)`(k, 1)`; `n = 2, 3` enter the plate's
    /// mass centre and inertia (section V.A). For a contour it is the region moment
    /// `n int int r^k x^(n-1) dA` by Green's theorem (exact for any simple polygon).
    pub fn edge_integral(&self, k: u32, n: u32) -> f64 {
        match &self.shape {
            Shape::Polynomial {
                leading_edge,
                trailing_edge,
                ..
            } => {
                let degree =
                    k as usize + n as usize * leading_edge.degree().max(trailing_edge.degree());
                let f = |s: f64| {
                    s.powi(k as i32)
                        * (leading_edge.eval(s).powi(n as i32)
                            - trailing_edge.eval(s).powi(n as i32))
                };
                self.span.powi(k as i32 + 1) * integrate_exact(f, degree)
            }
            Shape::Measured {
                leading_edge,
                trailing_edge,
            } => integrate_segments(leading_edge, trailing_edge, k, n, |a, b| {
                a.powi(n as i32) - b.powi(n as i32)
            }),
            Shape::Beta {
                leading_edge_fraction: a,
                ..
            } => {
                let factor = a.powi(n as i32) - (-(1.0 - a)).powi(n as i32);
                factor * self.chord_integral(k, n)
            }
            Shape::Contour(_) if n == 0 => 0.0,
            Shape::Contour(c) => f64::from(n) * c.region_moment(k, n - 1),
        }
    }

    /// The area S = int_0^l c(r) dr (m^2), eq. (10).
    pub fn area(&self) -> f64 {
        self.chord_integral(0, 1)
    }

    /// The aspect ratio AR = l^2 / S, eq. (11).
    pub fn aspect_ratio(&self) -> f64 {
        self.span * self.span / self.area()
    }

    /// The mean chord c_bar = S / l (m), eq. (12).
    pub fn mean_chord(&self) -> f64 {
        self.area() / self.span
    }

    /// The k-th moment of area S_k = int_0^l r^k c(r) dr (m^(k+2)), eq. (14).
    pub fn area_moment(&self, k: u32) -> f64 {
        self.chord_integral(k, 1)
    }

    /// The non-dimensional radius of the k-th moment of area,
    /// r~_k = (S_k / (S l^k))^(1/k), eq. (15). `k >= 1`.
    pub fn radius_of_moment(&self, k: u32) -> f64 {
        let kf = k as f64;
        (self.area_moment(k) / (self.area() * self.span.powi(k as i32))).powf(1.0 / kf)
    }

    /// The normalised virtual mass v~ = int_0^1 c~^2 dr~ = l int_0^l c^2 dr / S^2, eq. (16).
    pub fn virtual_mass(&self) -> f64 {
        let s = self.area();
        self.span * self.chord_integral(0, 2) / (s * s)
    }

    /// The non-dimensional radius of the k-th moment of virtual mass,
    /// r~_k(v) = ((1/v~) int_0^1 c~^2 r~^k dr~)^(1/k), eq. (17). `k >= 1`.
    pub fn virtual_mass_radius(&self, k: u32) -> f64 {
        let ratio =
            self.chord_integral(k, 2) / (self.chord_integral(0, 2) * self.span.powi(k as i32));
        ratio.powf(1.0 / k as f64)
    }

    /// The centre of pressure of a force per unit span proportional to r^2 c(r) (a wing in
    /// pure flapping): S_3 / S_2 = l r~_3^3 / r~_2^2 (m). See erratum 1: Table 1's r_cp is
    /// [`paper_centre_of_pressure`](Self::paper_centre_of_pressure) instead.
    pub fn centre_of_pressure(&self) -> f64 {
        self.area_moment(3) / self.area_moment(2)
    }

    /// The quantity Table 1 prints as r_cp: l r~_3 / r~_2 (m). It lies beyond the wing tip
    /// for the Monarch (erratum 1) and is kept only for the comparison with Table 1.
    pub fn paper_centre_of_pressure(&self) -> f64 {
        self.span * self.radius_of_moment(3) / self.radius_of_moment(2)
    }

    /// All the parameters of section III.A at once.
    pub fn parameters(&self) -> WingParameters {
        WingParameters {
            span: self.span,
            area: self.area(),
            aspect_ratio: self.aspect_ratio(),
            mean_chord: self.mean_chord(),
            r: [
                self.radius_of_moment(1),
                self.radius_of_moment(2),
                self.radius_of_moment(3),
            ],
            area_moments: [
                self.area_moment(1),
                self.area_moment(2),
                self.area_moment(3),
            ],
            virtual_mass: self.virtual_mass(),
            r_virtual: [self.virtual_mass_radius(1), self.virtual_mass_radius(2)],
            centre_of_pressure: self.centre_of_pressure(),
            paper_centre_of_pressure: self.paper_centre_of_pressure(),
        }
    }

    /// The mass centre nu_R of the right wing as a uniform thin plate, from the joint, in
    /// F_R (m), section V.A with eq. (43):
    /// `nu_x = (1/S) int (c_LE^2 - c_TE^2)/2 dy`, `nu_y = (1/S) int c y dy = r~_1 l`, `nu_z = 0`.
    pub fn plate_mass_centre(&self) -> Vec3 {
        let s = self.area();
        Vec3::new(
            0.5 * self.edge_integral(0, 2) / s,
            self.chord_integral(1, 1) / s,
            0.0,
        )
    }

    /// The inertia J_R of the right wing as a uniform thin plate of mass `mass`, about the
    /// joint, in F_R (kg m^2), section V.A with eq. (44):
    /// `J_xx = (m/S) int y^2 c dy`, `J_xy = -(m/S) int y (c_LE^2 - c_TE^2)/2 dy`,
    /// `J_yy = (m/S) int (c_LE^3 - c_TE^3)/3 dy`, `J_zz = J_xx + J_yy`, the rest zero.
    pub fn plate_inertia(&self, mass: f64) -> Mat3 {
        let density = mass / self.area();
        let j_xx = density * self.chord_integral(2, 1);
        let j_xy = -density * 0.5 * self.edge_integral(1, 2);
        let j_yy = density * self.edge_integral(0, 3) / 3.0;
        Mat3::new(j_xx, j_xy, 0.0, j_xy, j_yy, 0.0, 0.0, 0.0, j_xx + j_yy)
    }
}
