//! `danaus.mocap.process`: a motion-capture trial (VICON CSV, XLSX or C3D) through the
//! facade's section V.B pipeline, as numpy columns, the stroke plane and the fitted
//! kinematics.

use std::path::PathBuf;

use danaus::mocap::{FrameRange, MocapFit, MocapOptions, fit_trial_with, load_marker_set};
use danaus::mocap_pipeline::ThoraxFrame;
use danaus::mocap_pipeline::fourier::FourierFit;
use danaus::mocap_pipeline::kinematics_fit::FitOrders;
use danaus::mocap_pipeline::pipeline::FrameRecord;
use danaus::morphology::Insect;
use numpy::PyArray1;
use pyo3::exceptions::{PyImportError, PyKeyError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{IntoPyResult, InvalidInputError};
use crate::morphology::PyMorphology;

/// The columns of the per-frame table: the command line's `frames.csv` header (same
/// names, same units: `_m` metres, `_deg` degrees, `_nd` dimensionless, SI otherwise).
pub fn frame_columns() -> Vec<String> {
    danaus::mocap_pipeline::frame_columns()
}

/// The row of one frame, in the order of [`frame_columns`] (the frame number as f64; a
/// force without a mass is NaN, the empty cell of `frames.csv`).
pub fn frame_row(f: &FrameRecord) -> Vec<f64> {
    let mut r = vec![f.frame as f64, f.time, f.x.x, f.x.y, f.x.z];
    for m in [&f.r, &f.q_r, &f.q_l, &f.q_a] {
        for i in 0..3 {
            for j in 0..3 {
                r.push(m[(i, j)]);
            }
        }
    }
    for a in [f.right, f.left, f.mean] {
        r.extend([a.phi.to_degrees(), a.theta.to_degrees(), a.psi.to_degrees()]);
    }
    r.extend([f.theta_b.to_degrees(), f.theta_a.to_degrees()]);
    for v in [&f.velocity, &f.acceleration] {
        r.extend([v.x, v.y, v.z]);
    }
    match f.force {
        Some(force) => r.extend([force.x, force.y, force.z]),
        None => r.extend([f64::NAN; 3]),
    }
    r
}

/// A processed motion-capture trial and the kinematics fitted to it (paper section V.B).
/// The per-frame table has the columns of the command line's `frames.csv`:
/// `result["phi_mean_deg"]`, `result.columns`, `result.to_dict()`, `result.to_pandas()`.
#[pyclass(name = "MocapResult", module = "danaus.mocap", frozen)]
pub struct PyMocapResult {
    fit: MocapFit,
    columns: Vec<String>,
    /// Row-major `frames x columns`.
    table: Vec<f64>,
}

impl PyMocapResult {
    fn column<'py>(&self, py: Python<'py>, j: usize) -> Bound<'py, PyAny> {
        let n = self.columns.len();
        let values = self.table.iter().skip(j).step_by(n).copied();
        if j == 0 {
            PyArray1::from_vec(py, values.map(|v| v as i64).collect()).into_any()
        } else {
            PyArray1::from_vec(py, values.collect()).into_any()
        }
    }
}

fn fourier_dict<'py>(py: Python<'py>, f: &FourierFit) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("frequency_hz", f.series.frequency)?;
    d.set_item("multiple", f.series.multiple)?;
    d.set_item("a0_deg", f.series.a0)?;
    d.set_item("an_deg", PyArray1::from_slice(py, &f.series.an))?;
    d.set_item("bn_deg", PyArray1::from_slice(py, &f.series.bn))?;
    d.set_item("rms_residual_deg", f.rms_residual)?;
    d.set_item("r_squared", f.r_squared)?;
    Ok(d)
}

