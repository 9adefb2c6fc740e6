//! The per-wingbeat Kalman filter on the wingbeat map, with a measurement delay.
//!
//! The filter state is `x = (e, b)`: the map's state error `e` (`n` entries, the
//! coordinates of [`crate::lqr`](mod@crate::lqr)) and the gyro bias `b` (constant). Between wingbeat
//! starts, with the commands `u` known,
//!
//! ```text
//! e_{j+1} = A e_j + B_from u_{j-1} + B_to u_j + w_j,     b_{j+1} = b_j,   w_j ~ N(0, Q)
//! y_j     = H (C e_j + D_from u_{j-1} + D_to u_j, b) + v_j,               v_j ~ N(0, R)
//! ```
//!
//! (`A`, `B` of [`crate::update::linearise_blended`]; `C`, `D` the same sensitivities to
//! the measurement time, or `C = I`, `D = 0` at the wingbeat start; `H`, `R` of
//! [`super::Layout`]). A delay of `D = d + delta` wingbeats (`d` whole, `0 <= delta < 1`)
//! means: the measurement used at the start of wingbeat `k` was taken at the start of
//! wingbeat `k - d` (`delta = 0`) or at the fraction `1 - delta` of wingbeat `k - d - 1`
//! (`delta > 0`); with the lag `L = d` or `d + 1`, measurement `j` arrives at the start of
//! `k = j + L`. The filter keeps the prediction `x_{j|j-1}, P_{j|j-1}` of the oldest
//! wingbeat whose measurement is still due; when it arrives it is updated (Joseph form)
//!
//! ```text
//! S = H_j P H_j^T + R,   G = P H_j^T S^-1,   x <- x + G (y_j - H_j x - H D u),
//! P <- (I - G H_j) P (I - G H_j)^T + G R G^T
//! ```
//!
//! and the estimate for the command at `k` is its prediction over the `L` wingbeats since,
//! through the commands flown (exact for the linear map: a predictor, so the delay leaves
//! the closed-loop multipliers of the delay-free loop and adds zeros). Before the first
//! measurement arrives the estimate is the prior `x_0 = 0`, `P_0`, predicted.

use danaus_dynamics::integrate::{IntegratorOptions, State};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::error::{ControlError, Result};
use crate::estimation::sensors::{Layout, SensorOptions, non_negative};
use crate::params::Params;
use crate::update::{BlendedLinearisation, BlendedPlant, UpdateOptions, blended_sensitivities};

/// The longest delay accepted (wingbeats).
pub const MAX_DELAY_WINGBEATS: f64 = 64.0;

/// The filter's tuning.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FilterOptions {
    /// The process noise's standard deviations per wingbeat for the velocity rows (m/s),
    /// the angular-velocity rows (rad/s) and the attitude rows (rad) of `e` (default
    /// `[1e-4, 1e-2, 1e-4]`): what the filter allows for the map's nonlinearity and
    /// unmodelled loads.
    pub process_std: [f64; 3],
    /// The prior's standard deviations at the first wingbeat, the same rows (default
    /// `[0.01, 0.5, 0.01]`); the bias prior is the gyro's `bias_std`.
    pub initial_std: [f64; 3],
}

impl Default for FilterOptions {
    fn default() -> Self {
        Self {
            process_std: [1e-4, 1e-2, 1e-4],
            initial_std: [0.01, 0.5, 0.01],
        }
    }
}

/// Sensors, delay and filter of a loop flown on estimates.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EstimationOptions {
    /// The sensors.
    pub sensors: SensorOptions,
    /// The filter's tuning.
    pub filter: FilterOptions,
    /// The measurement delay in wingbeats, a whole number or not (default 0; at most
    /// [`MAX_DELAY_WINGBEATS`]).
    pub delay_wingbeats: f64,
}

