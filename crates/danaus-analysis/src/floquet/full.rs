//! The full model (57) driven by the torques recovered along the (62) orbit:
//! [`analyse_full`].

use danaus_dynamics::integrate::State;
use danaus_dynamics::{
    FullModel, FullState, ModelKind, Multibody, PrescribedWingsModel, configuration_on_motion,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use nalgebra::DVector;

use crate::error::{AnalysisError, Result};
use crate::shooting::{Coordinate, PoincareMap};
use crate::torques::{FeedbackTorques, PeriodicTorques};

use super::*;

/// The labels of the full model's reduced coordinates (27).
const FULL_LABELS: [&str; 27] = [
    "x_dot.x",
    "x_dot.y",
    "x_dot.z",
    "eta.x",
    "eta.y",
    "eta.z",
    "Omega.x",
    "Omega.y",
    "Omega.z",
    "eta_R.x",
    "eta_R.y",
    "eta_R.z",
    "Omega_R.x",
    "Omega_R.y",
    "Omega_R.z",
    "eta_L.x",
    "eta_L.y",
    "eta_L.z",
    "Omega_L.x",
    "Omega_L.y",
    "Omega_L.z",
    "eta_A.x",
    "eta_A.y",
    "eta_A.z",
    "Omega_A.x",
    "Omega_A.y",
    "Omega_A.z",
];

/// The full model (57) as the Floquet analysis drives it: the periodic (61) torques plus
/// the joint feedback about the prescribed kinematics.
pub type DrivenFullModel = FullModel<FeedbackTorques<PeriodicTorques, FlightKinematics>>;

/// The reduced coordinates of the full model's Poincare map and their labels: `x_dot`,
/// then for the thorax and each link (right wing, left wing, abdomen) its attitude
/// deviation `eta` (`R exp(eta)`) and angular velocity (27 in all; the position is left
/// out).
pub fn full_coordinates() -> (Vec<Coordinate>, Vec<String>) {
    let mut coords: Vec<Coordinate> = (3..6).map(Coordinate::Vector).collect();
    for k in 0..4 {
        coords.extend((0..3).map(|axis| Coordinate::Rotation { k, axis }));
        coords.extend((6 + 3 * k..9 + 3 * k).map(Coordinate::Vector));
    }
    (coords, FULL_LABELS.iter().map(|s| s.to_string()).collect())
}

/// The (62) state `(R*, x_dot*, Omega*)` (position 0) of a (62) report's fixed point.
///
/// # Errors
/// A report that is not of model (62) (not 9 coordinates) or has non-finite entries.
pub fn thorax_fixed_point(report: &FloquetReport) -> Result<State<1, 9>> {
    let fp = &report.fixed_point;
    if fp.len() != 9 || fp.iter().any(|x| !x.is_finite()) {
        return Err(AnalysisError::invalid(
            "fixed_point",
            format!(
                "a finite model (62) fixed point has 9 coordinates, got {}",
                fp.len()
            ),
        ));
    }
    Ok(PrescribedWingsModel::<FlightKinematics>::state(
        &Vec3::zeros(),
        &danaus_lie::so3::exp(&Vec3::new(fp[3], fp[4], fp[5])),
        &Vec3::new(fp[0], fp[1], fp[2]),
        &Vec3::new(fp[6], fp[7], fp[8]),
    ))
}

/// A (62) state at `t` lifted to the full model (57): the joints on their prescribed
/// kinematics (attitudes and rates at `t`).
pub fn lift_thorax_state(kinematics: &FlightKinematics, t: f64, y: &State<1, 9>) -> FullState {
    let v = &y.vector;
    let (g, xi) = configuration_on_motion(
        kinematics,
        t,
        &Vec3::new(v[0], v[1], v[2]),
        &y.rotations[0],
        &Vec3::new(v[3], v[4], v[5]),
        &Vec3::new(v[6], v[7], v[8]),
    );
    DrivenFullModel::state(&g, &xi)
}

/// The torques of eq. (61) along the (62) orbit of `thorax` (a model-62 report of the same
/// problem), tabulated and splined over one period with `options.torque_nodes`.
///
/// # Errors
/// A bad report, failing model construction or integration.
pub fn orbit_torques(
    problem: &FloquetProblem,
    options: &FloquetOptions,
    thorax: &FloquetReport,
) -> Result<PeriodicTorques> {
    options.validate()?;
    let body = Multibody::for_flight(
        &problem.insect,
        &problem.kinematics,
        problem.dynamics.clone(),
    )
    .map_err(|e| AnalysisError::dynamics("building the model", e))?;
    let model = PrescribedWingsModel::new(body, problem.kinematics.clone());
    PeriodicTorques::tabulate(
        &model,
        &thorax_fixed_point(thorax)?,
        problem.initial.time,
        problem.kinematics.period(),
        options.torque_nodes,
        &options.integrator,
    )
}

/// The full model (57) of `problem` driven by `torques` and `options.joint_feedback`.
///
/// # Errors
/// A model that cannot be built, bad feedback gains.
pub fn driven_full_model(
    problem: &FloquetProblem,
    options: &FloquetOptions,
    torques: &PeriodicTorques,
) -> Result<DrivenFullModel> {
    options.joint_feedback.validate()?;
    let body = Multibody::for_flight(
        &problem.insect,
        &problem.kinematics,
        problem.dynamics.clone(),
    )
    .map_err(|e| AnalysisError::dynamics("building the model", e))?;
    let drive = FeedbackTorques::new(
        torques.clone(),
        problem.kinematics.clone(),
        &options.joint_feedback,
        body.mass_model(),
    );
    Ok(FullModel::new(body, drive))
}

/// Both analyses behind [`ModelKind::Full`]: the (62) orbit, the torques recovered along
/// it, and the full model's report.
#[derive(Debug, Clone)]
pub struct FullAnalysis {
    /// The model (62) analysis whose orbit the torques come from (its cross-check and
    /// convergence run skipped).
    pub thorax: FloquetReport,
    /// The (61) torques along that orbit.
    pub torques: PeriodicTorques,
    /// The full model's analysis.
    pub full: FloquetReport,
}

/// The Floquet analysis of the full model (57) (issue 7): analyses the (62) orbit of
/// `problem` (as [`analyse`] does, with its retries), tabulates the (61) torques along it
/// ([`orbit_torques`]) and analyses the full model driven by them (and the feedback of
/// `options`) from the (62) fixed point lifted to the full state ([`analyse_full_with`]).
///
/// # Errors
/// As [`analyse`], for either model.
pub fn analyse_full(problem: &FloquetProblem, options: &FloquetOptions) -> Result<FullAnalysis> {
    options.validate()?;
    let mut p62 = problem.clone();
    p62.model = ModelKind::PrescribedWings;
    let o62 = FloquetOptions {
        cross_check: false,
        convergence_wingbeats: 0,
        ..options.clone()
    };
    let thorax = analyse(&p62, &o62)?;
    let torques = orbit_torques(problem, options, &thorax)?;
    let full = analyse_full_with(problem, options, &thorax, &torques)?;
    Ok(FullAnalysis {
        thorax,
        torques,
        full,
    })
}

/// The Floquet analysis of the full model (57) driven by `torques` (recovered along the
/// orbit of the (62) report `thorax`) and `options.joint_feedback`, Newton starting from
/// the (62) fixed point lifted to the full state. The heading symmetry (yawing the whole
/// orbit; joint states are relative to the thorax and the torques are in F_B, so they do
/// not change) is handled as for (62).
///
/// # Errors
/// As [`analyse_map`].
pub fn analyse_full_with(
    problem: &FloquetProblem,
    options: &FloquetOptions,
    thorax: &FloquetReport,
    torques: &PeriodicTorques,
) -> Result<FloquetReport> {
    let model = driven_full_model(problem, options, torques)?;
    let k = &problem.kinematics;
    let t0 = problem.initial.time;
    let (coords, labels) = full_coordinates();
    let map = PoincareMap::new(
        &model,
        t0,
        k.period(),
        coords,
        labels,
        State::<4, 18>::identity(),
        options.integrator,
    )?
    .with_rhs_step(options.rhs_step);
    let y0 = lift_thorax_state(k, t0, &thorax_fixed_point(thorax)?);
    let fb = &options.joint_feedback;
    let system = format!(
        "{}, full model (57), {}",
        problem.insect.name,
        if fb.is_open_loop() {
            "open-loop joint torques".to_string()
        } else {
            format!("joints {} Hz, zeta {}", fb.frequency_hz, fb.damping_ratio)
        }
    );
    let notes = vec![
        format!(
            "joint torques: eq. (61) along the (62) orbit with multipliers up to {:.4}, \
             periodic cubic spline on {} nodes, estimated error {:.1e} of {:.1e} N m",
            thorax.max_modulus,
            torques.nodes(),
            torques.interpolation_error(),
            torques.scale()
        ),
        if fb.is_open_loop() {
            "no joint feedback".to_string()
        } else {
            format!(
                "PD joint feedback about the kinematics: K_i = w^2 J_i, C_i = 2 zeta w J_i, \
                 w = 2 pi {} Hz, zeta = {}",
                fb.frequency_hz, fb.damping_ratio
            )
        },
    ];
    let heading = |p: &State<4, 18>| {
        let v = Vec3::new(p.vector[3], p.vector[4], p.vector[5]);
        let dv = Vec3::z().cross(&v);
        let eta = p.rotations[0].transpose() * Vec3::z();
        let mut d = DVector::zeros(27);
        d.as_mut_slice()[..6].copy_from_slice(&[dv.x, dv.y, dv.z, eta.x, eta.y, eta.z]);
        vec![d]
    };
    let mut report = analyse_map::<_, 4, 18, 27, 747>(&map, &y0, options, &system, &heading)?;
    report.notes = notes;
    Ok(report)
}
