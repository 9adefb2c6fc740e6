//! The per-element path of the model: the forces of one blade element from its flow
//! (`terms`, eqs. (23), (25), (33)-(37) and the optional terms) and the spanwise
//! distribution built from them ([`QuasiSteadyModel::spanwise`]); the hot path
//! `accumulate` reproduces these sums to round-off.

use danaus_lie::Vec3;
use danaus_lie::so3::{self, Axis};

use super::QuasiSteadyModel;
use crate::velocity::{ChordVelocity, angle_of_attack, norm_u_alpha_dot, rotational_sign, sgn};
use crate::{
    AddedMassForm, ElementLoad, ForceCoefficients, PitchAxisSource, SpanwiseDistribution,
    ThoraxState, WingState,
};

/// The per-unit-span terms of one element (N/m), wing frame.
pub(super) struct Terms {
    pub(super) alpha: f64,
    pub(super) norm_u_alpha_dot: f64,
    pub(super) lift: Vec3,
    pub(super) drag: Vec3,
    pub(super) rotational: Vec3,
    pub(super) added_mass: Vec3,
    pub(super) rotational_drag: Vec3,
    /// The impulse-form added mass's moment about the element's mid-chord (the Munk
    /// moment and the angular impulse's rate), element frame; zero otherwise.
    pub(super) added_mass_moment: Vec3,
}

/// The flow of one element, element frame: `U`, `U_dot`, the frame's angular velocity
/// `W` and the rate of its `e2` part, the root's spanwise velocity, the pitch rate.
pub(super) struct Flow {
    pub(super) u: Vec3,
    pub(super) u_dot: Vec3,
    pub(super) frame_rate: Vec3,
    pub(super) pitch_acceleration: f64,
    pub(super) span_velocity: f64,
    pub(super) pitch_rate: f64,
}

impl<C: ForceCoefficients> QuasiSteadyModel<C> {
    /// The per-unit-span forces of one element seeing chord velocity `u` and rate `u_dot`.
    #[inline]
    pub(super) fn terms(&self, c: f64, le: f64, flow: &Flow, floor: f64) -> Terms {
        let (u, u_dot, frame_rate, pitch_rate) =
            (&flow.u, &flow.u_dot, &flow.frame_rate, flow.pitch_rate);
        let station_axis = self.options.pitch_axis_source == PitchAxisSource::Planform;
        let rho = self.air_density;
        let speed = (u.x * u.x + u.z * u.z).sqrt();
        let zero = Vec3::zeros();
        let (alpha, nad, lift, drag, rotational) = if speed > floor {
            let alpha = angle_of_attack(u);
            let q = 0.5 * rho * c * speed;
            // eq. (23): direction sgn(U1 U3) e2 x U, with ||e2 x U|| = ||U||.
            let e2_u = Vec3::new(u.z, 0.0, -u.x);
            let (c_l, c_d) = if self.coefficients.is_signed() {
                self.coefficients.signed(u.x, u.z)
            } else {
                (
                    self.coefficients.lift(alpha) * sgn(u.x * u.z),
                    self.coefficients.drag(alpha),
                )
            };
            // The options' coefficient scales (1: the product is exact, bit for bit).
            let sc = &self.options.scales;
            let lift = (q * c_l * sc.lift) * e2_u;
            // eq. (25)
            let drag = (-q * c_d * sc.drag) * u;
            let nad = norm_u_alpha_dot(u, u_dot);
            let rotational = if self.options.rotational_force {
                // eqs. (33), (35)-(37)
                let sig = rotational_sign(u, u_dot, alpha, nad);
                if station_axis {
                    // C_rot(r) c^2 = pi (0.75 - c_LE / c) c^2.
                    let kc = std::f64::consts::PI * (0.75 * c - le) * c;
                    Vec3::new(0.0, 0.0, rho * kc * nad.abs() * sig * sc.rotational)
                } else {
                    Vec3::new(
                        0.0,
                        0.0,
                        rho * self.c_rot * nad.abs() * sig * c * c * sc.rotational,
                    )
                }
            } else {
                zero
            };
            (alpha, nad, lift, drag, rotational)
        } else {
            (0.0, 0.0, zero, zero, zero)
        };
        let (added_mass, added_mass_moment) = if self.options.added_mass {
            // Virtual mass of a plate section, rho pi c^2 / 4, times the normal acceleration.
            let m_a = 0.25 * std::f64::consts::PI * rho * c * c;
            if self.options.added_mass_form == AddedMassForm::Impulse {
                // Kirchhoff's equations of the chord: the impulse m_a V_m e3 with V_m the
                // normal velocity at mid-chord x_m e1, the angular impulse m_66 W2 e2.
                let w = frame_rate;
                let x_m = le - 0.5 * c;
                let v_m = u.z - x_m * w.y;
                let v_m_dot = u_dot.z - x_m * flow.pitch_acceleration;
                let p = Vec3::new(0.0, 0.0, m_a * v_m);
                // -(dP/dt + W x P)
                let f = -Vec3::new(0.0, 0.0, m_a * v_m_dot) - w.cross(&p);
                // The whole velocity of the mid-chord point (the spanwise part included).
                let v =
                    Vec3::new(u.x, flow.span_velocity, u.z) + w.cross(&Vec3::new(x_m, 0.0, 0.0));
                let m66 = m_a * c * c / 32.0;
                let e2 = Vec3::y();
                let m = -v.cross(&p) - m66 * (flow.pitch_acceleration * e2 + w.y * w.cross(&e2));
                (f, m)
            } else {
                (Vec3::new(0.0, 0.0, -m_a * u_dot.z), zero)
            }
        } else {
            (zero, zero)
        };
        let rotational_drag = if self.options.rotational_drag {
            // int_{c_TE}^{c_LE} x |x| dx: the planform's, or x0's (times c^3).
            let lever = if station_axis {
                let te = le - c;
                (le * le * le.abs() - te * te * te.abs()) / 3.0
            } else {
                self.rotational_drag_lever * c * c * c
            };
            let k = 0.5 * rho * self.options.rotational_drag_coefficient * lever;
            Vec3::new(0.0, 0.0, k * pitch_rate * pitch_rate.abs())
        } else {
            zero
        };
        Terms {
            alpha,
            norm_u_alpha_dot: nad,
            lift,
            drag,
            rotational,
            added_mass,
            rotational_drag,
            added_mass_moment,
        }
    }

