//! The start perturbation of `danaus fly --perturb` and the wind of `--gust`, parsed from
//! their command-line text with errors that name the key and the cause.

use danaus_lie::Vec3;

use danaus_control::WindSensing;

use crate::error::{Error, Result};

/// The keys of `--perturb`, their units and the largest magnitude accepted (beyond it a
/// typo, not a perturbation: the Monarch flies at about 1.3 m/s and beats at 10 Hz).
const KEYS: [(&str, &str, f64); 9] = [
    ("vx", "m/s", 10.0),
    ("vy", "m/s", 10.0),
    ("vz", "m/s", 10.0),
    ("p", "deg/s", 3600.0),
    ("q", "deg/s", 3600.0),
    ("r", "deg/s", 3600.0),
    ("roll", "deg", 180.0),
    ("pitch", "deg", 180.0),
    ("yaw", "deg", 180.0),
];

/// The default start perturbation of `danaus fly`: 0.1 m/s forward, 0.05 m/s down, a
/// pitch rate of about 1 rad/s, 1 deg roll, 2 deg pitch (the example of danaus-control).
pub const DEFAULT_PERTURBATION: &str = "vx=0.1,vz=0.05,q=57.3,roll=1,pitch=2";

/// A deviation from the trimmed wingbeat start of model (62): velocity `(vx, vy, vz)`
/// (F_I, m/s), body rates `(p, q, r)` (F_B, deg/s) and the attitude `R = R* exp(eta)` with
/// `eta = (roll, pitch, yaw)` about the body axes (deg). Stored in SI units (rad, rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Perturbation {
    /// `x_dot - x_dot*` (m/s, F_I).
    pub velocity: [f64; 3],
    /// `Omega - Omega*` (rad/s, F_B).
    pub angular_velocity: [f64; 3],
    /// `eta` with `R = R* exp(eta)` (rad, F_B).
    pub attitude: [f64; 3],
}

impl Perturbation {
    /// The perturbation as a full left-trivialised tangent of the (62) state
    /// `(x, x_dot, Omega, eta)` (danaus-control's `retract` order), position zero.
    pub fn tangent(&self) -> [f64; 12] {
        let mut d = [0.0; 12];
        d[3..6].copy_from_slice(&self.velocity);
        d[6..9].copy_from_slice(&self.angular_velocity);
        d[9..12].copy_from_slice(&self.attitude);
        d
    }

    /// The perturbation as a tangent of `State<K, M>`: the thorax velocity and angular
    /// velocity (vector components 3..9) and attitude (the first attitude block at `M`);
    /// the joints of (57) start on the trimmed reference.
    pub fn tangent_of<const K: usize, const M: usize>(&self) -> Vec<f64> {
        let d = self.tangent();
        let mut out = vec![0.0; M + 3 * K];
        out[3..9].copy_from_slice(&d[3..9]);
        out[M..M + 3].copy_from_slice(&d[9..12]);
        out
    }

    /// Each entry multiplied by the matching entry of `u` (the Monte Carlo's samples in
    /// `[-1, 1]`, order `vx, vy, vz, p, q, r, roll, pitch, yaw`).
    pub fn scaled(&self, u: &[f64; 9]) -> Self {
        let s = |a: &[f64; 3], o: usize| [a[0] * u[o], a[1] * u[o + 1], a[2] * u[o + 2]];
        Self {
            velocity: s(&self.velocity, 0),
            angular_velocity: s(&self.angular_velocity, 3),
            attitude: s(&self.attitude, 6),
        }
    }

    /// The nine values in the units of the keys (m/s, deg/s, deg), key order.
    pub fn in_key_units(&self) -> [f64; 9] {
        let mut out = [0.0; 9];
        for a in 0..3 {
            out[a] = self.velocity[a];
            out[3 + a] = self.angular_velocity[a].to_degrees();
            out[6 + a] = self.attitude[a].to_degrees();
        }
        out
    }
}

impl std::str::FromStr for Perturbation {
    type Err = Error;

