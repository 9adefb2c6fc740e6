//! The impulse-form added mass of an untwisted wing in closed form: every one of its
//! per-node terms is a polynomial in the span station `r`, the chord `c(r)` and the
//! mid-chord offset `x_m(r) = c_LE(r) - c(r) / 2` with coefficients from the wing's
//! velocity field, so its span sums are seven planform moments times those coefficients
//! (see [`AddedMassMoments`]). The hot path ([`super::QuasiSteadyModel`]'s `accumulate`)
//! then spends a few dozen flops on the added mass instead of a few hundred per node.
//!
//! The moments are taken with the span's static quadrature (its fixed elements); a span
//! split at the sign changes of `U1`, `U3` samples the other terms at other nodes, but the
//! added mass's integrand is smooth across those points, so both are quadratures of the
//! same integral (the difference is the rule's error, tested against the per-node sum).

use danaus_lie::Vec3;

use crate::BladeElement;

/// The planform moments `M[phi] = sum_k w_k phi(r_k)` of the impulse-form added mass over
/// the span's static quadrature, with `x_m = c_LE - c / 2` the mid-chord offset from the
/// span axis.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct AddedMassMoments {
    /// `M[c^2]`.
    c2: f64,
    /// `M[r c^2]`.
    r_c2: f64,
    /// `M[r^2 c^2]`.
    r2_c2: f64,
    /// `M[c^2 x_m]`.
    c2_xm: f64,
    /// `M[r c^2 x_m]`.
    r_c2_xm: f64,
    /// `M[c^2 x_m^2]`.
    c2_xm2: f64,
    /// `M[c^4]` (the chord's rotational added inertia `m_66 = m_a c^2 / 32`).
    c4: f64,
}

/// The closed-form added-mass sums of one wing (wing frame; the names of
/// [`super::QuasiSteadyModel`]'s `accumulate` pass).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct AddedMassSums {
    /// `[sum w f_x, sum w r f_x]` of the `e1` force density.
    pub(super) x: [f64; 2],
    /// `[sum w f_y, sum w r f_y]` of the `e2` force density.
    pub(super) y: [f64; 2],
    /// `[sum w f_z, sum w r f_z]` of the `e3` force density.
    pub(super) z: [f64; 2],
    /// The moment beyond `s r e2 x F`: the mid-chord lever, Munk's moment and the rate
    /// of the angular impulse.
    pub(super) moment: Vec3,
}

/// What the added mass adds to the acceleration sensitivities (see `accumulate`'s
/// `Sensitivity`): `mz[1], mz[3], mz[5]`, `my[1], my[3]` and the pitch-acceleration
/// columns.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct AddedMassSensitivity {
    pub(super) mz: [f64; 3],
    pub(super) my: [f64; 2],
    pub(super) force_pitch_z: f64,
    pub(super) moment_pitch_x: f64,
    pub(super) moment_pitch_y: f64,
}

/// The wing's velocity field at one instant as the closed form needs it (wing frame):
/// `U = u0 + r u1` and its rate, the frame's angular velocity `w` and the `e2` component
/// of its acceleration, and the root's velocity along the span.
pub(super) struct AddedMassField {
    pub(super) u0: Vec3,
    pub(super) u1: Vec3,
    pub(super) u0_dot: Vec3,
    pub(super) u1_dot: Vec3,
    pub(super) w: Vec3,
    pub(super) w_dot_y: f64,
    pub(super) span_velocity: f64,
}

impl AddedMassMoments {
    /// The moments over `elements` with the leading edges `leading` (one per element).
    pub(super) fn new(elements: &[BladeElement], leading: &[f64]) -> Self {
        let mut m = Self::default();
        for (e, &le) in elements.iter().zip(leading) {
            let (r, c, w) = (e.r, e.chord, e.weight);
            let c2 = w * c * c;
            let x_m = le - 0.5 * c;
            m.c2 += c2;
            m.r_c2 += c2 * r;
            m.r2_c2 += c2 * r * r;
            m.c2_xm += c2 * x_m;
            m.r_c2_xm += c2 * r * x_m;
            m.c2_xm2 += c2 * x_m * x_m;
            m.c4 += c2 * c * c;
        }
        m
    }

