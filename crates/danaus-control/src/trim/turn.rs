//! The coordinated turn of model (62): a periodic orbit in a frame rotating about the
//! inertial vertical at the turn rate `r` ([`TrimSpec::turn_rate`], rad/s, positive to
//! the right: `x` towards `y` in F_I NED).
//!
//! Nothing in (62) depends on the position or the heading (gravity is vertical, the air
//! still), so if one wingbeat of length `T` ends on the start state turned by
//! `psi = r T` about the vertical, every wingbeat does: the wingbeat starts lie on a
//! helix of radius `u / r` about a vertical axis. With `Q = R_z(psi)` the turn acts on
//! the state as `x -> Q x`, `x_dot -> Q x_dot`, `R -> Q R` (F_I quantities), the body
//! rates and joint coordinates unchanged (body-relative). The residual in the rotating
//! frame replaces the straight trim's (module documentation of [`super`]) by
//!
//! ```text
//! r = [ Q^T x_dot(T) - x_dot(0)              (velocity, F_I)
//!       Omega(T) - Omega(0)                  (body rates, F_B)
//!       log((Q R0)^T R(T))                    (attitude, F_B)
//!       x(T) / T - v_chord                    (the chord of the arc, x(0) = 0)
//!       yaw(R0) ]                             (the heading gauge; the roll is free)
//!
//! v_chord = R_z(psi/2) diag(sinc(psi/2), sinc(psi/2), 1) v_cmd
//! ```
//!
//! `v_cmd` the commanded velocity at the wingbeat start (F_I NED; `(u, 0, -c)` for the
//! forward speed `u` along the start heading and the climb rate `c`): a circle flown at
//! the horizontal speed `u` and rate `r` advances by the chord
//! `2 (u / r) sin(psi / 2) = u T sinc(psi / 2)` at half the turn angle, and climbs
//! `c T`. The roll condition of the straight trim is dropped: the bank is what the turn
//! trim finds (with the left-right differences in the free set, [`TURN_FREE`]).
//!
//! Jacobian. The turn is a constant linear map of the end state's tangent,
//! `G = diag(Q^T, Q^T, I, I)` on `(dx, dx_dot, dOmega, eta)` (the left-trivialised
//! attitude deviation `eta` of `Q^T R exp(eta)` is unchanged), so the rows are those of
//! `G Phi - I` and `G Psi`, with the attitude rows taken through the exact derivative of
//! the logarithm, `d log(A^T B) = J_r^-1(d) eta_B - J_l^-1(d) eta_A` (so the Jacobian is
//! exact off the orbit too). With the frequency free, `T` and so `psi` move:
//! `dpsi/dp_f = -psi / (1 + p_f)`, `dQ^T/dpsi = -hat(e_z) Q^T`, and
//! `d log(...)/dpsi = -J_r^-1(d) R(T)^T e_z`, `dv_chord/dpsi` in closed form.
//!
//! The linearised map in the rotating frame ([`linearise_turn`]) is `A = (G Phi)`,
//! `B = (G Psi)` on the coordinates without the position: the LQR of a turn trim is
//! designed on the turned map, and a law scheduled at heading `h` turns its velocity
//! columns by `R_z(h)^T` as the straight trims' do.
//!
//! ```
//! use danaus_control::manoeuvre::turn_state;
//! use danaus_control::sensitivity::difference;
//! use danaus_control::trim::turn::TURN_FREE;
//! use danaus_control::{Params, Plant, PrescribedWings, TrimSpec, flow, trim_prescribed_wings};
//! use danaus_dynamics::integrate::IntegratorOptions;
//! use danaus_dynamics::{DynamicsOptions, Multibody};
//! use danaus_kinematics::FlightKinematics;
//! use danaus_lie::Vec3;
//! use danaus_morphology::Insect;
//!
//! let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default())?;
//! let k = FlightKinematics::monarch_paper();
//! let plant = PrescribedWings::new(&body, &k);
//! // The (62) Monarch level at 1.6 m/s turning right at 10 deg/s (a quick spec for the
//! // example; the tests use rtol 1e-9 and the residual 1e-7).
//! let mut spec = TrimSpec::new(TURN_FREE.to_vec(), Vec3::new(1.6, 0.0, 0.0));
//! spec.turn_rate = 10f64.to_radians();
//! spec.integrator = IntegratorOptions::adaptive(1e-8, 1e-10);
//! spec.tolerance = 1e-6;
//! let th = k.thorax(0.0);
//! let y0 = PrescribedWings::state(&Vec3::zeros(), &th.attitude, &spec.velocity, &th.angular_velocity);
//! let t = trim_prescribed_wings(&plant, &y0, &Params::zeros(), &spec)?;
//! // Flown again, the wingbeat ends on its start turned by r T about the vertical ...
//! let end = flow(&plant, &t.start, &t.params, &IntegratorOptions::adaptive(1e-10, 1e-12))?;
//! let psi = spec.turn_rate * plant.period(&t.params);
//! assert!(difference(&turn_state(&t.start, psi), &end).rows(3, 9).norm() < 1e-4);
//! // ... and banks to the right (NED: a positive roll).
//! assert!(danaus_lie::euler::euler_321(&t.start.rotations[0])[0] > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

