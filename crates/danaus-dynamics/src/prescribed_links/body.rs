//! [`LinkedBody`]: the thorax with its prescribed links, and the solves of the thorax rows
//! of (57) for (62) and (63) (module documentation of [`super`]).

use danaus_aero::body::InsectBodies;
use danaus_aero::{QuasiSteadyModel, ThoraxState, WingLoad, WingState};
use danaus_kinematics::{AttitudeMotion, FlightKinematics};
use danaus_lie::so3::{self, hat};
use danaus_lie::{Mat3, Vec3, WingSide};
use danaus_morphology::{Insect, RigidLink};
use nalgebra::{SMatrix, SVector};

use crate::config::Link;
use crate::error::DynamicsError;
use crate::multibody::ROTATION_TOLERANCE;
use crate::options::{AccelerationCoupling, DynamicsOptions};

mod air;
mod build;

pub use air::pair_reynolds_numbers;
pub use build::{pair_models, pair_models_at};

/// A 6-vector `(x_ddot, Omega_dot)`: the thorax accelerations (F_I, F_B).
pub(super) type Vec6 = SVector<f64, 6>;

/// One body hinged to the thorax by a spherical joint, on prescribed motion.
#[derive(Debug, Clone, PartialEq)]
pub struct PrescribedLink {
    /// A name for outputs and errors (`right`, `hind_left`, `abdomen`, ...).
    pub name: String,
    /// Mass `m_i`, hinge `mu_i` (F_B), mass centre `nu_i` and inertia `J_i` about the hinge
    /// (F_i) (eqs. 43-44).
    pub body: RigidLink,
    /// Index of the [`FlightKinematics`] (in [`LinkedBody::new`]'s list) the link follows.
    pub kinematics: usize,
    /// Which of that kinematics' three joint motions it follows (`Q_R`, `Q_L` or `Q_A`,
    /// eqs. 3-9).
    pub part: Link,
    /// Index of the wing's quasi-steady model (in [`LinkedBody::new`]'s list) for a wing
    /// that carries aerodynamic loads; `None` for a link without (the abdomen). The side
    /// (span along `+e2` or `-e2` of F_i) follows from `part`.
    pub aero: Option<usize>,
}

/// The thorax at one instant: `(x, R, x_dot, Omega)` (eqs. 1, 39).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThoraxMotion {
    /// Mass-centre position `x` in F_I (m).
    pub x: Vec3,
    /// Attitude `R` (F_B -> F_I).
    pub r: Mat3,
    /// Velocity `x_dot` in F_I (m/s).
    pub x_dot: Vec3,
    /// Angular velocity `Omega` in F_B (rad/s).
    pub omega: Vec3,
}

/// The thorax state and its accelerations at one instant (the links follow their
/// kinematics at `t`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkedEvaluation {
    /// Time (s).
    pub t: f64,
    /// `(x, R, x_dot, Omega)`.
    pub thorax: ThoraxMotion,
    /// `x_ddot` in F_I (m/s^2): solved in (62) and (63).
    pub x_ddot: Vec3,
    /// `Omega_dot` in F_B (rad/s^2): solved in (62), prescribed in (63).
    pub omega_dot: Vec3,
}

/// One link's motion at an instant, relative to the thorax.
#[derive(Debug, Clone, Copy)]
pub(super) struct LinkInstant {
    /// `(Q_i, Omega_i, Omega_i_dot)`.
    pub motion: AttitudeMotion,
    /// Mass centre `c_i = mu_i + Q_i nu_i` in F_B.
    pub c: Vec3,
    /// `c_i'` = `Q_i (Omega_i x nu_i)`, its rate relative to the thorax (F_B).
    pub c_dot: Vec3,
    /// `c_i''`, its acceleration relative to the thorax (F_B).
    pub c_ddot: Vec3,
}

/// A thorax carrying any number of prescribed links (wings of every pair, abdomen), with
/// the quasi-steady loads of every wing and gravity: the models (62) and (63) in
/// Newton-Euler form (module documentation of [`super`]). Built once; evaluation never
/// allocates.
#[derive(Debug, Clone)]
pub struct LinkedBody {
    thorax_mass: f64,
    thorax_inertia: Mat3,
    links: Vec<PrescribedLink>,
    /// `J_ci`, each link's inertia about its mass centre (F_i).
    centre_inertia: Vec<Mat3>,
    kinematics: Vec<FlightKinematics>,
    aero: Vec<QuasiSteadyModel>,
    options: DynamicsOptions,
    gravity: f64,
    wind: Vec3,
    total_mass: f64,
    /// The thorax's and abdomen's own aerodynamics (not in the paper; [`air`]).
    bodies: Option<InsectBodies>,
    /// The link that carries the abdomen's load.
    abdomen_link: Option<usize>,
    /// Per wing model, the induced velocity its blade elements add to the wind, in F_B
    /// (not in the paper; [`air`]).
    induced: Option<Vec<Vec3>>,
}

