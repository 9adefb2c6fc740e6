//! Where on the chord the blade-element forces act, and the powers that follow: the
//! [`QuasiSteadyModel::hinge_load`] pass (not part of the paper's model, which puts every
//! resultant on the span axis with zero moment, section III before eq. (18)).

use std::f64::consts::PI;

use danaus_lie::Vec3;
use danaus_lie::so3::{self, Axis};

use super::QuasiSteadyModel;
use crate::velocity::{ChordVelocity, side_sign};
use crate::{
    AddedMassForm, ChordwiseOptions, ForceCoefficients, HingeLoad, ThoraxState, WingState,
};

impl<C: ForceCoefficients> QuasiSteadyModel<C> {
    /// The aerodynamic moment about the wing root with every force at its own point of the
    /// chord, and the hinge and vehicle powers (see [`HingeLoad`]).
    ///
    /// The forces are those of [`Self::wing_load`] (the same elements, the same terms);
    /// with [`crate::AeroOptions::chordwise`] `= Some(..)` they act at the chordwise points
    /// of [`ChordwiseOptions`], measured on each chord from its leading and trailing edges
    /// relative to the span axis `e2` (the pitching axis of the kinematics). Those edges
    /// are the planform's `c_LE(r)`, `c_TE(r)` for a model built by [`Self::new`]; for a
    /// model built from a chord alone the span axis sits at the chord fraction
    /// [`crate::AeroOptions::pitch_axis`] of every station. The planform's `r = 0` is the
    /// joint. With `chordwise = None` every force acts on the span axis, as in the paper
    /// (except the impulse-form added mass, at mid-chord with its Kirchhoff moment); in
    /// every case `moment` equals `wing_load`'s to round-off (this is the per-element
    /// reference of the hot path). Never allocates.
    ///
    /// ```
    /// use danaus_aero::{AeroOptions, ChordwiseOptions, QuasiSteadyModel, ThoraxState, WingState};
    /// use danaus_lie::{Mat3, Vec3, WingSide};
    /// use danaus_morphology::Insect;
    /// let monarch = Insect::monarch();
    /// let options = AeroOptions { chordwise: Some(ChordwiseOptions::default()), ..Default::default() };
    /// let model = QuasiSteadyModel::new(monarch.wing(), monarch.air_density, options)?;
    /// let wing = WingState {
    ///     side: WingSide::Right,
    ///     root: monarch.right_wing_root(),
    ///     attitude: Mat3::identity(),
    ///     angular_velocity: Vec3::new(20.0, 0.0, 0.0), // flapping down
    ///     angular_acceleration: Vec3::zeros(),
    /// };
    /// let h = model.hinge_load(&ThoraxState::at_rest(), &wing, &Vec3::zeros());
    /// assert!(h.hinge_power > 0.0); // the hinge drives the wing against the air
    /// # Ok::<(), danaus_aero::AeroError>(())
    /// ```
    pub fn hinge_load(&self, thorax: &ThoraxState, wing: &WingState, wind: &Vec3) -> HingeLoad {
        let field = ChordVelocity::new(thorax, wing, wind, self.options.velocity);
        let s = side_sign(wing.side);
        let l = self.elements.span();
        let chordwise: Option<ChordwiseOptions> = self.options.chordwise;
        let impulse =
            self.options.added_mass && self.options.added_mass_form == AddedMassForm::Impulse;
        let mut force = Vec3::zeros();
        let mut moment = Vec3::zeros();
        self.for_each_node::<true>(&field, |r, wt, c, le| {
            let ry = so3::exp_axis(Axis::Y, self.twist * r / l);
            let flow = field.element_flow(r, &ry);
            let t = self.terms(c, le, &flow, field.speed_floor(r));
            // Fractions are measured from the edge that meets the flow: the leading edge
            // when the chord moves towards +e1 (U1 >= 0).
            let at = |d: f64| {
                if flow.u.x >= 0.0 {
                    le - d * c
                } else {
                    le - c + d * c
                }
            };
            let (x_tr, x_rot) = match &chordwise {
                None => (0.0, 0.0),
                Some(o) => (
                    at(o.cp_offset + o.cp_slope * t.alpha / PI),
                    at(o.rotational_point),
                ),
            };
            // The added mass at mid-chord: always in the impulse form (its Kirchhoff moment
            // is about mid-chord), with the chordwise points otherwise.
            let x_am = if impulse || chordwise.is_some() {
                le - 0.5 * c
            } else {
                0.0
            };
            let e1 = ry * Vec3::x();
            let y = Vec3::new(0.0, s * r, 0.0);
            for (x, f) in [
                (x_tr, t.lift + t.drag),
                (x_rot, t.rotational),
                (x_am, t.added_mass),
                (0.0, t.rotational_drag),
            ] {
                let f = ry * f;
                force += wt * f;
                moment += wt * (y + x * e1).cross(&f);
            }
            moment += wt * (ry * t.added_mass_moment);
        });
        // The joint's inertial velocity and the thorax's angular velocity, in F_i.
        let q_t = wing.attitude.transpose();
        let v_root = q_t
            * (thorax.attitude.transpose() * thorax.velocity
                + thorax.angular_velocity.cross(&wing.root));
        let omega = q_t * thorax.angular_velocity;
        HingeLoad {
            force,
            moment,
            hinge_power: -moment.dot(&wing.angular_velocity),
            vehicle_power: force.dot(&v_root) + moment.dot(&omega),
        }
    }
}
