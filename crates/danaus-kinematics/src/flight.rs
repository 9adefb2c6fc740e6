//! [`FlightKinematics`]: the compiled, allocation-free evaluation of a
//! [`KinematicsSpec`]: wing attitudes (eqs. 3-8), thorax and abdomen pitch (eq. 9, 1).

use std::path::Path;

use danaus_lie::so3::Axis;
use danaus_lie::{Mat3, Vec3, WingAngles, WingSide, so3, wing};
use serde::{Deserialize, Serialize};

use crate::{AbdomenMode, AngleLaw, AngleSample, CompiledLaw, KinematicsError, KinematicsSpec};

/// The paper's Monarch kinematics (the authors' published fits), embedded at compile time from
/// `data/kinematics/monarch_paper.toml` through the crate-local symlink, so the crate
/// packages on its own.
const MONARCH_PAPER_TOML: &str = include_str!("../monarch_paper.toml");
/// The same with the thorax pitch the authors' simulations use (the paper as run),
/// `data/kinematics/monarch_paper_asrun.toml`.
const MONARCH_PAPER_AS_RUN_TOML: &str = include_str!("../monarch_paper_asrun.toml");

/// A prescribed rotation and its rates at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeMotion {
    /// `Q_i` (relative to the thorax, `F_i -> F_B`) or `R` (thorax, `F_B -> F_I`).
    pub attitude: Mat3,
    /// `Omega_i`, resolved in the moving frame: `Q_i_dot = Q_i hat(Omega_i)`
    /// (eqs. 4, 7, 9; 1).
    pub angular_velocity: Vec3,
    /// `d/dt Omega_i`.
    pub angular_acceleration: Vec3,
}

/// Selects one prescribed angle for [`FlightKinematics::angle`] and the modifiers.
///
/// `Phi`, `Theta` and `Psi` mean the angle of both wings (modifiers apply to both; reading
/// returns the right wing's); the `Right*`/`Left*` variants one wing only (modifying one
/// wing of symmetric kinematics makes them asymmetric).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Angle {
    /// Flapping angle `phi` of both wings.
    Phi,
    /// Pitch angle `theta` of both wings.
    Theta,
    /// Deviation angle `psi` of both wings.
    Psi,
    /// `phi_R`.
    RightPhi,
    /// `theta_R`.
    RightTheta,
    /// `psi_R`.
    RightPsi,
    /// `phi_L`.
    LeftPhi,
    /// `theta_L`.
    LeftTheta,
    /// `psi_L`.
    LeftPsi,
    /// Thorax pitch `theta_B`.
    ThoraxPitch,
    /// Abdomen pitch relative to the thorax `theta_A` (as applied, after the
    /// [`AbdomenMode`]).
    AbdomenPitch,
}

impl Angle {
    /// Every selector, in declaration order.
    pub const ALL: [Angle; 11] = [
        Angle::Phi,
        Angle::Theta,
        Angle::Psi,
        Angle::RightPhi,
        Angle::RightTheta,
        Angle::RightPsi,
        Angle::LeftPhi,
        Angle::LeftTheta,
        Angle::LeftPsi,
        Angle::ThoraxPitch,
        Angle::AbdomenPitch,
    ];

    /// The selector's name as accepted by [`str::parse`]: `phi`, `theta`, `psi`,
    /// `right.phi`, ..., `left.psi`, `thorax_pitch`, `abdomen_pitch`.
    pub fn name(self) -> &'static str {
        match self {
            Angle::Phi => "phi",
            Angle::Theta => "theta",
            Angle::Psi => "psi",
            Angle::RightPhi => "right.phi",
            Angle::RightTheta => "right.theta",
            Angle::RightPsi => "right.psi",
            Angle::LeftPhi => "left.phi",
            Angle::LeftTheta => "left.theta",
            Angle::LeftPsi => "left.psi",
            Angle::ThoraxPitch => "thorax_pitch",
            Angle::AbdomenPitch => "abdomen_pitch",
        }
    }
}

impl std::fmt::Display for Angle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Angle {
    type Err = KinematicsError;
    /// Parses the names of [`Angle::name`] (for command lines and sweep files).
    fn from_str(s: &str) -> Result<Self, KinematicsError> {
        Angle::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| KinematicsError::UnknownName {
                what: "angle",
                name: s.to_string(),
                expected: "phi, theta, psi, right.phi, right.theta, right.psi, left.phi, \
                           left.theta, left.psi, thorax_pitch, abdomen_pitch",
            })
    }
}

