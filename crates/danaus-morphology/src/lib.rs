//! # danaus-morphology
//!
//! The morphology of a flapping-wing insect for the Danaus flight-dynamics model, the
//! Monarch butterfly by default (paper sections III.A and V.A, Table 1):
//!
//! - [`planform`]: the wing planform [`WingPlanform`] — chord c(r), leading and trailing
//!   edges, built from measured samples by least-squares polynomial fits or from
//!   Ellington's beta distribution — and its parameters S, AR, c_bar, S_k, r~_k, v~, r~_k(v)
//!   and centres of pressure (eqs. 10-17), with exact spanwise integrals; the thin-plate
//!   mass centre and inertia of section V.A.
//! - [`measured`]: [`MeasuredPlanform`], a planform through measured edge samples by
//!   shape-preserving piecewise cubics, with exact spanwise integrals.
//! - [`contour`]: [`ContourPlanform`], a planform from a closed contour of points, a
//!   polygon integrated exactly (Green's theorem per edge), with piecewise-linear edges.
//! - [`mass`]: [`RigidLink`] (a wing or the abdomen hinged to the thorax, eqs. 43-44),
//!   [`MassModel`], cylinder inertias and the parallel-axis shift.
//! - [`insect`]: [`Insect`], thorax, abdomen, wings, air density (and optionally viscosity)
//!   and gravity, with TOML load and save and the embedded Monarch [`Insect::monarch`]; an
//!   optional `[aero]` table kept for the aerodynamics layer ([`Insect::aero_section`]);
//!   further mirror pairs of wings (`[[wing_pairs]]`, hind wings) with their own planform,
//!   mass and hinge ([`Insect::wing_pairs`], [`WingPair`]).
//!   The species files `data/species/*.toml` of the workspace (Monarch, fruit fly,
//!   bumblebee, hawkmoth) are in this format.
//! - [`polynomial`]: polynomials in the scaled span `r / l`, their QR least-squares fit and
//!   exact moments.
//! - [`table1`]: the derived Monarch parameters beside the paper's Table 1.
//!
//! ```
//! use danaus_morphology::Insect;
//! let monarch = Insect::monarch();
//! let wing = monarch.wing();
//! assert!((wing.area() - 1.2751e-3).abs() < 1e-6);
//! let m = monarch.mass_model();
//! assert!((m.total_mass() - (1.485e-4 + 1.092e-4 + 2.0 * 2.51e-5)).abs() < 1e-12);
//! ```

#![warn(missing_docs)]

pub mod contour;
pub mod insect;
pub mod mass;
pub mod measured;
pub mod planform;
pub mod polynomial;
mod special;
pub mod table1;

mod error;

pub use contour::ContourPlanform;
pub use danaus_lie::{Mat3, Vec3};
pub use error::MorphologyError;
pub use insect::{
    INERTIA_SCALE_RANGE, Insect, InsectSpec, Segment, WingMassCentre, WingPair, WingPairSpec,
    WingSpec,
};
pub use mass::{MassModel, RigidLink};
pub use measured::MeasuredPlanform;
pub use planform::{
    BetaPlanform, CHORD_ROUND_OFF, MAX_LENGTH, MIN_LENGTH, PlanformSamples, PlanformSpec,
    WingParameters, WingPlanform,
};
pub use table1::{Table1Row, table1_comparison};