    /// The spanwise distribution of flow and force per unit span at every node, for plots.
    /// Allocates its result; `sum_k weight_k * element_k.force()` equals
    /// [`Self::wing_load`]'s force.
    pub fn spanwise(
        &self,
        thorax: &ThoraxState,
        wing: &WingState,
        wind: &Vec3,
    ) -> SpanwiseDistribution {
        let field = ChordVelocity::new(thorax, wing, wind, self.options.velocity);
        let mut elements = Vec::with_capacity(self.elements.len() + 4);
        self.for_each_node::<true>(&field, |r, weight, chord, le| {
            let u = field.velocity(r);
            let u_dot = field.velocity_rate(r);
            // The element frame: the wing frame turned by the twist tau(r) about e2.
            let ry = so3::exp_axis(Axis::Y, self.twist * r / self.elements.span());
            let mut t = self.terms(chord, le, &field.element_flow(r, &ry), field.speed_floor(r));
            // The mid-chord lever arm of the impulse form's force, and its own moment.
            let am_moment = if self.options.added_mass
                && self.options.added_mass_form == AddedMassForm::Impulse
            {
                let x_m = le - 0.5 * chord;
                ry * (Vec3::new(x_m, 0.0, 0.0).cross(&t.added_mass) + t.added_mass_moment)
            } else {
                Vec3::zeros()
            };
            for v in [
                &mut t.lift,
                &mut t.drag,
                &mut t.rotational,
                &mut t.added_mass,
                &mut t.rotational_drag,
            ] {
                *v = ry * *v;
            }
            elements.push(ElementLoad {
                r,
                weight,
                chord,
                velocity: u,
                velocity_rate: u_dot,
                alpha: t.alpha,
                norm_u_alpha_dot: t.norm_u_alpha_dot,
                lift: t.lift,
                drag: t.drag,
                rotational: t.rotational,
                added_mass: t.added_mass,
                rotational_drag: t.rotational_drag,
                added_mass_moment: am_moment,
            });
        });
        SpanwiseDistribution {
            side: wing.side,
            elements,
        }
    }
}

impl ChordVelocity {
    /// The flow of the element at `r` whose frame is the wing frame turned by `ry`.
    pub(super) fn element_flow(&self, r: f64, ry: &danaus_lie::Mat3) -> Flow {
        let back = ry.transpose();
        Flow {
            u: back * self.velocity(r),
            u_dot: back * self.velocity_rate(r),
            frame_rate: back * self.frame_rate,
            pitch_acceleration: self.frame_acceleration.y,
            span_velocity: self.span_velocity,
            pitch_rate: self.pitch_rate,
        }
    }
}
