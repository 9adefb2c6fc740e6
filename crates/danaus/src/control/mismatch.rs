//! The insect a closed-loop flight meets when it is not the one its law was designed on
//! ([`Mismatch`]: `danaus fly --mismatch`, the scenario's `[control.robustness]`); what
//! each factor perturbs is listed in [`crate::control::robustness`].

use std::borrow::Cow;

use danaus_morphology::{Insect, PlanformSpec};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The range every scale factor of a [`Mismatch`] must lie in: a factor of four either
/// way (beyond it the insect is another species, not a mismatch).
pub const SCALE_RANGE: (f64, f64) = (0.25, 4.0);

/// The largest mismatch wind component accepted (m/s): about fifteen times the Monarch's
/// flight speed.
pub const MAX_MISMATCH_WIND: f64 = 20.0;

/// The insect flown differs from the insect designed on: scale factors on its masses,
/// wing chord and aerodynamic loads, and a wind the design did not see. [`Default`] is
/// nominal (every factor 1, no wind). TOML (`[control.robustness]`) and `--mismatch`
/// use the same keys.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Mismatch {
    /// Every mass (and so every inertia) times this, in [`SCALE_RANGE`]. Default 1.
    pub mass: f64,
    /// Every segment's inertia about its own mass centre times this, the masses kept
    /// (the species file's `inertia_scale` times it), in [`SCALE_RANGE`]. Default 1.
    pub inertia: f64,
    /// The first wing pair's chord (and so its area) times this, the span kept, in
    /// [`SCALE_RANGE`]. Default 1.
    pub wing_area: f64,
    /// Every aerodynamic load times this (as the air density), in [`SCALE_RANGE`].
    /// Default 1.
    pub aero: f64,
    /// A constant wind met in flight (m/s, F_I NED), each component within
    /// `+-`[`MAX_MISMATCH_WIND`]. Default zero.
    pub wind: [f64; 3],
}

impl Default for Mismatch {
    fn default() -> Self {
        Self {
            mass: 1.0,
            inertia: 1.0,
            wing_area: 1.0,
            aero: 1.0,
            wind: [0.0; 3],
        }
    }
}

/// The keys of `--mismatch` in the order of [`Mismatch::values`].
const KEYS: [&str; 7] = [
    "mass",
    "inertia",
    "wing_area",
    "aero",
    "wind_x",
    "wind_y",
    "wind_z",
];

impl Mismatch {
    /// Whether every factor is 1 and the wind zero (the flight is then the nominal one).
    pub fn is_nominal(&self) -> bool {
        *self == Self::default()
    }

    /// The seven values in the order of the `--mismatch` keys.
    pub fn values(&self) -> [f64; 7] {
        [
            self.mass,
            self.inertia,
            self.wing_area,
            self.aero,
            self.wind[0],
            self.wind[1],
            self.wind[2],
        ]
    }

    /// Checks every value against its range.
    ///
    /// # Errors
    /// One line naming the key (`mass`, `wind_x`, ...) and the cause.
    pub fn validate(&self) -> std::result::Result<(), String> {
        let (lo, hi) = SCALE_RANGE;
        for (key, v) in KEYS.iter().zip(self.values()) {
            let wind = key.starts_with("wind");
            let ok = v.is_finite()
                && if wind {
                    v.abs() <= MAX_MISMATCH_WIND
                } else {
                    (lo..=hi).contains(&v)
                };
            if !ok {
                let range = if wind {
                    format!("within +-{MAX_MISMATCH_WIND} m/s")
                } else {
                    format!("a factor in [{lo}, {hi}]")
                };
                return Err(format!("{key} = {v} is not {range}"));
            }
        }
        Ok(())
    }

    /// The insect flown: `nominal` itself when nominal, otherwise its description with
    /// the masses, the segments' inertias about their centres, the first pair's chord and
    /// the air density scaled, rebuilt.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming `--mismatch` when the values fail [`Self::validate`] or
    /// the scaled insect is not valid.
    pub fn flown_insect<'a>(&self, nominal: &'a Insect) -> Result<Cow<'a, Insect>> {
        if self.is_nominal() {
            return Ok(Cow::Borrowed(nominal));
        }
        self.validate()
            .map_err(|m| Error::Invalid(format!("mismatch: {m}")))?;
        let mut spec = nominal.to_spec();
        spec.thorax.mass *= self.mass;
        spec.abdomen.mass *= self.mass;
        spec.wing.mass *= self.mass;
        for pair in &mut spec.wing_pairs {
            pair.mass *= self.mass;
        }
        spec.inertia_scale = Some(spec.inertia_scale.unwrap_or(1.0) * self.inertia);
        spec.air_density *= self.aero;
        scale_chord(&mut spec.wing.planform, self.wing_area);
        Insect::from_spec(&spec)
            .map(Cow::Owned)
            .map_err(|e| Error::Invalid(format!("mismatch: the perturbed insect: {e}")))
    }
}

/// Every chordwise coordinate of the planform times `s` (the span kept): the area times
/// `s`.
fn scale_chord(planform: &mut PlanformSpec, s: f64) {
    match planform {
        PlanformSpec::Samples(p) => {
            p.leading_edge.iter_mut().for_each(|v| *v *= s);
            p.trailing_edge.iter_mut().for_each(|v| *v *= s);
        }
        PlanformSpec::Measured(p) => {
            p.leading_edge.iter_mut().for_each(|v| *v *= s);
            p.trailing_edge.iter_mut().for_each(|v| *v *= s);
        }
        PlanformSpec::Beta(p) => p.area *= s,
        PlanformSpec::Contour(p) => p.points.iter_mut().for_each(|[_, x]| *x *= s),
    }
}

impl std::str::FromStr for Mismatch {
    type Err = Error;

    /// `KEY=VALUE,...` with the keys `mass`, `inertia`, `wing_area`, `aero` (factors) and `wind_x`,
    /// `wind_y`, `wind_z` (m/s); `none` is nominal. Unlisted keys are nominal.
    fn from_str(s: &str) -> Result<Self> {
        let bad = |m: String| Error::Invalid(format!("--mismatch `{s}`: {m}"));
        let mut m = Self::default();
        if s.trim() == "none" {
            return Ok(m);
        }
        let mut seen = [false; KEYS.len()];
        for item in s.split(',') {
            let (key, value) = item
                .split_once('=')
                .ok_or_else(|| bad(format!("`{item}` is not KEY=VALUE")))?;
            let key = key.trim();
            let i = KEYS.iter().position(|k| *k == key).ok_or_else(|| {
                bad(format!(
                    "unknown key `{key}` (known: mass, inertia, wing_area, aero as factors; \
                     wind_x, wind_y, wind_z in m/s)"
                ))
            })?;
            let v: f64 = value
                .trim()
                .parse()
                .map_err(|_| bad(format!("{key} = `{value}` is not a number")))?;
            if std::mem::replace(&mut seen[i], true) {
                return Err(bad(format!("{key} is given twice")));
            }
            match i {
                0 => m.mass = v,
                1 => m.inertia = v,
                2 => m.wing_area = v,
                3 => m.aero = v,
                a => m.wind[a - 4] = v,
            }
        }
        m.validate().map_err(bad)?;
        Ok(m)
    }
}
