//! The multiple-shooting least-squares problem of the free thorax (62): one segment per
//! training wingbeat, each flown from its own node state, the residual of every segment
//! stacked, and its Jacobian from the variational equations of (62) per segment.
//!
//! A node is the state `(x, x_dot, Omega, eta)` at the wingbeat's first sample, the
//! attitude `R = R_rec exp(eta)` about the recorded (fitted) attitude of that sample. The
//! nodes are free and tied to the data only: each segment's samples (its node's sample
//! included) pull its node, and no continuity defect joins the segments. Model (62) is
//! open-loop unstable, so a defect `y_k(t_k+1) - node_k+1` weighted at any level the data
//! can support would hand the divergence of each segment on to the next, the problem
//! single shooting has; the recording already ties consecutive nodes to one trajectory.

use danaus_dynamics::PrescribedWingsState;
use danaus_dynamics::integrate::State;
use danaus_lie::{Mat3, Vec3, so3};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use rayon::prelude::*;
use serde::Serialize;

use super::flight::{ODE_PARAMETERS, WingKinematics};
use super::free::{FREE_COORDINATES, ScaledFree};
use super::solver::LeastSquares;
use super::{IdentifyError, IdentifyOptions, Parameter, Recording};

/// The residual rows per sample: position, velocity, attitude.
pub(super) const ROWS: usize = 9;

/// The fewest samples a training wingbeat of the free thorax must hold: its node has
/// [`FREE_COORDINATES`] unknowns and each sample gives nine residuals, the node's own
/// sample only tying the node to the data.
pub const MIN_SEGMENT_SAMPLES: usize = 3;

/// The bound of a node's attitude offset `eta` from the recorded attitude, per component
/// (rad, about 57 deg): the thorax attitude of a marker fit is good to a few degrees, and
/// the logarithm of SO(3) stays far from its cut at `pi`.
pub const ATTITUDE_OFFSET_BOUND: f64 = 1.0;

/// The bound of a node's body rate, per component (rad/s): some ten times the thorax
/// pitch rate of a Monarch's wingbeat (the pitch swings about 0.5 rad at 10 Hz, 30 rad/s).
pub const ANGULAR_VELOCITY_BOUND: f64 = 300.0;

/// The names of a node's components, in the order of the coordinates of (62)
/// ([`FREE_COORDINATES`]): position (m), velocity (m/s), body rate (rad/s, `F_B`),
/// attitude offset (rad).
pub const NODE_NAMES: [&str; FREE_COORDINATES] = [
    "x_x", "x_y", "x_z", "v_x", "v_y", "v_z", "omega_x", "omega_y", "omega_z", "eta_x", "eta_y",
    "eta_z",
];

/// The recorded thorax attitude a free-thorax identification compares (62) with, at every
/// sample of its [`Recording`].
#[derive(Debug, Clone, PartialEq)]
pub struct ThoraxRecording {
    /// The thorax attitude `R` (`F_B -> F_I`): the reference of the attitude residual.
    pub attitude: Vec<Mat3>,
    /// The thorax angular velocity `Omega` (`F_B`, rad/s): the nodes' start values.
    pub angular_velocity: Vec<Vec3>,
    /// The standard deviation of the attitude error per body axis (rad): the weights of
    /// the attitude residual.
    pub noise: [f64; 3],
    /// Where the noise comes from.
    pub source: &'static str,
}