/// All prescribed angle laws of a flight, compiled for evaluation.
///
/// Built from a [`KinematicsSpec`] (the TOML description, see the [`crate::spec`] module
/// for the format), validated once; every evaluation afterwards is allocation-free.
/// Serialises as its spec.
///
/// ```
/// use danaus_kinematics::{Angle, FlightKinematics};
/// let k = FlightKinematics::monarch_paper();
/// let t = 0.25 * k.period();
/// // The right wing attitude Q_R(t) of eq. (3), a rotation, and the angle phi whose exact
/// // rate matches a central difference.
/// let q_r = k.right_wing(t);
/// assert!((q_r.attitude.transpose() * q_r.attitude - danaus_kinematics::Mat3::identity()).norm() < 1e-14);
/// let phi = k.angle(Angle::RightPhi, t);
/// let h = 1e-6;
/// let fd = (k.angle(Angle::RightPhi, t + h).value - k.angle(Angle::RightPhi, t - h).value) / (2.0 * h);
/// assert!((phi.rate - fd).abs() < 1e-5 * phi.rate.abs().max(1.0));
/// # Ok::<(), danaus_kinematics::KinematicsError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "KinematicsSpec", into = "KinematicsSpec")]
pub struct FlightKinematics {
    spec: KinematicsSpec,
    frequency: f64,
    beta: f64,
    right: [CompiledLaw; 3],
    left: [CompiledLaw; 3],
    thorax: CompiledLaw,
    abdomen: CompiledLaw,
}

impl TryFrom<KinematicsSpec> for FlightKinematics {
    type Error = KinematicsError;
    fn try_from(spec: KinematicsSpec) -> Result<Self, KinematicsError> {
        FlightKinematics::new(spec)
    }
}

impl From<FlightKinematics> for KinematicsSpec {
    fn from(k: FlightKinematics) -> KinematicsSpec {
        k.spec
    }
}

fn compile_wing(w: &crate::WingKinematics, f: f64) -> [CompiledLaw; 3] {
    [w.phi.compile(f), w.theta.compile(f), w.psi.compile(f)]
}

fn effective_abdomen(spec: &KinematicsSpec) -> AngleLaw {
    match spec.abdomen_mode {
        AbdomenMode::Measured => spec.abdomen_pitch.clone(),
        AbdomenMode::Fixed => spec.abdomen_pitch.fixed_at_mean(),
        AbdomenMode::Opposite => spec.abdomen_pitch.opposite(),
    }
}

fn check_finite(field: &str, value: f64) -> Result<(), KinematicsError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(KinematicsError::NonFinite {
            field: field.into(),
            value,
        })
    }
}

impl FlightKinematics {
    /// Validates `spec` and compiles every law at its common frequency.
    ///
    /// # Errors
    /// The first bad field of [`KinematicsSpec::validate`].
    pub fn new(spec: KinematicsSpec) -> Result<Self, KinematicsError> {
        spec.validate()?;
        let f = spec.frequency_hz;
        Ok(Self {
            frequency: f,
            beta: spec.stroke_plane_angle_deg.to_radians(),
            right: compile_wing(&spec.right_wing, f),
            left: compile_wing(spec.left_wing_or_right(), f),
            thorax: spec.thorax_pitch.compile(f),
            abdomen: effective_abdomen(&spec).compile(f),
            spec,
        })
    }

    /// The Monarch kinematics the paper's authors fit to trial 196 (their published fits),
    /// from the embedded `data/kinematics/monarch_paper.toml`: Fourier series at the common
    /// `f = 10.2247` Hz, `beta = 25.4292` deg, symmetric wings.
    pub fn monarch_paper() -> Self {
        Self::from_toml_str(MONARCH_PAPER_TOML)
            .expect("the embedded data/kinematics/monarch_paper.toml is valid")
    }

    /// The Monarch kinematics as the paper's authors ran their simulations, from the
    /// embedded `data/kinematics/monarch_paper_asrun.toml`: [`Self::monarch_paper`] with
    /// the hand-tuned thorax pitch `theta_B'(t) = 1.3 theta_B(t) - 0.3 A0 - 3 deg`
    /// (`A0` lowered by 3 deg, `AN` and `BN` multiplied by 1.3).
    pub fn monarch_paper_as_run() -> Self {
        Self::from_toml_str(MONARCH_PAPER_AS_RUN_TOML)
            .expect("the embedded data/kinematics/monarch_paper_asrun.toml is valid")
    }

