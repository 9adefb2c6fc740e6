//! The articulated butterfly: mass model, aerodynamic model and options, and the solves of
//! the Euler-Lagrange equations (57) shared by the three models: the full system for given
//! joint torques, the first six rows (60)/(62) for prescribed joints, the first three rows
//! (63) for a prescribed thorax attitude, and the joint torques of (61).

use danaus_aero::body::InsectBodies;
use danaus_aero::model::CoefficientScales;
use danaus_aero::{QuasiSteadyModel, ThoraxState, WingLoad, WingState};
use danaus_lie::so3::hat;
use danaus_lie::{Vec3, WingSide};
use danaus_morphology::Insect;
use nalgebra::{SMatrix, SVector};

use crate::config::{Configuration, Link, Vec15, Velocity, block3};
use crate::error::DynamicsError;
use crate::forces::{BodyLoad, aerodynamic_force, gravity_force, torque_force};
use crate::inertia::{InertiaTerms, rigid_link};
use crate::mass::MassModel;
use crate::options::{AccelerationCoupling, DynamicsOptions};

mod air;
mod outputs;
mod scaled;
mod solve;

use solve::solve_dense;

pub use outputs::DerivedOutputs;

/// The largest `|R^T R - I|` accepted for an attitude in a state.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// The butterfly model: mass model (eqs. 42-45), quasi-steady aerodynamics (section III)
/// and options. Cheap to clone; evaluation never allocates.
#[derive(Debug, Clone)]
pub struct Multibody {
    mass: MassModel,
    aero: Option<QuasiSteadyModel>,
    options: DynamicsOptions,
    gravity: f64,
    wind: Vec3,
    /// The thorax's and abdomen's own loads ([`Multibody::with_body_aerodynamics`]).
    bodies: Option<InsectBodies>,
    /// The wing pair's induced velocity in `F_B` ([`Multibody::with_induced_flow`]).
    induced: Option<Vec3>,
}

/// The aerodynamic loads at one instant: the two wing loads (F_i, about the roots) and the
/// matching body loads `[R, L, A]` for eq. (52) (the abdomen's own load with body
/// aerodynamics, zero otherwise, as in the paper), and the thorax's own load.
#[derive(Debug, Clone, Copy)]
pub struct Loads {
    /// `[right, left]` wing loads from danaus-aero (zero when aerodynamics is off).
    pub wings: [WingLoad; 2],
    /// `[F_i, M_i]` per link for eq. (52).
    pub bodies: [BodyLoad; 3],
    /// The thorax's own load (`F_B`, moment about the thorax mass centre; zero without body
    /// aerodynamics).
    pub thorax: BodyLoad,
}

impl Loads {
    /// No load at all.
    pub fn zero() -> Self {
        Self {
            wings: [WingLoad::zero(); 2],
            bodies: [BodyLoad::default(); 3],
            thorax: BodyLoad::default(),
        }
    }
}

/// The full state of the vehicle at one instant, whatever model produced it.
#[derive(Debug, Clone, Copy)]
pub struct Evaluation {
    /// Time (s).
    pub t: f64,
    /// `g = (x, R, Q_R, Q_L, Q_A)`.
    pub configuration: Configuration,
    /// `xi`.
    pub velocity: Velocity,
    /// `xi_dot` (prescribed parts exact, the unknown parts from the model).
    pub acceleration: Vec15,
}

impl Multibody {
    /// The model of an insect: its mass model and a quasi-steady model of its wing.
    ///
    /// ```
    /// use danaus_dynamics::{DynamicsOptions, Multibody};
    /// use danaus_morphology::Insect;
    ///
    /// let insect = Insect::monarch();
    /// let body = Multibody::new(&insect, DynamicsOptions::default())?;
    /// assert_eq!(body.mass_model().total_mass(), insect.mass_model().total_mass());
    /// assert!(body.has_aerodynamics());
    /// // Without aerodynamics: the inertial and gravitational terms of eq. (52) alone.
    /// let options = DynamicsOptions { aerodynamics: false, ..Default::default() };
    /// assert!(!Multibody::new(&insect, options)?.has_aerodynamics());
    /// # Ok::<(), danaus_dynamics::DynamicsError>(())
    /// ```
    ///
    /// # Errors
    /// Invalid options or aerodynamic options.
    pub fn new(insect: &Insect, options: DynamicsOptions) -> Result<Self, DynamicsError> {
        let aero = if options.aerodynamics {
            Some(QuasiSteadyModel::new(
                insect.wing(),
                insect.air_density,
                options.aero.clone(),
            )?)
        } else {
            None
        };
        Self::from_parts(insect.mass_model(), aero, options)
    }