impl ThoraxRecording {
    /// Checks the lengths against `n` samples, the values and the noise.
    ///
    /// # Errors
    /// [`IdentifyError::Recording`] naming the series and the sample, or
    /// [`IdentifyError::Option`] for a noise that is not positive and finite.
    pub fn validate(&self, n: usize) -> Result<(), IdentifyError> {
        let bad = |field, index, reason: String| {
            Err(IdentifyError::Recording {
                field,
                index,
                reason,
            })
        };
        for (field, len) in [
            ("attitude", self.attitude.len()),
            ("angular_velocity", self.angular_velocity.len()),
        ] {
            if len != n {
                return bad(field, len.min(n), format!("{len} samples for {n} times"));
            }
        }
        for i in 0..n {
            if so3::check_rotation(&self.attitude[i], 1e-6).is_err() {
                return bad("attitude", i, "not a rotation matrix".into());
            }
            if !self.angular_velocity[i].iter().all(|x| x.is_finite()) {
                return bad("angular_velocity", i, "not finite".into());
            }
        }
        if !self.noise.iter().all(|s| s.is_finite() && *s > 0.0) {
            return Err(IdentifyError::Option {
                field: "attitude noise",
                reason: format!(
                    "the sigmas {:?} rad must be positive and finite",
                    self.noise
                ),
            });
        }
        Ok(())
    }
}

/// One segment: a wingbeat flown from its node.
#[derive(Debug, Clone)]
pub(super) struct Segment {
    /// The wingbeat, from 1.
    pub wingbeat: usize,
    /// The sample of the node.
    pub node: usize,
    /// The samples of the residual (the node's first).
    pub samples: Vec<usize>,
}

/// The estimate of one segment's node.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NodeEstimate {
    /// The wingbeat, from 1.
    pub wingbeat: usize,
    /// The node's time (s), the wingbeat's first sample.
    pub time: f64,
    /// The values in the order of [`NODE_NAMES`] (position, velocity, body rate, attitude
    /// offset from the recorded attitude).
    pub values: [f64; FREE_COORDINATES],
    /// Their standard errors (`None`: held at the recorded value, or not identifiable).
    pub standard_errors: [Option<f64>; FREE_COORDINATES],
    /// The node's thorax pitch (rad, about `e2`).
    pub thorax_pitch: f64,
}

/// What the multiple shooting of the free thorax (62) adds to an
/// [`super::Identification`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThoraxFit {
    /// The attitude noise that weights the attitude residual (rad, per body axis).
    pub attitude_noise: [f64; 3],
    /// Where it comes from.
    pub attitude_noise_source: &'static str,
    /// The node of every training wingbeat.
    pub nodes: Vec<NodeEstimate>,
    /// The simulated thorax attitude at every recorded sample, before and after.
    #[serde(skip)]
    pub simulated_attitude: [Vec<Mat3>; 2],
}

/// The start state of (62) of a node `(x, x_dot, Omega, eta)` about the attitude `r`.
pub(super) fn node_state(r: &Mat3, node: &[f64; FREE_COORDINATES]) -> PrescribedWingsState {
    let eta = Vec3::new(node[9], node[10], node[11]);
    State::new(
        [r * so3::exp(&eta)],
        SVector::<f64, 9>::from_column_slice(&node[..9]),
    )
}

/// The weighted least-squares problem of the segments.
pub(super) struct Shooting<'p, 'a, P: WingKinematics> {
    pub flight: &'p ScaledFree<'a, P>,
    pub recording: &'p Recording,
    pub thorax: &'p ThoraxRecording,
    /// The training segments.
    pub segments: Vec<Segment>,
    /// The sigmas of position, velocity and attitude.
    pub sigmas: [f64; ROWS],
    /// The freed parameters of the ODE ([`Parameter::index`] at least 6).
    pub shared: Vec<Parameter>,
    /// The free node components (indices into [`NODE_NAMES`]).
    pub node_free: Vec<usize>,
    pub base_p: [f64; ODE_PARAMETERS],
    /// The start node of every segment (the recorded state).
    pub base_nodes: Vec<[f64; FREE_COORDINATES]>,
    pub options: &'p IdentifyOptions,
}

impl<P: WingKinematics> Shooting<'_, '_, P> {
    /// The column of the first free component of segment `s`'s node.
    pub fn node_column(&self, s: usize) -> usize {
        self.shared.len() + s * self.node_free.len()
    }

