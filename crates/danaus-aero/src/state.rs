//! What the wing sees of the thorax and of itself, and what the air gives back.

use danaus_lie::{Mat3, Vec3, WingSide};
use nalgebra::SMatrix;

/// The thorax state as the wing sees it (paper section II.A).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThoraxState {
    /// Attitude `R` (F_B -> F_I), eq. (1).
    pub attitude: Mat3,
    /// Velocity of the thorax mass centre `x_dot`, resolved in F_I (m/s).
    pub velocity: Vec3,
    /// Angular velocity `Omega`, resolved in F_B (rad/s), eq. (1).
    pub angular_velocity: Vec3,
    /// Acceleration `x_ddot`, resolved in F_I (m/s^2); enters `U_dot` for the rotational
    /// force and the added mass.
    pub acceleration: Vec3,
    /// Angular acceleration `Omega_dot`, resolved in F_B (rad/s^2).
    pub angular_acceleration: Vec3,
}

impl ThoraxState {
    /// A thorax at rest with attitude `R = I`.
    pub fn at_rest() -> Self {
        Self {
            attitude: Mat3::identity(),
            velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            acceleration: Vec3::zeros(),
            angular_acceleration: Vec3::zeros(),
        }
    }
}

/// One wing's state relative to the thorax (paper section II.B).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingState {
    /// Which wing: sets the chord position `+r e2` (right) or `-r e2` (left) in the wing frame.
    pub side: WingSide,
    /// Wing root `mu_i`: thorax mass centre -> joint, resolved in F_B (m).
    pub root: Vec3,
    /// Attitude `Q_i` (F_i -> F_B), eqs. (3), (6).
    pub attitude: Mat3,
    /// Angular velocity `Omega_i` relative to the thorax, resolved in F_i, eqs. (4)-(8).
    pub angular_velocity: Vec3,
    /// Angular acceleration `d/dt Omega_i`, resolved in F_i.
    pub angular_acceleration: Vec3,
}

/// The aerodynamic load on one wing: resultant force and moment about the wing root,
/// resolved in the wing frame F_i, with the breakdown by mechanism. `force` is the sum of
/// the five force parts and `moment` of the five moment parts; disabled parts are zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingLoad {
    /// Resultant aerodynamic force (N), F_i.
    pub force: Vec3,
    /// Resultant moment about the wing root (N m), F_i; eqs. (27), (32) plus the other parts.
    pub moment: Vec3,
    /// Translational lift `L_i`, eqs. (24), (29).
    pub lift: Vec3,
    /// Translational drag `D_i`, eqs. (26), (31) (erratum 5: the left drag is in F_L).
    pub drag: Vec3,
    /// Rotational force `F_rot`, eq. (38).
    pub rotational: Vec3,
    /// Added-mass force (Sane & Dickinson 2002); zero unless enabled.
    pub added_mass: Vec3,
    /// Rotational (pitch-damping) drag; zero unless enabled.
    pub rotational_drag: Vec3,
    /// Moment of the lift about the root.
    pub lift_moment: Vec3,
    /// Moment of the drag about the root.
    pub drag_moment: Vec3,
    /// Moment of the rotational force about the root (`M_rot_R`, `M_rot_L`).
    pub rotational_moment: Vec3,
    /// Moment of the added-mass force about the root.
    pub added_mass_moment: Vec3,
    /// Moment of the rotational drag about the root.
    pub rotational_drag_moment: Vec3,
}

impl WingLoad {
    /// All parts zero.
    pub fn zero() -> Self {
        let z = Vec3::zeros();
        Self {
            force: z,
            moment: z,
            lift: z,
            drag: z,
            rotational: z,
            added_mass: z,
            rotational_drag: z,
            lift_moment: z,
            drag_moment: z,
            rotational_moment: z,
            added_mass_moment: z,
            rotational_drag_moment: z,
        }
    }

    /// `true` if every component of every part is finite.
    pub fn is_finite(&self) -> bool {
        [
            self.force,
            self.moment,
            self.lift,
            self.drag,
            self.rotational,
            self.added_mass,
            self.rotational_drag,
            self.lift_moment,
            self.drag_moment,
            self.rotational_moment,
            self.added_mass_moment,
            self.rotational_drag_moment,
        ]
        .iter()
        .all(|v| v.iter().all(|x| x.is_finite()))
    }
}

/// One wing's aerodynamic moment with every force at its chordwise point, and the powers,
/// from [`crate::QuasiSteadyModel::hinge_load`]. Forces and moments in F_i, moments about
/// the wing root.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HingeLoad {
    /// Resultant force (N), `wing_load`'s to round-off.
    pub force: Vec3,
    /// Moment about the root of the forces at their points of application (N m); its
    /// `e2` component is the aerodynamic moment about the span (pitching) axis.
    pub moment: Vec3,
    /// `-M . Omega_i` (W): the power the hinge supplies against the air through the wing's
    /// rotation relative to the thorax (what CFD codes report as aerodynamic power).
    pub hinge_power: f64,
    /// `F . v_root + M . (Q^T Omega)` (W): the power of this wing's load on the thorax's
    /// motion, its share of `xi . f_a` (v_root the joint's inertial velocity in F_i). The
    /// rate of aerodynamic work on the wing is `vehicle_power - hinge_power`.
    pub vehicle_power: f64,
}

