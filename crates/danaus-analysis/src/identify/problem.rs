//! The weighted least-squares problem of an identification: the residual over the
//! training samples and its Jacobian from the variational equations.

use danaus_dynamics::ThoraxAttitude;
use nalgebra::{DMatrix, DVector, SVector};

use super::flight::{ODE_PARAMETERS, ScaledThorax, WingKinematics};
use super::parameters::{FULL_PARAMETERS, FitTarget, Parameter};
use super::solver::LeastSquares;
use super::{IdentifyError, IdentifyOptions, Recording};

/// The weighted least-squares problem over the training samples.
pub(super) struct Problem<'p, 'a, P: WingKinematics, A: ThoraxAttitude> {
    pub flight: &'p ScaledThorax<'a, P, A>,
    pub recording: &'p Recording,
    pub training: Vec<usize>,
    pub times: Vec<f64>,
    /// Position and velocity sigmas.
    pub sigmas: [f64; 6],
    /// Force sigmas (N), when the fit holds the force rows.
    pub force_sigmas: Option<[f64; 3]>,
    /// The total mass (kg): the measured force is `m x_ddot - m g e3`.
    pub mass: f64,
    pub fit: FitTarget,
    pub free: Vec<Parameter>,
    pub base: [f64; FULL_PARAMETERS],
    pub options: &'p IdentifyOptions,
}

impl<P: WingKinematics, A: ThoraxAttitude> Problem<'_, '_, P, A> {
    pub fn full(&self, theta: &DVector<f64>) -> [f64; FULL_PARAMETERS] {
        let mut all = self.base;
        for (k, p) in self.free.iter().enumerate() {
            all[p.index()] = theta[k];
        }
        all
    }

    pub fn at(&self, all: &[f64; FULL_PARAMETERS]) -> String {
        Parameter::ALL
            .iter()
            .map(|p| format!("{} = {:.6}", p.name(), all[p.index()]))
            .collect::<Vec<_>>()
            .join(", ")
    }

    pub fn split(all: &[f64; FULL_PARAMETERS]) -> (SVector<f64, 6>, SVector<f64, ODE_PARAMETERS>) {
        (
            SVector::<f64, 6>::from_column_slice(&all[..6]),
            SVector::<f64, ODE_PARAMETERS>::from_column_slice(&all[6..]),
        )
    }

    /// The rows per sample: 6 (trajectory), 3 (force) or 9.
    fn rows(&self) -> usize {
        (if self.fit.trajectory() { 6 } else { 0 }) + if self.fit.force() { 3 } else { 0 }
    }

    /// The weighted residual of the simulated states (and accelerations, for the force
    /// rows) at the training samples.
    fn residual_of(
        &self,
        states: &[SVector<f64, 6>],
        accelerations: Option<&[danaus_lie::Vec3]>,
    ) -> DVector<f64> {
        let rows = self.rows();
        let mut r = DVector::zeros(rows * self.training.len());
        for (k, &i) in self.training.iter().enumerate() {
            let mut o = rows * k;
            if self.fit.trajectory() {
                for a in 0..3 {
                    r[o + a] = (self.recording.position[i][a] - states[k][a]) / self.sigmas[a];
                    r[o + 3 + a] =
                        (self.recording.velocity[i][a] - states[k][3 + a]) / self.sigmas[3 + a];
                }
                o += 6;
            }
            if let (Some(sf), Some(sim), Some(rec)) = (
                self.force_sigmas,
                accelerations,
                self.recording.acceleration.as_ref(),
            ) {
                for a in 0..3 {
                    // (m a_rec - m g e3) - (m a_sim - m g e3)
                    r[o + a] = self.mass * (rec[i][a] - sim[k][a]) / sf[a];
                }
            }
        }
        r
    }

    fn integration(
        &self,
        all: &[f64; FULL_PARAMETERS],
    ) -> impl Fn(danaus_dynamics::integrate::IntegrationError) -> IdentifyError {
        let at = self.at(all);
        move |source| IdentifyError::Integration {
            at: at.clone(),
            source,
        }
    }
}

impl<P: WingKinematics, A: ThoraxAttitude> LeastSquares for Problem<'_, '_, P, A> {
    type Error = IdentifyError;

    fn residual(&mut self, theta: &DVector<f64>) -> Result<DVector<f64>, IdentifyError> {
        let all = self.full(theta);
        let (y0, p) = Self::split(&all);
        let t0 = self.recording.times[0];
        let fail = self.integration(&all);
        let states = self
            .flight
            .states(t0, &y0, &p, &self.times, &self.options.integrator)
            .map_err(&fail)?;
        let accelerations = if self.fit.force() {
            Some(
                self.flight
                    .accelerations(&self.times, &states, &p)
                    .map_err(&fail)?,
            )
        } else {
            None
        };
        Ok(self.residual_of(&states, accelerations.as_deref()))
    }

    fn jacobian(
        &mut self,
        theta: &DVector<f64>,
    ) -> Result<(DVector<f64>, DMatrix<f64>), IdentifyError> {
        let all = self.full(theta);
        let (y0, p) = Self::split(&all);
        let t0 = self.recording.times[0];
        let mut flags = [false; ODE_PARAMETERS];
        for f in &self.free {
            if f.index() >= 6 {
                flags[f.index() - 6] = true;
            }
        }
        let fail = self.integration(&all);
        let step = self.options.step;
        let samples = self
            .flight
            .sensitivities(
                t0,
                &y0,
                &p,
                flags,
                step,
                &self.times,
                &self.options.integrator,
            )
            .map_err(&fail)?;
        let states: Vec<SVector<f64, 6>> = samples.iter().map(|s| s.state).collect();
        let forces = if self.fit.force() {
            Some(
                self.flight
                    .acceleration_sensitivities(&self.times, &samples, &p, flags, step)
                    .map_err(&fail)?,
            )
        } else {
            None
        };
        let accelerations: Option<Vec<_>> = forces
            .as_ref()
            .map(|f| f.iter().map(|s| s.acceleration).collect());
        let r = self.residual_of(&states, accelerations.as_deref());
        let rows = self.rows();
        let mut j = DMatrix::zeros(r.len(), self.free.len());
        for (k, s) in samples.iter().enumerate() {
            for (c, f) in self.free.iter().enumerate() {
                let mut o = rows * k;
                if self.fit.trajectory() {
                    let column = if f.index() < 6 {
                        s.phi.column(f.index()).into_owned()
                    } else {
                        s.psi.column(f.index() - 6).into_owned()
                    };
                    for row in 0..6 {
                        // r = (rec - sim) / sigma
                        j[(o + row, c)] = -column[row] / self.sigmas[row];
                    }
                    o += 6;
                }
                if let (Some(forces), Some(sf)) = (&forces, self.force_sigmas) {
                    let a = &forces[k];
                    let column = if f.index() < 6 {
                        a.d_start.column(f.index()).into_owned()
                    } else {
                        a.d_parameters.column(f.index() - 6).into_owned()
                    };
                    for row in 0..3 {
                        j[(o + row, c)] = -self.mass * column[row] / sf[row];
                    }
                }
            }
        }
        Ok((r, j))
    }
}
