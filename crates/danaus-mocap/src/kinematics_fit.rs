//! From a processed trial to a [`FlightKinematics`]: the Fourier fits of paper section V.B
//! (orders 5, 5, 1 for `phi`, `theta`, `psi` at `2 f`; 1 for the thorax and abdomen
//! pitch), written through `danaus-kinematics`' serde types.
//!
//! The wingbeat frequency is the periodogram peak of the flapping angle refined by variable
//! projection on the flapping angle's fit (the authors' common `f` is their `phi` fit's);
//! every series is then fitted linearly at that common frequency, as the authors evaluate
//! them. Each series is also refitted with its own frequency, which is recorded in the TOML
//! as the documentation-only `fitted_frequency_hz` (the authors' table lists the same).

use danaus_kinematics::{AbdomenMode, AngleLaw, FlightKinematics, KinematicsSpec, WingKinematics};

use crate::fourier::{
    FourierFit, SeriesSpec, fit_common_frequency, fit_fixed_frequency, periodogram_peak,
};
use crate::pipeline::ProcessedTrial;
use crate::{MocapError, Result};

/// Fourier orders (numbers of harmonics) of the fitted series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FitOrders {
    /// Flapping angle `phi` (paper: 5).
    pub phi: usize,
    /// Wing pitch `theta` (paper: 5).
    pub theta: usize,
    /// Deviation `psi` (paper: 1).
    pub psi: usize,
    /// Harmonic multiplier of `psi` (paper: 2, its harmonic is the wingbeat's second).
    pub psi_harmonic: u32,
    /// Thorax pitch `theta_B` (paper: 1).
    pub thorax_pitch: usize,
    /// Abdomen relative pitch `theta_A` (paper: 1).
    pub abdomen_pitch: usize,
}

impl FitOrders {
    /// The paper's orders (section V.B): 5 harmonics for `phi` and `theta`, 1 for `psi`
    /// at the wingbeat's second harmonic, 1 for the thorax and abdomen pitch. The default,
    /// which `danaus mocap` and `danaus.mocap.process()` read.
    pub const PAPER: Self = Self {
        phi: 5,
        theta: 5,
        psi: 1,
        psi_harmonic: 2,
        thorax_pitch: 1,
        abdomen_pitch: 1,
    };
}

impl Default for FitOrders {
    /// [`FitOrders::PAPER`].
    fn default() -> Self {
        Self::PAPER
    }
}

/// The fitted kinematics of a trial (angles in degrees, like the paper's table).
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicsFit {
    /// The periodogram estimate of `f` (Hz) that started the nonlinear fit.
    pub periodogram_frequency: f64,
    /// The common wingbeat frequency `f` (Hz).
    pub frequency: f64,
    /// Stroke-plane angle `beta` (deg).
    pub beta_deg: f64,
    /// Left/right-averaged flapping angle at `f`.
    pub phi: FourierFit,
    /// Averaged wing pitch at `f`.
    pub theta: FourierFit,
    /// Averaged deviation at `psi_harmonic f`.
    pub psi: FourierFit,
    /// Thorax pitch at `f`.
    pub thorax_pitch: FourierFit,
    /// Abdomen relative pitch at `f`.
    pub abdomen_pitch: FourierFit,
    /// Each series refitted with its own frequency (same order as above: phi, theta, psi,
    /// thorax, abdomen); for `psi` the frequency is of its own harmonic base `h f`. This is
    /// documentation (the TOML's `fitted_frequency_hz`): where a single-series fit fails
    /// the entry is the common `h f`.
    pub own_frequency: [f64; 5],
    /// Source description.
    pub source: String,
    /// Fit-quality warnings (see [`MIN_PHI_R_SQUARED`], [`MIN_FLAPPING_AMPLITUDE_DEG`]);
    /// errors instead when the trial was processed with `PipelineOptions::strict`.
    pub warnings: Vec<String>,
}