impl EstimationOptions {
    /// Checks the sensors, the tuning and the delay.
    ///
    /// # Errors
    /// The first bad field, named (e.g. `delay_wingbeats`, `filter.process_std[1]`).
    pub fn validate(&self) -> Result<()> {
        self.sensors.validate()?;
        for (name, v) in [
            ("filter.process_std", &self.filter.process_std),
            ("filter.initial_std", &self.filter.initial_std),
        ] {
            for (i, x) in v.iter().enumerate() {
                non_negative(&format!("{name}[{i}]"), *x)?;
            }
        }
        let d = self.delay_wingbeats;
        if !(d.is_finite() && (0.0..=MAX_DELAY_WINGBEATS).contains(&d)) {
            return Err(ControlError::invalid(
                "delay_wingbeats",
                format!("{d} must be in [0, {MAX_DELAY_WINGBEATS}]"),
            ));
        }
        Ok(())
    }

    /// `(L, delta)`: the lag in wingbeats and the fraction of a wingbeat.
    pub fn lag(&self) -> (usize, f64) {
        let d = self.delay_wingbeats.floor();
        let delta = self.delay_wingbeats - d;
        (d as usize + usize::from(delta > 0.0), delta)
    }
}

/// The filter of a trim: the matrices of the module documentation and the reference
/// state at the measurement time.
#[derive(Debug, Clone)]
pub struct EstimatorDesign<const K: usize, const M: usize> {
    /// The options it was designed for.
    pub options: EstimationOptions,
    /// The sensor layout.
    pub layout: Layout,
    /// `A` (`n x n`), `B_from`, `B_to` (`n x m`).
    pub a: DMatrix<f64>,
    /// `B_from`.
    pub b_from: DMatrix<f64>,
    /// `B_to`.
    pub b_to: DMatrix<f64>,
    /// `C` (`n x n`), the state at the measurement time from the wingbeat start.
    pub c: DMatrix<f64>,
    /// `D_from` (`n x m`).
    pub d_from: DMatrix<f64>,
    /// `D_to` (`n x m`).
    pub d_to: DMatrix<f64>,
    /// `H` on `(e, b)`.
    pub h: DMatrix<f64>,
    /// `R`.
    pub r: DMatrix<f64>,
    /// `Q` on `(e, b)`.
    pub q: DMatrix<f64>,
    /// `P_0` on `(e, b)`.
    pub p0: DMatrix<f64>,
    /// The lag `L` (wingbeats).
    pub lag: usize,
    /// The measurement time as a fraction of the wingbeat (0: the start).
    pub measure_fraction: f64,
    /// The trim orbit's state at the measurement time.
    pub reference: State<K, M>,
}

/// A diagonal matrix over `(e, b)` from the per-class values `v` (velocity, angular
/// velocity, attitude rows of `e`) and `bias` on `b`, squared.
fn diagonal(n: usize, attitude: usize, v: &[f64; 3], bias: f64) -> DMatrix<f64> {
    DMatrix::from_fn(n + 3, n + 3, |i, j| {
        if i != j {
            return 0.0;
        }
        let s = if i < 3 {
            v[0]
        } else if i < attitude {
            v[1]
        } else if i < n {
            v[2]
        } else {
            bias
        };
        s * s
    })
}

