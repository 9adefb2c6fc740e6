//! The command line's arguments: [`Cli`] and its [`Command`]s (clap derive), with the
//! value parsers that check numbers and names as they are read.

use std::path::PathBuf;

use crate::control::TrimRequest;
use crate::{ModelKind, Result};
use clap::{Parser, Subcommand};

/// Parses `--model`: the kebab-case names of [`ModelKind`] and their aliases
/// (`position`, `thorax`, `63`, `62`, `57`).
fn parse_model(s: &str) -> std::result::Result<ModelKind, danaus_dynamics::kind::UnknownModelKind> {
    s.parse()
}

/// Parses `abdomen-study --model`: the models the abdomen study runs, (63) and (62), by
/// any of their names; the full model (57) is rejected here, so `--help` offers only what
/// runs.
fn parse_abdomen_model(s: &str) -> std::result::Result<ModelKind, String> {
    match parse_model(s) {
        Ok(m) if danaus_analysis::abdomen::DEFAULT_MODELS.contains(&m) => Ok(m),
        Ok(m) => Err(format!(
            "the abdomen study runs prescribed-thorax (63) and prescribed-wings (62), not {m}"
        )),
        Err(e) => Err(e.to_string()),
    }
}

/// Parses a finite number `> 0` (tolerances).
fn parse_positive(s: &str) -> std::result::Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("{v} is not a finite number > 0")),
        Err(e) => Err(format!("not a number: {e}")),
    }
}

/// Parses a finite number `>= 0` (a feedback frequency, a damping ratio).
fn parse_non_negative(s: &str) -> std::result::Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        Ok(v) => Err(format!("{v} is not a finite number >= 0")),
        Err(e) => Err(format!("not a number: {e}")),
    }
}

/// Parses `--thorax-frame`: `authors` or `orthonormal`.
fn parse_thorax_frame(
    s: &str,
) -> std::result::Result<danaus_mocap::ThoraxFrame, danaus_mocap::MocapError> {
    s.parse()
}

/// Parses `--frames A..B` / `A..=B`.
fn parse_frames(s: &str) -> Result<crate::mocap::FrameRange> {
    s.parse()
}

/// Parses `--velocity VX,VY,VZ` (m/s, NED), each finite and within +-10 m/s.
fn parse_velocity(s: &str) -> std::result::Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("`{s}` is not VX,VY,VZ (three numbers in m/s)"));
    }
    let mut v = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        v[k] = match p.trim().parse::<f64>() {
            Ok(x) if x.is_finite() && x.abs() <= TrimRequest::MAX_SPEED_MPS => x,
            _ => {
                return Err(format!(
                    "`{p}` is not a number within +-{} m/s",
                    TrimRequest::MAX_SPEED_MPS
                ));
            }
        };
    }
    Ok(v)
}

/// `--free NAMES`: danaus-control's parameter names, comma-separated.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeList(pub Vec<danaus_control::Parameter>);

/// Parses `--free stroke_amplitude,mean_stroke`.
fn parse_free(s: &str) -> std::result::Result<FreeList, danaus_control::ControlError> {
    s.split(',')
        .map(|n| n.trim().parse())
        .collect::<std::result::Result<Vec<_>, _>>()
        .map(FreeList)
}

/// The factors of `--region-of-attraction` (one value on the command line, so clap does
/// not take the list for repeated occurrences).
#[derive(Debug, Clone, PartialEq)]
pub struct Scales(pub Vec<f64>);

/// `--region-of-attraction`: [`crate::control::robustness::parse_scales`].
fn parse_scales(s: &str) -> std::result::Result<Scales, String> {
    crate::control::robustness::parse_scales(s)
        .map(Scales)
        .map_err(|e| e.to_string())
}

/// Parses a count in `[1, 100000]` (wingbeats, Monte Carlo runs).
fn parse_count(s: &str) -> std::result::Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if (1..=100_000).contains(&n) => Ok(n),
        _ => Err(format!("`{s}` is not a whole number in [1, 100000]")),
    }
}

