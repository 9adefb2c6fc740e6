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

use danaus_dynamics::integrate::{IntegratorOptions, LieOde, RhsError, State, Tangent, integrate};
use danaus_lie::so3;
use nalgebra::{DMatrix, DVector, SVector};
use rayon::prelude::*;

use crate::error::{AnalysisError, Result};

/// From this many reduced coordinates on, [`PoincareMap::linearise`] evaluates the
/// columns of `A(t)` in parallel (rayon).
pub const PARALLEL_COLUMNS: usize = 16;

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

    /// `p exp(delta)`: the point displaced by a reduced tangent vector.
    pub fn retract(&self, p: &State<K, M>, delta: &[f64]) -> State<K, M> {
        let mut u = Tangent::<K, M>::zero();
        for (c, d) in self.coordinates.iter().zip(delta) {
            match *c {
                Coordinate::Vector(i) => u.vector[i] = *d,
                Coordinate::Rotation { k, axis } => u.rotations[k][axis] = *d,
            }
        }
        let mut out = *p;
        for k in 0..K {
            out.rotations[k] = p.rotations[k] * so3::exp(&u.rotations[k]);
        }
        out.vector += u.vector;
        out
    }

    /// `q - p` in reduced coordinates: `log(R_p^T R_q)` for attitudes, plain differences
    /// for vector components (the inverse of [`Self::retract`]).
    pub fn difference(&self, p: &State<K, M>, q: &State<K, M>) -> DVector<f64> {
        let u = p.local_difference(q);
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
    /// (`2n` extra evaluations per stage), plus `-hat(w_k)` on the attitude rows from
    /// `eta_dot = delta w - w x eta` (the linearised `R_dot = R hat(w)` for
    /// `R = R* exp(eta)`). The absolute tolerance is raised to the relative one for this
    /// integration (the entries of `Phi` are of order 1). `MA` must be `M + n^2` (the augmented vector: the state's vector
    /// part, then `Phi` column by column). Returns `(P(p), Phi(t0 + T))`.
    ///
    /// # Errors
    /// A wrong `MA`, or the integration's error.
    pub fn jacobian_variational<const MA: usize>(
        &self,
        p: &State<K, M>,
    ) -> Result<(State<K, M>, DMatrix<f64>)> {
        let n = self.dim();
        if MA != M + n * n {
            return Err(AnalysisError::invalid(
                "MA",
                format!(
                    "the augmented dimension must be M + n^2 = {}, got {MA}",
                    M + n * n
                ),
            ));
        }
        let p = self.normalise(p);
        let mut v0 = SVector::<f64, MA>::zeros();
        v0.fixed_rows_mut::<M>(0).copy_from(&p.vector);
        for j in 0..n {
            v0[M + j * n + j] = 1.0;
        }
        let y0 = State::<K, MA>::new(p.rotations, v0);
        let aug = Augmented { map: self, n };
        let mut options = self.integrator;
        options.max_steps = options.max_steps.min(200_000);
        // The entries of Phi are O(1) (Phi(t0) = I) and carry the noise of the
        // central-difference linearisation, ~ rounding / rhs_step: an absolute tolerance
        // below the relative one (1e-12 against 1e-10 by default) is unattainable on them
        // and made the step control shrink the steps (33 s instead of 0.5 s for one (62)
        // monodromy, with the same result to 1e-6; measured in
        // docs/equations/danaus-analysis.md).
        options.atol = options.atol.max(options.rtol);
        let sol = integrate(&aug, self.t0, &y0, &[self.t0 + self.period], &options)
            .map_err(|e| AnalysisError::dynamics("variational equations", e.into()))?;
        let yt = sol.states[0];
        let mut end = State::<K, M>::new(yt.rotations, yt.vector.fixed_rows::<M>(0).into_owned());
        end = self.normalise(&end);
        let phi = DMatrix::from_fn(n, n, |i, j| yt.vector[M + j * n + i]);
        Ok((end, phi))
    }

    /// The linearisation `A(t)` of the right-hand side at `(t, y)` in reduced coordinates
    /// (see [`Self::jacobian_variational`]) and the right-hand side itself.
    ///
    /// # Errors
    /// The right-hand side's error.
    pub fn linearise(
        &self,
        t: f64,
        y: &State<K, M>,
    ) -> Result<(Tangent<K, M>, DMatrix<f64>), RhsError> {
        let n = self.dim();
        let f0 = self.ode.eval(t, y)?;
        let mut a = DMatrix::zeros(n, n);
        let column = |j: usize| -> Result<DVector<f64>, RhsError> {
            let h = match self.coordinates[j] {
                Coordinate::Vector(i) => self.rhs_step * (1.0 + y.vector[i].abs()),
                Coordinate::Rotation { .. } => self.rhs_step,
            };
            let mut d = vec![0.0; n];
            d[j] = h;
            let fp = self.ode.eval(t, &self.retract(y, &d))?;
            d[j] = -h;
            let fm = self.ode.eval(t, &self.retract(y, &d))?;
            Ok(self.reduce(&(fp - fm)) / (2.0 * h))
        };
        // Large maps (the full model's 27 coordinates, 54 evaluations per stage) spread the
        // columns over the cores; small ones stay serial (rayon's overhead per stage would
        // exceed the work).
        if n >= PARALLEL_COLUMNS {
            let cols: Vec<DVector<f64>> = (0..n)
                .into_par_iter()
                .map(column)
                .collect::<Result<_, RhsError>>()?;
            for (j, c) in cols.iter().enumerate() {
                a.set_column(j, c);
            }
        } else {
            for j in 0..n {
                a.set_column(j, &column(j)?);
            }
        }
        // eta_dot = delta w - w x eta on the attitude rows.
        for (r, cr) in self.coordinates.iter().enumerate() {
            if let Coordinate::Rotation { k, axis: ar } = *cr {
                let w_hat = so3::hat(&f0.rotations[k]);
                for (c, cc) in self.coordinates.iter().enumerate() {
                    if let Coordinate::Rotation { k: kc, axis: ac } = *cc
                        && kc == k
                    {
                        a[(r, c)] -= w_hat[(ar, ac)];
                    }
                }
            }
        }
        Ok((f0, a))
    }
}

/// The state augmented with the variational matrix `Phi`.
struct Augmented<'m, 'a, O: ?Sized, const K: usize, const M: usize> {
    map: &'m PoincareMap<'a, O, K, M>,
    n: usize,
}

impl<O: LieOde<K, M> + Sync + ?Sized, const K: usize, const M: usize, const MA: usize> LieOde<K, MA>
    for Augmented<'_, '_, O, K, M>
{
    fn eval(&self, t: f64, y: &State<K, MA>) -> Result<Tangent<K, MA>, RhsError> {
        let n = self.n;
        let base = State::<K, M>::new(y.rotations, y.vector.fixed_rows::<M>(0).into_owned());
        let (f0, a) = self.map.linearise(t, &base)?;
        let mut out = Tangent::<K, MA>::zero();
        out.rotations = f0.rotations;
        out.vector.fixed_rows_mut::<M>(0).copy_from(&f0.vector);
        for j in 0..n {
            for i in 0..n {
                let mut s = 0.0;
                for l in 0..n {
                    s += a[(i, l)] * y.vector[M + j * n + l];
                }
                out.vector[M + j * n + i] = s;
            }
        }
        Ok(out)
    }
}
