//! An independent, closed-form implementation of the prescribed-thorax dynamics, eq. (63),
//! against the facade's run of danaus-dynamics' `PrescribedThoraxModel` (block inertia matrices,
//! implicit acceleration coupling).
//!
//! Here the inertial coupling of (63), `sum_i (J_i12 Omega_dot + J_i13 Omega_i_dot +
//! K_i12 Omega + K_i13 Omega_i)`, is written as what it is physically: the mass-weighted
//! accelerations of the wing and abdomen mass centres relative to the thorax,
//! `m_i d^2/dt^2 [R (mu_i + Q_i nu_i)]`, in closed form from the prescribed motions; the
//! acceleration that enters the loads through `U_dot` is found by fixed-point passes instead
//! of the dynamics crate's exact affine solve. Agreement of the two is a check of the
//! inertia blocks `J_g`, `K_g` (eqs. 45-55) and of the coupling solve.

use danaus::{Duration, Scenario, simulate};
use danaus_aero::{AeroOptions, QuasiSteadyModel, ThoraxState, WingLoad, WingState};
use danaus_dynamics::integrate::{IntegratorOptions, LieOde, RhsError, State, Tangent, integrate};
use danaus_kinematics::{AttitudeMotion, FlightKinematics};
use danaus_lie::{Vec3, WingSide};
use danaus_morphology::{Insect, MassModel, RigidLink};
use nalgebra::SVector;

/// Eq. (63) on R^6 (`x`, `x_dot`) with the coupling in closed form.
struct ClosedForm63 {
    kinematics: FlightKinematics,
    mass: MassModel,
    aero: QuasiSteadyModel,
    wind: Vec3,
    /// Fixed-point passes for the acceleration in `U_dot` (contraction about 0.2 per pass).
    passes: usize,
}

/// One evaluation: `x_ddot` (F_I), the wing loads (F_i) and the coupling force (F_I).
struct Evaluation {
    acceleration: Vec3,
    right_load: WingLoad,
    coupling_force: Vec3,
}

/// `d^2/dt^2 [R (mu + Q nu)]` in F_I: the acceleration of a link's mass centre relative to
/// the thorax mass centre, for prescribed thorax attitude `thorax` and joint motion `q`.
fn relative_acceleration(thorax: &AttitudeMotion, q: &AttitudeMotion, link: &RigidLink) -> Vec3 {
    let om = thorax.angular_velocity;
    let om_dot = thorax.angular_acceleration;
    // The joint: d^2/dt^2 (R mu) = R (Omega x (Omega x mu) + Omega_dot x mu).
    let joint = om.cross(&om.cross(&link.joint)) + om_dot.cross(&link.joint);
    // The mass centre about the joint: the link turns at w = Q^T Omega + Omega_i (F_i).
    let qt = q.attitude.transpose();
    let w = qt * om + q.angular_velocity;
    let w_dot = qt * om_dot - q.angular_velocity.cross(&(qt * om)) + q.angular_acceleration;
    let nu = link.centre_of_mass;
    let arm = w.cross(&w.cross(&nu)) + w_dot.cross(&nu);
    thorax.attitude * (joint + q.attitude * arm)
}

impl ClosedForm63 {
    fn new(
        insect: &Insect,
        kinematics: FlightKinematics,
        aero: AeroOptions,
        passes: usize,
    ) -> Self {
        Self {
            aero: QuasiSteadyModel::new(insect.wing(), insect.air_density, aero).unwrap(),
            mass: insect.mass_model(),
            kinematics,
            wind: Vec3::zeros(),
            passes,
        }
    }

    fn evaluate(&self, t: f64, velocity: &Vec3) -> Evaluation {
        let k = &self.kinematics;
        let (thorax, right, left, abdomen) =
            (k.thorax(t), k.right_wing(t), k.left_wing(t), k.abdomen(t));
        let m = self.mass.total_mass();
        let mut coupling = Vec3::zeros();
        for (q, link) in [
            (&right, &self.mass.right_wing),
            (&left, &self.mass.left_wing),
            (&abdomen, &self.mass.abdomen),
        ] {
            coupling -= link.mass * relative_acceleration(&thorax, q, link);
        }
        let gravity = Vec3::new(0.0, 0.0, m * self.mass.gravity);
        let mut state = ThoraxState {
            attitude: thorax.attitude,
            velocity: *velocity,
            angular_velocity: thorax.angular_velocity,
            acceleration: Vec3::zeros(),
            angular_acceleration: thorax.angular_acceleration,
        };
        let wing = |side, link: &RigidLink, q: &AttitudeMotion| WingState {
            side,
            root: link.joint,
            attitude: q.attitude,
            angular_velocity: q.angular_velocity,
            angular_acceleration: q.angular_acceleration,
        };
        let rs = wing(WingSide::Right, &self.mass.right_wing, &right);
        let ls = wing(WingSide::Left, &self.mass.left_wing, &left);
        let mut out = None;
        for _ in 0..=self.passes {
            let rl = self.aero.wing_load(&state, &rs, &self.wind);
            let ll = self.aero.wing_load(&state, &ls, &self.wind);
            let aero = thorax.attitude * (right.attitude * rl.force + left.attitude * ll.force);
            state.acceleration = (aero + gravity + coupling) / m;
            out = Some(Evaluation {
                acceleration: state.acceleration,
                right_load: rl,
                coupling_force: coupling,
            });
        }
        out.unwrap()
    }
}