/// The trim's options, shared by `danaus trim` and `danaus fly`.
#[derive(Debug, Clone, clap::Args)]
pub struct TrimArgs {
    /// The free model: `position` (`prescribed-thorax`, `63`), `thorax`
    /// (`prescribed-wings`, `62`) or `full` (`57`, joints under computed torques).
    /// Default: `trim` the scenario's model, `fly` thorax (62).
    #[arg(long, value_parser = parse_model)]
    pub model: Option<ModelKind>,
    /// `hover` (zero mean velocity) or `forward` (the mean velocity of --velocity).
    #[arg(long, default_value = "forward", value_parser = crate::control::trim::parse_target)]
    pub target: crate::control::Target,
    /// The commanded mean velocity of `--target forward`, VX,VY,VZ in m/s, F_I NED (z
    /// down). Default: the recorded flight's 1.30 m/s forward and 0.38 m/s climb,
    /// i.e. 1.30,0,-0.38.
    #[arg(long, value_name = "VX,VY,VZ", allow_hyphen_values = true, value_parser = parse_velocity)]
    pub velocity: Option<[f64; 3]>,
    /// The free parameters, comma-separated (danaus-control's names, e.g.
    /// stroke_amplitude,mean_stroke,pitch_offset, the forward default; hover adds
    /// stroke_plane,pitch_phase).
    #[arg(long, value_name = "NAMES", value_parser = parse_free)]
    pub free: Option<FreeList>,
    /// What the underdetermined trim minimises: `change` (the parameter change from the
    /// scenario's kinematics) or `power` (the mean aerodynamic power over the wingbeat).
    #[arg(long, default_value = "change", value_parser = crate::control::trim::parse_cost)]
    pub cost: crate::control::Cost,
}

impl TrimArgs {
    /// The request of these flags (no `--model`: the scenario's model, as the request's
    /// default).
    pub fn request(&self) -> TrimRequest {
        TrimRequest {
            model: self.model,
            target: self.target,
            velocity: self.velocity,
            free: self.free.as_ref().map(|f| f.0.clone()),
            cost: self.cost,
        }
    }
}

/// The options of `danaus floquet` ([`crate::analysis::FloquetRequest`] as flags; its
/// defaults are the request's).
#[derive(Debug, Clone, clap::Args)]
pub struct FloquetArgs {
    /// The model: `prescribed-thorax` (alias `position`, `63`) = eq. (63) (3x3, fast),
    /// `prescribed-wings` (`thorax`, `62`) = eq. (62) (9x9, a few seconds) or `full`
    /// (`57`) = eq. (57) driven by the (61) torques of the (62) orbit (27x27, about
    /// 1.5 minutes of CPU with the default joint feedback and convergence run).
    #[arg(long, default_value = crate::analysis::FloquetRequest::DEFAULT_MODEL.name(), value_parser = parse_model)]
    pub model: ModelKind,
    /// Relative tolerance of the integrator, overriding the scenario's `[integrator]`
    /// (default: the scenario's, tightened to at most 1e-10, which Newton needs).
    #[arg(long, requires = "atol", allow_negative_numbers = true, value_parser = parse_positive)]
    pub rtol: Option<f64>,
    /// Absolute tolerance, with `--rtol` (default: the scenario's, at most 1e-12).
    #[arg(long, requires = "rtol", allow_negative_numbers = true, value_parser = parse_positive)]
    pub atol: Option<f64>,
    /// Wingbeats of the forward simulation checking the convergence (0 skips it).
    #[arg(long, default_value_t = crate::analysis::FloquetRequest::DEFAULT_CONVERGENCE_WINGBEATS)]
    pub convergence_wingbeats: usize,
    /// `--model full` only: the natural frequency (Hz) of a PD joint feedback about the
    /// prescribed kinematics, gains `K_i = w^2 J_i`, `C_i = 2 zeta w J_i` (default 120;
    /// 0: open-loop torques, whose orbit is violently unstable, |mu| ~ 2e5, and on which
    /// Newton may not converge).
    #[arg(long, allow_negative_numbers = true, value_parser = parse_non_negative)]
    pub joint_frequency: Option<f64>,
    /// `--model full` only: the damping ratio `zeta` of the joint feedback (default 0.7).
    #[arg(long, allow_negative_numbers = true, value_parser = parse_non_negative)]
    pub joint_damping: Option<f64>,
}