    /// Parses and validates a kinematics TOML text (format: [`crate::spec`]).
    ///
    /// # Errors
    /// [`KinematicsError::Parse`] for malformed TOML or an unknown, missing or mistyped key
    /// (with line and column), then the errors of [`FlightKinematics::new`].
    pub fn from_toml_str(s: &str) -> Result<Self, KinematicsError> {
        Self::parse(s, "<string>")
    }

    fn parse(s: &str, origin: &str) -> Result<Self, KinematicsError> {
        // Parse into the spec first, so validation errors keep their typed variant.
        let spec: KinematicsSpec = toml::from_str(s).map_err(|e| KinematicsError::Parse {
            origin: origin.to_string(),
            message: crate::file::toml_error_line(s, &e),
        })?;
        Self::new(spec)
    }

    /// Reads, parses and validates a kinematics TOML file (a regular file of at most
    /// [`crate::file::MAX_FILE_BYTES`]).
    ///
    /// # Errors
    /// [`KinematicsError::Io`] if the file cannot be read, is not a regular file or is
    /// larger than the limit; [`KinematicsError::Parse`] with the file as its origin (line
    /// and column, no quoted text); validation errors wrapped in
    /// [`KinematicsError::InFile`].
    ///
    /// ```
    /// use danaus_kinematics::FlightKinematics;
    /// let k = FlightKinematics::load("../../data/kinematics/monarch_paper.toml".as_ref())?;
    /// // The file is the authors' fits the embedded default carries.
    /// assert_eq!(k.frequency(), FlightKinematics::monarch_paper().frequency());
    /// // A missing file is an error naming it.
    /// let e = FlightKinematics::load("no/such/file.toml".as_ref()).unwrap_err();
    /// assert!(e.to_string().contains("no/such/file.toml"));
    /// # Ok::<(), danaus_kinematics::KinematicsError>(())
    /// ```
    pub fn load(path: &Path) -> Result<Self, KinematicsError> {
        let text = crate::file::read_text(path, crate::file::MAX_FILE_BYTES).map_err(|source| {
            KinematicsError::Io {
                path: path.to_path_buf(),
                source,
            }
        })?;
        Self::parse(&text, &path.display().to_string()).map_err(|e| match e {
            e @ KinematicsError::Parse { .. } => e,
            other => KinematicsError::InFile {
                path: path.to_path_buf(),
                source: Box::new(other),
            },
        })
    }