    /// The model from a mass model and an optional aerodynamic model (used when
    /// `options.aerodynamics` is true; with `None` there are no aerodynamic loads).
    ///
    /// # Errors
    /// Invalid options.
    pub fn from_parts(
        mass: MassModel,
        aero: Option<QuasiSteadyModel>,
        options: DynamicsOptions,
    ) -> Result<Self, DynamicsError> {
        options.validate()?;
        let gravity = if options.gravity { mass.gravity } else { 0.0 };
        let wind = Vec3::from(options.wind);
        let aero = if options.aerodynamics { aero } else { None };
        Ok(Self {
            mass,
            aero,
            options,
            gravity,
            wind,
            bodies: None,
            induced: None,
        })
    }

    /// The same model (aerodynamics, bodies' loads, induced flow, options) with another
    /// mass model, e.g. a wing's mass centre moved (the gravity from `mass` when on).
    pub fn with_mass_model(mut self, mass: MassModel) -> Self {
        self.gravity = if self.options.gravity {
            mass.gravity
        } else {
            0.0
        };
        self.mass = mass;
        self
    }

    /// The mass model.
    pub fn mass_model(&self) -> &MassModel {
        &self.mass
    }

    /// The options.
    pub fn options(&self) -> &DynamicsOptions {
        &self.options
    }

    /// The gravitational acceleration in use (0 when gravity is off).
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// `true` when aerodynamic loads are computed.
    pub fn has_aerodynamics(&self) -> bool {
        self.aero.is_some()
    }

    /// The aerodynamic loads at `(g, xi, xi_dot)`; `xi_dot` enters through `U_dot`. With
    /// body aerodynamics the bodies' own loads too ([`Loads::thorax`], the abdomen's slot).
    #[inline]
    pub fn loads(&self, g: &Configuration, xi: &Velocity, xi_dot: &Vec15) -> Loads {
        let mut out = Loads::zero();
        if let Some(aero) = &self.aero {
            let thorax = thorax_state(g, xi, xi_dot);
            let wind = self.wing_wind(g);
            for k in 0..2 {
                let w = aero.wing_load(&thorax, &self.wing_state(k, g, xi, xi_dot), &wind);
                out.bodies[k] = BodyLoad {
                    force: w.force,
                    moment: w.moment,
                };
                out.wings[k] = w;
            }
        }
        self.add_body_loads(g, xi, &mut out);
        out
    }

    /// The wing state of wing `k` (0 right, 1 left) for danaus-aero.
    #[inline]
    fn wing_state(&self, k: usize, g: &Configuration, xi: &Velocity, xi_dot: &Vec15) -> WingState {
        let (link, side) = if k == 0 {
            (Link::RightWing, WingSide::Right)
        } else {
            (Link::LeftWing, WingSide::Left)
        };
        WingState {
            side,
            root: rigid_link(&self.mass, link).joint,
            attitude: *g.q(link),
            angular_velocity: *xi.omega_link(link),
            angular_acceleration: block3(xi_dot, 2 + k),
        }
    }

    /// `(F_i, M_i)` of the wings whose flag is set (the others zero).
    #[inline]
    fn body_loads(
        &self,
        g: &Configuration,
        xi: &Velocity,
        xi_dot: &Vec15,
        which: [bool; 2],
        scales: &CoefficientScales,
    ) -> [BodyLoad; 3] {
        let mut out = [BodyLoad::default(); 3];
        if let Some(aero) = &self.aero {
            let thorax = thorax_state(g, xi, xi_dot);
            let wind = self.wing_wind(g);
            for k in 0..2 {
                if which[k] {
                    let wing = self.wing_state(k, g, xi, xi_dot);
                    let w = aero.wing_load_scaled(&thorax, &wing, &wind, scales);
                    out[k] = BodyLoad {
                        force: w.force,
                        moment: w.moment,
                    };
                }
            }
        }
        out
    }

    /// `f_a + f_g` (eqs. 52, 49) for given loads.
    #[inline]
    fn external_force(&self, g: &Configuration, loads: &Loads) -> Vec15 {
        let mut f = gravity_force(&self.mass, g, self.gravity);
        if self.aero.is_some() {
            f += self.loads_force(g, loads);
        }
        f
    }