impl FloquetArgs {
    /// The request of these flags.
    pub fn request(&self) -> crate::analysis::FloquetRequest {
        crate::analysis::FloquetRequest {
            model: self.model,
            tolerances: self.rtol.zip(self.atol),
            convergence_wingbeats: self.convergence_wingbeats,
            joint_frequency_hz: self.joint_frequency,
            joint_damping: self.joint_damping,
        }
    }
}

/// The fitting options of `danaus mocap` ([`crate::mocap::MocapOptions`] as flags; its
/// defaults are the options').
#[derive(Debug, Clone, clap::Args)]
pub struct MocapArgs {
    /// A marker-set TOML (danaus-mocap's format: which marker is which; default: the
    /// Monarch's T1, T2, wing and abdomen markers).
    #[arg(long, value_name = "FILE")]
    pub marker_set: Option<PathBuf>,
    /// The thorax frame: `orthonormal` (default; every per-frame attitude a rotation)
    /// or `authors` (the paper's construction, which reproduces its printed stroke
    /// plane; its per-frame thorax matrices are NOT rotations: neither orthogonal nor
    /// of unit columns).
    #[arg(long, default_value = "orthonormal", value_parser = parse_thorax_frame)]
    pub thorax_frame: danaus_mocap::ThoraxFrame,
    /// Only VICON frames A..B (B excluded) or A..=B, in the file's frame numbers.
    #[arg(long, value_name = "A..B", value_parser = parse_frames)]
    pub frames: Option<crate::mocap::FrameRange>,
    /// Fourier harmonics of the flapping angle phi (the paper: 5).
    #[arg(long, default_value_t = danaus_mocap::FitOrders::PAPER.phi)]
    pub phi_order: usize,
    /// Fourier harmonics of the wing pitch theta (the paper: 5).
    #[arg(long, default_value_t = danaus_mocap::FitOrders::PAPER.theta)]
    pub theta_order: usize,
    /// Fourier harmonics of the deviation psi (the paper: 1).
    #[arg(long, default_value_t = danaus_mocap::FitOrders::PAPER.psi)]
    pub psi_order: usize,
    /// The wingbeat harmonic that psi's first harmonic is (the paper: 2).
    #[arg(long, default_value_t = danaus_mocap::FitOrders::PAPER.psi_harmonic)]
    pub psi_harmonic: u32,
    /// Fourier harmonics of the thorax pitch theta_B (the paper: 1).
    #[arg(long, default_value_t = danaus_mocap::FitOrders::PAPER.thorax_pitch)]
    pub thorax_pitch_order: usize,
    /// Fourier harmonics of the abdomen's relative pitch theta_A (the paper: 1).
    #[arg(long, default_value_t = danaus_mocap::FitOrders::PAPER.abdomen_pitch)]
    pub abdomen_pitch_order: usize,
}