impl<const K: usize, const M: usize> EstimatorDesign<K, M> {
    /// The filter for the trim `(start, params)` of `plant` with the blended map `lin`
    /// (whose update options are `update`): for a fractional delay the sensitivities to
    /// the measurement time come from [`blended_sensitivities`] (`N = M + 3K`,
    /// `MA = M + N^2 + 2 N NP`).
    ///
    /// # Errors
    /// Invalid options, sizes or sensors for the model, or the integration's error.
    #[allow(clippy::too_many_arguments)]
    pub fn new<P: BlendedPlant<K, M> + ?Sized, const N: usize, const MA: usize>(
        plant: &P,
        start: &State<K, M>,
        params: &Params,
        lin: &BlendedLinearisation,
        update: &UpdateOptions,
        options: &EstimationOptions,
        integrator: &IntegratorOptions,
        rhs_step: f64,
    ) -> Result<Self> {
        options.validate()?;
        let layout = Layout::new::<K, M>(&options.sensors)?;
        let n = layout.n;
        if lin.a.nrows() != n {
            return Err(ControlError::invalid(
                "linearisation",
                format!(
                    "A is {}x{0}, the model's map state has {n} entries",
                    lin.a.nrows()
                ),
            ));
        }
        let m = lin.controls.len();
        let (lag, delta) = options.lag();
        let (c, d_from, d_to, reference, measure_fraction) = if delta > 0.0 {
            let f = 1.0 - delta;
            let s = blended_sensitivities::<P, K, M, N, MA>(
                plant,
                start,
                params,
                params,
                update,
                &lin.controls,
                f,
                integrator,
                rhs_step,
            )?;
            let on = |psi: &DMatrix<f64>| {
                DMatrix::from_fn(n, m, |i, j| psi[(3 + i, lin.controls[j].index())])
            };
            (
                s.phi.view((3, 3), (n, n)).into_owned(),
                on(&s.psi_from),
                on(&s.psi_to),
                s.end,
                f,
            )
        } else {
            (
                DMatrix::identity(n, n),
                DMatrix::zeros(n, m),
                DMatrix::zeros(n, m),
                *start,
                0.0,
            )
        };
        let f = &options.filter;
        let bias = if options.sensors.rate_gyro.enabled {
            options.sensors.rate_gyro.bias_std
        } else {
            0.0
        };
        Ok(Self {
            options: *options,
            h: layout.matrix(),
            r: layout.noise(&options.sensors),
            q: diagonal(n, layout.attitude, &f.process_std, 0.0),
            p0: diagonal(n, layout.attitude, &f.initial_std, bias),
            layout,
            a: lin.a.clone(),
            b_from: lin.b_from.clone(),
            b_to: lin.b_to.clone(),
            c,
            d_from,
            d_to,
            lag,
            measure_fraction,
            reference,
        })
    }

    /// `(e, b)` predicted one wingbeat with the commands `u_prev`, `u`.
    pub fn predict(
        &self,
        x: &DVector<f64>,
        u_prev: &DVector<f64>,
        u: &DVector<f64>,
    ) -> DVector<f64> {
        let n = self.a.nrows();
        let mut out = x.clone();
        let e = x.rows(0, n);
        out.rows_mut(0, n)
            .copy_from(&(&self.a * e + &self.b_from * u_prev + &self.b_to * u));
        out
    }

    /// `F P F^T + Q` with `F = diag(A, I)`.
    pub fn predict_covariance(&self, p: &DMatrix<f64>) -> DMatrix<f64> {
        let f = self.transition();
        &f * p * f.transpose() + &self.q
    }

    /// `F = diag(A, I)` on `(e, b)`.
    pub fn transition(&self) -> DMatrix<f64> {
        let n = self.a.nrows();
        let mut f = DMatrix::identity(n + 3, n + 3);
        f.view_mut((0, 0), (n, n)).copy_from(&self.a);
        f
    }

    /// `H_j = H diag(C, I)` on `(e, b)`.
    pub fn measurement(&self) -> DMatrix<f64> {
        let n = self.a.nrows();
        let mut g = DMatrix::identity(n + 3, n + 3);
        g.view_mut((0, 0), (n, n)).copy_from(&self.c);
        &self.h * g
    }
}

/// The running filter: the prediction of the oldest wingbeat whose measurement is due,
/// and the commands flown.
#[derive(Debug, Clone)]
pub struct Estimator<'d, const K: usize, const M: usize> {
    design: &'d EstimatorDesign<K, M>,
    /// The wingbeat `j` the filter state refers to.
    wingbeat: usize,
    x: DVector<f64>,
    p: DMatrix<f64>,
    /// `u_i` for `i = 0, 1, ...` (deviations on the controls).
    commands: Vec<DVector<f64>>,
    m: usize,
}