    /// The span sums of Kirchhoff's chord loads (`AddedMassForm::Impulse`) for the field
    /// `v`, with `k_am = -pi rho / 4` (the virtual mass per unit span is `-k_am c^2`).
    ///
    /// Per node (untwisted) `V_m = U3 - x_m W2` and
    /// `F = k_am c^2 (V_m W2, -V_m W1, U3_dot - x_m W2_dot)`; the moment beyond
    /// `s r e2 x F` is the mid-chord lever `x_m e1 x F`, Munk's `m_a V_m (-v_2, U1, 0)`
    /// with `v_2` the span velocity plus `x_m W3`, and `-m_66 (W2_dot e2 + W2 W x e2)`.
    /// Each sum below is that expression with `U = u0 + r u1` expanded and the planform
    /// moments substituted.
    pub(super) fn sums(&self, v: &AddedMassField, k_am: f64) -> AddedMassSums {
        let (u0z, u1z, u0x, u1x) = (v.u0.z, v.u1.z, v.u0.x, v.u1.x);
        let (ud0z, ud1z) = (v.u0_dot.z, v.u1_dot.z);
        let (wx, wy, wz, wdy) = (v.w.x, v.w.y, v.w.z, v.w_dot_y);
        // sum w c^2 V_m and sum w r c^2 V_m.
        let s0 = u0z * self.c2 + u1z * self.r_c2 - wy * self.c2_xm;
        let s1 = u0z * self.r_c2 + u1z * self.r2_c2 - wy * self.r_c2_xm;
        // sum w c^2 (U3_dot - x_m W2_dot) and with r.
        let d0 = ud0z * self.c2 + ud1z * self.r_c2 - wdy * self.c2_xm;
        let d1 = ud0z * self.r_c2 + ud1z * self.r2_c2 - wdy * self.r_c2_xm;
        // sum w c^2 x_m V_m.
        let xv = u0z * self.c2_xm + u1z * self.r_c2_xm - wy * self.c2_xm2;
        // sum w c^2 x_m (U3_dot - x_m W2_dot).
        let xd = ud0z * self.c2_xm + ud1z * self.r_c2_xm - wdy * self.c2_xm2;
        // sum w c^2 V_m U1.
        let vu = u0z * u0x * self.c2 + (u0z * u1x + u1z * u0x) * self.r_c2 + u1z * u1x * self.r2_c2
            - wy * (u0x * self.c2_xm + u1x * self.r_c2_xm);
        // sum w m_66 = -k_am M[c^4] / 32.
        let m66 = -k_am * self.c4 / 32.0;
        // Munk: sum w m_a V_m v_2 with v_2 = span velocity + x_m W3.
        let munk = k_am * (v.span_velocity * s0 + wz * xv);
        AddedMassSums {
            x: [k_am * wy * s0, k_am * wy * s1],
            y: [-k_am * wx * s0, -k_am * wx * s1],
            z: [k_am * d0, k_am * d1],
            moment: Vec3::new(
                munk + m66 * wy * wz,
                -k_am * xd - k_am * vu - m66 * wdy,
                -k_am * wx * xv - m66 * wy * wx,
            ),
        }
    }

    /// The added mass's part of the acceleration sensitivities (untwisted), at the
    /// distance `s` (`+1` right, `-1` left) of the wing's span axis.
    pub(super) fn sensitivity(&self, k_am: f64, s: f64) -> AddedMassSensitivity {
        AddedMassSensitivity {
            mz: [k_am * self.c2, k_am * self.r_c2, k_am * self.r2_c2],
            my: [-k_am * self.c2_xm, -k_am * self.r_c2_xm],
            force_pitch_z: -k_am * self.c2_xm,
            moment_pitch_x: -s * k_am * self.r_c2_xm,
            moment_pitch_y: k_am * self.c2_xm2 + k_am * self.c4 / 32.0,
        }
    }
}