impl MocapArgs {
    /// The options of these flags, `strict` the global `--strict`.
    ///
    /// # Errors
    /// A marker-set file that cannot be read or parsed, naming the file.
    pub fn options(&self, strict: bool) -> crate::Result<crate::mocap::MocapOptions> {
        Ok(crate::mocap::MocapOptions {
            marker_set: match &self.marker_set {
                Some(p) => crate::mocap::load_marker_set(p)?,
                None => danaus_mocap::MarkerSet::monarch(),
            },
            thorax_frame: self.thorax_frame,
            orders: danaus_mocap::FitOrders {
                phi: self.phi_order,
                theta: self.theta_order,
                psi: self.psi_order,
                psi_harmonic: self.psi_harmonic,
                thorax_pitch: self.thorax_pitch_order,
                abdomen_pitch: self.abdomen_pitch_order,
            },
            frames: self.frames,
            strict,
        })
    }
}

/// The options of `danaus fly` (boxed in [`Command::Fly`]: the largest command).
#[derive(Debug, Clone, clap::Args)]
pub struct FlyArgs {
    /// A scenario TOML file (default: the embedded Monarch).
    pub scenario: Option<PathBuf>,
    /// The trim flown about.
    #[command(flatten)]
    pub trim: TrimArgs,
    /// `lqr` (per-wingbeat LQR on six kinematic parameters) or `none` (the trimmed
    /// parameters every wingbeat).
    #[arg(long, default_value = "lqr", value_parser = crate::control::design::parse_controller)]
    pub controller: crate::control::ControllerKind,
    /// Wingbeats to fly.
    #[arg(long, default_value_t = crate::control::FlyRequest::DEFAULT_WINGBEATS, value_parser = parse_count)]
    pub wingbeats: usize,
    /// The start perturbation from the trim, KEY=VALUE,...: vx, vy, vz (m/s, F_I),
    /// p, q, r (deg/s, body rates), roll, pitch, yaw (deg, R = R* exp(eta) about the
    /// body axes); `none`. With --monte-carlo: the amplitude of each key.
    #[arg(long, default_value = crate::control::perturb::DEFAULT_PERTURBATION, allow_hyphen_values = true)]
    pub perturb: crate::control::Perturbation,
    /// A gust: step:AXIS:SPEED@T (SPEED m/s along x, y or z from T s on) or
    /// sine:AXIS:AMP:FREQ (m/s, Hz); held constant over each wingbeat.
    #[arg(long, allow_hyphen_values = true)]
    pub gust: Option<crate::control::Gust>,
    /// What the law measures of the air: `ground` (nothing) or `airspeed`.
    #[arg(long, default_value = "ground", value_parser = crate::control::fly::parse_wind_sensing)]
    pub wind_sensing: danaus_control::WindSensing,
    /// Success: RMS velocity error over the last ten wingbeats below this (m/s).
    #[arg(long, default_value_t = crate::control::FlyRequest::DEFAULT_SUCCESS_VELOCITY_MPS, value_parser = parse_positive)]
    pub success_velocity: f64,
    /// Success also needs the RMS attitude error over the last ten wingbeats below this
    /// (deg).
    #[arg(long, default_value_t = crate::control::FlyRequest::DEFAULT_SUCCESS_ATTITUDE_DEG, value_parser = parse_positive)]
    pub success_attitude: f64,
    /// And the RMS body-rate error over the last ten wingbeats below this (rad/s).
    #[arg(long, default_value_t = crate::control::FlyRequest::DEFAULT_SUCCESS_RATE_RADPS, value_parser = parse_positive)]
    pub success_rate: f64,
    /// Fly a perturbed insect, the law designed on the nominal one, KEY=VALUE,...: mass,
    /// inertia, wing_area, aero (factors in [0.25, 4]), wind_x, wind_y, wind_z (m/s, F_I NED, met
    /// in flight only); `none`. Default: the scenario's [control.robustness] (nominal).
    #[arg(long, allow_hyphen_values = true)]
    pub mismatch: Option<crate::control::Mismatch>,
    /// How the parameters change at each wingbeat start: `jump` (at once, the default)
    /// or `blend` (a quintic blend over the scenario's [control.update] fraction of the
    /// wingbeat, default 0.25: wing angles and rates continuous; the LQR is designed on
    /// the blended map). Default: the scenario's [control.update] mode.
    #[arg(long, value_name = "MODE", value_parser = crate::scenario::control::parse_update_mode)]
    pub update: Option<danaus_control::UpdateMode>,
    /// Fly on the estimate of a Kalman filter fed by the scenario's [control.estimation]
    /// sensors (noise, bias, seed) instead of the true state.
    #[arg(long)]
    pub estimate: bool,
    /// The sensors' delay in wingbeats, fractional allowed, in [0, 64] (needs
    /// --estimate). Default: the scenario's [control.estimation] delay_wingbeats (0).
    #[arg(long, value_name = "WINGBEATS", allow_hyphen_values = true, value_parser = crate::scenario::control::parse_delay)]
    pub delay: Option<f64>,
    /// Fly this many runs from random starts within the --perturb amplitudes and write
    /// monte_carlo.csv / .json instead of one flight.
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub monte_carlo: Option<usize>,
    /// With --monte-carlo: only the runs r with r mod N == I (merge with fly-merge).
    #[arg(long, value_name = "I/N", requires = "monte_carlo")]
    pub shard: Option<String>,
    /// With --monte-carlo N: the region of attraction, N runs at each of these factors on
    /// the --perturb amplitudes (e.g. 0.25,0.5,1,2,4); writes region_of_attraction.csv /
    /// .json (success rate with a 95 % Wilson interval per factor) and its figure; with
    /// --shard I/N only that shard's runs (merge with fly-merge).
    #[arg(long, value_name = "SCALES", requires = "monte_carlo", value_parser = parse_scales)]
    pub region_of_attraction: Option<Scales>,
    /// Fly a command profile (TOML: the trim family's grid, the outer loop, `[[segment]]`s
    /// of commanded velocity and `[[waypoint]]`s) on (62) with the scheduled LQR; writes
    /// command.json (the tracking error per leg) and command.csv (per wingbeat).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["monte_carlo", "gust", "estimate", "delay", "update", "mismatch"])]
    pub command: Option<PathBuf>,
    /// Output directory (created if missing).
    #[arg(short, long, default_value = "out/fly")]
    pub out: PathBuf,
    /// Skip the figures.
    #[arg(long)]
    pub no_figures: bool,
}

