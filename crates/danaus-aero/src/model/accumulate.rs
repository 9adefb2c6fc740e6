//! The hot path of the model: the wing load summed over the span nodes in one pass, with
//! the load's sensitivity to the accelerations when asked (`accumulate`, used by
//! [`QuasiSteadyModel::wing_load`] and [`QuasiSteadyModel::wing_load_affine`]).

use super::QuasiSteadyModel;
use crate::velocity::{ChordVelocity, sgn};
use crate::{AddedMassForm, ForceCoefficients, WingLoad};
use danaus_lie::Vec3;

impl<C: ForceCoefficients> QuasiSteadyModel<C> {
    /// The load summed over the span nodes and, with `SENS`, the moments of the gradient
    /// `(gx, gz) = d (e3 . dF) / d (e1.U_dot, e3.U_dot)` of each element's force per unit
    /// span: `[sum w gx, sum w gz, sum w r gx, sum w r gz, sum w r^2 gx, sum w r^2 gz]`.
    ///
    /// The hot path of [`Self::wing_load`]: per node only the in-plane components
    /// `(e1.U, e3.U)` and scalars are formed (every force density lies in the `e1, e3`
    /// plane, and the moment of a force `f` at `s r e2` is `s r (f3, 0, -f1)`), and the
    /// coefficients, from the [`crate::CoefficientTable`] of an analytic model (no library call)
    /// or exactly through one `atan` otherwise. The rotational force of eqs. (33)-(37) is taken
    /// in its closed form `-sgn(U1) rho C_rot c^2 (U1 U3_dot - U3 U1_dot) / ||U||`, which
    /// is `-rho C_rot c^2 U3_dot` at `alpha = 0`; at `U1 = 0` (`alpha = pi/2`) eq. (34)'s
    /// one-sided value gives `rho C_rot c^2 |U1_dot| sgn(U3)`, with the slope of the given
    /// side. It equals the private per-element `terms` (used by [`Self::spanwise`]) to
    /// round-off (tested to 1e-14).
    #[inline(always)]
    pub(super) fn accumulate<const SENS: bool, const TWIST: bool>(
        &self,
        field: &ChordVelocity,
        s: f64,
    ) -> (WingLoad, [[f64; 6]; 2]) {
        let rho = self.air_density;
        let rot_on = self.options.rotational_force;
        let am_on = self.options.added_mass;
        let am_impulse = self.options.added_mass_form == AddedMassForm::Impulse;
        let rd_on = self.options.rotational_drag;
        let k_rot = rho * self.c_rot;
        let k_am = -0.25 * std::f64::consts::PI * rho;
        let pr = field.pitch_rate;
        let k_rd = 0.5
            * rho
            * self.options.rotational_drag_coefficient
            * self.rotational_drag_lever
            * (pr * pr.abs());
        let (u0, u1, ud0, ud1) = (field.u0, field.u1, field.u0_dot, field.u1_dot);
        let w = field.frame_rate;
        // twist angle per metre of span: tau(r) = twist r / l
        let twist_rate = self.twist / self.elements.span();
        // [w f, w r f] sums, wing frame: lift x, lift z, drag x, drag z, rotational z,
        // added-mass z, rotational-drag z, added-mass x, (unused), rotational x,
        // rotational-drag x.
        let mut f = [[0.0f64; 2]; 11];
        // Moments of the sensitivity of the e3 (mz) and e1 (mx) force densities.
        let mut mz = [0.0; 6];
        let mut mx = [0.0; 6];
        // [w f, w r f] of the added mass along e2 (impulse form).
        let mut am_y = [0.0f64; 2];
        self.for_each_node(field, |r, wt, c| {
            // The element frame is the wing frame turned by tau(r) about e2: components
            // v' = Ry(tau)^T v, and back v = Ry(tau) v' (tau = 0 without twist).
            let (sn, cs) = if TWIST {
                (twist_rate * r).sin_cos()
            } else {
                (0.0, 1.0)
            };
            let (ux, uz) = (u0.x + r * u1.x, u0.z + r * u1.z);
            let (udx, udz) = (ud0.x + r * ud1.x, ud0.z + r * ud1.z);
            let (ux, uz, udx, udz) = if TWIST {
                (
                    cs * ux - sn * uz,
                    sn * ux + cs * uz,
                    cs * udx - sn * udz,
                    sn * udx + cs * udz,
                )
            } else {
                (ux, uz, udx, udz)
            };
            let wr = wt * r;
            // Add an element-frame force (vx', vz') to the wing-frame sums kx, kz.
            let mut add = |kx: usize, kz: usize, vx: f64, vz: f64| {
                let (x, z) = if TWIST {
                    (cs * vx + sn * vz, -sn * vx + cs * vz)
                } else {
                    (vx, vz)
                };
                f[kx][0] += wt * x;
                f[kx][1] += wr * x;
                f[kz][0] += wt * z;
                f[kz][1] += wr * z;
            };
            // The sensitivity (gx', gz') of an element-frame e3' force to (udx', udz'):
            // in wing-frame rates (Gx, Gz) = (c gx' + s gz', -s gx' + c gz'), the force
            // along Ry e3 = (s, 0, c).
            let mut sens = |gx: f64, gz: f64| {
                let (gx, gz) = if TWIST {
                    (cs * gx + sn * gz, -sn * gx + cs * gz)
                } else {
                    (gx, gz)
                };
                for (m, dir) in [(&mut mz, cs), (&mut mx, sn)] {
                    if TWIST || dir != 0.0 {
                        m[0] += wt * dir * gx;
                        m[1] += wt * dir * gz;
                        m[2] += wr * dir * gx;
                        m[3] += wr * dir * gz;
                        m[4] += wr * r * dir * gx;
                        m[5] += wr * r * dir * gz;
                    }
                }
            };
            let speed = (ux * ux + uz * uz).sqrt();
            if speed > field.speed_floor(r) {
                let (a1, a3) = (ux.abs(), uz.abs());
                let q = 0.5 * rho * c * speed;
                // C_L with the sign rule of eq. (23) applied (times +-1 or 0, exact), C_D.
                let (c_l, c_d) = match &self.table {
                    // C_L, C_D at alpha = atan2(|U3|, |U1|) without the arctangent.
                    Some(t) => {
                        let (l, d) = t.eval(a1, a3);
                        (l * sgn(ux * uz), d)
                    }
                    // The folded alpha through one `atan`, or a signed model's own angle.
                    None => self.coefficients.signed(ux, uz),
                };
                // eq. (23): C_L q e2 x U, e2 x U = (U3, 0, -U1); eq. (25).
                let cl = q * c_l;
                let cd = -q * c_d;
                add(0, 1, cl * uz, -cl * ux);
                add(2, 3, cd * ux, cd * uz);
                if rot_on {
                    let kc = k_rot * c * c;
                    let (rot, gx, gz) = if ux == 0.0 {
                        let side = if udx < 0.0 { -1.0 } else { 1.0 };
                        (kc * udx.abs() * sgn(uz), kc * sgn(uz) * side, 0.0)
                    } else {
                        let g = -sgn(ux) * kc / speed;
                        (g * (ux * udz - uz * udx), -g * uz, g * ux)
                    };
                    add(9, 4, 0.0, rot);
                    if SENS {
                        sens(gx, gz);
                    }
                }
            }
            if am_on {
                // Virtual mass of a plate section, rho pi c^2 / 4, times the normal rate.
                let g = k_am * c * c;
                add(7, 5, 0.0, g * udz);
                if am_impulse {
                    // -m_a U_n (W' x e3), W' x e3 = (W'2, -W'1, 0), W' = Ry^T W:
                    // velocities only, no acceleration sensitivity.
                    let w1 = if TWIST { cs * w.x - sn * w.z } else { w.x };
                    add(7, 5, g * uz * w.y, 0.0);
                    am_y[0] += wt * (-g * uz * w1);
                    am_y[1] += wr * (-g * uz * w1);
                }
                if SENS {
                    sens(0.0, g);
                }
            }
            if rd_on {
                add(10, 6, 0.0, k_rd * c * c * c);
            }
        });
        let lift = Vec3::new(f[0][0], 0.0, f[1][0]);
        let drag = Vec3::new(f[2][0], 0.0, f[3][0]);
        let xz = |kx: usize, kz: usize| Vec3::new(f[kx][0], 0.0, f[kz][0]);
        // moment of (fx, 0, fz) at s r e2: s r (fz, 0, -fx)
        let moment_xz = |kx: usize, kz: usize| Vec3::new(s * f[kz][1], 0.0, -s * f[kx][1]);
        let mut out = WingLoad {
            force: Vec3::zeros(),
            moment: Vec3::zeros(),
            lift,
            drag,
            rotational: xz(9, 4),
            added_mass: Vec3::new(f[7][0], am_y[0], f[5][0]),
            rotational_drag: xz(10, 6),
            lift_moment: moment_xz(0, 1),
            drag_moment: moment_xz(2, 3),
            rotational_moment: moment_xz(9, 4),
            // The spanwise part (am_y) has no moment about the root: it acts along e2.
            added_mass_moment: moment_xz(7, 5),
            rotational_drag_moment: moment_xz(10, 6),
        };
        out.force = out.lift + out.drag + out.rotational + out.added_mass + out.rotational_drag;
        out.moment = out.lift_moment
            + out.drag_moment
            + out.rotational_moment
            + out.added_mass_moment
            + out.rotational_drag_moment;
        (out, [mz, mx])
    }
}
