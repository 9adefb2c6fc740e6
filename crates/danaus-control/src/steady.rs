//! Steady flight across species and speeds with model (63): a hover trim of each shipped
//! species, and the Monarch's forward-flight trims across speeds with the mean
//! aerodynamic power `P(U)` (the power curve), with either trim cost
//! ([`crate::trim::Cost`]: the minimum change or the minimum power).
//!
//! The species' kinematics are the illustrative Berman-Wang laws of
//! `data/kinematics/berman_wang_example.toml` at each species' wingbeat frequency from
//! Berman & Wang (2007, J. Fluid Mech. 582, Table 1: fruit fly 254 Hz, bumblebee 116 Hz,
//! hawkmoth 26.3 Hz), the force coefficients from the species file's `[aero]` table; the
//! Monarch flies the authors' Fourier kinematics. A periodic orbit with zero mean velocity
//! has zero mean acceleration, so each hover trim's mean vertical aerodynamic force
//! equals the weight (tests).

use danaus_aero::AeroOptions;
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;
use serde::Serialize;

use crate::error::{ControlError, Result};
use crate::params::{Parameter, Params};
use crate::plant::PrescribedThorax;
use crate::study::{WingbeatMean, wingbeat_mean};
use crate::trim::{Cost, Trim, TrimSpec, trim_prescribed_thorax};

/// The wingbeat frequencies of Berman & Wang (2007, J. Fluid Mech. 582, Table 1) for the
/// shipped species files (`data/species/<name>.toml`): `(name, Hz)`.
pub const SPECIES_FREQUENCIES_HZ: [(&str, f64); 3] = [
    ("fruit_fly", 254.0),
    ("bumblebee", 116.0),
    ("hawkmoth", 26.3),
];

/// One trimmed steady flight of (63).
#[derive(Debug, Clone, Serialize)]
pub struct SteadyFlight {
    /// The species or case name.
    pub name: String,
    /// The commanded mean velocity (m/s, F_I, NED).
    pub velocity: [f64; 3],
    /// The wingbeat frequency flown (Hz).
    pub frequency_hz: f64,
    /// The weight `m g` (N).
    pub weight: f64,
    /// The trim residual.
    pub residual: f64,
    /// Trim iterations.
    pub iterations: usize,
    /// What the trim minimised.
    pub cost: Cost,
    /// The projected power gradient at the trim ([`crate::trim::Optimality`]).
    pub projected_power_gradient: Option<f64>,
    /// The trimmed parameters (name -> value).
    pub parameters: std::collections::BTreeMap<String, f64>,
    /// The means over the trimmed wingbeat.
    pub means: WingbeatMean,
}

/// The samples of the wingbeat means (trapezoid rule, see [`wingbeat_mean`]).
pub const MEAN_SAMPLES: usize = 800;

fn steady(
    name: &str,
    body: &Multibody,
    k: &FlightKinematics,
    t: &Trim<0, 6>,
    spec: &TrimSpec,
) -> Result<SteadyFlight> {
    let plant = PrescribedThorax::new(body, k);
    let means = wingbeat_mean(&plant, &t.start, &t.params, &spec.integrator, MEAN_SAMPLES)?;
    Ok(SteadyFlight {
        name: name.into(),
        velocity: [spec.velocity.x, spec.velocity.y, spec.velocity.z],
        frequency_hz: k.spec().frequency_hz * (1.0 + t.params[Parameter::Frequency.index()]),
        weight: body.mass_model().total_mass() * body.gravity(),
        residual: t.residual,
        iterations: t.iterations,
        cost: t.cost,
        projected_power_gradient: t.optimality.map(|o| o.projected_gradient),
        parameters: Parameter::ALL
            .iter()
            .map(|q| (q.name().to_string(), t.params[q.index()]))
            .collect(),
        means,
    })
}