/// Flight dynamics of flapping-wing flyers (the Monarch butterfly).
#[derive(Debug, Parser)]
#[command(name = "danaus", version, about, long_about = None)]
pub struct Cli {
    /// Print nothing but errors; no progress bars.
    #[arg(short, long, global = true)]
    pub quiet: bool,
    /// Turn every warning (a trial's data quality, a fit's quality, a scenario outside the
    /// quasi-steady model's validity range, a figure not drawn) into an error, exit code 1.
    #[arg(long, global = true)]
    pub strict: bool,
    /// Write into an output directory that holds other content (a run of another command,
    /// files a user added, a directory that is not a Danaus run): the run's files replace
    /// theirs of the same name, files an earlier Danaus manifest there listed are removed,
    /// nothing else is touched. For the single-file outputs (`sweep-merge --out`,
    /// `synthetic-trial`): replace an existing file. A symbolic link is never followed.
    #[arg(long, global = true)]
    pub force: bool,
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a scenario (default: the embedded Monarch, paper Fig. 12) and write the
    /// trajectory CSV, an MCAP file for Foxglove and figures into DIR.
    Simulate {
        /// A scenario TOML file (default: the embedded `monarch_paper_x.toml`).
        scenario: Option<PathBuf>,
        /// Output directory (created if missing).
        #[arg(short, long, default_value = "out/simulate")]
        out: PathBuf,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
        /// Print the run's summary as JSON on stdout (nothing else goes to stdout).
        #[arg(long)]
        json: bool,
    },
    /// Process a VICON motion-capture trial (paper section V.B): writes the per-frame
    /// table, the fitted kinematics TOML and figures into DIR.
    Mocap {
        /// The trial: a VICON Nexus "Trajectories" export as CSV or XLSX, or a C3D file
        /// (the format is read from the content).
        trial: PathBuf,
        /// Output directory (created if missing).
        #[arg(short, long, default_value = "out/mocap")]
        out: PathBuf,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
        #[command(flatten)]
        /// The fitting options.
        fit: MocapArgs,
        /// Print the trial's summary as JSON on stdout (nothing else goes to stdout).
        #[arg(long)]
        json: bool,
    },
    /// Write the synthetic stand-in for trial 196 (danaus-mocap's marker generator driven by
    /// the authors' kinematics) as a VICON CSV.
    SyntheticTrial {
        /// Output file (an existing file is kept unless the global `--force`).
        #[arg(default_value = "out/synthetic-trial/monarch_synthetic.csv")]
        out: PathBuf,
    },
    /// Print the insect's derived parameters beside the paper's Table 1.
    Morphology {
        /// A morphology TOML file (default: the embedded Monarch).
        file: Option<PathBuf>,
    },
    /// Floquet analysis of the periodic orbit of the stroke-to-stroke Poincare map: writes
    /// floquet.md, floquet.json and figures of the multipliers and the convergence.
    Floquet {
        /// A scenario TOML file (default: the embedded Monarch); its insect, kinematics,
        /// `[dynamics]`, `[integrator]` and `[initial]` are used.
        scenario: Option<PathBuf>,
        /// The analysis.
        #[command(flatten)]
        request: FloquetArgs,
        /// Output directory (created if missing).
        #[arg(short, long, default_value = "out/floquet")]
        out: PathBuf,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
        /// Print the Floquet report (floquet.json) on stdout (nothing else goes to stdout).
        #[arg(long)]
        json: bool,
    },
    /// The abdomen study of paper Fig. 13: measured / fixed / opposite abdomen undulation
    /// for the models (63) and (62); writes abdomen_study.md, .csv and figures.
    AbdomenStudy {
        /// A scenario TOML file (default: the embedded Monarch).
        scenario: Option<PathBuf>,
        /// Output directory (created if missing).
        #[arg(short, long, default_value = "out/abdomen-study")]
        out: PathBuf,
        /// Wingbeats simulated per case (the paper: 50).
        #[arg(long, default_value_t = 50)]
        wingbeats: usize,
        /// Only this model (`prescribed-thorax`/`position`/`63` or
        /// `prescribed-wings`/`thorax`/`62`; default: both; the full model (57) is not
        /// studied). The scenario's `[dynamics]`, `[integrator]` and `[initial]` are used.
        #[arg(long, value_parser = parse_abdomen_model)]
        model: Option<ModelKind>,
        /// Run the free-thorax model (62) open loop, as the paper does. Its orbit is
        /// unstable (it tumbles within a few wingbeats), so by default (62) is flown closed
        /// loop instead: each abdomen mode trimmed for the recorded forward flight and held
        /// by the per-wingbeat LQR (danaus-control), written to
        /// abdomen_study_closed_loop.json and .md. (63) always runs open loop.
        #[arg(long)]
        open_loop: bool,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
        /// Print the study's report as JSON on stdout (nothing else goes to stdout).
        #[arg(long)]
        json: bool,
    },
    /// Run a parameter sweep (grid or Latin hypercube) from a sweep TOML file, or one
    /// shard of it; writes sweep.csv (sweep-shard-I-of-N.csv) and, for a 2-D grid, a heat
    /// map of the first output.
    Sweep {
        /// The sweep TOML file.
        spec: PathBuf,
        /// Run only the points k with k mod N == I.
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// A scenario whose insect, kinematics and dynamics options the sweep modifies
        /// (default: the embedded Monarch).
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Output directory (created if missing).
        #[arg(short, long, default_value = "out/sweep")]
        out: PathBuf,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
    },
    /// Tethered loads: hold the body at the scenario's `[initial]` velocity and attitude,
    /// run the prescribed wingbeat and write the cycle means of the aerodynamic force,
    /// moment and power (loads.json), the time series (loads.csv) and figures into DIR.
    Loads {
        /// A scenario TOML file (default: the embedded Monarch).
        scenario: Option<PathBuf>,
        /// Print the JSON summary on stdout (instead of the text summary).
        #[arg(long)]
        json: bool,
        /// Wingbeats run; the means are over the last.
        #[arg(long, default_value_t = crate::loads::LoadsOptions::DEFAULT_WINGBEATS)]
        wingbeats: usize,
        /// Report in the units R = f = rho = 1 (reference length, wingbeat frequency, air
        /// density).
        #[arg(long)]
        nondimensional: bool,
        /// Run this aerodynamic profile (paper, as-run, extended) instead of the scenario's;
        /// the scenario's explicit [dynamics.aero] keys still apply over it.
        #[arg(long)]
        profile: Option<String>,
        /// Output directory (created if missing).
        #[arg(short, long, default_value = "out/loads")]
        out: PathBuf,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
    },
    /// Trim a free model (63), (62) or (57) for hover or forward flight (danaus-control): writes
    /// trim.json, the trimmed kinematics.toml and trimmed.toml, a scenario that flies the
    /// trim open loop for one wingbeat (`danaus simulate trimmed.toml`).
    Trim {
        /// A scenario TOML file (default: the embedded Monarch); its insect, kinematics,
        /// `[dynamics]` and `[initial]` velocity (the first guess) are used.
        scenario: Option<PathBuf>,
        /// The trim.
        #[command(flatten)]
        trim: TrimArgs,
        /// Output directory (created if missing).
        #[arg(short, long, default_value = "out/trim")]
        out: PathBuf,
    },
    /// Identify the coefficient scales (and start state) of model (63) from a recorded
    /// trial: writes identify.json and identified.toml, a scenario flying the calibrated
    /// model. Exit status 1 (outputs written) when the fit does not converge.
    Identify(super::identify::IdentifyArgs),
    /// Fly model (62) or (57) closed loop: trim, linearise, design the LQR, fly from a perturbed
    /// start; writes trajectory.csv, trajectory.mcap, wingbeats.csv, closed_loop.json,
    /// trim.json and figures. Exit status 1 (outputs written) when the flight fails.
    Fly(Box<FlyArgs>),
    /// Merge the Monte Carlo shards of `danaus fly --monte-carlo N --shard I/N` (their
    /// output directories) into the result of the whole Monte Carlo (monte_carlo.csv and
    /// .json byte for byte the unsharded run's, and its figure).
    FlyMerge {
        /// The shards' output directories.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output directory.
        #[arg(short, long, default_value = "out/fly-merged")]
        out: PathBuf,
        /// Skip the figure.
        #[arg(long)]
        no_figures: bool,
    },
    /// Print a shell completion script for danaus on stdout (e.g.
    /// `danaus completions bash > ~/.local/share/bash-completion/completions/danaus`).
    Completions {
        /// The shell: bash, zsh, fish, elvish or powershell.
        shell: clap_complete::Shell,
    },
    /// Merge shard CSVs of `danaus sweep --shard` into the CSV of the whole sweep (byte
    /// for byte the unsharded run's).
    SweepMerge {
        /// The shard CSV files.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// The merged CSV file (an existing file is kept unless the global `--force`).
        #[arg(short, long)]
        out: PathBuf,
    },
}

/// The default joint-feedback frequency of `floquet --model full` (Hz), the joint driver's
/// ([`danaus_dynamics::JointGains::DEFAULT_FREQUENCY_HZ`]).
pub const DEFAULT_JOINT_FREQUENCY_HZ: f64 = crate::analysis::DEFAULT_JOINT_FREQUENCY_HZ;