impl LieOde<0, 6> for ClosedForm63 {
    fn eval(&self, t: f64, y: &State<0, 6>) -> Result<Tangent<0, 6>, RhsError> {
        let v = Vec3::new(y.vector[3], y.vector[4], y.vector[5]);
        let a = self.evaluate(t, &v).acceleration;
        Ok(Tangent::new(
            [],
            SVector::<f64, 6>::from([v.x, v.y, v.z, a.x, a.y, a.z]),
        ))
    }
}

#[test]
fn relative_acceleration_matches_finite_differences_of_the_mass_centre() {
    let k = FlightKinematics::monarch_paper();
    let mass = Insect::monarch().mass_model();
    let q_of = |i: usize, t: f64| match i {
        0 => k.right_wing(t),
        1 => k.left_wing(t),
        _ => k.abdomen(t),
    };
    let links = [&mass.right_wing, &mass.left_wing, &mass.abdomen];
    let pos = |i: usize, t: f64| {
        k.thorax(t).attitude * (links[i].joint + q_of(i, t).attitude * links[i].centre_of_mass)
    };
    // Central second difference, truncation h^2/12 |x''''| ~ 1e-10 * (2 pi f)^2 |x''|.
    let h = 1e-5;
    for t in [0.0, 0.013, 0.031, 0.047, 0.08] {
        for (i, link) in links.iter().enumerate() {
            let fd = (pos(i, t + h) - 2.0 * pos(i, t) + pos(i, t - h)) / (h * h);
            let exact = relative_acceleration(&k.thorax(t), &q_of(i, t), link);
            assert!(
                (fd - exact).norm() < 1e-4 * (1.0 + exact.norm()),
                "link {i}, t = {t}: {fd:?} vs {exact:?}"
            );
        }
    }
}

#[test]
fn dynamics_crate_position_model_agrees_with_the_closed_form_63() {
    let mut s = Scenario::monarch_default();
    s.duration = Duration::Wingbeats(2.0);
    let a = simulate(&s).unwrap();
    let r = s.resolve().unwrap();
    let reference = ClosedForm63::new(&r.insect, r.kinematics.clone(), s.dynamics.aero.clone(), 12);
    let p0 = Vec3::from(s.initial.position);
    let v0 = Vec3::from(s.initial.velocity);
    let y0 = State::<0, 6>::new(
        [],
        SVector::<f64, 6>::from([p0.x, p0.y, p0.z, v0.x, v0.y, v0.z]),
    );
    let times: Vec<f64> = a.samples.iter().map(|x| x.t).collect();
    let options: IntegratorOptions = s.integrator;
    let b = integrate(&reference, s.initial.time, &y0, &times, &options).unwrap();
    assert_eq!(a.samples.len(), b.states.len());
    let mut worst_coupling = 0.0f64;
    for (x, y) in a.samples.iter().zip(&b.states) {
        let position = Vec3::new(y.vector[0], y.vector[1], y.vector[2]);
        let velocity = Vec3::new(y.vector[3], y.vector[4], y.vector[5]);
        assert!((x.position - position).norm() < 1e-6, "t = {}", x.t);
        assert!((x.velocity - velocity).norm() < 1e-5, "t = {}", x.t);
        let e = reference.evaluate(x.t, &velocity);
        worst_coupling = worst_coupling.max((x.coupling_force - e.coupling_force).norm());
        let f = (x.right_load.force - e.right_load.force).norm();
        assert!(
            f < 1e-7 + 1e-5 * x.right_load.force.norm(),
            "t = {}: {f}",
            x.t
        );
        assert!(x.acceleration.iter().all(|v| v.is_finite()));
    }
    assert!(
        worst_coupling < 1e-8,
        "coupling forces differ by {worst_coupling} N"
    );
    // The flight moved: not a comparison of a trivial trajectory.
    assert!(a.samples.last().unwrap().position.norm() > 0.05);
}
