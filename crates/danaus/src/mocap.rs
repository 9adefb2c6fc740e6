//! Motion capture: read a trial (VICON CSV, XLSX or C3D), run danaus-mocap's section V.B pipeline, and fit
//! the prescribed kinematics the simulations use.

use std::path::Path;

use danaus_kinematics::FlightKinematics;
use danaus_mocap::kinematics_fit::{FitOrders, KinematicsFit, fit_kinematics};
use danaus_mocap::pipeline::{PipelineOptions, ProcessedTrial, process_trial};
use danaus_mocap::synthetic::{SyntheticSpec, generate_trial};
use danaus_mocap::{MarkerSet, ThoraxFrame, Trial, read_trial};
use danaus_morphology::Insect;

use crate::error::{Error, Result};

/// A processed trial and the kinematics fitted to it.
#[derive(Debug, Clone)]
pub struct MocapFit {
    /// Per-frame attitudes, angles, velocity, acceleration and measured force.
    pub processed: ProcessedTrial,
    /// The Fourier fits (degrees) with their frequencies and goodness of fit.
    pub fit: KinematicsFit,
    /// The fits as prescribed kinematics (paper section V.B).
    pub kinematics: FlightKinematics,
}

/// How `danaus mocap` reads, cuts, processes and fits a trial; the default is the paper's
/// processing (Monarch marker set, orthonormal thorax frame, the paper's Fourier orders,
/// every frame, warnings collected).
#[derive(Debug, Clone, PartialEq)]
pub struct MocapOptions {
    /// Which marker plays which role (danaus-mocap's marker-set TOML).
    pub marker_set: MarkerSet,
    /// The thorax frame of the processing (`ThoraxFrame::Authors` reproduces the paper's
    /// printed stroke plane; its per-frame matrices are not rotations).
    pub thorax_frame: ThoraxFrame,
    /// The Fourier orders of the fits (paper section V.B: 5, 5, 1, 1, 1).
    pub orders: FitOrders,
    /// Only these VICON frame numbers (as in the file), if given.
    pub frames: Option<FrameRange>,
    /// Turn every warning of the reader, the pipeline and the fit into an error.
    pub strict: bool,
}

impl Default for MocapOptions {
    fn default() -> Self {
        Self {
            marker_set: MarkerSet::monarch(),
            thorax_frame: ThoraxFrame::default(),
            orders: FitOrders::default(),
            frames: None,
            strict: false,
        }
    }
}

/// A range of VICON frame numbers, `first..=last` (both in the file's numbering).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameRange {
    /// The first frame kept.
    pub first: i64,
    /// The last frame kept.
    pub last: i64,
}

impl std::str::FromStr for FrameRange {
    type Err = Error;

    /// Parses `A..B` (frames A to B-1, as a Rust range) or `A..=B` (A to B).
    fn from_str(s: &str) -> Result<Self> {
        let bad = |why: &str| {
            Error::Invalid(format!("frame range {s:?}: {why} (expected A..B or A..=B)"))
        };
        let (a, b, inclusive) = if let Some((a, b)) = s.split_once("..=") {
            (a, b, true)
        } else if let Some((a, b)) = s.split_once("..") {
            (a, b, false)
        } else {
            return Err(bad("no `..`"));
        };
        let first: i64 = a.trim().parse().map_err(|_| bad("A is not an integer"))?;
        let end: i64 = b.trim().parse().map_err(|_| bad("B is not an integer"))?;
        let last = if inclusive {
            Some(end)
        } else {
            end.checked_sub(1)
        };
        match last {
            Some(last) if last >= first => Ok(Self { first, last }),
            _ => Err(bad("the range is empty")),
        }
    }
}

/// The frames of `trial` in `range` (VICON frame numbers), as a trial of their own.
///
/// # Errors
/// [`Error::Invalid`] naming the trial and its frames when the range is not inside them.
pub fn cut_trial(trial: &Trial, range: FrameRange) -> Result<Trial> {
    let n = trial.n_frames() as i64;
    let (lo, hi) = (trial.first_frame, trial.first_frame + n - 1);
    if n == 0 || range.first < lo || range.last > hi {
        return Err(Error::Invalid(format!(
            "{}: --frames {}..={} is not inside the trial's frames {lo}..={hi}",
            trial.source, range.first, range.last
        )));
    }
    let (a, b) = ((range.first - lo) as usize, (range.last - lo) as usize + 1);
    let positions = trial.positions.iter().map(|m| m[a..b].to_vec()).collect();
    let mut cut = Trial::new(
        trial.source.clone(),
        trial.rate,
        range.first,
        trial.markers.clone(),
        positions,
    )?;
    cut.subject.clone_from(&trial.subject);
    cut.warnings.clone_from(&trial.warnings);
    Ok(cut)
}