impl LinkedBody {
    /// The links, in the order of every per-link output.
    pub fn links(&self) -> &[PrescribedLink] {
        &self.links
    }

    /// The kinematics the links follow.
    pub fn kinematics(&self) -> &[FlightKinematics] {
        &self.kinematics
    }

    /// The options.
    pub fn options(&self) -> &DynamicsOptions {
        &self.options
    }

    /// The total mass `m` (kg), every link included (eq. 50 over all bodies).
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// Thorax mass `m_B` (kg) and inertia `J_B` about its mass centre (F_B), eq. (42).
    pub fn thorax(&self) -> (f64, Mat3) {
        (self.thorax_mass, self.thorax_inertia)
    }

    /// The gravitational acceleration in use (0 when gravity is off).
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// `true` when the wings carry aerodynamic loads.
    pub fn has_aerodynamics(&self) -> bool {
        !self.aero.is_empty()
    }

    /// `J_ci` of link `i` (about its mass centre, F_i).
    pub(super) fn centre_inertia(&self, i: usize) -> &Mat3 {
        &self.centre_inertia[i]
    }

    /// The prescribed motion of link `i` at `t` relative to the thorax.
    #[inline]
    pub fn link_motion(&self, i: usize, t: f64) -> AttitudeMotion {
        let l = &self.links[i];
        let k = &self.kinematics[l.kinematics];
        match l.part {
            Link::RightWing => k.right_wing(t),
            Link::LeftWing => k.left_wing(t),
            Link::Abdomen => k.abdomen(t),
        }
    }

    /// Link `i`'s motion and mass-centre kinematics at `t`.
    #[inline]
    pub(super) fn link_instant(&self, i: usize, t: f64) -> LinkInstant {
        let motion = self.link_motion(i, t);
        let b = &self.links[i].body;
        let (q, w, wd) = (
            &motion.attitude,
            &motion.angular_velocity,
            &motion.angular_acceleration,
        );
        let nu = &b.centre_of_mass;
        let w_x_nu = w.cross(nu);
        LinkInstant {
            c: b.joint + q * nu,
            c_dot: q * w_x_nu,
            c_ddot: q * (w.cross(&w_x_nu) + wd.cross(nu)),
            motion,
        }
    }

    /// The aerodynamic load of link `i` (F_i, moment about its hinge) for the thorax at
    /// `s` with accelerations `acc = (x_ddot, Omega_dot)`; `None` for a link without a wing
    /// model or with aerodynamics off.
    pub(super) fn wing_load(
        &self,
        i: usize,
        s: &ThoraxMotion,
        acc: &Vec6,
        motion: &AttitudeMotion,
    ) -> Option<WingLoad> {
        let (model, wing, wind) = self.wing_input(i, &s.r, motion)?;
        Some(model.wing_load(&aero_thorax(s, acc), &wing, &wind))
    }

    /// Link `i`'s wing model, wing state and the air velocity its blade elements see (the
    /// wind, plus the induced flow of its model when set), at thorax attitude `r`.
    fn wing_input(
        &self,
        i: usize,
        r: &Mat3,
        motion: &AttitudeMotion,
    ) -> Option<(&QuasiSteadyModel, WingState, Vec3)> {
        let l = &self.links[i];
        let index = l.aero?;
        let model = self.aero.get(index)?;
        let side = match l.part {
            Link::RightWing => WingSide::Right,
            _ => WingSide::Left,
        };
        Some((
            model,
            WingState {
                side,
                root: l.body.joint,
                attitude: motion.attitude,
                angular_velocity: motion.angular_velocity,
                angular_acceleration: motion.angular_acceleration,
            },
            self.wing_wind(index, r),
        ))
    }

    /// Rejects a non-finite time or thorax state and an attitude off SO(3).
    ///
    /// # Errors
    /// [`DynamicsError::NonFinite`] or [`DynamicsError::NotARotation`] naming the time.
    pub fn check(&self, t: f64, s: &ThoraxMotion) -> Result<(), DynamicsError> {
        let finite = t.is_finite()
            && [s.x, s.x_dot, s.omega]
                .iter()
                .all(|v| v.iter().all(|x| x.is_finite()))
            && s.r.iter().all(|x| x.is_finite());
        if !finite {
            return Err(DynamicsError::NonFinite {
                t,
                what: "time or thorax state (x, R, x_dot, Omega)".into(),
            });
        }
        let e = so3::orthogonality_error(&s.r);
        if e > ROTATION_TOLERANCE {
            return Err(DynamicsError::NotARotation {
                t,
                what: format!("thorax attitude: |R^T R - I| = {e:.3e}"),
            });
        }
        Ok(())
    }

