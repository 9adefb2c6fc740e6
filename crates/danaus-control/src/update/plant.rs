//! The free models along a parameter schedule, the blended wingbeat and its sensitivities
//! to the start state, to the previous and to the new parameters, by the one variational
//! engine ([`danaus_dynamics::variational`]).

// Coordinates are addressed by index arithmetic, as in `sensitivity`.
#![allow(clippy::needless_range_loop)]

use danaus_dynamics::integrate::{
    IntegrationError, IntegratorOptions, LieOde, RhsError, State, Tangent, integrate,
};
use danaus_dynamics::variational::{ParametricOde, Spec, integrate_variational};
use danaus_dynamics::{
    ComputedTorque, DynamicsError, Evaluation, FullModel, Model, PrescribedThoraxModel,
    PrescribedWingsModel,
};
use nalgebra::{DMatrix, SVector};

use crate::error::{ControlError, Result};
use crate::params::{NP, Parameter, Params};
use crate::plant::{FullPlant, Plant, PrescribedThorax, PrescribedWings};
use crate::update::{Blended, Schedule, UpdateOptions};

/// The number of parameters of a blended wingbeat: `p_{k-1}` then `p_k`.
pub const NP2: usize = 2 * NP;

/// `(p_{k-1}, p_k)` stacked into the parameter vector of a blended wingbeat.
pub fn stack(from: &Params, to: &Params) -> SVector<f64, NP2> {
    SVector::<f64, NP2>::from_fn(|i, _| if i < NP { from[i] } else { to[i - NP] })
}

/// A [`Plant`] whose kinematics can follow a [`Schedule`] ([`Blended`]): (62), (63) and
/// (57).
pub trait BlendedPlant<const K: usize, const M: usize>: Plant<K, M> {
    /// The whole vehicle state at `(t, y)` along `schedule`.
    ///
    /// # Errors
    /// As [`Plant::evaluate`].
    fn evaluate_blended(
        &self,
        t: f64,
        y: &State<K, M>,
        schedule: &Schedule,
    ) -> Result<Evaluation, DynamicsError>;

    /// The right-hand side along `schedule`; for a jump it is [`Plant::rhs`] at
    /// `schedule.to`.
    ///
    /// # Errors
    /// As [`Plant::rhs`].
    fn rhs_blended(
        &self,
        t: f64,
        y: &State<K, M>,
        schedule: &Schedule,
    ) -> Result<Tangent<K, M>, RhsError>;
}

impl BlendedPlant<1, 9> for PrescribedWings<'_> {
    fn evaluate_blended(
        &self,
        t: f64,
        y: &State<1, 9>,
        s: &Schedule,
    ) -> Result<Evaluation, DynamicsError> {
        PrescribedWingsModel::new(self.multibody(), Blended::new(self.kinematics(), *s))
            .evaluate(t, y)
    }

    #[inline]
    fn rhs_blended(
        &self,
        t: f64,
        y: &State<1, 9>,
        s: &Schedule,
    ) -> Result<Tangent<1, 9>, RhsError> {
        PrescribedWingsModel::new(self.multibody(), Blended::new(self.kinematics(), *s)).eval(t, y)
    }
}

impl BlendedPlant<0, 6> for PrescribedThorax<'_> {
    fn evaluate_blended(
        &self,
        t: f64,
        y: &State<0, 6>,
        s: &Schedule,
    ) -> Result<Evaluation, DynamicsError> {
        let b = Blended::new(self.kinematics(), *s);
        PrescribedThoraxModel::new(self.multibody(), b, b).evaluate(t, y)
    }

    #[inline]
    fn rhs_blended(
        &self,
        t: f64,
        y: &State<0, 6>,
        s: &Schedule,
    ) -> Result<Tangent<0, 6>, RhsError> {
        let b = Blended::new(self.kinematics(), *s);
        PrescribedThoraxModel::new(self.multibody(), b, b).eval(t, y)
    }
}

impl FullPlant<'_> {
    fn blended_model(
        &self,
        s: &Schedule,
    ) -> FullModel<
        ComputedTorque<Blended<'_>, &danaus_dynamics::Multibody>,
        &danaus_dynamics::Multibody,
    > {
        let body = self.multibody();
        FullModel::new(
            body,
            ComputedTorque::with_gains(body, Blended::new(self.kinematics(), *s), self.gains()),
        )
    }
}

