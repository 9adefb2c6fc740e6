//! The wake of a free flight (`docs/aerodynamics.md`, "The wake in free flight"; not in
//! the paper): every wing pair's induced velocity, held in the body frame `F_B` (the disc
//! is the pair's stroke plane, which turns with the thorax).
//!
//! It starts from the momentum fixed point of the tethered wingbeat at the flight's start
//! velocity and attitude ([`crate::tethered::tethered_loads`] of a [`HeldInsect`]: the
//! pair's own `v_i` by Glauert's momentum balance and, for a hind pair, the fore pair's
//! wake at its disc). With `[dynamics.aero.induced] free_flight = "wingbeat"` (the
//! default) each pair's own `v_i` is then the dynamic inflow state ([`DynamicInflow`],
//! Pitt-Peters) advanced at the end of every wingbeat over that wingbeat, with the pair's
//! mean force and the mean free stream of the wingbeat held (both in `F_B`): in a periodic
//! flight it relaxes to the momentum solution of its own wingbeat. A hind pair's fore wake
//! scales with the fore pair's `v_i` (the vortex-cylinder wake of
//! `danaus_aero::induced::tandem_wake` is linear in it, at the start's overlap and
//! separation). With `"frozen"` the start's values are held.
//!
//! The linked run ([`crate::run::run_linked`]) flies the models (62)/(63) in it, wingbeat
//! by wingbeat when it updates ([`Wake::updates`]).

use danaus_aero::induced::{ActuatorDisc, DynamicInflow, FreeFlightWake};
use danaus_lie::Vec3;
use danaus_lie::so3::{self, Axis};

use crate::error::DynamicsError;
use crate::tethered::{HeldInsect, Sampling, TetheredError, tethered_loads};

/// Runge-Kutta steps of [`DynamicInflow::advance`] per wingbeat: the Monarch's inflow
/// time constant is about a fifth of its wingbeat, so a step is a twelfth of it.
pub const INFLOW_STEPS_PER_WINGBEAT: usize = 64;

/// Instants per wingbeat at which the pairs' forces are averaged (the periodic trapezoid
/// rule, as the tethered means).
pub const WAKE_AVERAGING_INSTANTS: usize = 64;

/// The wake of every pair, in `F_B`.
#[derive(Debug, Clone)]
pub struct Wake {
    /// Per pair: its dynamic inflow (the disc in `F_B`).
    inflow: Vec<DynamicInflow>,
    /// Per pair: its own induced velocity (`F_B`).
    own: Vec<Vec3>,
    /// Per pair: its fore wake over the fore pair's own `v_i` (0 for the fore pair).
    fore_factor: Vec<f64>,
    mode: FreeFlightWake,
    air_density: f64,
    period: f64,
}

