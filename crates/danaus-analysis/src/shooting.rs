//! The stroke-to-stroke Poincare map of a `T`-periodic [`LieOde`] on `SO(3)^K x R^M`,
//! restricted to the coordinates that do not drift, with its Jacobian by variational
//! equations and by central differences, and Newton shooting for its fixed point.
//!
//! Coordinates. A point of the reduced space is a full [`State`] whose excluded vector
//! components (the position `x`, on which no model depends) are reset to a template after
//! every period. Deviations are left-trivialised like the integrators: an attitude
//! deviates as `R exp(eta)` and a vector component additively, so the reduced tangent
//! space is `R^n` with `n = 3K + (kept vector components)`, ordered as the caller's list
//! of [`Coordinate`]s. With `P(p exp(delta)) = P(p) exp(A delta + o(delta))` the matrix
//! `A` is the Jacobian of the map; at a fixed point it is the monodromy matrix, whose
//! eigenvalues are the Floquet multipliers.

use danaus_dynamics::integrate::{IntegratorOptions, LieOde, State, Tangent, integrate};
use danaus_dynamics::variational::{Spec, Unparameterised, integrate_variational_parallel};
use nalgebra::{DMatrix, DVector, SVector};
use rayon::prelude::*;

use crate::error::{AnalysisError, Result};

/// From this many reduced coordinates on, [`PoincareMap::jacobian_variational`] evaluates
/// the columns of `A(t)` in parallel (rayon).
pub use danaus_dynamics::variational::PARALLEL_COLUMNS;

/// One coordinate of the reduced state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coordinate {
    /// Component `i` of the state's vector part.
    Vector(usize),
    /// Axis `axis` (0, 1, 2) of the deviation `eta` of attitude `k`, `R_k exp(eta)`.
    Rotation {
        /// The attitude.
        k: usize,
        /// The axis of `eta`.
        axis: usize,
    },
}

/// The Poincare map over one period of a periodic Lie-group ODE, on the coordinates that
/// matter (see the module documentation).
pub struct PoincareMap<'a, O: ?Sized, const K: usize, const M: usize> {
    ode: &'a O,
    t0: f64,
    period: f64,
    coordinates: Vec<Coordinate>,
    labels: Vec<String>,
    template: State<K, M>,
    kept: [bool; M],
    integrator: IntegratorOptions,
    rhs_step: f64,
}

impl<'a, O: LieOde<K, M> + Sync + ?Sized, const K: usize, const M: usize> PoincareMap<'a, O, K, M> {
    /// The map `y(t0) -> y(t0 + period)` of `ode` on `coordinates` (with a label each).
    /// Vector components not listed are reset to their value in `template` after each
    /// period; every attitude must be listed (all three axes).
    ///
    /// # Errors
    /// A bad period, a coordinate out of range or listed twice, a missing attitude axis,
    /// or labels that do not match.
    pub fn new(
        ode: &'a O,
        t0: f64,
        period: f64,
        coordinates: Vec<Coordinate>,
        labels: Vec<String>,
        template: State<K, M>,
        integrator: IntegratorOptions,
    ) -> Result<Self> {
        if !(period.is_finite() && period > 0.0 && t0.is_finite()) {
            return Err(AnalysisError::invalid(
                "period",
                format!("period {period} from t0 = {t0} must be positive and finite"),
            ));
        }
        if labels.len() != coordinates.len() {
            return Err(AnalysisError::invalid(
                "labels",
                format!(
                    "{} labels for {} coordinates",
                    labels.len(),
                    coordinates.len()
                ),
            ));
        }
        let mut kept = [false; M];
        let mut rot = vec![[false; 3]; K];
        for (n, c) in coordinates.iter().enumerate() {
            let seen = match *c {
                Coordinate::Vector(i) if i < M => std::mem::replace(&mut kept[i], true),
                Coordinate::Rotation { k, axis } if k < K && axis < 3 => {
                    std::mem::replace(&mut rot[k][axis], true)
                }
                _ => {
                    return Err(AnalysisError::invalid(
                        format!("coordinates[{n}]"),
                        format!("{c:?} is out of range for K = {K}, M = {M}"),
                    ));
                }
            };
            if seen {
                return Err(AnalysisError::invalid(
                    format!("coordinates[{n}]"),
                    format!("{c:?} is listed twice"),
                ));
            }
        }
        if let Some(k) = rot.iter().position(|r| !r.iter().all(|b| *b)) {
            return Err(AnalysisError::invalid(
                "coordinates",
                format!("attitude {k} must be listed with all three axes"),
            ));
        }
        integrator
            .validate()
            .map_err(|e| AnalysisError::invalid("integrator", e.to_string()))?;
        Ok(Self {
            ode,
            t0,
            period,
            coordinates,
            labels,
            template,
            kept,
            integrator,
            rhs_step: 1e-6,
        })
    }

