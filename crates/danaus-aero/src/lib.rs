//! # danaus-aero
//!
//! Quasi-steady blade-element aerodynamics of a flapping wing (paper section III), without
//! the fast-flapping assumption: every chord sees the thorax's translation and rotation,
//! the wing's rotation and a uniform wind.
//!
//! - [`velocity`]: chord velocity relative to the wind `U(r)` and its rate `U_dot(r)`,
//!   eqs. (18), (21) (erratum 6); angle of attack, eqs. (19)-(22); `||U|| alpha_dot`,
//!   eq. (34); the rotational-force sign, eq. (36).
//! - [`coefficients`]: `C_L(alpha)`, `C_D(alpha)` behind [`ForceCoefficients`]:
//!   Sane-Dickinson (default), Berman-Wang, tabulated, tabulated over the signed angle
//!   ([`SignedTabulated`], cambered wings).
//! - [`coefficient_table`]: [`CoefficientTable`], the piecewise-polynomial `C_L`, `C_D`
//!   that replaces the trigonometric calls of the smooth models on the hot path (to 1e-14).
//! - [`quadrature`]: Gauss-Legendre nodes and weights, the spanwise [`BladeElements`].
//! - [`options`]: [`AeroOptions`] (serde, for the scenario TOML): node count, coefficient
//!   model, velocity model, pitching axis, optional terms, span splitting;
//!   [`AeroOptions::for_insect`] reads a species file's `[aero]` table.
//! - [`state`]: inputs [`ThoraxState`], [`WingState`]; outputs [`WingLoad`] (resultant and
//!   breakdown), [`AffineWingLoad`] (the load with its exact sensitivity to the
//!   accelerations) and [`SpanwiseDistribution`] (per node, for plots).
//! - [`model`]: [`QuasiSteadyModel`]: lift (23)-(24), drag (25)-(26), their moments (27),
//!   (32), rotational force (33)-(38), optional added mass and rotational drag, integrated
//!   over the span with the span split where `U1` or `U3` changes sign;
//!   [`QuasiSteadyModel::wing_load_affine`] adds the load's linear sensitivity to the
//!   accelerations in the same pass; [`QuasiSteadyModel::hinge_load`] puts each force at
//!   its chordwise point ([`ChordwiseOptions`]) and gives the hinge power `-M . Omega_i`
//!   and the vehicle power ([`HingeLoad`]); [`QuasiSteadyModel::for_wing_pairs`] builds one
//!   model per mirror pair of an insect's wings (fore and hind wings).
//! - [`induced`] (not in the paper): the momentum induced flow of a wing pair,
//!   [`momentum_inflow`] (Glauert), [`induced_power`], [`tandem_wake`] and the dynamic
//!   inflow [`DynamicInflow`] (Pitt-Peters), with [`InducedFlowOptions`].
//! - [`body`] (not in the paper): thorax and abdomen as slender bodies of revolution,
//!   [`SlenderBody`], [`body_load`] (Allen-Perkins cross-flow drag, laminar axial drag),
//!   with [`BodyAeroOptions`].
//! - [`validity`]: the advance ratio and Reynolds number of a flight condition against
//!   the ranges of insect flight, [`validity::check`] returning typed
//!   [`validity::ValidityWarning`]s.
//! - [`AeroProfile`]: `paper`, `as-run`, `extended`, the starting points of
//!   [`AeroOptions`]; [`LiftingLineSuction`], the first-principles coefficients, and
//!   [`CoefficientModel::fitted_range`] for the fitted ones. See `docs/aerodynamics.md`.
//!
//! Design notes, the equation table and the quadrature convergence study are in
//! `docs/equations/danaus-aero.md` of the workspace.
//!
//! ```
//! use danaus_aero::{AeroOptions, QuasiSteadyModel, ThoraxState, WingState};
//! use danaus_lie::{Mat3, Vec3, WingSide};
//! use danaus_morphology::Insect;
//!
//! let monarch = Insect::monarch();
//! let model =
//!     QuasiSteadyModel::new(monarch.wing(), monarch.air_density, AeroOptions::default()).unwrap();
//! // Thorax flying forward at 1 m/s, right wing flat, flapping down at 20 rad/s.
//! let thorax = ThoraxState { velocity: Vec3::new(1.0, 0.0, 0.0), ..ThoraxState::at_rest() };
//! let wing = WingState {
//!     side: WingSide::Right,
//!     root: monarch.right_wing_root(),
//!     attitude: Mat3::identity(),
//!     angular_velocity: Vec3::new(20.0, 0.0, 0.0),
//!     angular_acceleration: Vec3::zeros(),
//! };
//! let load = model.wing_load(&thorax, &wing, &Vec3::zeros());
//! assert!(load.force.z < 0.0); // lift points dorsally (-e3) on a downstroke
//! assert!((load.force - (load.lift + load.drag + load.rotational)).norm() < 1e-15);
//!
//! // Any planform from a span and a chord function, here an elliptic wing.
//! let (l, c0) = (0.06, 0.03);
//! let ellipse = QuasiSteadyModel::from_chord(
//!     l,
//!     move |r| c0 * (1.0 - (r / l).powi(2)).max(0.0).sqrt(),
//!     1.225,
//!     AeroOptions::default(),
//! )
//! .unwrap();
//! assert!(ellipse.wing_load(&thorax, &wing, &Vec3::zeros()).lift.norm() > 0.0);
//! ```

#![warn(missing_docs)]

pub mod body;
pub mod coefficient_table;
pub mod coefficients;
pub mod induced;
pub mod model;
pub mod options;
pub mod quadrature;
pub mod state;
pub mod validity;
pub mod velocity;

mod error;

pub use body::{BodyAeroOptions, BodyLoad, SlenderBody, body_load};
pub use coefficient_table::CoefficientTable;
pub use coefficients::{
    BermanWang, CoefficientModel, FittedRange, ForceCoefficients, LiftingLineSuction, ProfileDrag,
    SaneDickinson, SignedTabulated, Tabulated,
};
pub use error::AeroError;
pub use induced::{
    ActuatorDisc, DynamicInflow, FreeFlightWake, InducedFlowOptions, InflowSolution, induced_power,
    momentum_inflow, tandem_wake,
};
pub use model::QuasiSteadyModel;
pub use options::PitchAxisSource;
pub use options::{
    AddedMassForm, AeroOptions, AeroProfile, COEFFICIENT_SCALE_RANGE, ChordwiseOptions,
    DEFAULT_NODES, SpanQuadrature, VelocityModel,
};
pub use quadrature::{BladeElement, BladeElements, gauss_legendre};
pub use state::{
    AffineWingLoad, ElementLoad, HingeLoad, SpanwiseDistribution, ThoraxState, WingLoad, WingState,
};
pub use velocity::{ChordVelocity, angle_of_attack, norm_u_alpha_dot};

// The types the public signatures name, reachable from this crate alone.
pub use danaus_lie::{Mat3, Vec3, WingSide};
pub use danaus_morphology::WingPlanform;