    /// The first `N` thorax rows (3: translation; 6: also rotation) at the thorax state
    /// `s`, the loads evaluated at the accelerations `acc`: the coefficient rows `M`
    /// (`N x 6`, acting on `(x_ddot, Omega_dot)`), the right side `f(acc) - bias` and, with
    /// `jacobian`, `A = d f / d (x_ddot, Omega_dot)` from the affine wing loads.
    #[inline]
    fn rows<const N: usize>(
        &self,
        t: f64,
        s: &ThoraxMotion,
        acc: &Vec6,
        jacobian: bool,
    ) -> (SMatrix<f64, N, 6>, SVector<f64, N>, SMatrix<f64, N, 6>) {
        let (r, w) = (&s.r, &s.omega);
        let down_b = r.tr_mul(&Vec3::z()) * self.gravity;
        let thorax = aero_thorax(s, acc);
        let mut sum_mc = Mat3::zeros(); // sum m_i hat(c_i)
        let mut j_x = self.thorax_inertia;
        let mut bias_x = Vec3::zeros(); // sum m_i b_i (F_B)
        let mut bias_w = w.cross(&(self.thorax_inertia * w));
        let mut force_b = Vec3::zeros();
        let mut moment_b = Vec3::zeros();
        let mut a_mat = SMatrix::<f64, N, 6>::zeros();
        for i in 0..self.links.len() {
            let li = self.link_instant(i, t);
            let body = &self.links[i].body;
            let m = body.mass;
            let q = &li.motion.attitude;
            let b = w.cross(&w.cross(&li.c)) + w.cross(&li.c_dot) * 2.0 + li.c_ddot;
            let c_hat = hat(&li.c);
            sum_mc += c_hat * m;
            bias_x += b * m;
            if N == 6 {
                let (wi, wid) = (&li.motion.angular_velocity, &li.motion.angular_acceleration);
                let jc = &self.centre_inertia[i];
                let qt_w = q.tr_mul(w);
                let omega_i = qt_w + wi;
                j_x += q * jc * q.transpose() - c_hat * c_hat * m;
                bias_w += li.c.cross(&b) * m
                    + q * (jc * (wid - wi.cross(&qt_w)) + omega_i.cross(&(jc * omega_i)));
                moment_b += li.c.cross(&down_b) * m;
            }
            if let Some(b) = self.abdomen_body_load(i, s, &li.motion) {
                force_b += b.force_body;
                if N == 6 {
                    moment_b += b.moment_body;
                }
            }
            let Some((model, wing, wind)) = self.wing_input(i, r, &li.motion) else {
                continue;
            };
            let load = if jacobian {
                let a = model.wing_load_affine(&thorax, &wing, &wind);
                let rq = r * q;
                let mu_q = hat(&body.joint) * q;
                for c in 0..6 {
                    let df = a.d_force_d_accel.column(c).into_owned();
                    let top = rq * df;
                    for k in 0..3 {
                        a_mat[(k, c)] += top[k];
                    }
                    if N == 6 {
                        let mid = mu_q * df + q * a.d_moment_d_accel.column(c);
                        for k in 0..3 {
                            a_mat[(3 + k, c)] += mid[k];
                        }
                    }
                }
                a.load
            } else {
                model.wing_load(&thorax, &wing, &wind)
            };
            let fq = q * load.force;
            force_b += fq;
            if N == 6 {
                moment_b += body.joint.cross(&fq) + q * load.moment;
            }
        }
        if let Some(thorax) = self.thorax_body_load(s) {
            force_b += thorax.force_body;
            if N == 6 {
                moment_b += thorax.moment_body;
            }
        }
        let mut m_rows = SMatrix::<f64, N, 6>::zeros();
        let mut rhs = SVector::<f64, N>::zeros();
        for k in 0..3 {
            m_rows[(k, k)] = self.total_mass;
        }
        m_rows
            .fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-(r * sum_mc)));
        let f_x = r * (force_b - bias_x) + Vec3::z() * (self.gravity * self.total_mass);
        rhs.fixed_rows_mut::<3>(0).copy_from(&f_x);
        if N == 6 {
            m_rows
                .fixed_view_mut::<3, 3>(3, 0)
                .copy_from(&(sum_mc * r.transpose()));
            m_rows.fixed_view_mut::<3, 3>(3, 3).copy_from(&j_x);
            rhs.fixed_rows_mut::<3>(3).copy_from(&(moment_b - bias_w));
        }
        (m_rows, rhs, a_mat)
    }

    /// Solves the first `N` rows for the first `N` accelerations, the others given in
    /// `known` (their first `N` entries ignored): `M a = f(a) - bias` with the loads
    /// coupled to the accelerations as `options.acceleration_coupling` says.
    fn solve<const N: usize>(
        &self,
        t: f64,
        s: &ThoraxMotion,
        known: Vec6,
    ) -> Result<LinkedEvaluation, DynamicsError> {
        self.check(t, s)?;
        let mut a_eval = known;
        for k in 0..N {
            a_eval[k] = 0.0;
        }
        let singular = || DynamicsError::Singular {
            t,
            what: if N == 6 {
                "thorax rows of the mass matrix (eq. 62)".to_string()
            } else {
                "translational rows of the mass matrix (eq. 63)".to_string()
            },
        };
        // (M_NN - A_NN) delta = f(a_eval) - bias - M a_eval, a = a_eval + delta.
        let step = |a_eval: &Vec6, jacobian: bool| -> Result<Vec6, DynamicsError> {
            let (m, rhs, a_mat) = self.rows::<N>(t, s, a_eval, jacobian);
            let lhs: SMatrix<f64, N, N> =
                (m.fixed_view::<N, N>(0, 0) - a_mat.fixed_view::<N, N>(0, 0)).into_owned();
            let delta = solve_leading(&lhs, &(rhs - m * a_eval)).ok_or_else(singular)?;
            let mut out = *a_eval;
            for k in 0..N {
                out[k] += delta[k];
            }
            Ok(out)
        };
        let acc = if !self.has_aerodynamics() {
            step(&a_eval, false)?
        } else {
            match self.options.acceleration_coupling {
                AccelerationCoupling::Implicit => step(&a_eval, true)?,
                AccelerationCoupling::Neglect => step(&a_eval, false)?,
                AccelerationCoupling::FixedPoint => {
                    let mut a = step(&a_eval, false)?;
                    for _ in 0..self.options.fixed_point_iterations {
                        a = step(&a, false)?;
                    }
                    a
                }
            }
        };
        if !acc.iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::NonFinite {
                t,
                what: "thorax acceleration (x_ddot, Omega_dot)".into(),
            });
        }
        Ok(LinkedEvaluation {
            t,
            thorax: *s,
            x_ddot: acc.fixed_rows::<3>(0).into_owned(),
            omega_dot: acc.fixed_rows::<3>(3).into_owned(),
        })
    }

    /// Model (62): the thorax accelerations `(x_ddot, Omega_dot)` of the free thorax with
    /// every link on its prescribed motion (the first six rows of (57), `C = 0`).
    ///
    /// # Errors
    /// A non-finite state, an attitude off SO(3), singular thorax rows or a non-finite
    /// result.
    pub fn thorax_acceleration(
        &self,
        t: f64,
        s: &ThoraxMotion,
    ) -> Result<LinkedEvaluation, DynamicsError> {
        self.solve::<6>(t, s, Vec6::zeros())
    }

    /// Model (63): `x_ddot` with the thorax attitude prescribed (`Omega_dot` given, F_B)
    /// (the first three rows of (57)).
    ///
    /// # Errors
    /// As [`Self::thorax_acceleration`].
    pub fn position_acceleration(
        &self,
        t: f64,
        s: &ThoraxMotion,
        omega_dot: &Vec3,
    ) -> Result<LinkedEvaluation, DynamicsError> {
        let mut known = Vec6::zeros();
        known.fixed_rows_mut::<3>(3).copy_from(omega_dot);
        self.solve::<3>(t, s, known)
    }
}

/// What the wings see of the thorax at `s` with accelerations `acc`.
#[inline]
fn aero_thorax(s: &ThoraxMotion, acc: &Vec6) -> ThoraxState {
    ThoraxState {
        attitude: s.r,
        velocity: s.x_dot,
        angular_velocity: s.omega,
        acceleration: acc.fixed_rows::<3>(0).into_owned(),
        angular_acceleration: acc.fixed_rows::<3>(3).into_owned(),
    }
}

/// Solves `a x = b` for `N <= 6` by a fixed-size 6x6 LU of `diag(a, I)` (nalgebra's LU
/// needs a concrete size); `None` when `a` is singular.
#[inline]
fn solve_leading<const N: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let mut a6 = nalgebra::Matrix6::<f64>::identity();
    a6.fixed_view_mut::<N, N>(0, 0).copy_from(a);
    let mut b6 = Vec6::zeros();
    b6.fixed_rows_mut::<N>(0).copy_from(b);
    let x = a6.lu().solve(&b6)?;
    Some(x.fixed_rows::<N>(0).into_owned())
}