/// Below this `R^2` the flapping-angle fit, which sets the wingbeat frequency, is flagged.
/// Pure noise fitted with `2 N + 1` free coefficients on `n` samples has an expected `R^2`
/// of about `(2 N + 1) / n` (0.11 for the paper's `N = 5` on 99 frames; 0.016 measured on
/// a large noise trial); the recorded Monarch gives 0.994. 0.5 (half the variance
/// explained by the wingbeat) separates the two with a wide margin on both sides.
pub const MIN_PHI_R_SQUARED: f64 = 0.5;

/// Below this first-harmonic amplitude of `phi` (deg) the wings are taken not to flap and
/// the "wingbeat" frequency to be noise: a Monarch flaps with about 60 deg, a motionless
/// trial gives 0.
pub const MIN_FLAPPING_AMPLITUDE_DEG: f64 = 5.0;

impl KinematicsFit {
    /// The five fits in the order phi, theta, psi, thorax pitch, abdomen pitch.
    pub fn fits(&self) -> [&FourierFit; 5] {
        [
            &self.phi,
            &self.theta,
            &self.psi,
            &self.thorax_pitch,
            &self.abdomen_pitch,
        ]
    }

    fn law(fit: &FourierFit, own: f64) -> AngleLaw {
        AngleLaw::Fourier {
            a0_deg: fit.series.a0,
            an_deg: fit.series.an.clone(),
            bn_deg: fit.series.bn.clone(),
            harmonic: fit.series.multiple.round() as u32,
            fitted_frequency_hz: Some(own),
        }
    }

    /// The fit as the `danaus-kinematics` file description (symmetric wings).
    pub fn to_spec(&self) -> KinematicsSpec {
        let own = self.own_frequency;
        KinematicsSpec {
            frequency_hz: self.frequency,
            stroke_plane_angle_deg: self.beta_deg,
            abdomen_mode: AbdomenMode::Measured,
            description: Some(format!(
                "danaus-mocap fit of {}: orders phi {}, theta {}, psi {} at {} f, thorax {}, abdomen {}; R^2 {:.4}, {:.4}, {:.4}, {:.4}, {:.4}",
                self.source,
                self.phi.series.order(),
                self.theta.series.order(),
                self.psi.series.order(),
                self.psi.series.multiple,
                self.thorax_pitch.series.order(),
                self.abdomen_pitch.series.order(),
                self.phi.r_squared,
                self.theta.r_squared,
                self.psi.r_squared,
                self.thorax_pitch.r_squared,
                self.abdomen_pitch.r_squared,
            )),
            right_wing: WingKinematics {
                phi: Self::law(&self.phi, own[0]),
                theta: Self::law(&self.theta, own[1]),
                psi: Self::law(&self.psi, own[2]),
            },
            left_wing: None,
            thorax_pitch: Self::law(&self.thorax_pitch, own[3]),
            abdomen_pitch: Self::law(&self.abdomen_pitch, own[4]),
        }
    }

    /// The fit as a [`FlightKinematics`] (validated by `danaus-kinematics`).
    ///
    /// # Errors
    /// [`MocapError::Output`] with `danaus-kinematics`' reason if it rejects the fit.
    pub fn to_flight_kinematics(&self) -> Result<FlightKinematics> {
        FlightKinematics::new(self.to_spec()).map_err(|e| MocapError::Output {
            what: "kinematics".into(),
            reason: e.to_string(),
        })
    }

    /// The kinematics TOML that `FlightKinematics::from_toml_str` loads.
    ///
    /// # Errors
    /// As [`KinematicsFit::to_flight_kinematics`].
    pub fn to_toml_string(&self) -> Result<String> {
        Ok(self.to_flight_kinematics()?.to_toml_string())
    }
}