/// A wing load together with its exact linear sensitivity to the accelerations that enter
/// `U_dot` (eqs. 18, 21 differentiated): what [`crate::QuasiSteadyModel::wing_load_affine`]
/// returns in one pass over the span.
///
/// Only the rotational force (eqs. 33-37) and the added mass depend on the accelerations,
/// and both are linear in `U_dot(r) = U_0_dot + r U_1_dot` (and, for the impulse-form
/// added mass, the pitch acceleration `e2 . W_dot`) (the sign rule (35)-(36) makes
/// `|alpha_dot| sig_rot` equal to `-sgn(U3) alpha_dot`, and `-U3_dot` at `alpha = 0`); the
/// span split depends on `U` only. So for accelerations `a'` of the same state,
/// `load(a') = load(a) + d_*_d_accel (a' - a)` exactly, except at a chord with `U1 = 0`
/// exactly (`alpha = pi/2`, where eq. (34)'s one-sided value `-|U1_dot|` makes the force
/// `|U1_dot|`-shaped): there the slope on the side of the given `U1_dot` is used
/// (`U1_dot >= 0` counts as the positive side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AffineWingLoad {
    /// The load at the accelerations of the given states (equal to `wing_load`'s).
    pub load: WingLoad,
    /// `d force / d (e1.U_0_dot, e3.U_0_dot, e1.U_1_dot, e3.U_1_dot)` (wing frame): the
    /// sensitivity to the affine coefficients of `U_dot(r)`.
    pub d_force_d_rate: SMatrix<f64, 3, 4>,
    /// `d moment / d (e1.U_0_dot, e3.U_0_dot, e1.U_1_dot, e3.U_1_dot)`.
    pub d_moment_d_rate: SMatrix<f64, 3, 4>,
    /// `d force / d (x_ddot, Omega_dot, Omega_i_dot)`: columns 0-2 the thorax acceleration
    /// in F_I, 3-5 its angular acceleration in F_B, 6-8 the wing's angular acceleration
    /// relative to the thorax in F_i; the force in F_i.
    pub d_force_d_accel: SMatrix<f64, 3, 9>,
    /// `d moment / d (x_ddot, Omega_dot, Omega_i_dot)`, columns as `d_force_d_accel`.
    pub d_moment_d_accel: SMatrix<f64, 3, 9>,
    /// `d force / d (e2 . W_dot)`, the sensitivity to the wing's pitch acceleration
    /// ([`crate::ChordVelocity::frame_acceleration`]) that the impulse-form added mass's
    /// rotational term adds (zero otherwise); included in `d_force_d_accel`.
    pub d_force_d_pitch_acceleration: Vec3,
    /// `d moment / d (e2 . W_dot)`; included in `d_moment_d_accel`.
    pub d_moment_d_pitch_acceleration: Vec3,
}

/// One blade element of a [`SpanwiseDistribution`]: the flow it sees and the force per
/// unit span it produces (N/m), resolved in the wing frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementLoad {
    /// Spanwise position `r` (m).
    pub r: f64,
    /// Quadrature weight (m).
    pub weight: f64,
    /// Chord `c(r)` (m).
    pub chord: f64,
    /// Chord velocity relative to the wind `U(r)`, eqs. (18), (21) (m/s).
    pub velocity: Vec3,
    /// Its time derivative `U_dot(r)` (m/s^2).
    pub velocity_rate: Vec3,
    /// Angle of attack `alpha(r) in [0, pi/2]` (rad), eqs. (19)-(22).
    pub alpha: f64,
    /// `||U|| alpha_dot`, eq. (34) (m/s^2... i.e. (m/s)(rad/s)).
    pub norm_u_alpha_dot: f64,
    /// Lift per unit span, eq. (23).
    pub lift: Vec3,
    /// Drag per unit span, eq. (25).
    pub drag: Vec3,
    /// Rotational force per unit span, eq. (37).
    pub rotational: Vec3,
    /// Added-mass force per unit span.
    pub added_mass: Vec3,
    /// Rotational drag per unit span.
    pub rotational_drag: Vec3,
    /// The impulse-form added mass's moment per unit span about the element's span-axis
    /// point `s r e2` beyond that of its force there (the mid-chord lever arm, the Munk
    /// moment and the angular impulse's rate; [`crate::AddedMassForm::Impulse`]); zero
    /// otherwise. `sum_k weight_k (s r_k e2 x added_mass_k + added_mass_moment_k)` is
    /// `wing_load`'s `added_mass_moment`.
    pub added_mass_moment: Vec3,
}

impl ElementLoad {
    /// Total force per unit span (N/m).
    pub fn force(&self) -> Vec3 {
        self.lift + self.drag + self.rotational + self.added_mass + self.rotational_drag
    }
}

/// The spanwise distribution of one wing's flow and load, root to tip (for plots).
#[derive(Debug, Clone, PartialEq)]
pub struct SpanwiseDistribution {
    /// Which wing.
    pub side: WingSide,
    /// One entry per quadrature node.
    pub elements: Vec<ElementLoad>,
}