    /// Rejects NaN/infinite entries and attitudes off SO(3).
    ///
    /// # Errors
    /// [`DynamicsError::NonFinite`] naming the time and the quantity, or
    /// [`DynamicsError::NotARotation`] naming the body.
    pub fn check(&self, t: f64, g: &Configuration, xi: &Velocity) -> Result<(), DynamicsError> {
        if !t.is_finite() {
            return Err(DynamicsError::NonFinite {
                t,
                what: "time".into(),
            });
        }
        if !g.is_finite() {
            return Err(DynamicsError::NonFinite {
                t,
                what: "configuration (x, R, Q_R, Q_L, Q_A)".into(),
            });
        }
        if !xi.is_finite() {
            return Err(DynamicsError::NonFinite {
                t,
                what: "velocity (x_dot, Omega, Omega_R, Omega_L, Omega_A)".into(),
            });
        }
        let rot = |name: &str, r: &danaus_lie::Mat3| {
            let e = danaus_lie::so3::orthogonality_error(r);
            if e > ROTATION_TOLERANCE {
                Err(DynamicsError::NotARotation {
                    t,
                    what: format!("{name} attitude: |R^T R - I| = {e:.3e}"),
                })
            } else {
                Ok(())
            }
        };
        rot("thorax", &g.r)?;
        for link in Link::ALL {
            rot(link.name(), g.q(link))?;
        }
        Ok(())
    }

    /// Solves the first `N` rows of (57) for the first `N` accelerations (`N` = 3: eq. 63,
    /// 6: eq. 62, 15: eq. 57), the other `15 - N` given in `acc`, with the torques `tau`
    /// (their force `f_tau` has no entry in the first six rows).
    fn solve_prefix<const N: usize>(
        &self,
        t: f64,
        g: &Configuration,
        xi: &Velocity,
        mut acc: Vec15,
        tau: Option<&[Vec3; 3]>,
        scales: &CoefficientScales,
    ) -> Result<Evaluation, DynamicsError> {
        self.check(t, g, xi)?;
        // Only the first N rows of J_g and h enter (eq. 63: 3, eq. 62: 6).
        let (j_rows, h) = InertiaTerms::leading_rows::<N>(&self.mass, g, xi);
        for k in 0..N {
            acc[k] = 0.0;
        }
        let mut base = gravity_force(&self.mass, g, self.gravity);
        if self.bodies.is_some() {
            // The bodies' loads do not depend on the accelerations: they join the known
            // side, whatever the coupling of the wings' loads.
            base += self.body_force(g, xi);
        }
        if let Some(tau) = tau {
            base += torque_force(g, tau);
        }
        let b: SVector<f64, N> = base.fixed_rows::<N>(0) - h - j_rows * acc;
        let j: SMatrix<f64, N, N> = j_rows.fixed_view::<N, N>(0, 0).into_owned();
        let singular = || DynamicsError::Singular {
            t,
            what: match N {
                15 => "mass matrix J_g (eq. 54)".to_string(),
                6 => "thorax block J_11 of the mass matrix (eq. 62)".to_string(),
                _ => "translational block of the mass matrix (eq. 63)".to_string(),
            },
        };
        let fa = |acc: &Vec15, which: [bool; 2]| -> SVector<f64, N> {
            let loads = self.body_loads(g, xi, acc, which, scales);
            aerodynamic_force(&self.mass, g, &loads)
                .fixed_rows::<N>(0)
                .into_owned()
        };
        let solution: SVector<f64, N> = if self.aero.is_none() {
            solve_dense(j, b).ok_or_else(singular)?
        } else {
            match self.options.acceleration_coupling {
                AccelerationCoupling::Neglect => {
                    solve_dense(j, b + fa(&acc, [true; 2])).ok_or_else(singular)?
                }
                AccelerationCoupling::FixedPoint => {
                    let mut a = solve_dense(j, b + fa(&acc, [true; 2])).ok_or_else(singular)?;
                    for _ in 0..self.options.fixed_point_iterations {
                        let mut trial = acc;
                        trial.fixed_rows_mut::<N>(0).copy_from(&a);
                        a = solve_dense(j, b + fa(&trial, [true; 2])).ok_or_else(singular)?;
                    }
                    a
                }
                AccelerationCoupling::Implicit => {
                    // f_a is affine in xi_dot: the quasi-steady loads see the accelerations
                    // only through U_dot, linearly (rotational force, added mass). danaus-aero
                    // returns each wing's load with its exact sensitivity to (x_ddot,
                    // Omega_dot, Omega_i_dot) in one pass, so A = d f_a / d a (the first N
                    // accelerations) is assembled from two wing evaluations, and
                    // (J_NN - A) a = b + f_a(0) is solved in one step. The tests check A
                    // against perturbing every acceleration component.
                    let (f0, a_mat) = self.implicit_loads::<N>(g, xi, &acc, scales);
                    solve_dense(j - a_mat, b + f0).ok_or_else(singular)?
                }
            }
        };
        acc.fixed_rows_mut::<N>(0).copy_from(&solution);
        if !acc.iter().all(|x| x.is_finite()) {
            return Err(DynamicsError::NonFinite {
                t,
                what: "acceleration xi_dot".into(),
            });
        }
        Ok(Evaluation {
            t,
            configuration: *g,
            velocity: *xi,
            acceleration: acc,
        })
    }