impl BlendedPlant<4, 18> for FullPlant<'_> {
    fn evaluate_blended(
        &self,
        t: f64,
        y: &State<4, 18>,
        s: &Schedule,
    ) -> Result<Evaluation, DynamicsError> {
        self.blended_model(s).evaluate(t, y)
    }

    #[inline]
    fn rhs_blended(
        &self,
        t: f64,
        y: &State<4, 18>,
        s: &Schedule,
    ) -> Result<Tangent<4, 18>, RhsError> {
        self.blended_model(s).eval(t, y)
    }
}

/// A blended plant along one schedule: a [`LieOde`] for the integrators.
pub struct AtSchedule<'a, P: ?Sized> {
    /// The plant.
    pub plant: &'a P,
    /// The schedule.
    pub schedule: Schedule,
}

impl<P: BlendedPlant<K, M> + ?Sized, const K: usize, const M: usize> LieOde<K, M>
    for AtSchedule<'_, P>
{
    #[inline]
    fn eval(&self, t: f64, y: &State<K, M>) -> Result<Tangent<K, M>, RhsError> {
        self.plant.rhs_blended(t, y, &self.schedule)
    }
}

/// One blended wingbeat from `y0`, from `from` to `to`: the states at the fractions
/// `fractions` of the wingbeat (each in `(0, 1]`, increasing) and the wingbeat's length.
///
/// # Errors
/// An invalid schedule ([`Schedule::new`]) or fractions, or the integration's error.
pub fn blended_flow<P: BlendedPlant<K, M> + ?Sized, const K: usize, const M: usize>(
    plant: &P,
    y0: &State<K, M>,
    from: &Params,
    to: &Params,
    update: &UpdateOptions,
    fractions: &[f64],
    integrator: &IntegratorOptions,
) -> Result<(Vec<State<K, M>>, f64)> {
    let schedule = Schedule::new(plant.kinematics().period(), from, to, update)?;
    check_fractions(fractions)?;
    let t_end = schedule.end_time();
    let times: Vec<f64> = fractions.iter().map(|f| f * t_end).collect();
    let sol = integrate(&AtSchedule { plant, schedule }, 0.0, y0, &times, integrator)
        .map_err(|e| ControlError::dynamics("one blended wingbeat", e.into()))?;
    Ok((sol.states, t_end))
}

fn check_fractions(fractions: &[f64]) -> Result<()> {
    let mut last = 0.0;
    for (i, f) in fractions.iter().enumerate() {
        if !(*f > last && *f <= 1.0) {
            return Err(ControlError::invalid(
                format!("fractions[{i}]"),
                format!("{f} must be in (0, 1] and above the previous one"),
            ));
        }
        last = *f;
    }
    Ok(())
}

/// A blended wingbeat (to a fraction of it) with its sensitivities.
#[derive(Debug, Clone)]
pub struct BlendSensitivity<const K: usize, const M: usize> {
    /// `y(0)`.
    pub start: State<K, M>,
    /// `y(t1)`, `t1 = fraction T_end`.
    pub end: State<K, M>,
    /// `t1` (s).
    pub time: f64,
    /// The fraction of the wingbeat `t1 / T_end`.
    pub fraction: f64,
    /// `Phi = dy(t1)/dy(0)`, `N x N` in the full coordinates.
    pub phi: DMatrix<f64>,
    /// `dy(t1)/dp_{k-1}`, `N x NP` (zero outside the integrated columns).
    pub psi_from: DMatrix<f64>,
    /// `dy(t1)/dp_k`, `N x NP`.
    pub psi_to: DMatrix<f64>,
}

struct ScheduleOde<'a, P: ?Sized> {
    plant: &'a P,
    base_period: f64,
    update: UpdateOptions,
}

impl<P: BlendedPlant<K, M> + ?Sized, const K: usize, const M: usize> ParametricOde<K, M, NP2>
    for ScheduleOde<'_, P>
{
    #[inline]
    fn eval(
        &self,
        t: f64,
        y: &State<K, M>,
        p: &SVector<f64, NP2>,
    ) -> Result<Tangent<K, M>, RhsError> {
        let from = p.fixed_rows::<NP>(0).into_owned();
        let to = p.fixed_rows::<NP>(NP).into_owned();
        let s = Schedule::unchecked(self.base_period, &from, &to, &self.update);
        self.plant.rhs_blended(t, y, &s)
    }
}