    /// Sets the step of the central differences of the right-hand side inside the
    /// variational equations (default `1e-6`, scaled by `1 + |y_i|` for vector
    /// components).
    pub fn with_rhs_step(mut self, step: f64) -> Self {
        self.rhs_step = step;
        self
    }

    /// The dimension `n` of the reduced state.
    pub fn dim(&self) -> usize {
        self.coordinates.len()
    }

    /// The coordinate labels, e.g. `x_dot.x`, `eta.y`, `Omega.z`.
    pub fn labels(&self) -> &[String] {
        &self.labels
    }

    /// The period `T`.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The start time `t0` of each period.
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// The integrator options.
    pub fn integrator(&self) -> &IntegratorOptions {
        &self.integrator
    }

    /// The state with its excluded components reset to the template.
    pub fn normalise(&self, y: &State<K, M>) -> State<K, M> {
        let mut out = *y;
        for i in 0..M {
            if !self.kept[i] {
                out.vector[i] = self.template.vector[i];
            }
        }
        out
    }

    /// `p exp(delta)`: the point displaced by a reduced tangent vector ([`State::retract`]
    /// of the tangent vector whose listed coordinates are `delta`, the others zero).
    pub fn retract(&self, p: &State<K, M>, delta: &[f64]) -> State<K, M> {
        let mut u = Tangent::<K, M>::zero();
        for (c, d) in self.coordinates.iter().zip(delta) {
            match *c {
                Coordinate::Vector(i) => u.vector[i] = *d,
                Coordinate::Rotation { k, axis } => u.rotations[k][axis] = *d,
            }
        }
        p.retract(&u)
    }

    /// `q - p` in reduced coordinates: `log(R_p^T R_q)` for attitudes, plain differences
    /// for vector components (the inverse of [`Self::retract`]).
    pub fn difference(&self, p: &State<K, M>, q: &State<K, M>) -> DVector<f64> {
        let u = p.difference(q);
        self.reduce(&u)
    }

    fn reduce(&self, u: &Tangent<K, M>) -> DVector<f64> {
        DVector::from_iterator(
            self.dim(),
            self.coordinates.iter().map(|c| match *c {
                Coordinate::Vector(i) => u.vector[i],
                Coordinate::Rotation { k, axis } => u.rotations[k][axis],
            }),
        )
    }

    /// One period of the flow from `p` (normalised), `P(p)`.
    ///
    /// # Errors
    /// The integration's error.
    pub fn apply(&self, p: &State<K, M>) -> Result<State<K, M>> {
        let y0 = self.normalise(p);
        let sol = integrate(
            self.ode,
            self.t0,
            &y0,
            &[self.t0 + self.period],
            &self.integrator,
        )
        .map_err(|e| AnalysisError::dynamics("Poincare map", e.into()))?;
        Ok(self.normalise(&sol.states[0]))
    }

    /// The iterates `P^k(p)`, `k = 0..=n`, one period at a time (each sample is an end
    /// point of the integration, not a dense-output value: the interpolant's error,
    /// 1e-7 for model 62 at `rtol = 1e-10`, would be a noise floor).
    ///
    /// # Errors
    /// The integration's error.
    pub fn iterate(&self, p: &State<K, M>, n: usize) -> Result<Vec<State<K, M>>> {
        let mut out = Vec::with_capacity(n + 1);
        out.push(self.normalise(p));
        for _ in 0..n {
            let next = self.apply(out.last().expect("not empty"))?;
            out.push(next);
        }
        Ok(out)
    }

    /// The residual `P(p) - p` (reduced coordinates) and `P(p)`.
    ///
    /// # Errors
    /// The integration's error.
    pub fn residual(&self, p: &State<K, M>) -> Result<(DVector<f64>, State<K, M>)> {
        let q = self.apply(p)?;
        Ok((self.difference(&self.normalise(p), &q), q))
    }