/// Fits the Fourier series of section V.B to a processed trial.
///
/// ```
/// use danaus_mocap::{FitOrders, MarkerSet, PipelineOptions, fit_kinematics, process_trial};
/// use danaus_mocap::synthetic::{SyntheticSpec, generate_trial};
///
/// let trial = generate_trial(&SyntheticSpec::monarch()).unwrap();
/// let out = process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap();
/// let fit = fit_kinematics(&out, &FitOrders::default()).unwrap();
/// assert!(fit.phi.r_squared > 0.999 && fit.warnings.is_empty());
/// ```
///
/// # Errors
/// [`MocapError::InvalidArgument`] for `psi_harmonic` 0 or a harmonic at or above the
/// Nyquist frequency ([`FitOrders::check_nyquist`], before the fit at the lowest admissible
/// frequency and after it at the fitted one), [`MocapError::Fit`] naming the trial for a
/// trial without duration or a failed fit, and, when the trial was processed in strict mode,
/// [`MocapError::Strict`] for a fit below [`MIN_PHI_R_SQUARED`] or
/// [`MIN_FLAPPING_AMPLITUDE_DEG`].
pub fn fit_kinematics(trial: &ProcessedTrial, orders: &FitOrders) -> Result<KinematicsFit> {
    let duration = trial.frames.last().map_or(0.0, |f| f.time);
    orders.validate(trial.rate, duration)?;
    fit_checked(trial, orders).map_err(|e| e.in_source(&trial.source))
}