/// The blended wingbeat from `y0` (from `from` to `to`) to the fraction `fraction` of it,
/// with `Phi = dy(t1)/dy(0)` and the sensitivities to both parameter vectors on the
/// `controls` columns, by the variational engine with central differences of step
/// `rhs_step`; the end time `t1 = fraction T_end(p_{k-1}, p_k)` moves with the
/// frequencies: `dy(t1)/dp += f(t1, y(t1)) fraction dT_end/dp` ([`Schedule::end_time_derivatives`]).
/// `N` must be `M + 3K` and `MA` must be `M + N^2 + 2 N NP`.
///
/// # Errors
/// Wrong sizes, an invalid schedule, fraction or control list, or the integration's error.
#[allow(clippy::too_many_arguments)]
pub fn blended_sensitivities<
    P: BlendedPlant<K, M> + ?Sized,
    const K: usize,
    const M: usize,
    const N: usize,
    const MA: usize,
>(
    plant: &P,
    y0: &State<K, M>,
    from: &Params,
    to: &Params,
    update: &UpdateOptions,
    controls: &[Parameter],
    fraction: f64,
    integrator: &IntegratorOptions,
    rhs_step: f64,
) -> Result<BlendSensitivity<K, M>> {
    if N != M + 3 * K || MA != M + N * N + N * NP2 {
        let n = M + 3 * K;
        return Err(ControlError::invalid(
            "N, MA",
            format!(
                "need N = M + 3K = {n} and MA = M + N^2 + 2 N NP = {}, got {N} and {MA}",
                M + n * n + n * NP2
            ),
        ));
    }
    check_fractions(&[fraction])?;
    if !(rhs_step > 0.0 && rhs_step.is_finite()) {
        return Err(ControlError::invalid(
            "rhs_step",
            format!("{rhs_step} must be positive"),
        ));
    }
    let base_period = plant.kinematics().period();
    let schedule = Schedule::new(base_period, from, to, update)?;
    let mut parameters = [false; NP2];
    for c in controls {
        parameters[c.index()] = !schedule.is_jump();
        parameters[NP + c.index()] = true;
    }
    let mut coordinates = [0; N];
    for (j, c) in coordinates.iter_mut().enumerate() {
        *c = j;
    }
    let spec = Spec::<N, NP2> {
        coordinates,
        frozen: 3,
        parameters,
        forward: false,
        step: rhs_step,
        quadrature: None,
        parallel: false,
    };
    let t1 = fraction * schedule.end_time();
    let ode = ScheduleOde {
        plant,
        base_period,
        update: *update,
    };
    let v = integrate_variational::<_, K, M, N, NP2, MA>(
        &ode,
        0.0,
        t1,
        y0,
        &stack(from, to),
        &spec,
        integrator,
    )
    .map_err(|e| ControlError::dynamics("blended variational equations", e.into()))?;
    let mut psi = v.psi;
    let f_end = plant.rhs_blended(t1, &v.end, &schedule).map_err(|source| {
        ControlError::dynamics(
            "right-hand side at the blended wingbeat's end",
            IntegrationError::Rhs { t: t1, source }.into(),
        )
    })?;
    let f_flat = f_end.to_flat();
    let col = Parameter::Frequency.index();
    let [d_from, d_to] = schedule.end_time_derivatives();
    for (c, d) in [(col, d_from), (NP + col, d_to)] {
        if parameters[c] {
            for i in 0..N {
                psi[(i, c)] += f_flat[i] * fraction * d;
            }
        }
    }
    if v.phi.iter().chain(psi.iter()).any(|x| !x.is_finite()) {
        return Err(ControlError::NonFinite {
            what: "blended variational matrices".into(),
        });
    }
    Ok(BlendSensitivity {
        start: *y0,
        end: v.end,
        time: t1,
        fraction,
        phi: v.phi,
        psi_from: psi.columns(0, NP).into_owned(),
        psi_to: psi.columns(NP, NP).into_owned(),
    })
}