    /// The description as TOML text; [`Self::from_toml_str`] reads it back exactly.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(&self.spec).expect("a validated kinematics spec serialises to TOML")
    }

    /// Writes [`Self::to_toml_string`] to `path` (to a temporary file first, then renamed,
    /// so nothing is half-written).
    ///
    /// # Errors
    /// [`KinematicsError::Io`] naming the file if it cannot be written or renamed (then
    /// `path` is left as it was).
    pub fn save(&self, path: &Path) -> Result<(), KinematicsError> {
        let io = |source| KinematicsError::Io {
            path: path.to_path_buf(),
            source,
        };
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".tmp");
        let tmp = std::path::PathBuf::from(tmp);
        std::fs::write(&tmp, self.to_toml_string()).map_err(io)?;
        std::fs::rename(&tmp, path).map_err(io)
    }

    /// The description this was built from.
    pub fn spec(&self) -> &KinematicsSpec {
        &self.spec
    }

    /// The wingbeat frequency `f` (Hz).
    pub fn frequency(&self) -> f64 {
        self.frequency
    }

    /// The wingbeat period `T = 1/f` (s); every law is `T`-periodic.
    pub fn period(&self) -> f64 {
        1.0 / self.frequency
    }

    /// The stroke-plane angle `beta` (rad) of eqs. (3) and (6).
    pub fn stroke_plane_angle(&self) -> f64 {
        self.beta
    }

    /// Whether the left wing copies the right (no `left_wing` in the spec).
    pub fn is_symmetric(&self) -> bool {
        self.spec.left_wing.is_none()
    }

    fn law(&self, angle: Angle) -> &CompiledLaw {
        match angle {
            Angle::Phi | Angle::RightPhi => &self.right[0],
            Angle::Theta | Angle::RightTheta => &self.right[1],
            Angle::Psi | Angle::RightPsi => &self.right[2],
            Angle::LeftPhi => &self.left[0],
            Angle::LeftTheta => &self.left[1],
            Angle::LeftPsi => &self.left[2],
            Angle::ThoraxPitch => &self.thorax,
            Angle::AbdomenPitch => &self.abdomen,
        }
    }

    /// One angle with its rate and second derivative at time `t` (rad, rad/s, rad/s^2).
    #[inline]
    pub fn angle(&self, angle: Angle, t: f64) -> AngleSample {
        self.law(angle).evaluate(t)
    }

    /// The exact mean of one angle over a wingbeat (rad), see [`AngleLaw::mean_deg`].
    pub fn mean(&self, angle: Angle) -> f64 {
        let law = match angle {
            Angle::Phi | Angle::RightPhi => &self.spec.right_wing.phi,
            Angle::Theta | Angle::RightTheta => &self.spec.right_wing.theta,
            Angle::Psi | Angle::RightPsi => &self.spec.right_wing.psi,
            Angle::LeftPhi => &self.spec.left_wing_or_right().phi,
            Angle::LeftTheta => &self.spec.left_wing_or_right().theta,
            Angle::LeftPsi => &self.spec.left_wing_or_right().psi,
            Angle::ThoraxPitch => &self.spec.thorax_pitch,
            // Every abdomen mode keeps the mean.
            Angle::AbdomenPitch => &self.spec.abdomen_pitch,
        };
        law.mean_deg().to_radians()
    }

    /// The wing Euler angles `(phi, theta, psi)` of one wing at time `t`, with their first
    /// and second time derivatives: `[angles, rates, accelerations]`.
    #[inline]
    pub fn wing_angles(&self, side: WingSide, t: f64) -> [WingAngles; 3] {
        let laws = match side {
            WingSide::Right => &self.right,
            WingSide::Left => &self.left,
        };
        let [p, th, ps] = [
            laws[0].evaluate(t),
            laws[1].evaluate(t),
            laws[2].evaluate(t),
        ];
        [
            WingAngles::new(p.value, th.value, ps.value),
            WingAngles::new(p.rate, th.rate, ps.rate),
            WingAngles::new(p.acceleration, th.acceleration, ps.acceleration),
        ]
    }

    #[inline]
    fn wing(&self, side: WingSide, t: f64) -> AttitudeMotion {
        let [a, r, acc] = self.wing_angles(side, t);
        AttitudeMotion {
            attitude: wing::attitude(side, self.beta, &a),
            angular_velocity: wing::angular_velocity(side, &a, &r),
            angular_acceleration: wing::angular_acceleration(side, &a, &r, &acc),
        }
    }

    /// The right wing relative to the thorax: `Q_R(t)` of eq. (3), `Omega_R` of eq. (5)
    /// and its time derivative. Allocation-free.
    #[inline]
    pub fn right_wing(&self, t: f64) -> AttitudeMotion {
        self.wing(WingSide::Right, t)
    }

    /// The left wing relative to the thorax: `Q_L(t)` of eq. (6), `Omega_L` of eq. (8)
    /// and its time derivative. Allocation-free.
    #[inline]
    pub fn left_wing(&self, t: f64) -> AttitudeMotion {
        self.wing(WingSide::Left, t)
    }

    #[inline]
    fn pitch(law: &CompiledLaw, t: f64) -> AttitudeMotion {
        let a = law.evaluate(t);
        AttitudeMotion {
            attitude: so3::exp_axis(Axis::Y, a.value),
            angular_velocity: Vec3::new(0.0, a.rate, 0.0),
            angular_acceleration: Vec3::new(0.0, a.acceleration, 0.0),
        }
    }

    /// The abdomen relative to the thorax: `Q_A(t) = exp(theta_A(t) e2^)` (eq. 9), with
    /// `Omega_A = theta_A_dot e2`, after the [`AbdomenMode`].
    #[inline]
    pub fn abdomen(&self, t: f64) -> AttitudeMotion {
        Self::pitch(&self.abdomen, t)
    }

    /// The thorax attitude for the prescribed-attitude model (63):
    /// `R(t) = exp(theta_B(t) e2^)` (positive nose-up), `Omega = theta_B_dot e2` (eq. 1).
    #[inline]
    pub fn thorax(&self, t: f64) -> AttitudeMotion {
        Self::pitch(&self.thorax, t)
    }

    /// The abdomen mode in use.
    pub fn abdomen_mode(&self) -> AbdomenMode {
        self.spec.abdomen_mode
    }

    /// The same kinematics with the abdomen `Measured`, `Fixed` at its mean, or in
    /// `Opposite` phase (`2 mean - theta_A`); the paper's abdomen study (Fig. 13).
    /// The measured law is kept, so modes can be switched back and forth.
    pub fn with_abdomen(&self, mode: AbdomenMode) -> Self {
        let mut spec = self.spec.clone();
        spec.abdomen_mode = mode;
        Self::new(spec).expect("changing the abdomen mode keeps a valid spec")
    }

    fn map_law(
        &self,
        angle: Angle,
        map: impl Fn(&AngleLaw) -> AngleLaw,
    ) -> Result<Self, KinematicsError> {
        let mut spec = self.spec.clone();
        let one_wing = matches!(
            angle,
            Angle::RightPhi
                | Angle::RightTheta
                | Angle::RightPsi
                | Angle::LeftPhi
                | Angle::LeftTheta
                | Angle::LeftPsi
        );
        if one_wing && spec.left_wing.is_none() {
            spec.left_wing = Some(spec.right_wing.clone());
        }
        let apply = |law: &mut AngleLaw| *law = map(law);
        match angle {
            Angle::Phi | Angle::Theta | Angle::Psi => {
                let field = |w: &mut crate::WingKinematics| match angle {
                    Angle::Phi => apply(&mut w.phi),
                    Angle::Theta => apply(&mut w.theta),
                    _ => apply(&mut w.psi),
                };
                field(&mut spec.right_wing);
                if let Some(left) = spec.left_wing.as_mut() {
                    field(left);
                }
            }
            Angle::RightPhi => apply(&mut spec.right_wing.phi),
            Angle::RightTheta => apply(&mut spec.right_wing.theta),
            Angle::RightPsi => apply(&mut spec.right_wing.psi),
            Angle::LeftPhi | Angle::LeftTheta | Angle::LeftPsi => {
                let left = spec.left_wing.as_mut().expect("materialised above");
                match angle {
                    Angle::LeftPhi => apply(&mut left.phi),
                    Angle::LeftTheta => apply(&mut left.theta),
                    _ => apply(&mut left.psi),
                }
            }
            Angle::ThoraxPitch => apply(&mut spec.thorax_pitch),
            Angle::AbdomenPitch => apply(&mut spec.abdomen_pitch),
        }
        Self::new(spec)
    }

    /// The same kinematics with the oscillation of `angle` about its mean scaled by
    /// `factor` (`mean + factor (a - mean)`); for parameter sweeps.
    ///
    /// # Errors
    /// [`KinematicsError::NonFinite`] for a non-finite `factor`; the validation errors of
    /// the modified law.
    pub fn scale_amplitude(&self, angle: Angle, factor: f64) -> Result<Self, KinematicsError> {
        check_finite("factor", factor)?;
        self.map_law(angle, |law| law.scaled(factor))
    }

    /// The same kinematics with `angle` shifted by `delta` radians of wingbeat phase,
    /// `a'(t) = a(t + delta / (2 pi f))` (positive leads).
    ///
    /// # Errors
    /// [`KinematicsError::NonFinite`] for a non-finite `delta`; the validation errors of the
    /// modified law.
    pub fn shift_phase(&self, angle: Angle, delta: f64) -> Result<Self, KinematicsError> {
        check_finite("delta", delta)?;
        self.map_law(angle, |law| law.phase_shifted(delta))
    }

    /// The same kinematics with `angle`'s law replaced by `law` (validated).
    ///
    /// # Errors
    /// The errors of [`AngleLaw::validate`], naming the angle's field.
    pub fn with_law(&self, angle: Angle, law: AngleLaw) -> Result<Self, KinematicsError> {
        self.map_law(angle, |_| law.clone())
    }

    /// The same kinematics at another common wingbeat frequency (Hz, > 0).
    ///
    /// # Errors
    /// [`KinematicsError::NonFinite`] or [`KinematicsError::OutOfRange`] unless
    /// `frequency_hz` is finite and positive.
    pub fn with_frequency(&self, frequency_hz: f64) -> Result<Self, KinematicsError> {
        let mut spec = self.spec.clone();
        spec.frequency_hz = frequency_hz;
        Self::new(spec)
    }

    /// The same kinematics with another stroke-plane angle `beta` (rad).
    ///
    /// # Errors
    /// [`KinematicsError::NonFinite`] or [`KinematicsError::OutOfRange`] for a bad `beta`.
    pub fn with_stroke_plane_angle(&self, beta: f64) -> Result<Self, KinematicsError> {
        let mut spec = self.spec.clone();
        spec.stroke_plane_angle_deg = beta.to_degrees();
        Self::new(spec)
    }
}
