//! A thorax carrying any number of prescribed links: the reduced models (62) and (63) for
//! an insect with several wing pairs (not in the paper, whose Monarch has one pair).
//!
//! In (62) and (63) every hinged body is prescribed, so only the thorax rows of (57) are
//! solved, with the joint motion known. Those rows are the balance of linear momentum of
//! the whole vehicle (F_I) and of angular momentum about the thorax mass centre (F_B): a
//! virtual rotation of the thorax with the joints locked turns every link with it (see
//! [`crate::forces`]). [`LinkedBody`] writes them in Newton-Euler form, link by link, so
//! that the number of links is a runtime list built once and the system solved stays
//! fixed-size, 6x6 for (62) and 3x3 for (63). With `c_i = mu_i + Q_i nu_i` the link's mass
//! centre in F_B, `c_i' = Q_i (Omega_i x nu_i)` and `c_i'' = Q_i (Omega_i x (Omega_i x
//! nu_i) + Omega_i_dot x nu_i)` its rates relative to the thorax, and `omega_i = Q_i^T Omega
//! + Omega_i` its absolute angular velocity (F_i):
//!
//! ```text
//! m x_ddot - R sum m_i hat(c_i) Omega_dot + R sum m_i b_i                     = f_x
//! sum m_i hat(c_i) R^T x_ddot + J_x Omega_dot + Omega x J_B Omega
//!     + sum [m_i c_i x b_i + Q_i (J_ci (Omega_i_dot - Omega_i x Q_i^T Omega)
//!            + omega_i x J_ci omega_i)]                                       = f_Omega
//! b_i = Omega x (Omega x c_i) + 2 Omega x c_i' + c_i''
//! J_x = J_B + sum (Q_i J_ci Q_i^T - m_i hat(c_i)^2)
//! f_x = R sum_wings Q_i F_i + m g e3
//! f_Omega = sum_wings (mu_i x Q_i F_i + Q_i M_i) + sum m_i c_i x g R^T e3
//! ```
//!
//! `J_ci` is the link's inertia about its own mass centre (F_i), `m` the total mass. These
//! are the first six rows of (57) with `J_g` (54), `L_g` (57, 64), `ad*` (56), `f_g` (49)
//! and `f_a` (52) summed over the hinged bodies; the tests check them against the
//! Lagrangian implementation ([`crate::PrescribedWingsModel`]) for the Monarch, and by
//! conservation laws, energy balance and finite differences of the momenta on a four-wing
//! insect.
//!
//! - [`LinkedBody`], [`PrescribedLink`]: the thorax, its links and their kinematics and
//!   wing models; [`LinkedBody::thorax_acceleration`] (62),
//!   [`LinkedBody::position_acceleration`] (63).
//! - [`LinkedWingsModel`] (62, `State<1, 9>`) and [`LinkedThoraxModel`] (63,
//!   `State<0, 6>`): the right-hand sides.
//! - [`LinkedOutputs`]: loads, joint torques (61), powers, energies and momenta of one
//!   instant ([`LinkedBody::outputs`]).

mod body;
mod models;
mod outputs;

pub use body::{
    LinkedBody, LinkedEvaluation, PrescribedLink, ThoraxMotion, pair_models, pair_models_at,
    pair_reynolds_numbers,
};
pub use models::{LinkedThoraxModel, LinkedWingsModel};
pub use outputs::LinkedOutputs;