    /// `KEY=VALUE,...` with the keys `vx, vy, vz` (m/s), `p, q, r` (deg/s), `roll, pitch,
    /// yaw` (deg); `none` is no perturbation. Unlisted keys are zero.
    fn from_str(s: &str) -> Result<Self> {
        let bad = |m: String| Error::Invalid(format!("--perturb `{s}`: {m}"));
        let mut values = [None; 9];
        if s.trim() == "none" {
            return Ok(Self::default());
        }
        for item in s.split(',') {
            let (key, value) = item
                .split_once('=')
                .ok_or_else(|| bad(format!("`{item}` is not KEY=VALUE")))?;
            let key = key.trim();
            let i = KEYS.iter().position(|(k, _, _)| *k == key).ok_or_else(|| {
                bad(format!(
                    "unknown key `{key}` (known: vx, vy, vz in m/s; p, q, r in deg/s; roll, \
                     pitch, yaw in deg)"
                ))
            })?;
            let (_, unit, limit) = KEYS[i];
            let v: f64 = value
                .trim()
                .parse()
                .map_err(|_| bad(format!("{key} = `{value}` is not a number")))?;
            if !(v.is_finite() && v.abs() <= limit) {
                return Err(bad(format!(
                    "{key} = {v} {unit} is not finite or beyond +-{limit} {unit}"
                )));
            }
            if values[i].replace(v).is_some() {
                return Err(bad(format!("{key} is given twice")));
            }
        }
        let v = values.map(|v| v.unwrap_or(0.0));
        Ok(Self {
            velocity: [v[0], v[1], v[2]],
            angular_velocity: [v[3].to_radians(), v[4].to_radians(), v[5].to_radians()],
            attitude: [v[6].to_radians(), v[7].to_radians(), v[8].to_radians()],
        })
    }
}

/// `ground` or `airspeed` as a [`WindSensing`] (`danaus fly --wind-sensing`, the Python
/// `wind_sensing=`).
///
/// # Errors
/// [`Error::Invalid`] naming the value.
pub fn parse_wind_sensing(s: &str) -> Result<WindSensing> {
    match s {
        "ground" => Ok(WindSensing::Ground),
        "airspeed" => Ok(WindSensing::Airspeed),
        other => Err(Error::Invalid(format!(
            "`{other}` is not ground or airspeed"
        ))),
    }
}

/// The largest gust speed accepted (m/s): ten times the Monarch's flight speed.
const MAX_GUST_SPEED: f64 = 20.0;

/// A wind `w(t)` (F_I, m/s, NED) along one axis. danaus-control holds the wind constant
/// over a wingbeat: wingbeat `k` flies in `w(t_k)`, `t_k` its start time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gust {
    /// `step:AXIS:SPEED@T`: `SPEED` (m/s) along `AXIS` from time `T` (s) on.
    Step {
        /// 0, 1, 2 for x, y, z.
        axis: usize,
        /// m/s.
        speed: f64,
        /// s.
        from: f64,
    },
    /// `sine:AXIS:AMP:FREQ`: `AMP sin(2 pi FREQ t)` (m/s, Hz) along `AXIS`.
    Sine {
        /// 0, 1, 2 for x, y, z.
        axis: usize,
        /// m/s.
        amplitude: f64,
        /// Hz.
        frequency: f64,
    },
}

impl Gust {
    /// The wind at time `t` (s).
    pub fn wind(&self, t: f64) -> Vec3 {
        let mut w = Vec3::zeros();
        match *self {
            Gust::Step { axis, speed, from } => {
                if t >= from {
                    w[axis] = speed;
                }
            }
            Gust::Sine {
                axis,
                amplitude,
                frequency,
            } => w[axis] = amplitude * (std::f64::consts::TAU * frequency * t).sin(),
        }
        w
    }
}

impl std::str::FromStr for Gust {
    type Err = Error;