/// Reads the marker-set TOML at `path`.
///
/// # Errors
/// [`Error::Read`] if it cannot be read, [`Error::InFile`] naming it when danaus-mocap
/// rejects its content.
pub fn load_marker_set(path: &Path) -> Result<MarkerSet> {
    let text = crate::files::read_text(path, crate::files::MAX_TOML_BYTES)?;
    MarkerSet::from_toml_str(&text).map_err(|e| Error::in_file(path, e.into()))
}

/// Reads the trial at `path` (CSV, XLSX or C3D, by content), processes it (measured force
/// with the Monarch's total mass) and fits the kinematics with the paper's Fourier orders.
///
/// # Errors
/// As [`fit_trial_with`].
pub fn fit_trial(path: &Path) -> Result<MocapFit> {
    fit_trial_for(path, &Insect::monarch())
}

/// [`fit_trial`] with the measured force `m x_ddot - m g e3` computed for `insect`.
///
/// ```
/// use danaus::mocap::fit_trial_for;
/// use danaus::morphology::Insect;
/// // The synthetic trial the project ships: the authors' kinematics through the marker
/// // generator at 10.2247 Hz, with 0.2 mm marker noise.
/// let fit = fit_trial_for("../../data/trials/monarch_synthetic.csv".as_ref(), &Insect::monarch())?;
/// assert!((fit.kinematics.frequency() - 10.2247).abs() < 0.05);
/// # Ok::<(), danaus::Error>(())
/// ```
///
/// # Errors
/// As [`fit_trial_with`].
pub fn fit_trial_for(path: &Path, insect: &Insect) -> Result<MocapFit> {
    fit_trial_with(path, insect, &MocapOptions::default())
}

/// Reads the trial at `path` with `danaus_mocap::read_trial` (the format from the content),
/// keeps `options.frames`, runs the section V.B pipeline with `options` and fits the
/// kinematics. The warnings are in `processed.warnings` and `fit.warnings`; under
/// `options.strict` the first one is an error instead.
///
/// # Errors
/// The reader's, the pipeline's and the fit's errors ([`Error::Mocap`]), a frame range
/// outside the trial ([`Error::Invalid`]).
pub fn fit_trial_with(path: &Path, insect: &Insect, options: &MocapOptions) -> Result<MocapFit> {
    let mut trial = read_trial(path)?;
    if let Some(range) = options.frames {
        trial = cut_trial(&trial, range)?;
    }
    let pipeline = PipelineOptions {
        total_mass: Some(insect.mass_model().total_mass()),
        gravity: insect.gravity,
        thorax_frame: options.thorax_frame,
        strict: options.strict,
        ..PipelineOptions::default()
    };
    let processed = process_trial(&trial, &options.marker_set, &pipeline)?;
    let fit = fit_kinematics(&processed, &options.orders)?;
    let kinematics = fit.to_flight_kinematics()?;
    Ok(MocapFit {
        processed,
        fit,
        kinematics,
    })
}

impl MocapFit {
    /// Every warning of the reader, the pipeline and the fit, in that order.
    pub fn warnings(&self) -> impl Iterator<Item = &str> {
        self.processed
            .warnings
            .iter()
            .chain(&self.fit.warnings)
            .map(String::as_str)
    }
}

/// The summary of a processed trial that `danaus mocap --json` prints: the stroke plane,
/// the fitted frequency and the goodness of each Fourier fit (section V.B).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MocapSummary {
    /// The trial file.
    pub trial: String,
    /// Frames processed.
    pub frames: usize,
    /// Frame rate (Hz).
    pub rate_hz: f64,
    /// Duration from the first to the last frame (s).
    pub duration_s: f64,
    /// Stroke-plane angle `beta` after the yaw correction (deg).
    pub beta_deg: f64,
    /// Yaw offset of the stroke-plane normal (deg).
    pub stroke_yaw_offset_deg: f64,
    /// Fitted wingbeat frequency `f` (Hz).
    pub frequency_hz: f64,
    /// Per fitted angle (`phi`, `theta`, `psi`, `thorax_pitch`, `abdomen_pitch`): RMS
    /// residual (deg) and `R^2`.
    pub fits: Vec<FitQuality>,
    /// Every warning of the reader, the pipeline and the fit.
    pub warnings: Vec<String>,
}