/// The dynamics options of a species: the defaults with the species file's `[aero]` table.
///
/// # Errors
/// A bad `[aero]` table (danaus-aero's error, named by the species).
pub fn species_options(insect: &Insect) -> Result<DynamicsOptions> {
    let aero = AeroOptions::for_insect(insect).map_err(|source| ControlError::Aero {
        context: format!("[aero] of species `{}`", insect.name),
        source,
    })?;
    Ok(DynamicsOptions {
        aero,
        ..DynamicsOptions::default()
    })
}

/// `kinematics` at the wingbeat frequency `frequency_hz`.
///
/// # Errors
/// A frequency the kinematics rejects.
pub fn at_frequency(kinematics: &FlightKinematics, frequency_hz: f64) -> Result<FlightKinematics> {
    let mut spec = kinematics.spec().clone();
    spec.frequency_hz = frequency_hz;
    FlightKinematics::new(spec).map_err(|source| ControlError::Kinematics {
        context: format!("kinematics at {frequency_hz} Hz"),
        source,
    })
}

/// The hover trim spec of the Berman-Wang laws (`docs/control.md`, hover): free pitch
/// phase, stroke amplitude and stroke plane, the amplitude in +-0.6 and the stroke plane
/// in +-46 deg.
pub fn berman_wang_hover_spec() -> TrimSpec {
    let mut spec = TrimSpec::new(
        vec![
            Parameter::PitchPhase,
            Parameter::StrokeAmplitude,
            Parameter::StrokePlane,
        ],
        Vec3::zeros(),
    );
    for (p, b) in [
        (Parameter::StrokeAmplitude, 0.6),
        (Parameter::StrokePlane, 46f64.to_radians()),
    ] {
        spec.bounds.lower[p.index()] = -b;
        spec.bounds.upper[p.index()] = b;
    }
    spec
}

/// The hover trim spec of the species flying the Berman-Wang laws at their own
/// frequencies: [`berman_wang_hover_spec`] with the frequency free too. At the species'
/// frequencies the illustrative amplitudes make too little lift for the stroke
/// amplitude, the stroke plane and the pitch timing alone within their bounds (the fruit
/// fly and the bumblebee stall at residuals 2e-3); the trims raise the frequency by
/// 18-20 % (docs/control.md).
pub fn species_hover_spec() -> TrimSpec {
    let mut spec = berman_wang_hover_spec();
    spec.free.push(Parameter::Frequency);
    spec
}

/// The Monarch's (63) hover trim spec from the authors' kinematics, as the (62) hover
/// (`docs/control.md`): stroke amplitude, mean stroke, pitch offset, stroke plane and
/// pitch phase free, the offsets in +-45 deg and the stroke amplitude down to -0.6; start
/// at `p = 0`.
pub fn monarch_hover_spec() -> TrimSpec {
    let mut spec = TrimSpec::new(
        vec![
            Parameter::StrokeAmplitude,
            Parameter::MeanStroke,
            Parameter::PitchOffset,
            Parameter::StrokePlane,
            Parameter::PitchPhase,
        ],
        Vec3::zeros(),
    );
    for p in [
        Parameter::PitchOffset,
        Parameter::StrokePlane,
        Parameter::MeanStroke,
    ] {
        spec.bounds.lower[p.index()] = -45f64.to_radians();
        spec.bounds.upper[p.index()] = 45f64.to_radians();
    }
    spec.bounds.lower[Parameter::StrokeAmplitude.index()] = -0.6;
    spec
}

/// The power-curve trim spec: stroke amplitude, mean stroke, pitch offset and frequency
/// free, default bounds (without the frequency the level trims at 1 and 3 m/s stall).
pub fn power_curve_spec() -> TrimSpec {
    TrimSpec::new(
        vec![
            Parameter::StrokeAmplitude,
            Parameter::MeanStroke,
            Parameter::PitchOffset,
            Parameter::Frequency,
        ],
        Vec3::zeros(),
    )
}