#[pymethods]
impl PyMocapResult {
    fn __len__(&self) -> usize {
        self.fit.processed.frames.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "MocapResult(source={:?}, frames={}, frequency={:.4} Hz, beta={:.3} deg)",
            self.fit.processed.source,
            self.fit.processed.frames.len(),
            self.fit.fit.frequency,
            self.fit.processed.stroke_plane.beta.to_degrees()
        )
    }

    /// The per-frame column `name` (see `columns`): int64 for `frame_count`, float64 otherwise
    /// (NaN forces when no mass was given). Raises `KeyError` for an unknown name.
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        match self.columns.iter().position(|c| c == name) {
            Some(j) => Ok(self.column(py, j)),
            None => Err(PyKeyError::new_err(format!(
                "{name:?} is not a mocap column (see MocapResult.columns)"
            ))),
        }
    }

    /// The per-frame column names, in the order of `frames.csv`.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.columns.clone()
    }

    /// The per-frame table as `{name: array}`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (j, name) in self.columns.iter().enumerate() {
            d.set_item(name, self.column(py, j))?;
        }
        Ok(d)
    }

    /// The per-frame table as a `pandas.DataFrame` (requires pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|e| {
            PyImportError::new_err(format!("MocapResult.to_pandas needs pandas: {e}"))
        })?;
        pandas.call_method1("DataFrame", (self.to_dict(py)?,))
    }

    /// The trial's source (its path as given).
    #[getter]
    fn source(&self) -> &str {
        &self.fit.processed.source
    }

    /// Sampling rate (Hz).
    #[getter]
    fn rate(&self) -> f64 {
        self.fit.processed.rate
    }

    /// The stroke plane: `beta` (rad, of the yaw-corrected plane, the one simulations
    /// use), `yaw_offset` (rad), `normal` (unit, F_B, before the yaw correction, shape
    /// `(3,)`), `eigenvalues` (of the direction scatter, ascending) and `beta_deg`,
    /// `yaw_offset_deg`.
    #[getter]
    fn stroke_plane<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let sp = &self.fit.processed.stroke_plane;
        let d = PyDict::new(py);
        d.set_item("beta", sp.beta)?;
        d.set_item("beta_deg", sp.beta.to_degrees())?;
        d.set_item("yaw_offset", sp.yaw_offset)?;
        d.set_item("yaw_offset_deg", sp.yaw_offset.to_degrees())?;
        d.set_item(
            "normal",
            PyArray1::from_slice(py, &[sp.normal.x, sp.normal.y, sp.normal.z]),
        )?;
        d.set_item("eigenvalues", PyArray1::from_slice(py, &sp.eigenvalues))?;
        Ok(d)
    }

    /// The common wingbeat frequency `f` of the fit (Hz).
    #[getter]
    fn frequency(&self) -> f64 {
        self.fit.fit.frequency
    }

    /// The Fourier fits (degrees) of `phi`, `theta`, `psi`, `thorax_pitch`,
    /// `abdomen_pitch`: `{name: {"frequency_hz", "multiple", "a0_deg", "an_deg",
    /// "bn_deg", "rms_residual_deg", "r_squared"}}`.
    #[getter]
    fn fit<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let f = &self.fit.fit;
        let d = PyDict::new(py);
        d.set_item("phi", fourier_dict(py, &f.phi)?)?;
        d.set_item("theta", fourier_dict(py, &f.theta)?)?;
        d.set_item("psi", fourier_dict(py, &f.psi)?)?;
        d.set_item("thorax_pitch", fourier_dict(py, &f.thorax_pitch)?)?;
        d.set_item("abdomen_pitch", fourier_dict(py, &f.abdomen_pitch)?)?;
        Ok(d)
    }

    /// The fitted kinematics as TOML text (danaus-kinematics' format, the command line's
    /// `kinematics.toml`; a scenario loads it with `kinematics = { file = .. }`).
    fn kinematics_toml(&self) -> String {
        self.fit.kinematics.to_toml_string()
    }

    /// The per-frame table as the text of the command line's `frames.csv`.
    fn frames_csv(&self) -> String {
        danaus::mocap_pipeline::frames_csv(&self.fit.processed)
    }

    /// Every warning of the reader, the pipeline and the fit.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.fit.warnings().map(str::to_string).collect()
    }

    /// Writes the files of `danaus mocap` into `dir`: `frames.csv`, `kinematics.toml`,
    /// `summary.txt` and, if `figures`, the figures. Returns the paths written.
    ///
    /// Raises `WriteError`.
    #[pyo3(signature = (dir, figures = false))]
    fn write(&self, py: Python<'_>, dir: PathBuf, figures: bool) -> PyResult<Vec<PathBuf>> {
        let mut warnings = Vec::new();
        let written = py
            .detach(|| {
                danaus::output::mocap_run::write_outputs(&dir, &self.fit, figures, &mut |w| {
                    warnings.push(w)
                })
            })
            .py()?;
        crate::warn_all(py, &warnings)?;
        Ok(written)
    }
}