    /// `theta` at the start.
    pub fn theta0(&self) -> DVector<f64> {
        let mut theta = Vec::new();
        theta.extend(self.shared.iter().map(|p| self.base_p[p.index() - 6]));
        for node in &self.base_nodes {
            theta.extend(self.node_free.iter().map(|&j| node[j]));
        }
        DVector::from_vec(theta)
    }

    /// The ODE parameters and the nodes of `theta`.
    pub fn unpack(
        &self,
        theta: &DVector<f64>,
    ) -> (SVector<f64, ODE_PARAMETERS>, Vec<[f64; FREE_COORDINATES]>) {
        let mut p = SVector::from(self.base_p);
        for (k, q) in self.shared.iter().enumerate() {
            p[q.index() - 6] = theta[k];
        }
        let nodes = (0..self.segments.len())
            .map(|s| {
                let mut node = self.base_nodes[s];
                for (m, &j) in self.node_free.iter().enumerate() {
                    node[j] = theta[self.node_column(s) + m];
                }
                node
            })
            .collect();
        (p, nodes)
    }

    fn times(&self, s: &Segment) -> Vec<f64> {
        s.samples.iter().map(|&i| self.recording.times[i]).collect()
    }

    fn fail(
        &self,
        p: &SVector<f64, ODE_PARAMETERS>,
        segment: &Segment,
    ) -> impl Fn(danaus_dynamics::integrate::IntegrationError) -> IdentifyError {
        let at = format!(
            "wingbeat {} from its node, {}",
            segment.wingbeat,
            Parameter::ALL[6..]
                .iter()
                .map(|q| format!("{} = {:.6}", q.name(), p[q.index() - 6]))
                .collect::<Vec<_>>()
                .join(", ")
        );
        move |source| IdentifyError::Integration {
            at: at.clone(),
            source,
        }
    }

    /// The nine weighted residuals of sample `i` simulated as `y`, and the attitude error
    /// `e = log(R_rec^T R_sim)`.
    fn sample_residual(&self, i: usize, y: &PrescribedWingsState) -> ([f64; ROWS], Vec3) {
        let mut r = [0.0; ROWS];
        for a in 0..3 {
            r[a] = (self.recording.position[i][a] - y.vector[a]) / self.sigmas[a];
            r[3 + a] = (self.recording.velocity[i][a] - y.vector[3 + a]) / self.sigmas[3 + a];
        }
        let e = so3::log(&(self.thorax.attitude[i].transpose() * y.rotations[0]));
        for a in 0..3 {
            r[6 + a] = e[a] / self.sigmas[6 + a];
        }
        (r, e)
    }

    fn rows(&self) -> usize {
        ROWS * self.segments.iter().map(|s| s.samples.len()).sum::<usize>()
    }
}