/// The start of the Berman-Wang hover trims: a quarter-period pitch lead and -25 %
/// stroke amplitude (`docs/control.md`, hover).
pub fn berman_wang_hover_guess() -> Params {
    let mut guess = Params::zeros();
    guess[Parameter::PitchPhase.index()] = -90f64.to_radians();
    guess[Parameter::StrokeAmplitude.index()] = -0.25;
    guess
}

/// The hover trim of (63) for `insect` flying `kinematics` with `spec` (its velocity is
/// set to zero; its cost is used) from `guess`, at rest.
///
/// # Errors
/// Invalid options, a trim that does not converge, a failing integration.
pub fn hover(
    name: &str,
    insect: &Insect,
    kinematics: &FlightKinematics,
    spec: &TrimSpec,
    guess: &Params,
) -> Result<SteadyFlight> {
    let body = Multibody::new(insect, species_options(insect)?)
        .map_err(|e| ControlError::dynamics(format!("species `{name}`"), e))?;
    let mut spec = spec.clone();
    spec.velocity = Vec3::zeros();
    let plant = PrescribedThorax::new(&body, kinematics);
    let y0 = PrescribedThorax::state(&Vec3::zeros(), &Vec3::zeros());
    let t = trim_prescribed_thorax(&plant, &y0, guess, &spec)
        .map_err(|e| e.within(format!("hover trim of `{name}`")))?;
    steady(name, &body, kinematics, &t, &spec)
}

/// One point of the power curve.
#[derive(Debug, Clone, Serialize)]
pub struct PowerPoint {
    /// The commanded forward speed `U` (m/s, level flight).
    pub speed_mps: f64,
    /// The trimmed flight, `None` when the trim failed.
    pub flight: Option<SteadyFlight>,
    /// Why the trim failed (the error's message), `None` when it converged.
    pub failure: Option<String>,
}

/// The Monarch's (63) forward-flight trims at the level speeds `speeds` (m/s, in order),
/// each warm-started from the last converged one (the first from `p = 0` at the speed),
/// with the free set and the cost of `spec` (its velocity replaced; [`Cost::Power`]: the
/// minimum-power trims, the curve of least power for the free set), and the mean
/// aerodynamic power of each trimmed wingbeat. A speed whose trim fails is reported in
/// its point and the curve goes on.
///
/// # Errors
/// An empty or non-finite speed list, or a bad species `[aero]` table.
pub fn power_curve(
    insect: &Insect,
    kinematics: &FlightKinematics,
    spec: &TrimSpec,
    speeds: &[f64],
) -> Result<Vec<PowerPoint>> {
    if speeds.is_empty() || speeds.iter().any(|u| !u.is_finite()) {
        return Err(ControlError::invalid(
            "speeds",
            "need at least one finite speed",
        ));
    }
    let body = Multibody::new(insect, species_options(insect)?)
        .map_err(|e| ControlError::dynamics("power curve", e))?;
    let plant = PrescribedThorax::new(&body, kinematics);
    let mut out = Vec::with_capacity(speeds.len());
    let mut guess = (
        PrescribedThorax::state(&Vec3::zeros(), &Vec3::new(speeds[0], 0.0, 0.0)),
        Params::zeros(),
    );
    let mut previous = speeds[0];
    for &u in speeds {
        let mut s = spec.clone();
        s.velocity = Vec3::new(u, 0.0, 0.0);
        // Warm start: the last trim's start, its forward velocity moved by the step.
        let mut y0 = guess.0;
        y0.vector[3] += u - previous;
        let flight = trim_prescribed_thorax(&plant, &y0, &guess.1, &s).and_then(|t| {
            guess = (t.start, t.params);
            previous = u;
            steady(&format!("monarch {u} m/s"), &body, kinematics, &t, &s)
        });
        out.push(match flight {
            Ok(f) => PowerPoint {
                speed_mps: u,
                flight: Some(f),
                failure: None,
            },
            Err(e) => PowerPoint {
                speed_mps: u,
                flight: None,
                failure: Some(e.within(format!("power curve at {u} m/s")).to_string()),
            },
        });
    }
    Ok(out)
}