/// Reads a motion-capture trial (VICON CSV, XLSX or C3D: the format is read from the
/// content), runs the section V.B pipeline and fits the kinematics, releasing the GIL.
///
/// - `marker_set`: a marker-set TOML file (default: the Monarch's markers).
/// - `thorax_frame`: `"orthonormal"` (default) or `"authors"` (the paper's construction).
/// - `frames`: `"A..B"`, `"A..=B"` or a `(first, last)` tuple of VICON frame numbers
///   (both included), or None for every frame.
/// - `*_order`, `psi_harmonic`: the Fourier orders (default: the paper's 5, 5, 1, 1, 1
///   and 2).
/// - `morphology`: the insect whose mass gives the measured force (default: the Monarch).
/// - `strict`: every warning becomes a `MocapError`.
///
/// Raises `ReadError`, `MocapError` (naming the file and line or frame),
/// `InvalidInputError` (a frame range outside the trial, an unknown thorax frame).
#[pyfunction]
#[pyo3(signature = (
    path, *, marker_set = None, thorax_frame = "orthonormal", frames = None,
    phi_order = FitOrders::PAPER.phi, theta_order = FitOrders::PAPER.theta,
    psi_order = FitOrders::PAPER.psi, psi_harmonic = FitOrders::PAPER.psi_harmonic,
    thorax_pitch_order = FitOrders::PAPER.thorax_pitch,
    abdomen_pitch_order = FitOrders::PAPER.abdomen_pitch, morphology = None, strict = false
))]
#[allow(clippy::too_many_arguments)]
pub fn process(
    py: Python<'_>,
    path: PathBuf,
    marker_set: Option<PathBuf>,
    thorax_frame: &str,
    frames: Option<&Bound<'_, PyAny>>,
    phi_order: usize,
    theta_order: usize,
    psi_order: usize,
    psi_harmonic: u32,
    thorax_pitch_order: usize,
    abdomen_pitch_order: usize,
    morphology: Option<PyRef<'_, PyMorphology>>,
    strict: bool,
) -> PyResult<PyMocapResult> {
    let thorax_frame: ThoraxFrame = thorax_frame
        .parse()
        .map_err(|e| InvalidInputError::new_err(format!("thorax_frame: {e}")))?;
    let frames = match frames {
        None => None,
        Some(f) if f.is_none() => None,
        Some(f) => Some(frame_range(f)?),
    };
    let marker_set = match marker_set {
        Some(p) => load_marker_set(&p).py()?,
        None => danaus::mocap_pipeline::MarkerSet::monarch(),
    };
    let options = MocapOptions {
        marker_set,
        thorax_frame,
        orders: FitOrders {
            phi: phi_order,
            theta: theta_order,
            psi: psi_order,
            psi_harmonic,
            thorax_pitch: thorax_pitch_order,
            abdomen_pitch: abdomen_pitch_order,
        },
        frames,
        strict,
    };
    let insect = morphology.map_or_else(Insect::monarch, |m| m.insect.clone());
    let fit = py
        .detach(|| fit_trial_with(&path, &insect, &options))
        .py()?;
    let columns = frame_columns();
    let table = fit.processed.frames.iter().flat_map(frame_row).collect();
    Ok(PyMocapResult {
        fit,
        columns,
        table,
    })
}

