//! One run of a held body: every wing (and body) at every instant of the wingbeats run,
//! the cycle means over the last (the periodic trapezoid rule) and the summary (moved out
//! of the facade's `loads.rs`, unchanged).

use danaus_aero::{ThoraxState, WingState};
use danaus_kinematics::AttitudeMotion;
use danaus_lie::{Mat3, Vec3};

use super::terms::term_instants;
use super::{
    BODY_NAMES, BodyMeans, HeldBodies, HeldBody, LoadInstant, PowerSource, Sampling, TermInstant,
    TermMeans, Terms, TetheredError, TetheredLoads, TetheredRun, TetheredWing, WingInstant,
    WingMeans,
};

/// The run of [`super::tethered_loads_in_air`] with the bodies' own loads when `bodies`
/// is given.
pub(super) fn run_held(
    wings: &[TetheredWing<'_>],
    body: &HeldBody,
    options: &Sampling,
    air: Option<&[Vec3]>,
    bodies: Option<&HeldBodies<'_>>,
) -> Result<TetheredRun, TetheredError> {
    if air.is_some_and(|a| a.len() != wings.len()) {
        return Err(TetheredError::AirPerWing);
    }
    let winds: Vec<Vec3> = match air {
        Some(a) => a.iter().map(|v| body.wind + v).collect(),
        None => vec![body.wind; wings.len()],
    };
    options.validate()?;
    let n = options.samples_per_wingbeat;
    if wings.is_empty() {
        return Err(TetheredError::NoWings);
    }
    let period = 1.0 / body.frequency;
    let chordwise = wings.iter().any(|w| w.model.options().chordwise.is_some());
    let thorax = ThoraxState {
        attitude: body.attitude,
        velocity: body.velocity,
        ..ThoraxState::at_rest()
    };
    let total = options.wingbeats * n;
    let (fs, ms, ps, ts) = if options.nondimensional {
        let s = &body.scales;
        (s.force_N, s.moment_Nm, s.power_W, body.frequency)
    } else {
        (1.0, 1.0, 1.0, 1.0)
    };
    let mut series = Vec::with_capacity(total + 1);
    for k in 0..=total {
        let t = body.t0 + period * k as f64 / n as f64;
        let loads = wings
            .iter()
            .zip(&winds)
            .map(|(w, wind)| {
                let i = wing_instant(w, &thorax, wind, (w.motion)(t), chordwise);
                WingInstant {
                    force_body: i.force_body / fs,
                    moment_body: i.moment_body / ms,
                    power: i.power / ps,
                    terms: i.terms.map(|k| k.scaled(fs, ms, ps)),
                }
            })
            .collect();
        let bodies = bodies
            .map(|b| {
                b.instant(&body.attitude, &body.velocity, &body.wind, t)
                    .map(|i| i.scaled(fs, ms, ps))
                    .to_vec()
            })
            .unwrap_or_default();
        series.push(LoadInstant {
            t: t * ts,
            wings: loads,
            bodies,
        });
    }
    // The last wingbeat: instants total-n .. total-1 (the periodic trapezoid rule).
    let last = &series[total - n..total];
    let mean = |pick: &dyn Fn(&LoadInstant) -> Vec3, every: usize| {
        let picked: Vec<Vec3> = last.iter().step_by(every).map(pick).collect();
        picked.iter().sum::<Vec3>() / picked.len() as f64
    };
    let r = body.attitude;
    let mut per_wing = Vec::with_capacity(wings.len());
    for (i, w) in wings.iter().enumerate() {
        let f = mean(&|s| s.wings[i].force_body, 1);
        let m = mean(&|s| s.wings[i].moment_body, 1);
        let p = last.iter().map(|s| s.wings[i].power).sum::<f64>() / n as f64;
        let terms = Terms::from_array(std::array::from_fn(|k| {
            TermMeans::mean_of(last.iter().map(|s| s.wings[i].terms[k]))
        }));
        per_wing.push(WingMeans {
            name: w.name.clone(),
            mean_force_body_N: f.into(),
            mean_force_inertial_N: (r * f).into(),
            mean_moment_body_Nm: m.into(),
            mean_power_W: p,
            terms,
            wake_share: None,
        });
    }
    // The bodies' loads join the totals only when there are any (so that the wings-only
    // sums keep their exact arithmetic).
    let with_bodies = |wings: Vec3, s: &LoadInstant, pick: fn(&TermInstant) -> Vec3| {
        if s.bodies.is_empty() {
            wings
        } else {
            wings + s.bodies.iter().map(pick).sum::<Vec3>()
        }
    };
    let force_of = |s: &LoadInstant| {
        with_bodies(s.wings.iter().map(|w| w.force_body).sum::<Vec3>(), s, |b| {
            b.force_body
        })
    };
    let f = mean(&force_of, 1);
    let quadrature_error = if n.is_multiple_of(2) {
        (f - mean(&force_of, 2)).norm()
    } else {
        0.0
    };
    let m = mean(
        &|s| {
            with_bodies(
                s.wings.iter().map(|w| w.moment_body).sum::<Vec3>(),
                s,
                |b| b.moment_body,
            )
        },
        1,
    );
    let body_count = last[0].bodies.len();
    let bodies: Vec<BodyMeans> = (0..body_count)
        .map(|k| BodyMeans {
            name: BODY_NAMES[k].to_string(),
            means: TermMeans::mean_of(last.iter().map(|s| s.bodies[k])),
        })
        .collect();
    let mut power: f64 = per_wing.iter().map(|w| w.mean_power_W).sum();
    if !bodies.is_empty() {
        power += bodies.iter().map(|b| b.means.power_W).sum::<f64>();
    }
    let terms = per_wing
        .iter()
        .fold(Terms::default(), |a, w| a.plus(&w.terms));
    let f_inertial = r * f;
    let weight = body.weight / fs;
    let (power_source, power_definition) = if chordwise {
        (
            PowerSource::Hinge,
            "sum over the wings of -M_hinge . Omega_i (the forces at their chordwise points)",
        )
    } else {
        (
            PowerSource::Vehicle,
            "-xi . f_a = -sum over the wings of (F_i . v_root_i + M_i . (Q_i^T Omega + \
             Omega_i)), the forces on the span axes",
        )
    };
    let summary = TetheredLoads {
        scenario: body.name.clone(),
        profile: wings[0].model.options().profile.name().to_string(),
        units: if options.nondimensional {
            "nondimensional: R = f = rho = 1 (force / (rho f^2 R^4), moment / (rho f^2 R^5), \
             power / (rho f^3 R^5), time * f)"
                .into()
        } else {
            "SI".into()
        },
        scales: body.scales,
        wingbeats: options.wingbeats,
        samples_per_wingbeat: n,
        window: [series[total - n].t, series[total].t],
        thorax_pitch_deg: danaus_lie::euler::pitch_about_e2(&body.attitude).to_degrees(),
        velocity_mps: body.velocity.into(),
        wind_mps: body.wind.into(),
        mean_force_body_N: f.into(),
        mean_force_inertial_N: f_inertial.into(),
        mean_moment_body_Nm: m.into(),
        mean_moment_inertial_Nm: (r * m).into(),
        mean_power_W: power,
        power_source,
        power_definition: power_definition.into(),
        weight_N: weight,
        weight_ratio: -f_inertial.z / weight,
        quadrature_error_estimate_N: quadrature_error,
        terms,
        per_wing,
        bodies,
        induced: None,
        warnings: Vec::new(),
    };
    Ok(TetheredRun {
        summary,
        series,
        attitude: body.attitude,
    })
}

/// One wing's force in `F_B` (N) at `t` on a body held at `attitude` and `velocity`, its
/// blade elements seeing the air velocity `air` (`F_I`).
pub(super) fn wing_instant_si(
    wing: &TetheredWing<'_>,
    attitude: &Mat3,
    velocity: &Vec3,
    air: &Vec3,
    t: f64,
) -> Vec3 {
    let thorax = ThoraxState {
        attitude: *attitude,
        velocity: *velocity,
        ..ThoraxState::at_rest()
    };
    let motion = (wing.motion)(t);
    let state = wing_state(wing, &motion);
    motion.attitude * wing.model.wing_load(&thorax, &state, air).force
}

/// The aerodynamic state of `wing` in its prescribed `motion`.
fn wing_state(wing: &TetheredWing<'_>, motion: &AttitudeMotion) -> WingState {
    WingState {
        side: wing.side,
        root: wing.root,
        attitude: motion.attitude,
        angular_velocity: motion.angular_velocity,
        angular_acceleration: motion.angular_acceleration,
    }
}

/// One wing's load at one instant in SI units: the model's wing-frame load turned into the
/// body frame, the moment moved to the thorax mass centre, and the power to the air.
fn wing_instant(
    wing: &TetheredWing<'_>,
    thorax: &ThoraxState,
    wind: &Vec3,
    motion: AttitudeMotion,
    chordwise: bool,
) -> WingInstant {
    let state = wing_state(wing, &motion);
    let q = motion.attitude;
    // -xi . f_a of this wing: F . v_root + M . (Q^T Omega + Omega_i), Omega = 0 here.
    let v_root = q.transpose()
        * (thorax.attitude.transpose() * thorax.velocity
            + thorax.angular_velocity.cross(&wing.root));
    let omega = q.transpose() * thorax.angular_velocity + motion.angular_velocity;
    let l = wing.model.wing_load(thorax, &state, wind);
    let terms = term_instants(&l, &q, &wing.root, &v_root, &omega);
    let (force, moment, power) = if chordwise {
        let h = wing.model.hinge_load(thorax, &state, wind);
        (h.force, h.moment, h.hinge_power)
    } else {
        (
            l.force,
            l.moment,
            -(l.force.dot(&v_root) + l.moment.dot(&omega)),
        )
    };
    let force_body = q * force;
    WingInstant {
        force_body,
        moment_body: wing.root.cross(&force_body) + q * moment,
        power,
        terms,
    }
}