/// The quality of one Fourier fit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FitQuality {
    /// The angle.
    pub angle: String,
    /// RMS residual (deg).
    pub rms_residual_deg: f64,
    /// Coefficient of determination.
    pub r_squared: f64,
}

impl MocapSummary {
    /// The summary of `fit`, read from `trial`.
    pub fn new(trial: &Path, fit: &MocapFit) -> Self {
        let f = &fit.processed.frames;
        let k = &fit.fit;
        MocapSummary {
            trial: trial.display().to_string(),
            frames: f.len(),
            rate_hz: fit.processed.rate,
            duration_s: match (f.first(), f.last()) {
                (Some(a), Some(b)) => b.time - a.time,
                _ => 0.0,
            },
            beta_deg: fit.processed.stroke_plane.beta.to_degrees(),
            stroke_yaw_offset_deg: fit.processed.stroke_plane.yaw_offset.to_degrees(),
            frequency_hz: k.frequency,
            fits: [
                ("phi", &k.phi),
                ("theta", &k.theta),
                ("psi", &k.psi),
                ("thorax_pitch", &k.thorax_pitch),
                ("abdomen_pitch", &k.abdomen_pitch),
            ]
            .into_iter()
            .map(|(angle, q)| FitQuality {
                angle: angle.to_string(),
                rms_residual_deg: q.rms_residual,
                r_squared: q.r_squared,
            })
            .collect(),
            warnings: fit.warnings().map(str::to_string).collect(),
        }
    }
}

/// The synthetic stand-in for trial 196 that the project ships in `data/trials/`: the
/// authors' kinematics through danaus-mocap's marker generator (200 Hz, 99 frames, yaw
/// offset -7.77 deg, 1 m/s forward, 0.3 m/s climb), with 0.2 mm marker noise.
pub fn synthetic_trial_csv() -> Result<String> {
    let spec = SyntheticSpec {
        noise: 2e-4,
        ..SyntheticSpec::monarch()
    };
    let trial = generate_trial(&spec)?;
    Ok(danaus_mocap::write_vicon_csv(&trial))
}

/// The name of a trial for titles: the file stem of `source` (`monarch_trial_196` for
/// `../data/monarch_trial_196.csv`), or `source` itself when it has none.
pub fn trial_name(source: &str) -> String {
    Path::new(source)
        .file_stem()
        .map_or_else(|| source.to_string(), |s| s.to_string_lossy().into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trial_names_are_file_stems() {
        assert_eq!(
            trial_name("../shared/data/monarch_trial_196.csv"),
            "monarch_trial_196"
        );
        assert_eq!(trial_name("t.c3d"), "t");
        assert_eq!(trial_name(""), "");
    }

    /// `A..B` excludes B, `A..=B` includes it; empty and malformed ranges are errors.
    #[test]
    fn frame_ranges_parse_like_rust_ranges() {
        let r = |s: &str| s.parse::<FrameRange>();
        assert_eq!(
            r("48..60").unwrap(),
            FrameRange {
                first: 48,
                last: 59
            }
        );
        assert_eq!(
            r("48..=60").unwrap(),
            FrameRange {
                first: 48,
                last: 60
            }
        );
        assert_eq!(r(" -3 .. 2").unwrap(), FrameRange { first: -3, last: 1 });
        for bad in [
            "60..60",
            "61..=60",
            "1..x",
            "..5",
            "5",
            "1..-9223372036854775808",
        ] {
            assert!(r(bad).is_err(), "{bad}");
        }
    }

    /// A cut keeps the frames it names, with their numbers.
    #[test]
    fn a_cut_trial_keeps_its_frame_numbers() {
        let t = danaus_mocap::synthetic::generate_trial(&SyntheticSpec::monarch()).unwrap();
        let cut = cut_trial(
            &t,
            FrameRange {
                first: 50,
                last: 59,
            },
        )
        .unwrap();
        assert_eq!((cut.first_frame, cut.n_frames()), (50, 10));
        assert_eq!(cut.positions[0][0], t.positions[0][2]);
        assert!(
            cut_trial(
                &t,
                FrameRange {
                    first: 47,
                    last: 59
                }
            )
            .is_err()
        );
        assert!(
            cut_trial(
                &t,
                FrameRange {
                    first: 140,
                    last: 147
                }
            )
            .is_err()
        );
    }
}