/// `"A..B"`, `"A..=B"` or `(first, last)`.
fn frame_range(obj: &Bound<'_, PyAny>) -> PyResult<FrameRange> {
    if let Ok(s) = obj.extract::<String>() {
        return s.parse().py();
    }
    match obj.extract::<(i64, i64)>() {
        Ok((first, last)) if last >= first => Ok(FrameRange { first, last }),
        Ok((first, last)) => Err(InvalidInputError::new_err(format!(
            "frames ({first}, {last}): the range is empty"
        ))),
        Err(_) => Err(InvalidInputError::new_err(
            "frames: expected \"A..B\", \"A..=B\" or a (first, last) tuple",
        )),
    }
}

/// Writes the synthetic stand-in for trial 196 (the authors' kinematics through the
/// marker generator, 200 Hz, 0.2 mm noise) as a VICON CSV at `path`, as
/// `danaus synthetic-trial` does; returns the path.
///
/// Raises `WriteError`.
#[pyfunction]
pub fn write_synthetic_trial(path: PathBuf) -> PyResult<PathBuf> {
    danaus::output::mocap_run::write_synthetic_trial(&path).py()
}

/// Reads the trial at `src` (VICON CSV, XLSX or C3D) and writes it to `dst` as
/// `format`: `"csv"` (a VICON Nexus CSV), `"c3d"` (C3D with float coordinates) or
/// `"c3d-integer"` (C3D with 0.01 mm integers, coordinates within +-327 mm). The file is
/// written atomically; returns `dst`.
///
/// Raises `ReadError` / `MocapError` (reading, or a trial the format cannot hold),
/// `InvalidInputError` (an unknown format), `WriteError`.
#[pyfunction]
#[pyo3(signature = (src, dst, format = "c3d"))]
pub fn convert(py: Python<'_>, src: PathBuf, dst: PathBuf, format: &str) -> PyResult<PathBuf> {
    use danaus::mocap_pipeline::c3d::{PointFormat, write_c3d};
    let point_format = match format {
        "csv" => None,
        "c3d" => Some(PointFormat::Float),
        "c3d-integer" => Some(PointFormat::Integer),
        other => {
            return Err(InvalidInputError::new_err(format!(
                "format: {other:?} is not \"csv\", \"c3d\" or \"c3d-integer\""
            )));
        }
    };
    py.detach(|| -> danaus::Result<PathBuf> {
        let trial = danaus::mocap_pipeline::read_trial(&src)?;
        let bytes = match point_format {
            None => danaus::mocap_pipeline::write_vicon_csv(&trial).into_bytes(),
            Some(f) => write_c3d(&trial, f)?,
        };
        danaus::output::write_bytes_atomic(&dst, &bytes)?;
        Ok(dst.clone())
    })
    .py()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table's columns are those of `frames.csv`, in its order.
    #[test]
    fn columns_match_the_frames_csv_header() {
        let trial = danaus::mocap_pipeline::synthetic::generate_trial(
            &danaus::mocap_pipeline::synthetic::SyntheticSpec::monarch(),
        )
        .unwrap();
        let processed = danaus::mocap_pipeline::pipeline::process_trial(
            &trial,
            &danaus::mocap_pipeline::MarkerSet::monarch(),
            &Default::default(),
        )
        .unwrap();
        let csv = danaus::mocap_pipeline::frames_csv(&processed);
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        assert_eq!(header, frame_columns());
        assert_eq!(frame_row(&processed.frames[0]).len(), header.len());
    }
}