// Coordinates are addressed by index arithmetic (vector part, then attitude blocks).
#![allow(clippy::needless_range_loop)]

use danaus_dynamics::integrate::State;
use danaus_lie::{Mat3, Vec3, so3};
use nalgebra::{DMatrix, DVector};

use super::TrimSpec;
use super::change::Evaluated;
use crate::error::{ControlError, Result};
use crate::lqr::Linearisation;
use crate::params::{Parameter, Params};
use crate::sensitivity::Sensitivity;

/// The default free set of a turn trim: the forward set (stroke amplitude, mean stroke,
/// pitch offset) and their three left-right differences, the asymmetric kinematics that
/// bank and yaw the body (the [`crate::FLY_CONTROLS`] of the LQR, which make (62)
/// controllable).
pub const TURN_FREE: [Parameter; 6] = crate::lqr::FLY_CONTROLS;

/// The largest turn rate a spec may ask for (rad/s): 10 rad/s, about one turn in 0.6 s
/// (the Monarch's wingbeat is 0.098 s, so about 56 deg per wingbeat). Beyond it a typo.
pub const MAX_TURN_RATE: f64 = 10.0;

/// `sin(h) / h`, and `1 - h^2 / 6` near zero (the rounding of the quotient avoided).
pub fn sinc(h: f64) -> f64 {
    if h.abs() < 1e-4 {
        1.0 - h * h / 6.0
    } else {
        h.sin() / h
    }
}

/// `d sinc(h) / dh = (h cos h - sin h) / h^2`, and `-h / 3` near zero.
fn sinc_derivative(h: f64) -> f64 {
    if h.abs() < 1e-4 {
        -h / 3.0
    } else {
        (h * h.cos() - h.sin()) / (h * h)
    }
}