    /// The first `N` rows of `f_a` (eq. 52) at the accelerations `acc` and their Jacobian
    /// with respect to the first `N` accelerations, from one affine evaluation per wing
    /// (`QuasiSteadyModel::wing_load_affine`). Zero without aerodynamics.
    #[inline]
    fn implicit_loads<const N: usize>(
        &self,
        g: &Configuration,
        xi: &Velocity,
        acc: &Vec15,
        scales: &CoefficientScales,
    ) -> (SVector<f64, N>, SMatrix<f64, N, N>) {
        let mut a_mat = SMatrix::<f64, N, N>::zeros();
        let mut loads = [BodyLoad::default(); 3];
        let Some(aero) = &self.aero else {
            return (SVector::zeros(), a_mat);
        };
        let thorax = thorax_state(g, xi, acc);
        let wind = self.wing_wind(g);
        for (k, load) in loads.iter_mut().take(2).enumerate() {
            let link = if k == 0 {
                Link::RightWing
            } else {
                Link::LeftWing
            };
            let wing = self.wing_state(k, g, xi, acc);
            let w = aero.wing_load_affine_scaled(&thorax, &wing, &wind, scales);
            *load = BodyLoad {
                force: w.load.force,
                moment: w.load.moment,
            };
            // f_a of this wing (eq. 52 with the Omega-block completed): rows 0-2 R Q F,
            // rows 3-5 hat(mu) Q F + Q M, rows o..o+3 M. Columns of xi_dot: 0-2 x_ddot,
            // 3-5 Omega_dot, o..o+3 Omega_i_dot (the aero columns 0-2, 3-5, 6-8).
            let q = g.q(link);
            let rq = g.r * q;
            let mu_q = hat(&rigid_link(&self.mass, link).joint) * q;
            let o = link.offset();
            for c in 0..N {
                let ac = if c < 6 {
                    c
                } else if (o..o + 3).contains(&c) {
                    6 + c - o
                } else {
                    continue;
                };
                let df = w.d_force_d_accel.column(ac).into_owned();
                let dm = w.d_moment_d_accel.column(ac).into_owned();
                let top = rq * df;
                let mid = mu_q * df + q * dm;
                for r in 0..N.min(3) {
                    a_mat[(r, c)] += top[r];
                }
                for r in 3..N.min(6) {
                    a_mat[(r, c)] += mid[r - 3];
                }
                for r in o..N.min(o + 3) {
                    a_mat[(r, c)] += dm[r - o];
                }
            }
        }
        let f0 = aerodynamic_force(&self.mass, g, &loads)
            .fixed_rows::<N>(0)
            .into_owned();
        (f0, a_mat)
    }

    /// The full equations of motion (57): `xi_dot` for joint torques `tau` (F_B).
    ///
    /// # Errors
    /// Non-finite state, an attitude off SO(3) or a singular mass matrix.
    pub fn full_acceleration(
        &self,
        t: f64,
        g: &Configuration,
        xi: &Velocity,
        tau: &[Vec3; 3],
    ) -> Result<Evaluation, DynamicsError> {
        self.solve_prefix::<15>(
            t,
            g,
            xi,
            Vec15::zeros(),
            Some(tau),
            &CoefficientScales::UNIT,
        )
    }

