//! The cycle means term by term: the blade-element load of a wing is the sum of its
//! translational lift (eqs. 23, 24), translational drag (eqs. 25, 26), rotational force
//! (eqs. 33-38), added mass and rotational drag ([`danaus_aero::WingLoad`]'s parts), so
//! its mean force, moment and power split exactly into the means of these five terms.
//!
//! Each term's power is its share of the vehicle power `-xi . f_a` of eq. (52):
//! `-(F_k . v_root + M_k . (Q^T Omega + Omega_i))`, `F_k`, `M_k` the term's force and
//! moment about the root in the wing frame. The five shares sum to the wing's vehicle
//! power (the reported power when the chordwise model is off).

use danaus_aero::WingLoad;
use danaus_lie::{Mat3, Vec3};
use serde::Serialize;

/// The number of blade-element terms ([`Terms`]).
pub const TERM_COUNT: usize = 5;

/// One term's load at one instant: force in `F_B`, moment about the thorax mass centre in
/// `F_B`, its share of the vehicle power.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TermInstant {
    /// Force in `F_B`.
    pub force_body: Vec3,
    /// Moment about the thorax mass centre in `F_B`.
    pub moment_body: Vec3,
    /// Share of the vehicle power `-xi . f_a`.
    pub power: f64,
}

impl TermInstant {
    pub(super) fn scaled(self, force: f64, moment: f64, power: f64) -> Self {
        Self {
            force_body: self.force_body / force,
            moment_body: self.moment_body / moment,
            power: self.power / power,
        }
    }
}

/// One term's cycle means.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
#[allow(non_snake_case)]
pub struct TermMeans {
    /// Mean force in `F_B`.
    pub force_body_N: [f64; 3],
    /// Mean moment about the thorax mass centre in `F_B`.
    pub moment_body_Nm: [f64; 3],
    /// Mean share of the vehicle power.
    pub power_W: f64,
}

impl TermMeans {
    /// The mean of `instants` (the periodic trapezoid rule: their plain mean).
    pub(super) fn mean_of(instants: impl Iterator<Item = TermInstant>) -> Self {
        let (mut f, mut m, mut p, mut n) = (Vec3::zeros(), Vec3::zeros(), 0.0, 0usize);
        for i in instants {
            f += i.force_body;
            m += i.moment_body;
            p += i.power;
            n += 1;
        }
        let n = n.max(1) as f64;
        Self {
            force_body_N: (f / n).into(),
            moment_body_Nm: (m / n).into(),
            power_W: p / n,
        }
    }

    /// `self + other`, component by component.
    pub fn plus(&self, other: &Self) -> Self {
        let add = |a: [f64; 3], b: [f64; 3]| [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
        Self {
            force_body_N: add(self.force_body_N, other.force_body_N),
            moment_body_Nm: add(self.moment_body_Nm, other.moment_body_Nm),
            power_W: self.power_W + other.power_W,
        }
    }

    /// `self - other`, component by component.
    pub fn minus(&self, other: &Self) -> Self {
        let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        Self {
            force_body_N: sub(self.force_body_N, other.force_body_N),
            moment_body_Nm: sub(self.moment_body_Nm, other.moment_body_Nm),
            power_W: self.power_W - other.power_W,
        }
    }
}

/// The cycle means of the five blade-element terms of a wing (or their sums over wings).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Terms {
    /// Translational lift, eqs. (23), (24).
    pub translational_lift: TermMeans,
    /// Translational drag, eqs. (25), (26).
    pub translational_drag: TermMeans,
    /// Rotational force, eqs. (33)-(38) (zero when `rotational_force = false`).
    pub rotational: TermMeans,
    /// Added mass (zero unless `added_mass`).
    pub added_mass: TermMeans,
    /// Rotational drag (zero unless `rotational_drag`).
    pub rotational_drag: TermMeans,
}

impl Terms {
    /// The names of the terms, in the order of [`Self::as_array`] (the `loads.json` keys).
    pub const NAMES: [&'static str; TERM_COUNT] = [
        "translational_lift",
        "translational_drag",
        "rotational",
        "added_mass",
        "rotational_drag",
    ];

    /// The terms in the order of [`Self::NAMES`].
    pub fn as_array(&self) -> [&TermMeans; TERM_COUNT] {
        [
            &self.translational_lift,
            &self.translational_drag,
            &self.rotational,
            &self.added_mass,
            &self.rotational_drag,
        ]
    }

    pub(super) fn from_array(t: [TermMeans; TERM_COUNT]) -> Self {
        let [
            translational_lift,
            translational_drag,
            rotational,
            added_mass,
            rotational_drag,
        ] = t;
        Self {
            translational_lift,
            translational_drag,
            rotational,
            added_mass,
            rotational_drag,
        }
    }

    /// The sum of the five terms (the wing's total force, moment and vehicle power).
    pub fn total(&self) -> TermMeans {
        self.as_array()
            .iter()
            .fold(TermMeans::default(), |a, t| a.plus(t))
    }

    /// `self + other`, term by term.
    pub fn plus(&self, other: &Self) -> Self {
        let (a, b) = (self.as_array(), other.as_array());
        Self::from_array(std::array::from_fn(|k| a[k].plus(b[k])))
    }

    /// `self - other`, term by term.
    pub fn minus(&self, other: &Self) -> Self {
        let (a, b) = (self.as_array(), other.as_array());
        Self::from_array(std::array::from_fn(|k| a[k].minus(b[k])))
    }
}

/// The five terms of `load` (wing frame, moments about the root) at one instant: forces
/// turned into `F_B` by `q`, moments moved to the thorax mass centre (`root x F + Q M`),
/// powers `-(F_k . v_root + M_k . omega)` with the root velocity `v_root` and the wing's
/// angular velocity `omega` in the wing frame.
pub(super) fn term_instants(
    load: &WingLoad,
    q: &Mat3,
    root: &Vec3,
    v_root: &Vec3,
    omega: &Vec3,
) -> [TermInstant; TERM_COUNT] {
    let parts = [
        (load.lift, load.lift_moment),
        (load.drag, load.drag_moment),
        (load.rotational, load.rotational_moment),
        (load.added_mass, load.added_mass_moment),
        (load.rotational_drag, load.rotational_drag_moment),
    ];
    parts.map(|(f, m)| {
        let force_body = q * f;
        TermInstant {
            force_body,
            moment_body: root.cross(&force_body) + q * m,
            power: -(f.dot(v_root) + m.dot(omega)),
        }
    })
}