impl<P: WingKinematics + Sync> Shooting<'_, '_, P> {
    /// Segment `s`'s weighted residual and its Jacobian in the local columns (the shared
    /// parameters, then the node's free components).
    fn segment_jacobian(
        &self,
        s: usize,
        p: &SVector<f64, ODE_PARAMETERS>,
        node: &[f64; FREE_COORDINATES],
        flags: [bool; ODE_PARAMETERS],
    ) -> Result<(DVector<f64>, DMatrix<f64>), IdentifyError> {
        let segment = &self.segments[s];
        let times = self.times(segment);
        let y0 = node_state(&self.thorax.attitude[segment.node], node);
        let samples = self
            .flight
            .sensitivities(
                times[0],
                &y0,
                p,
                flags,
                self.options.step,
                &times,
                &self.options.integrator,
            )
            .map_err(self.fail(p, segment))?;
        // d(zeta_0)/d(eta): R_rec exp(eta + d) = R_rec exp(eta) exp(J_r(eta) d).
        let jr = so3::right_jacobian(&Vec3::new(node[9], node[10], node[11]));
        let (qs, qn) = (self.shared.len(), self.node_free.len());
        let mut r = DVector::zeros(ROWS * samples.len());
        let mut j = DMatrix::zeros(ROWS * samples.len(), qs + qn);
        for (k, (&i, sample)) in segment.samples.iter().zip(&samples).enumerate() {
            let o = ROWS * k;
            let (ri, e) = self.sample_residual(i, &sample.state);
            r.rows_mut(o, ROWS).copy_from_slice(&ri);
            // Rows of d(residual)/d(coordinates at t): -I / sigma on x, v; the attitude
            // error's J_r(e)^-1 / sigma on eta.
            let mut d = SMatrix::<f64, ROWS, FREE_COORDINATES>::zeros();
            for a in 0..6 {
                d[(a, a)] = -1.0 / self.sigmas[a];
            }
            let jinv = so3::right_jacobian_inverse(&e);
            for a in 0..3 {
                for b in 0..3 {
                    d[(6 + a, 9 + b)] = jinv[(a, b)] / self.sigmas[6 + a];
                }
            }
            let d_phi = d * sample.phi;
            let d_psi = d * sample.psi;
            for (c, par) in self.shared.iter().enumerate() {
                j.view_mut((o, c), (ROWS, 1))
                    .copy_from(&d_psi.column(par.index() - 6));
            }
            let mut d_node = d_phi;
            let eta_columns = d_phi.fixed_columns::<3>(9) * jr;
            d_node.fixed_columns_mut::<3>(9).copy_from(&eta_columns);
            for (m, &c) in self.node_free.iter().enumerate() {
                j.view_mut((o, qs + m), (ROWS, 1))
                    .copy_from(&d_node.column(c));
            }
        }
        Ok((r, j))
    }
}

impl<P: WingKinematics + Sync> LeastSquares for Shooting<'_, '_, P> {
    type Error = IdentifyError;

    /// The segments are independent: flown in parallel (rayon), assembled in order, so
    /// the result does not depend on the threads.
    fn residual(&mut self, theta: &DVector<f64>) -> Result<DVector<f64>, IdentifyError> {
        let (p, nodes) = self.unpack(theta);
        let this = &*self;
        let parts = (0..this.segments.len())
            .into_par_iter()
            .map(|s| {
                let segment = &this.segments[s];
                let times = this.times(segment);
                let y0 = node_state(&this.thorax.attitude[segment.node], &nodes[s]);
                let states = this
                    .flight
                    .states(times[0], &y0, &p, &times, &this.options.integrator)
                    .map_err(this.fail(&p, segment))?;
                Ok(segment
                    .samples
                    .iter()
                    .zip(&states)
                    .flat_map(|(&i, y)| this.sample_residual(i, y).0)
                    .collect::<Vec<f64>>())
            })
            .collect::<Result<Vec<_>, IdentifyError>>()?;
        Ok(DVector::from_iterator(
            this.rows(),
            parts.into_iter().flatten(),
        ))
    }

    fn jacobian(
        &mut self,
        theta: &DVector<f64>,
    ) -> Result<(DVector<f64>, DMatrix<f64>), IdentifyError> {
        let (p, nodes) = self.unpack(theta);
        let mut flags = [false; ODE_PARAMETERS];
        for q in &self.shared {
            flags[q.index() - 6] = true;
        }
        let this = &*self;
        let parts = (0..this.segments.len())
            .into_par_iter()
            .map(|s| this.segment_jacobian(s, &p, &nodes[s], flags))
            .collect::<Result<Vec<_>, IdentifyError>>()?;
        let (n, q) = (this.rows(), theta.len());
        let (qs, qn) = (this.shared.len(), this.node_free.len());
        let mut r = DVector::zeros(n);
        let mut j = DMatrix::zeros(n, q);
        let mut o = 0;
        for (s, (rs, js)) in parts.iter().enumerate() {
            let len = rs.len();
            r.rows_mut(o, len).copy_from(rs);
            j.view_mut((o, 0), (len, qs)).copy_from(&js.columns(0, qs));
            j.view_mut((o, this.node_column(s)), (len, qn))
                .copy_from(&js.columns(qs, qn));
            o += len;
        }
        Ok((r, j))
    }
}