    /// `step:AXIS:SPEED@T` or `sine:AXIS:AMP:FREQ`, `AXIS` one of `x, y, z` (F_I, NED).
    fn from_str(s: &str) -> Result<Self> {
        let bad = |m: &str| {
            Error::Invalid(format!(
                "--gust `{s}`: {m} (expected step:AXIS:SPEED@T or sine:AXIS:AMP:FREQ, AXIS x, \
                 y or z, m/s, s, Hz)"
            ))
        };
        let number = |text: &str, what: &str| -> Result<f64> {
            match text.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(bad(&format!("{what} `{text}` is not a finite number"))),
            }
        };
        let parts: Vec<&str> = s.split(':').collect();
        let axis = |a: &str| match a.trim() {
            "x" => Ok(0),
            "y" => Ok(1),
            "z" => Ok(2),
            other => Err(bad(&format!("unknown axis `{other}`"))),
        };
        let speed_ok = |v: f64, what: &str| {
            if v.abs() <= MAX_GUST_SPEED {
                Ok(v)
            } else {
                Err(bad(&format!(
                    "{what} {v} m/s is beyond +-{MAX_GUST_SPEED} m/s"
                )))
            }
        };
        match parts.as_slice() {
            ["step", a, rest] => {
                let (speed, from) = rest
                    .split_once('@')
                    .ok_or_else(|| bad("a step needs SPEED@T"))?;
                let from = number(from, "time")?;
                if from < 0.0 {
                    return Err(bad(&format!("time {from} s is negative")));
                }
                Ok(Gust::Step {
                    axis: axis(a)?,
                    speed: speed_ok(number(speed, "speed")?, "speed")?,
                    from,
                })
            }
            ["sine", a, amp, freq] => {
                let frequency = number(freq, "frequency")?;
                if !(frequency > 0.0 && frequency <= 1000.0) {
                    return Err(bad(&format!(
                        "frequency {frequency} Hz is not in (0, 1000]"
                    )));
                }
                Ok(Gust::Sine {
                    axis: axis(a)?,
                    amplitude: speed_ok(number(amp, "amplitude")?, "amplitude")?,
                    frequency,
                })
            }
            _ => Err(bad("unknown form")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Keys map to their slots and units; bad input names the key or the part.
    #[test]
    fn perturbations_and_gusts_parse_or_name_the_fault() {
        let p: Perturbation = "vx=0.1, pitch=2,r=-90".parse().unwrap();
        assert_eq!(p.velocity, [0.1, 0.0, 0.0]);
        assert_eq!(p.attitude[1], 2f64.to_radians());
        assert_eq!(p.angular_velocity[2], (-90f64).to_radians());
        let d = p.tangent();
        assert_eq!(
            (d[3], d[10], d[8]),
            (0.1, 2f64.to_radians(), (-90f64).to_radians())
        );
        assert_eq!(
            "none".parse::<Perturbation>().unwrap(),
            Perturbation::default()
        );
        for (text, named) in [
            ("vw=1", "`vw`"),
            ("vx=fast", "vx"),
            ("vx=1,vx=2", "twice"),
            ("roll=400", "roll"),
            ("vx", "KEY=VALUE"),
        ] {
            let e = text.parse::<Perturbation>().unwrap_err().to_string();
            assert!(e.contains(named) && !e.contains('\n'), "{text}: {e}");
        }
        let g: Gust = "step:x:0.05@0.5".parse().unwrap();
        assert_eq!(g.wind(0.49), Vec3::zeros());
        assert_eq!(g.wind(0.5), Vec3::new(0.05, 0.0, 0.0));
        let g: Gust = "sine:y:0.2:1".parse().unwrap();
        assert!((g.wind(0.25).y - 0.2).abs() < 1e-15);
        for (text, named) in [
            ("step:w:1@0", "axis"),
            ("step:x:1", "SPEED@T"),
            ("sine:x:1:0", "frequency"),
            ("sine:x:100:1", "amplitude"),
            ("gale:x:1", "unknown form"),
            ("step:x:1@-1", "negative"),
        ] {
            let e = text.parse::<Gust>().unwrap_err().to_string();
            assert!(e.contains(named), "{text}: {e}");
        }
    }
}