    /// The Jacobian of `P` at `p` by central differences of whole periods,
    /// `A e_j = (P(p exp(h e_j)) - P(p exp(-h e_j))) / 2h` (differences taken at `P(p)`),
    /// the `2n + 1` integrations run in parallel (rayon). Returns `(P(p), A)`.
    ///
    /// # Errors
    /// Any integration's error.
    pub fn jacobian_central(
        &self,
        p: &State<K, M>,
        step: f64,
    ) -> Result<(State<K, M>, DMatrix<f64>)> {
        let n = self.dim();
        let p = self.normalise(p);
        let jobs: Vec<(usize, f64)> = std::iter::once((usize::MAX, 0.0))
            .chain((0..n).flat_map(|j| [(j, step), (j, -step)]))
            .collect();
        let images: Vec<State<K, M>> = jobs
            .par_iter()
            .map(|&(j, h)| {
                if j == usize::MAX {
                    self.apply(&p)
                } else {
                    let mut d = vec![0.0; n];
                    d[j] = h;
                    self.apply(&self.retract(&p, &d))
                }
            })
            .collect::<Result<_>>()?;
        let centre = images[0];
        let mut a = DMatrix::zeros(n, n);
        for j in 0..n {
            let plus = self.difference(&centre, &images[1 + 2 * j]);
            let minus = self.difference(&centre, &images[2 + 2 * j]);
            a.set_column(j, &((plus - minus) / (2.0 * step)));
        }
        Ok((centre, a))
    }

    /// The Jacobian of `P` at `p` by the variational equations integrated along the orbit
    /// with it: `Phi_dot = A(t) Phi`, `Phi(t0) = I`, with `A(t)` the linearisation of the
    /// right-hand side in the reduced left-trivialised coordinates, formed at each stage
    /// by central differences of the right-hand side along the `n` coordinate directions
    /// (`2n` extra evaluations per stage, in parallel from [`PARALLEL_COLUMNS`] on), plus
    /// `-hat(w_k)` on the attitude rows from `eta_dot = delta w - w x eta` (the linearised
    /// `R_dot = R hat(w)` for `R = R* exp(eta)`): the variational engine
    /// [`danaus_dynamics::variational`] without parameters. The absolute tolerance is
    /// raised to the relative one for this integration (the entries of `Phi` are of order
    /// 1). `N` must be the map's dimension `n` and `MA` must be `M + n^2` (the augmented
    /// vector: the state's vector part, then `Phi` column by column). Returns
    /// `(P(p), Phi(t0 + T))`.
    ///
    /// # Errors
    /// A wrong `N` or `MA`, or the integration's error.
    pub fn jacobian_variational<const N: usize, const MA: usize>(
        &self,
        p: &State<K, M>,
    ) -> Result<(State<K, M>, DMatrix<f64>)> {
        let n = self.dim();
        if N != n || MA != M + n * n {
            return Err(AnalysisError::invalid(
                "MA",
                format!(
                    "the map has n = {n} coordinates and the augmented dimension must be \
                     M + n^2 = {}, got N = {N} and MA = {MA}",
                    M + n * n
                ),
            ));
        }
        let p = self.normalise(p);
        let mut coordinates = [0; N];
        for (c, coordinate) in coordinates.iter_mut().zip(&self.coordinates) {
            *c = match *coordinate {
                Coordinate::Vector(i) => i,
                Coordinate::Rotation { k, axis } => M + 3 * k + axis,
            };
        }
        let spec = Spec::<N, 0> {
            coordinates,
            frozen: 0,
            parameters: [],
            forward: false,
            step: self.rhs_step,
            quadrature: None,
            parallel: true,
        };
        let mut options = self.integrator;
        options.max_steps = options.max_steps.min(200_000);
        // The entries of Phi are O(1) (Phi(t0) = I) and carry the noise of the
        // central-difference linearisation, ~ rounding / rhs_step: an absolute tolerance
        // below the relative one (1e-12 against 1e-10 by default) is unattainable on them
        // and made the step control shrink the steps (33 s instead of 0.5 s for one (62)
        // monodromy, with the same result to 1e-6; measured in
        // docs/equations/danaus-analysis.md); the engine raises it.
        let v = integrate_variational_parallel::<_, K, M, N, 0, MA>(
            &Unparameterised(self.ode),
            self.t0,
            self.t0 + self.period,
            &p,
            &SVector::zeros(),
            &spec,
            &options,
        )
        .map_err(|e| AnalysisError::dynamics("variational equations", e.into()))?;
        Ok((self.normalise(&v.end), v.phi))
    }
}