impl<'d, const K: usize, const M: usize> Estimator<'d, K, M> {
    /// The filter at its prior, before wingbeat 0.
    pub fn new(design: &'d EstimatorDesign<K, M>) -> Self {
        let n = design.a.nrows();
        Self {
            design,
            wingbeat: 0,
            x: DVector::zeros(n + 3),
            p: design.p0.clone(),
            commands: Vec::new(),
            m: design.b_to.ncols(),
        }
    }

    fn command(&self, i: isize) -> DVector<f64> {
        if i < 0 {
            DVector::zeros(self.m)
        } else {
            self.commands[i as usize].clone()
        }
    }

    /// At the start of wingbeat `k` (`k` = the number of commands recorded so far), with
    /// the measurement of wingbeat `k - L` if it has arrived: the estimate of `(e_k, b)`
    /// and its covariance.
    ///
    /// # Errors
    /// A measurement of the wrong length, or a singular innovation covariance.
    pub fn estimate(
        &mut self,
        measurement: Option<&DVector<f64>>,
    ) -> Result<(DVector<f64>, DMatrix<f64>)> {
        let d = self.design;
        let k = self.commands.len();
        let (mut x, mut p) = (self.x.clone(), self.p.clone());
        let mut from = self.wingbeat;
        if let Some(y) = measurement {
            if y.len() != d.h.nrows() {
                return Err(ControlError::invalid(
                    "measurement",
                    format!("{} rows, the sensors give {}", y.len(), d.h.nrows()),
                ));
            }
            let j = self.wingbeat as isize;
            let hj = d.measurement();
            // Inside the wingbeat the measured state depends on its commands (both known:
            // a fractional delay arrives a wingbeat later at least).
            let offset = if d.measure_fraction > 0.0 {
                d.h.columns(0, d.a.nrows())
                    * (&d.d_from * self.command(j - 1) + &d.d_to * self.command(j))
            } else {
                DVector::zeros(d.h.nrows())
            };
            let s = &hj * &p * hj.transpose() + &d.r;
            let s = (&s + s.transpose()) * 0.5;
            let chol = s.cholesky().ok_or_else(|| ControlError::NonFinite {
                what: format!("wingbeat {k}: the innovation covariance is not positive definite"),
            })?;
            let g = chol.solve(&(&hj * &p)).transpose();
            let innovation = y - &hj * &x - offset;
            x += &g * innovation;
            let i_gh = DMatrix::identity(p.nrows(), p.nrows()) - &g * &hj;
            p = &i_gh * &p * i_gh.transpose() + &g * &d.r * g.transpose();
            // The filter moves on to the next wingbeat whose measurement is due.
            if (self.wingbeat as isize) < k as isize {
                self.x = d.predict(&x, &self.command(j - 1), &self.command(j));
                self.p = d.predict_covariance(&p);
                self.wingbeat += 1;
            } else {
                // L = 0: the update is at this wingbeat; predicted once its command is known.
                self.x = x.clone();
                self.p = p.clone();
            }
            from = j as usize;
        }
        // Predict from wingbeat `from` to `k` through the commands flown.
        for i in from..k {
            let i = i as isize;
            x = d.predict(&x, &self.command(i - 1), &self.command(i));
            p = d.predict_covariance(&p);
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::NonFinite {
                what: format!("the estimate at wingbeat {k}"),
            });
        }
        Ok((x, p))
    }

    /// Records the command `u_k` flown at wingbeat `k`; with `L = 0` the filter then
    /// predicts its updated state to wingbeat `k + 1`.
    pub fn record(&mut self, u: DVector<f64>) {
        self.commands.push(u);
        let k = self.commands.len() - 1;
        if self.design.lag == 0 && self.wingbeat == k {
            let j = k as isize;
            self.x = self
                .design
                .predict(&self.x, &self.command(j - 1), &self.command(j));
            self.p = self.design.predict_covariance(&self.p);
            self.wingbeat += 1;
        }
    }
}