impl Wake {
    /// The wake of the tethered start of `held` (module documentation): the momentum
    /// fixed point of one tethered wingbeat sampled at `samples_per_wingbeat` instants,
    /// turned into `F_B` with the held attitude `R_0`, `v_b = R_0^T (v_i + v_wake)`
    /// ([`Self::induced`]). The mode is `held.aero.induced.free_flight`, the period the
    /// first pair's.
    ///
    /// ```
    /// use danaus_aero::AeroProfile;
    /// use danaus_dynamics::tethered::HeldInsect;
    /// use danaus_dynamics::wake::Wake;
    /// use danaus_kinematics::FlightKinematics;
    /// use danaus_lie::{Mat3, Vec3};
    /// use danaus_morphology::Insect;
    /// let insect = Insect::monarch();
    /// let kinematics = [FlightKinematics::monarch_paper()];
    /// let held = HeldInsect {
    ///     name: "monarch",
    ///     insect: &insect,
    ///     pair_kinematics: &kinematics,
    ///     aero: &AeroProfile::Extended.options(),
    ///     attitude: Mat3::identity(),
    ///     velocity: Vec3::new(1.0, 0.0, -0.3),
    ///     wind: Vec3::zeros(),
    ///     t0: 0.0,
    /// };
    /// let wake = Wake::start(&held, 40)?;
    /// assert!(wake.updates() && wake.own()[0].norm() > 0.0);
    /// # Ok::<(), danaus_dynamics::tethered::TetheredError>(())
    /// ```
    ///
    /// # Errors
    /// The tethered run's [`TetheredError`] (a fixed point that does not converge, options
    /// the aerodynamics refuse), [`TetheredError::Aero`] for a disc the aerodynamics
    /// refuse.
    pub fn start(
        held: &HeldInsect<'_>,
        samples_per_wingbeat: usize,
    ) -> Result<Self, TetheredError> {
        let sampling = Sampling {
            wingbeats: 1,
            samples_per_wingbeat,
            nondimensional: false,
        };
        let run = tethered_loads(held, &sampling)?;
        let reports = run.summary.induced.map(|i| i.pairs).unwrap_or_default();
        let to_body = |v: [f64; 3]| held.attitude.tr_mul(&Vec3::from(v));
        let own: Vec<Vec3> = reports
            .iter()
            .map(|p| to_body(p.induced_velocity_mps))
            .collect();
        let fore = own.first().map_or(0.0, |v| v.norm());
        let fore_factor = reports
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let wake = Vec3::from(p.fore_wake_mps).norm();
                if k == 0 || fore == 0.0 {
                    0.0
                } else {
                    wake / fore
                }
            })
            .collect();
        let mut inflow = Vec::with_capacity(reports.len());
        for (p, k) in reports.iter().zip(held.pair_kinematics) {
            let normal = so3::exp_axis(Axis::Y, k.stroke_plane_angle()) * Vec3::x();
            // A pair at rest sweeps no disc; its state stays zero (no force, no wake).
            let area = if p.disc_area_m2 > 0.0 {
                p.disc_area_m2
            } else {
                f64::MIN_POSITIVE
            };
            inflow.push(DynamicInflow::new(ActuatorDisc::new(area, normal)?));
        }
        Ok(Self {
            inflow,
            own,
            fore_factor,
            mode: held.aero.induced.free_flight,
            air_density: held.insect.air_density,
            // The tethered run checked that there is a kinematics per pair.
            period: held.pair_kinematics[0].period(),
        })
    }

    /// The same wake with each pair's own induced velocity `own` (`F_B`, fore pair first)
    /// at the start instead of the tethered fixed point: the scenario key
    /// `[initial] induced_velocity` ([`crate::InitialCondition::induced_velocity`]), e.g.
    /// a trim's wake. The discs and the fore wake's factor stay those of the start.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidInitial`] naming `initial.induced_velocity` when `own` has
    /// not one velocity per pair.
    pub fn with_own(mut self, own: &[Vec3]) -> Result<Self, DynamicsError> {
        if own.len() != self.own.len() {
            return Err(DynamicsError::InvalidInitial {
                field: "initial.induced_velocity".into(),
                reason: format!(
                    "gives {} pairs' velocities, the insect has {} pairs",
                    own.len(),
                    self.own.len()
                ),
            });
        }
        self.own = own.to_vec();
        Ok(self)
    }

    /// `true` when the wake changes during the flight ([`FreeFlightWake::Wingbeat`]).
    pub fn updates(&self) -> bool {
        self.mode == FreeFlightWake::Wingbeat
    }

    /// The fore pair's wake at each pair's disc (`F_B`).
    fn fore_wake(&self, k: usize) -> Vec3 {
        match self.own.first() {
            Some(v) => *v * self.fore_factor[k],
            None => Vec3::zeros(),
        }
    }

    /// The air velocity each pair's blade elements see beyond the wind (`F_B`): its own
    /// induced velocity plus the fore wake at its disc.
    pub fn induced(&self) -> Vec<Vec3> {
        (0..self.own.len())
            .map(|k| self.own[k] + self.fore_wake(k))
            .collect()
    }

    /// Each pair's own induced velocity (`F_B`).
    pub fn own(&self) -> &[Vec3] {
        &self.own
    }

    /// Advances every pair's own induced velocity over one wingbeat (Pitt-Peters,
    /// [`DynamicInflow::advance`] in [`INFLOW_STEPS_PER_WINGBEAT`] steps) with the pair's
    /// mean force `force_b[k]` on the insect and the mean free stream `free_stream_b` (wind
    /// minus the thorax velocity), both means over that wingbeat in `F_B`; the fore wake
    /// adds to a hind pair's free stream. No change with [`FreeFlightWake::Frozen`].
    pub fn end_wingbeat(&mut self, force_b: &[Vec3], free_stream_b: &Vec3) {
        if !self.updates() {
            return;
        }
        let wakes: Vec<Vec3> = (0..self.own.len()).map(|k| self.fore_wake(k)).collect();
        for (k, v) in self.own.iter_mut().enumerate() {
            *v = self.inflow[k].advance(
                v,
                &force_b[k],
                &(free_stream_b + wakes[k]),
                self.air_density,
                self.period,
                INFLOW_STEPS_PER_WINGBEAT,
            );
        }
    }
}
