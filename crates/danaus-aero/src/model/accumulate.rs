//! The hot path of the model: the wing load summed over the span nodes in one pass, with
//! the load's sensitivity to the accelerations when asked (`accumulate`, used by
//! [`QuasiSteadyModel::wing_load`] and [`QuasiSteadyModel::wing_load_affine`]).

use std::f64::consts::PI;

use super::added_mass::AddedMassField;
use super::{CoefficientScales, QuasiSteadyModel};
use crate::velocity::{ChordVelocity, sgn};
use crate::{AddedMassForm, ForceCoefficients, PitchAxisSource, WingLoad};
use danaus_lie::Vec3;

/// The sensitivity sums of one pass (see [`QuasiSteadyModel::accumulate`]).
pub(super) struct Sensitivity {
    /// Moments of the gradient of the `e3` force density (wing frame).
    pub(super) mz: [f64; 6],
    /// Moments of the gradient of the `e1` force density (twist).
    pub(super) mx: [f64; 6],
    /// The gradient of the `e2` moment of the chordwise lever arms:
    /// `[sum w gx, sum w gz, sum w r gx, sum w r gz]` of `-x` times the force gradient.
    pub(super) my: [f64; 4],
    /// `d force / d (e2 . W_dot)` (impulse-form added mass).
    pub(super) force_pitch: Vec3,
    /// `d moment / d (e2 . W_dot)`.
    pub(super) moment_pitch: Vec3,
}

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
    ///
    /// `EXT` adds the terms that need the chord's geometry (the leading edge `c_LE(r)` of
    /// each node): the chordwise lever arms of [`crate::AeroOptions::chordwise`] (an `e2`
    /// moment `-x f_3'` of an element-frame force `f'` at `x e1'`), the planform's own
    /// pitching axis ([`PitchAxisSource::Planform`]) and the impulse-form added mass with
    /// its rotational term, Munk moment and rotational inertia. Without `EXT` the code is
    /// the paper's model as before, bit for bit.
    ///
    /// `scales` multiply the lift, drag and rotational forces where they are formed
    /// ([`CoefficientScales::UNIT`]: the unscaled model, bit for bit).
    #[inline(always)]
    pub(super) fn accumulate<const SENS: bool, const TWIST: bool, const EXT: bool>(
        &self,
        field: &ChordVelocity,
        s: f64,
        scales: &CoefficientScales,
    ) -> (WingLoad, Sensitivity) {
        let rho = self.air_density;
        let rot_on = self.options.rotational_force;
        let am_on = self.options.added_mass;
        let am_impulse = self.options.added_mass_form == AddedMassForm::Impulse;
        // Untwisted, the impulse form's span sums are planform moments (`added_mass`).
        let am_closed = EXT && am_on && am_impulse && !TWIST;
        let rd_on = self.options.rotational_drag;
        let chordwise = self.options.chordwise;
        let station_axis = self.options.pitch_axis_source == PitchAxisSource::Planform;
        let k_rot = rho * self.c_rot * scales.rotational;
        let k_am = -0.25 * std::f64::consts::PI * rho;
        let pr = field.pitch_rate;
        let k_rd = 0.5
            * rho
            * self.options.rotational_drag_coefficient
            * self.rotational_drag_lever
            * (pr * pr.abs());
        // Per station: k_rd without the scalar lever integral (the planform's instead).
        let k_rd_station = 0.5 * rho * self.options.rotational_drag_coefficient * (pr * pr.abs());
        let (u0, u1, ud0, ud1) = (field.u0, field.u1, field.u0_dot, field.u1_dot);
        let w = field.frame_rate;
        let w_dot_y = field.frame_acceleration.y;
        // twist angle per metre of span: tau(r) = twist r / l
        let twist_rate = self.twist / self.elements.span();
        // [w f, w r f] sums, wing frame: lift x, lift z, drag x, drag z, rotational z,
        // added-mass z, rotational-drag z, added-mass x, (unused), rotational x,
        // rotational-drag x.
        let mut f = [[0.0f64; 2]; 11];
        // Moments of the sensitivity of the e3 (mz) and e1 (mx) force densities.
        let mut mz = [0.0; 6];
        let mut mx = [0.0; 6];
        let mut my = [0.0; 4];
        // [w f, w r f] of the added mass along e2 (impulse form).
        let mut am_y = [0.0f64; 2];
        // EXT: the e2 moments of the chordwise lever arms (lift, drag, rotational, added
        // mass), the impulse form's moment beyond s r e2 x F, and its pitch-acceleration
        // sensitivities.
        let mut pitch = [0.0f64; 4];
        let mut am_moment = Vec3::zeros();
        let mut force_pitch = Vec3::zeros();
        let mut moment_pitch = Vec3::zeros();
        self.for_each_node::<EXT>(field, |r, wt, c, le| {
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
            // The sensitivity (gx', gz') of an element-frame e3' force at the chordwise
            // point `lever` to (udx', udz'): in wing-frame rates (Gx, Gz) = (c gx' + s gz',
            // -s gx' + c gz'), the force along Ry e3 = (s, 0, c).
            let mut sens = |gx: f64, gz: f64, lever: f64| {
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
                if EXT && lever != 0.0 {
                    my[0] -= wt * lever * gx;
                    my[1] -= wt * lever * gz;
                    my[2] -= wr * lever * gx;
                    my[3] -= wr * lever * gz;
                }
            };
            // A chordwise fraction `d` from the edge that meets the flow (the leading edge
            // when the chord moves towards +e1'), as an offset along e1' from the span axis.
            let at = |d: f64| {
                if ux >= 0.0 {
                    le - d * c
                } else {
                    le - c + d * c
                }
            };
            let speed = (ux * ux + uz * uz).sqrt();
            if speed > field.speed_floor(r) {
                let (a1, a3) = (ux.abs(), uz.abs());
                let q = 0.5 * rho * c * speed;
                // C_L with the sign rule of eq. (23) applied (times +-1 or 0, exact), C_D,
                // and (for the chordwise centre of pressure only) alpha itself.
                let with_angle = EXT && chordwise.is_some();
                let (c_l, c_d, alpha) = match &self.table {
                    // C_L, C_D (and alpha) at alpha = atan2(|U3|, |U1|) without the
                    // arctangent.
                    Some(t) if with_angle => {
                        let (l, d, alpha) = t.eval_with_angle(a1, a3);
                        (l * sgn(ux * uz), d, alpha)
                    }
                    Some(t) => {
                        let (l, d) = t.eval(a1, a3);
                        (l * sgn(ux * uz), d, 0.0)
                    }
                    // The folded alpha through one `atan`, or a signed model's own angle.
                    None => {
                        let (l, d) = self.coefficients.signed(ux, uz);
                        (l, d, if with_angle { a3.atan2(a1) } else { 0.0 })
                    }
                };
                // eq. (23): C_L q e2 x U, e2 x U = (U3, 0, -U1); eq. (25).
                let cl = q * c_l * scales.lift;
                let cd = -q * c_d * scales.drag;
                add(0, 1, cl * uz, -cl * ux);
                add(2, 3, cd * ux, cd * uz);
                let x_rot = if EXT && let Some(o) = &chordwise {
                    let x_tr = at(o.cp_offset + o.cp_slope * alpha / PI);
                    pitch[0] += wt * x_tr * cl * ux;
                    pitch[1] -= wt * x_tr * cd * uz;
                    at(o.rotational_point)
                } else {
                    0.0
                };
                if rot_on {
                    // C_rot c^2, the planform's axis x0(r) = c_LE / c: pi (0.75 c - c_LE) c.
                    let kc = if EXT && station_axis {
                        rho * PI * (0.75 * c - le) * c * scales.rotational
                    } else {
                        k_rot * c * c
                    };
                    let (rot, gx, gz) = if ux == 0.0 {
                        let side = if udx < 0.0 { -1.0 } else { 1.0 };
                        (kc * udx.abs() * sgn(uz), kc * sgn(uz) * side, 0.0)
                    } else {
                        let g = -sgn(ux) * kc / speed;
                        (g * (ux * udz - uz * udx), -g * uz, g * ux)
                    };
                    add(9, 4, 0.0, rot);
                    if EXT {
                        pitch[2] -= wt * x_rot * rot;
                    }
                    if SENS {
                        sens(gx, gz, x_rot);
                    }
                }
            }
            if am_on && !am_closed {
                // Virtual mass of a plate section, rho pi c^2 / 4 (= -g), times the normal rate.
                let g = k_am * c * c;
                if EXT && am_impulse {
                    // Kirchhoff's equations of the chord (see AddedMassForm::Impulse), element
                    // frame: mid-chord offset x_m, its normal velocity V_m and rate.
                    let x_m = le - 0.5 * c;
                    let (w1, w3) = if TWIST {
                        (cs * w.x - sn * w.z, sn * w.x + cs * w.z)
                    } else {
                        (w.x, w.z)
                    };
                    let v_m = uz - x_m * w.y;
                    let v_m_dot = udz - x_m * w_dot_y;
                    // F' = -m_a (V_m_dot e3 + V_m W' x e3), W' x e3 = (W'2, -W'1, 0).
                    let (fx, fy, fz) = (g * v_m * w.y, -g * v_m * w1, g * v_m_dot);
                    add(7, 5, fx, fz);
                    am_y[0] += wt * fy;
                    am_y[1] += wr * fy;
                    // Beyond s r e2 x F: the lever x_m e1' x F' = x_m (0, -fz, fy)'; the Munk
                    // moment -v_m x P = m_a V_m (-v_2, U1', 0)', v_2 = e2.v_root + x_m W'3;
                    // the angular impulse's rate -m_66 (W2_dot e2 + W2 W x e2),
                    // m_66 = m_a c^2 / 32, W x e2 = (-W3, 0, W1) (wing frame).
                    let v2 = field.span_velocity + x_m * w3;
                    let m66 = -g * c * c / 32.0;
                    let (e1x, e1z) = (cs, -sn);
                    let (e3x, e3z) = (sn, cs);
                    let munk_1 = g * v_m * v2;
                    am_moment.x += wt * (x_m * fy * e3x + munk_1 * e1x + m66 * w.y * w.z);
                    am_moment.y += wt * (-x_m * fz - g * v_m * ux - m66 * w_dot_y);
                    am_moment.z += wt * (x_m * fy * e3z + munk_1 * e1z - m66 * w.y * w.x);
                    if SENS {
                        sens(0.0, g, x_m);
                        // d fz / d W2_dot = -g x_m, along Ry e3; its moment at s r e2 and
                        // the e2 moments d(-x_m fz - m_66 W2_dot) / d W2_dot.
                        let k = -g * x_m;
                        force_pitch.x += wt * k * e3x;
                        force_pitch.z += wt * k * e3z;
                        moment_pitch.x += s * wr * k * e3z;
                        moment_pitch.z -= s * wr * k * e3x;
                        moment_pitch.y += wt * (g * x_m * x_m - m66);
                    }
                } else {
                    add(7, 5, 0.0, g * udz);
                    // The Sane-Dickinson force acts at mid-chord (chordwise on).
                    let x_am = if EXT && chordwise.is_some() {
                        le - 0.5 * c
                    } else {
                        0.0
                    };
                    if EXT {
                        pitch[3] -= wt * x_am * g * udz;
                    }
                    if SENS {
                        sens(0.0, g, x_am);
                    }
                }
            }
            if rd_on {
                let k = if EXT && station_axis {
                    // int_{c_TE}^{c_LE} x |x| dx, c_TE = c_LE - c.
                    let te = le - c;
                    k_rd_station * (le * le * le.abs() - te * te * te.abs()) / 3.0
                } else {
                    k_rd * c * c * c
                };
                add(10, 6, 0.0, k);
            }
        });
        if am_closed {
            let field = AddedMassField {
                u0: field.u0,
                u1: field.u1,
                u0_dot: field.u0_dot,
                u1_dot: field.u1_dot,
                w,
                w_dot_y,
                span_velocity: field.span_velocity,
            };
            let sums = self.added_mass_moments.sums(&field, k_am);
            for k in 0..2 {
                f[7][k] += sums.x[k];
                f[5][k] += sums.z[k];
                am_y[k] += sums.y[k];
            }
            am_moment += sums.moment;
            if SENS {
                let d = self.added_mass_moments.sensitivity(k_am, s);
                mz[1] += d.mz[0];
                mz[3] += d.mz[1];
                mz[5] += d.mz[2];
                my[1] += d.my[0];
                my[3] += d.my[1];
                force_pitch.z += d.force_pitch_z;
                moment_pitch.x += d.moment_pitch_x;
                moment_pitch.y += d.moment_pitch_y;
            }
        }
        let lift = Vec3::new(f[0][0], 0.0, f[1][0]);
        let drag = Vec3::new(f[2][0], 0.0, f[3][0]);
        let xz = |kx: usize, kz: usize| Vec3::new(f[kx][0], 0.0, f[kz][0]);
        // moment of (fx, 0, fz) at s r e2: s r (fz, 0, -fx); EXT: plus the e2 part.
        let moment_xz = |kx: usize, kz: usize, y: f64| Vec3::new(s * f[kz][1], y, -s * f[kx][1]);
        let mut out = WingLoad {
            force: Vec3::zeros(),
            moment: Vec3::zeros(),
            lift,
            drag,
            rotational: xz(9, 4),
            added_mass: Vec3::new(f[7][0], am_y[0], f[5][0]),
            rotational_drag: xz(10, 6),
            lift_moment: moment_xz(0, 1, if EXT { pitch[0] } else { 0.0 }),
            drag_moment: moment_xz(2, 3, if EXT { pitch[1] } else { 0.0 }),
            rotational_moment: moment_xz(9, 4, if EXT { pitch[2] } else { 0.0 }),
            // The spanwise part (am_y) has no moment about the root from s r e2: it acts
            // along e2; the impulse form's lever, Munk and rotational parts are am_moment.
            added_mass_moment: if EXT {
                moment_xz(7, 5, pitch[3]) + am_moment
            } else {
                moment_xz(7, 5, 0.0)
            },
            rotational_drag_moment: moment_xz(10, 6, 0.0),
        };
        out.force = out.lift + out.drag + out.rotational + out.added_mass + out.rotational_drag;
        out.moment = out.lift_moment
            + out.drag_moment
            + out.rotational_moment
            + out.added_mass_moment
            + out.rotational_drag_moment;
        let sens = Sensitivity {
            mz,
            mx,
            my,
            force_pitch,
            moment_pitch,
        };
        (out, sens)
    }
}