impl FitOrders {
    /// Each fitted series with its number of harmonics and harmonic multiple `m`: its top
    /// harmonic oscillates at `N m f`.
    fn series(&self) -> [(&'static str, usize, f64); 5] {
        [
            ("phi", self.phi, 1.0),
            ("theta", self.theta, 1.0),
            ("psi_harmonic", self.psi, self.psi_harmonic as f64),
            ("thorax_pitch", self.thorax_pitch, 1.0),
            ("abdomen_pitch", self.abdomen_pitch, 1.0),
        ]
    }

    /// Checks that every harmonic the fit puts in a series lies below the Nyquist
    /// frequency `rate / 2` at the wingbeat frequency `f` (Hz): `N m f < rate / 2`. Above
    /// it the samples cannot tell the harmonic from a lower one (aliasing), and the fitted
    /// coefficients mean nothing.
    ///
    /// # Errors
    /// [`MocapError::InvalidArgument`] naming the series' option (`phi`, ...,
    /// `psi_harmonic`) with the harmonic's frequency and the Nyquist frequency.
    pub fn check_nyquist(&self, rate: f64, f: f64) -> Result<()> {
        let nyquist = rate / 2.0;
        for (name, order, multiple) in self.series() {
            let top = order as f64 * multiple * f;
            if top >= nyquist {
                return Err(MocapError::InvalidArgument {
                    name: name.into(),
                    reason: format!(
                        "harmonic {order} x {multiple} of f = {f:.4} Hz is {top:.4e} Hz, at or above the Nyquist frequency {nyquist} Hz of {rate} Hz data"
                    ),
                });
            }
        }
        Ok(())
    }

    /// Checks the orders for a trial sampled at `rate` (Hz) lasting `duration` (s) before
    /// any fit: `psi_harmonic >= 1`, and [`FitOrders::check_nyquist`] at the lowest
    /// wingbeat frequency the fit searches, `1.5 / duration` (1.5 periods in the record):
    /// an order that fails there fails at every admissible `f`.
    ///
    /// # Errors
    /// [`MocapError::InvalidArgument`] naming the option.
    pub fn validate(&self, rate: f64, duration: f64) -> Result<()> {
        if self.psi_harmonic == 0 {
            return Err(MocapError::InvalidArgument {
                name: "psi_harmonic".into(),
                reason: "must be >= 1".into(),
            });
        }
        if duration > 0.0 {
            self.check_nyquist(rate, 1.5 / duration)?;
        }
        Ok(())
    }
}

fn fit_checked(trial: &ProcessedTrial, orders: &FitOrders) -> Result<KinematicsFit> {
    let t = trial.times();
    let deg = |get: fn(&crate::pipeline::FrameRecord) -> f64| -> Vec<f64> {
        trial.series(get).into_iter().map(f64::to_degrees).collect()
    };
    let phi = deg(|f| f.mean.phi);
    let theta = deg(|f| f.mean.theta);
    let psi = deg(|f| f.mean.psi);
    let theta_b = deg(|f| f.theta_b);
    let theta_a = deg(|f| f.theta_a);
    let duration = t.last().copied().unwrap_or(0.0);
    if duration <= 0.0 {
        return Err(MocapError::Fit {
            source_name: String::new(),
            series: "phi".into(),
            reason: "the trial has no duration".into(),
        });
    }
    // At least 1.5 periods in the record, at most a quarter of the sampling rate.
    let f_min = 1.5 / duration;
    let f_max = trial.rate / 4.0;
    let f0 = periodogram_peak(&t, &phi, f_min, f_max)?;
    let specs = [
        spec("phi", &phi, orders.phi, 1.0),
        spec("theta", &theta, orders.theta, 1.0),
        spec("psi", &psi, orders.psi, orders.psi_harmonic as f64),
        spec("thorax_pitch", &theta_b, orders.thorax_pitch, 1.0),
        spec("abdomen_pitch", &theta_a, orders.abdomen_pitch, 1.0),
    ];
    let (f, _) = fit_common_frequency(&t, &specs[..1], f0)?;
    orders.check_nyquist(trial.rate, f)?;
    let fits = specs
        .iter()
        .map(|s| fit_fixed_frequency(&t, s, f))
        .collect::<Result<Vec<_>>>()?;
    let mut own = [0.0; 5];
    for (o, s) in own.iter_mut().zip(&specs) {
        // A series with no harmonics has no frequency of its own.
        *o = if s.order == 0 {
            f * s.multiple
        } else {
            let single = SeriesSpec {
                multiple: 1.0,
                ..*s
            };
            fit_common_frequency(&t, &[single], f * s.multiple).map_or(f * s.multiple, |r| r.0)
        };
    }
    let mut warnings = Vec::new();
    let phi_fit = &fits[0];
    let amplitude = phi_fit
        .series
        .an
        .first()
        .zip(phi_fit.series.bn.first())
        .map_or(0.0, |(a, b)| a.hypot(*b));
    if amplitude < MIN_FLAPPING_AMPLITUDE_DEG {
        crate::pipeline::warn(
            &mut warnings,
            trial.strict,
            &trial.source,
            format!(
                "phi's wingbeat amplitude is {amplitude:.3} deg (< {MIN_FLAPPING_AMPLITUDE_DEG} deg): the wings hardly flap, f = {f:.3} Hz is not a wingbeat"
            ),
        )?;
    } else if phi_fit.r_squared < MIN_PHI_R_SQUARED {
        crate::pipeline::warn(
            &mut warnings,
            trial.strict,
            &trial.source,
            format!(
                "the phi fit explains R^2 = {:.3} of its variance (< {MIN_PHI_R_SQUARED}): f = {f:.3} Hz is not a clear wingbeat",
                phi_fit.r_squared
            ),
        )?;
    }
    let mut it = fits.into_iter();
    let mut next = || it.next().expect("five fits");
    Ok(KinematicsFit {
        periodogram_frequency: f0,
        frequency: f,
        beta_deg: trial.stroke_plane.beta.to_degrees(),
        phi: next(),
        theta: next(),
        psi: next(),
        thorax_pitch: next(),
        abdomen_pitch: next(),
        own_frequency: own,
        source: trial.source.clone(),
        warnings,
    })
}

fn spec<'a>(name: &'a str, values: &'a [f64], order: usize, multiple: f64) -> SeriesSpec<'a> {
    SeriesSpec {
        name,
        values,
        order,
        multiple,
    }
}