/// The rotation `R_z(psi)` about the inertial vertical (F_I NED: a positive `psi` turns
/// `x` towards `y`).
fn rz(psi: f64) -> Mat3 {
    let (s, c) = psi.sin_cos();
    Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `hat(e_z)`: `d R_z(psi) / dpsi = hat(e_z) R_z(psi)`.
fn hat_z() -> Mat3 {
    so3::hat(&Vec3::z())
}

/// The mean velocity over one wingbeat of a coordinated turn that starts with the
/// velocity `v` (F_I NED, m/s) and turns by `psi` (rad) about the vertical in the
/// wingbeat: the chord of the arc over the period,
/// `R_z(psi/2) diag(sinc(psi/2), sinc(psi/2), 1) v` (module documentation). `v` itself at
/// `psi = 0`.
///
/// ```
/// use danaus_control::trim::turn::chord_velocity;
/// use danaus_lie::Vec3;
///
/// // A quarter circle of radius 2 m flown in 1 s: from (0, 0) to (2, 2), so the mean
/// // velocity is (2, 2) m/s whatever the speed along the arc (pi m/s).
/// let speed = std::f64::consts::PI;
/// let v = chord_velocity(&Vec3::new(speed, 0.0, -0.5), std::f64::consts::FRAC_PI_2);
/// assert!((v - Vec3::new(2.0, 2.0, -0.5)).norm() < 1e-14);
/// assert_eq!(chord_velocity(&Vec3::new(1.0, 0.2, 0.3), 0.0), Vec3::new(1.0, 0.2, 0.3));
/// ```
pub fn chord_velocity(v: &Vec3, psi: f64) -> Vec3 {
    let h = psi / 2.0;
    let s = sinc(h);
    rz(h) * Vec3::new(s * v.x, s * v.y, v.z)
}

/// `d chord_velocity(v, psi) / dpsi`.
fn chord_velocity_derivative(v: &Vec3, psi: f64) -> Vec3 {
    let h = psi / 2.0;
    let (s, ds) = (sinc(h), sinc_derivative(h));
    let q = rz(h);
    let horizontal = Vec3::new(v.x, v.y, 0.0);
    (hat_z() * q * horizontal * s + q * horizontal * ds) * 0.5
}

/// `yaw(R)` of `R = Rz(yaw) Ry(pitch) Rx(roll)` and its gradient in the left-trivialised
/// deviation `e` of `R exp(e)` (exact: `dR = R hat(e)`).
fn yaw_and_gradient(r: &Mat3) -> (f64, Vec3) {
    let yaw = r[(1, 0)].atan2(r[(0, 0)]);
    let den = r[(0, 0)] * r[(0, 0)] + r[(1, 0)] * r[(1, 0)];
    // dR_10 = R_11 e3 - R_12 e2, dR_00 = R_01 e3 - R_02 e2.
    let g2 = (-r[(0, 0)] * r[(1, 2)] + r[(1, 0)] * r[(0, 2)]) / den;
    let g3 = (r[(0, 0)] * r[(1, 1)] - r[(1, 0)] * r[(0, 1)]) / den;
    (yaw, Vec3::new(0.0, g2, g3))
}

/// The turn angle of one wingbeat, `psi = r T` (rad), for the spec's turn rate and the
/// period `T` (s).
pub fn turn_angle(spec: &TrimSpec, period: f64) -> f64 {
    spec.turn_rate * period
}

/// Checks a turn rate: finite and within [`MAX_TURN_RATE`].
///
/// # Errors
/// [`ControlError::InvalidInput`] naming `turn_rate`.
pub fn validate_turn_rate(rate: f64) -> Result<()> {
    if !(rate.is_finite() && rate.abs() <= MAX_TURN_RATE) {
        return Err(ControlError::invalid(
            "turn_rate",
            format!("{rate} rad/s is not a number within +-{MAX_TURN_RATE} rad/s"),
        ));
    }
    Ok(())
}

/// The residual of the rotating frame and its Jacobian in `u = (z, p_free)` from one
/// wingbeat's sensitivities (module documentation). `K >= 1` (the thorax attitude is
/// the state's first rotation).
pub(super) fn assemble_turn<const K: usize, const M: usize, const N: usize>(
    s: &Sensitivity<K, M>,
    y0: &State<K, M>,
    p: &Params,
    spec: &TrimSpec,
) -> Evaluated {
    let nz = N - 3;
    let nf = spec.free.len();
    let rows = nz + 3 + 1;
    let mut r = DVector::zeros(rows);
    let mut j = DMatrix::zeros(rows, nz + nf);
    let t = s.period;
    let psi = turn_angle(spec, t);
    let q = rz(psi);
    let qt = q.transpose();
    let scale = 1.0 + p[Parameter::Frequency.index()];
    // dpsi/dp_f: T = T0 / (1 + p_f).
    let dpsi_df = -psi / scale;
    let free_col = |f: Parameter| spec.free.iter().position(|g| *g == f);
    let freq = free_col(Parameter::Frequency);
    // G Phi and G Psi on the full coordinates: Q^T on the position and velocity rows.
    let mut gphi = s.phi.clone();
    let mut gpsi = s.psi.clone();
    for block in [0, 3] {
        let rows_phi = qt * s.phi.fixed_rows::<3>(block);
        gphi.fixed_rows_mut::<3>(block).copy_from(&rows_phi);
        let rows_psi = qt * s.psi.fixed_rows::<3>(block);
        gpsi.fixed_rows_mut::<3>(block).copy_from(&rows_psi);
    }
    // Velocity: Q^T x_dot(T) - x_dot(0).
    let v_end = Vec3::new(s.end.vector[3], s.end.vector[4], s.end.vector[5]);
    let v0 = Vec3::new(y0.vector[3], y0.vector[4], y0.vector[5]);
    let dv = qt * v_end - v0;
    let dv_dpsi = -(hat_z() * qt * v_end);
    // The vector part beyond the velocity is body-relative: plain differences.
    for i in 0..(M - 3) {
        r[i] = if i < 3 {
            dv[i]
        } else {
            s.end.vector[3 + i] - y0.vector[3 + i]
        };
        for c in 0..nz {
            j[(i, c)] = gphi[(3 + i, 3 + c)] - if i == c { 1.0 } else { 0.0 };
        }
        for (c, f) in spec.free.iter().enumerate() {
            j[(i, nz + c)] = gpsi[(3 + i, f.index())];
        }
        if let (Some(c), true) = (freq, i < 3) {
            j[(i, nz + c)] += dv_dpsi[i] * dpsi_df;
        }
    }
    // Attitudes: log(A^T B) with A the start's, B the end's (the thorax's turned back).
    for k in 0..K {
        let (a, b) = if k == 0 {
            (y0.rotations[0], qt * s.end.rotations[0])
        } else {
            (y0.rotations[k], s.end.rotations[k])
        };
        let d = so3::log(&(a.transpose() * b));
        let jr = so3::right_jacobian_inverse(&d);
        let jl = so3::left_jacobian_inverse(&d);
        let row0 = M - 3 + 3 * k;
        let full0 = M + 3 * k;
        for l in 0..3 {
            r[row0 + l] = d[l];
        }
        for c in 0..nz {
            let col = gphi.fixed_view::<3, 1>(full0, 3 + c).into_owned();
            let v = jr * col;
            for l in 0..3 {
                j[(row0 + l, c)] = v[l];
            }
        }
        // -J_l^-1 on the start's own deviation (columns M - 3 + 3k .. of z).
        for l in 0..3 {
            for m in 0..3 {
                j[(row0 + l, row0 + m)] -= jl[(l, m)];
            }
        }
        for (c, f) in spec.free.iter().enumerate() {
            let col = gpsi.fixed_view::<3, 1>(full0, f.index()).into_owned();
            let mut v = jr * col;
            if k == 0 && Some(c) == freq {
                v += jr * (-(s.end.rotations[0].transpose() * Vec3::z())) * dpsi_df;
            }
            for l in 0..3 {
                j[(row0 + l, nz + c)] = v[l];
            }
        }
    }
    // The chord: x(T) / T - v_chord(psi).
    let x_end = Vec3::new(s.end.vector[0], s.end.vector[1], s.end.vector[2]);
    let x0 = Vec3::new(y0.vector[0], y0.vector[1], y0.vector[2]);
    let base_period = t * scale;
    let chord = chord_velocity(&spec.velocity, psi);
    let dchord = chord_velocity_derivative(&spec.velocity, psi);
    for a in 0..3 {
        r[nz + a] = (x_end[a] - x0[a]) / t - chord[a];
        for c in 0..nz {
            j[(nz + a, c)] = s.phi[(a, 3 + c)] / t;
        }
        for (c, f) in spec.free.iter().enumerate() {
            let mut v = s.psi[(a, f.index())] / t;
            if *f == Parameter::Frequency {
                // d(1/T)/dp_f = 1 / T0, and the chord turns with psi.
                v += (x_end[a] - x0[a]) / base_period - dchord[a] * dpsi_df;
            }
            j[(nz + a, nz + c)] = v;
        }
    }
    // The heading gauge: yaw(R0) = 0.
    let (yaw, g) = yaw_and_gradient(&y0.rotations[0]);
    r[nz + 3] = yaw;
    for axis in 0..3 {
        j[(nz + 3, M - 3 + axis)] = g[axis];
    }
    Evaluated {
        residual: r,
        jacobian: j,
    }
}

/// The turn residual and its Jacobian as the trim iterates on them: `(r, dr/du)` with
/// `u = (z, p_free)` (the state's tangent without the position, then the free
/// parameters in `spec.free` order), from one wingbeat's sensitivities `s` at `(y0, p)`.
/// The straight trim's when `spec.turn_rate` is zero. For checks (e.g. against
/// central differences of the residual).
pub fn residual<const K: usize, const M: usize, const N: usize>(
    s: &Sensitivity<K, M>,
    y0: &State<K, M>,
    p: &Params,
    spec: &TrimSpec,
) -> (DVector<f64>, DMatrix<f64>) {
    let e = super::assemble::<K, M, N>(s, y0, p, spec);
    (e.residual, e.jacobian)
}

/// The wingbeat map of a turn trim linearised in its rotating frame: `A = (G Phi)`,
/// `B = (G Psi)` on `controls` without the position (module documentation), `G` the
/// turn back by `psi = r T` (rad). [`crate::linearise`] bit for bit at `psi = 0`.
///
/// # Errors
/// As [`crate::linearise`].
pub fn linearise_turn<const K: usize, const M: usize>(
    s: &Sensitivity<K, M>,
    controls: &[Parameter],
    psi: f64,
) -> Result<Linearisation> {
    if psi == 0.0 {
        return crate::lqr::linearise(s, controls);
    }
    crate::lqr::check_controls(controls)?;
    let qt = rz(psi).transpose();
    let n = s.phi.nrows() - 3;
    let turned = |m: &DMatrix<f64>| {
        let mut g = m.clone();
        let v = qt * m.fixed_rows::<3>(3);
        g.fixed_rows_mut::<3>(3).copy_from(&v);
        g
    };
    let (gphi, gpsi) = (turned(&s.phi), turned(&s.psi));
    let a = gphi.view((3, 3), (n, n)).into_owned();
    let b = DMatrix::from_fn(n, controls.len(), |i, c| gpsi[(3 + i, controls[c].index())]);
    Linearisation::from_matrices(a, b, controls)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The chord's derivative in the turn angle against central differences, at a small
    /// and a large angle, and its near-zero branch against the exact quotient.
    #[test]
    fn the_chord_derivative_is_the_difference_quotient() {
        let v = Vec3::new(1.6, -0.1, -0.38);
        for psi in [1e-5, 0.035, 0.7, -1.3] {
            let h = 1e-6;
            let fd = (chord_velocity(&v, psi + h) - chord_velocity(&v, psi - h)) / (2.0 * h);
            let d = chord_velocity_derivative(&v, psi);
            assert!((fd - d).norm() < 1e-8, "{psi}: {fd:?} vs {d:?}");
        }
        // The series' truncation h^4 / 120 = 8e-19; the quotient rounds to 1 ulp.
        let h = 0.99e-4f64;
        assert!(
            (sinc(h) - h.sin() / h).abs() < 4e-16,
            "{}",
            sinc(h) - h.sin() / h
        );
    }

    /// The yaw gradient against central differences of `yaw(R exp(e))`.
    #[test]
    fn the_yaw_gradient_is_exact() {
        let r = danaus_lie::euler::from_euler_321(0.3, 0.4, -0.2);
        let (_, g) = yaw_and_gradient(&r);
        for axis in 0..3 {
            let mut e = Vec3::zeros();
            e[axis] = 1e-6;
            let fd = (yaw_and_gradient(&(r * so3::exp(&e))).0
                - yaw_and_gradient(&(r * so3::exp(&(-e)))).0)
                / 2e-6;
            assert!((fd - g[axis]).abs() < 1e-9, "{axis}: {fd} vs {}", g[axis]);
        }
    }
}