    /// Prescribed joints, eqs. (60)/(62): `(x_ddot, Omega_dot)` from the first six rows of
    /// (57), given `xi_dot_2 = (Omega_R_dot, Omega_L_dot, Omega_A_dot)` (F_i). With the
    /// joint torques internal (see [`crate::forces`]) those rows hold no torque, so no
    /// elimination is needed (`C = 0` in eq. 62). Returns the whole `xi_dot`.
    ///
    /// # Errors
    /// Non-finite state, an attitude off SO(3) or a singular `J_11`.
    pub fn thorax_acceleration(
        &self,
        t: f64,
        g: &Configuration,
        xi: &Velocity,
        joint_acceleration: &[Vec3; 3],
    ) -> Result<Evaluation, DynamicsError> {
        self.thorax_acceleration_scaled(t, g, xi, joint_acceleration, &CoefficientScales::UNIT)
    }

    /// The full equations of motion (57) for joints under a computed-torque law: `xi_dot`
    /// when the joint accelerations are `joint_acceleration` (F_i), the joint torques
    /// being those of eq. (61) that realise them. Those torques enter only the last nine
    /// rows of (57), which they satisfy by construction, so the first six rows are solved
    /// for `(x_ddot, Omega_dot)` with the joint accelerations given: the solve of (62),
    /// with one evaluation of the aerodynamics and of the inertia terms (instead of (62),
    /// (61) and the 15 x 15 solve of (57), three of each). Exact with
    /// [`AccelerationCoupling::Implicit`] (the default) or without aerodynamics; with the
    /// approximate couplings the loads of each solve see different accelerations, so
    /// there the torques of (61) are computed and (57) is solved with them as before.
    ///
    /// # Errors
    /// Non-finite state, an attitude off SO(3) or a singular mass matrix.
    pub fn commanded_acceleration(
        &self,
        t: f64,
        g: &Configuration,
        xi: &Velocity,
        joint_acceleration: &[Vec3; 3],
    ) -> Result<Evaluation, DynamicsError> {
        if self.aero.is_none()
            || self.options.acceleration_coupling == AccelerationCoupling::Implicit
        {
            return self.thorax_acceleration(t, g, xi, joint_acceleration);
        }
        let (_, tau) = self.computed_torque(t, g, xi, joint_acceleration)?;
        if tau.iter().any(|v| !v.iter().all(|x| x.is_finite())) {
            return Err(DynamicsError::NonFinite {
                t,
                what: "joint torques".into(),
            });
        }
        self.full_acceleration(t, g, xi, &tau)
    }

    /// The computed torque: the thorax acceleration of (62) for the joint accelerations
    /// `joint_acceleration` (F_i) and the joint torques `[tau_R, tau_L, tau_A]` (F_B) of
    /// eq. (61) that realise them, together.
    ///
    /// # Errors
    /// Non-finite state, an attitude off SO(3) or a singular `J_11`.
    pub fn computed_torque(
        &self,
        t: f64,
        g: &Configuration,
        xi: &Velocity,
        joint_acceleration: &[Vec3; 3],
    ) -> Result<(Evaluation, [Vec3; 3]), DynamicsError> {
        let e = self.thorax_acceleration(t, g, xi, joint_acceleration)?;
        let tau = self.joint_torques(&e);
        Ok((e, tau))
    }

    /// Prescribed joints and thorax attitude, eq. (63): `x_ddot` from the first three rows
    /// of (57), given `Omega_dot` (F_B) and the joint accelerations (F_i).
    ///
    /// # Errors
    /// Non-finite state or an attitude off SO(3).
    pub fn position_acceleration(
        &self,
        t: f64,
        g: &Configuration,
        xi: &Velocity,
        omega_dot: &Vec3,
        joint_acceleration: &[Vec3; 3],
    ) -> Result<Evaluation, DynamicsError> {
        self.position_acceleration_scaled(
            t,
            g,
            xi,
            omega_dot,
            joint_acceleration,
            &CoefficientScales::UNIT,
        )
    }
}

/// What the wings see of the thorax at `(g, xi, xi_dot)`.
#[inline]
fn thorax_state(g: &Configuration, xi: &Velocity, xi_dot: &Vec15) -> ThoraxState {
    ThoraxState {
        attitude: g.r,
        velocity: xi.x_dot,
        angular_velocity: xi.omega,
        acceleration: block3(xi_dot, 0),
        angular_acceleration: block3(xi_dot, 1),
    }
}
