//! The per-element path of the model: the forces of one blade element from its flow
//! (`terms`, eqs. (23), (25), (33)-(37) and the optional terms) and the spanwise
//! distribution built from them ([`QuasiSteadyModel::spanwise`]); the hot path
//! `accumulate` reproduces these sums to round-off.

use danaus_lie::Vec3;
use danaus_lie::so3::{self, Axis};

use super::QuasiSteadyModel;
use crate::velocity::{ChordVelocity, angle_of_attack, norm_u_alpha_dot, rotational_sign, sgn};
use crate::{
    AddedMassForm, ElementLoad, ForceCoefficients, SpanwiseDistribution, ThoraxState, WingState,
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
}

impl<C: ForceCoefficients> QuasiSteadyModel<C> {
    /// The per-unit-span forces of one element seeing chord velocity `u` and rate `u_dot`.
    #[inline]
    pub(super) fn terms(
        &self,
        c: f64,
        u: &Vec3,
        u_dot: &Vec3,
        (frame_rate, pitch_rate): (&Vec3, f64),
        floor: f64,
    ) -> Terms {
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
            let lift = (q * c_l) * e2_u;
            // eq. (25)
            let drag = (-q * c_d) * u;
            let nad = norm_u_alpha_dot(u, u_dot);
            let rotational = if self.options.rotational_force {
                // eqs. (33), (35)-(37)
                let sig = rotational_sign(u, u_dot, alpha, nad);
                Vec3::new(0.0, 0.0, rho * self.c_rot * nad.abs() * sig * c * c)
            } else {
                zero
            };
            (alpha, nad, lift, drag, rotational)
        } else {
            (0.0, 0.0, zero, zero, zero)
        };
        let added_mass = if self.options.added_mass {
            // Virtual mass of a plate section, rho pi c^2 / 4, times the normal acceleration.
            let m_a = 0.25 * std::f64::consts::PI * rho * c * c;
            let mut f = Vec3::new(0.0, 0.0, -m_a * u_dot.z);
            if self.options.added_mass_form == AddedMassForm::Impulse {
                // -m_a U_n (W x e3), W x e3 = (W2, -W1, 0).
                let w = frame_rate;
                f += -m_a * u.z * Vec3::new(w.y, -w.x, 0.0);
            }
            f
        } else {
            zero
        };
        let rotational_drag = if self.options.rotational_drag {
            let k = 0.5
                * rho
                * self.options.rotational_drag_coefficient
                * self.rotational_drag_lever
                * c
                * c
                * c;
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
        self.for_each_node(&field, |r, weight, chord| {
            let u = field.velocity(r);
            let u_dot = field.velocity_rate(r);
            // The element frame: the wing frame turned by the twist tau(r) about e2.
            let ry = so3::exp_axis(Axis::Y, self.twist * r / self.elements.span());
            let back = ry.transpose();
            let mut t = self.terms(
                chord,
                &(back * u),
                &(back * u_dot),
                (&(back * field.frame_rate), field.pitch_rate),
                field.speed_floor(r),
            );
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
            });
        });
        SpanwiseDistribution {
            side: wing.side,
            elements,
        }
    }
}
