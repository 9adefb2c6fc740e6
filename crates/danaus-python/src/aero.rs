//! `danaus.aero.QuasiSteady`: the quasi-steady blade-element load of one wing (paper
//! section III, eqs. (18)-(38)) at many states at once, numpy in, numpy out.

use danaus::aero::{AeroOptions, QuasiSteadyModel, ThoraxState, WingLoad, WingState};
use danaus::lie::{Mat3, Vec3, WingSide};
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::AeroError;
use crate::morphology::PyMorphology;

pub use crate::arrays::Arr;

/// One input: its values in logical (C) order and how many states it holds (1 when it is
/// a single vector or matrix broadcast to every state).
struct Input {
    values: Vec<f64>,
    count: usize,
}

/// Reads `array` of shape `(n, *tail)` or `tail` (one state, broadcast).
fn input(name: &str, array: &Arr<'_>, tail: &[usize]) -> PyResult<Input> {
    let shape = array.shape();
    let count = if shape == tail {
        1
    } else if shape.len() == tail.len() + 1 && &shape[1..] == tail {
        shape[0]
    } else {
        return Err(PyValueError::new_err(format!(
            "{name}: shape {shape:?} is neither {tail:?} nor (n, {})",
            tail.iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        )));
    };
    // C-contiguous arrays are copied as one slice; others element by element.
    let values: Vec<f64> = match array.as_slice() {
        Ok(slice) => slice.to_vec(),
        Err(_) => array.as_array().iter().copied().collect(),
    };
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name}: value {} (flat index {k}) is not finite",
            values[k]
        )));
    }
    Ok(Input { values, count })
}

fn optional(
    name: &str,
    array: Option<&Arr<'_>>,
    tail: &[usize],
    default: &[f64],
) -> PyResult<Input> {
    match array {
        Some(a) => input(name, a, tail),
        None => Ok(Input {
            values: default.to_vec(),
            count: 1,
        }),
    }
}

impl Input {
    fn vec3(&self, k: usize) -> Vec3 {
        let o = if self.count == 1 { 0 } else { 3 * k };
        Vec3::new(self.values[o], self.values[o + 1], self.values[o + 2])
    }

    fn mat3(&self, k: usize) -> Mat3 {
        let o = if self.count == 1 { 0 } else { 9 * k };
        Mat3::from_row_slice(&self.values[o..o + 9])
    }
}

const IDENTITY: [f64; 9] = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
const ZERO: [f64; 3] = [0.0; 3];

/// The inputs of one call, read from the arrays (each holds `n` states or one, broadcast).
pub struct States {
    n: usize,
    side: WingSide,
    root: Vec3,
    /// `Q_i`, `Omega_i`, `Omega_i_dot`, `R`, `x_dot`, `Omega`, `x_ddot`, `Omega_dot`.
    inputs: [Input; 8],
    wind: Vec3,
}

impl States {
    /// Number of states.
    pub fn len(&self) -> usize {
        self.n
    }

    /// `true` when there are no states.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The thorax and wing states of state `k`.
    fn state(&self, k: usize) -> (ThoraxState, WingState) {
        let [q, w, w_dot, r, v, o, a, o_dot] = &self.inputs;
        (
            ThoraxState {
                attitude: r.mat3(k),
                velocity: v.vec3(k),
                angular_velocity: o.vec3(k),
                acceleration: a.vec3(k),
                angular_acceleration: o_dot.vec3(k),
            },
            WingState {
                side: self.side,
                root: self.root,
                attitude: q.mat3(k),
                angular_velocity: w.vec3(k),
                angular_acceleration: w_dot.vec3(k),
            },
        )
    }
}

/// The names of the parts of a [`WingLoad`], in the order of [`load_parts`].
pub const PARTS: [&str; 12] = [
    "force",
    "moment",
    "lift",
    "drag",
    "rotational",
    "added_mass",
    "rotational_drag",
    "lift_moment",
    "drag_moment",
    "rotational_moment",
    "added_mass_moment",
    "rotational_drag_moment",
];

/// The parts of `l` in the order of [`PARTS`].
pub fn load_parts(l: &WingLoad) -> [Vec3; 12] {
    [
        l.force,
        l.moment,
        l.lift,
        l.drag,
        l.rotational,
        l.added_mass,
        l.rotational_drag,
        l.lift_moment,
        l.drag_moment,
        l.rotational_moment,
        l.added_mass_moment,
        l.rotational_drag_moment,
    ]
}

/// The quasi-steady aerodynamic model of one wing of an insect (paper section III):
/// lift (23)-(24), drag (25)-(26), their moments, the rotational force (33)-(38),
/// integrated over the span by Gauss-Legendre quadrature, with the options of the
/// morphology's `[aero]` table (default: the paper's).
#[pyclass(name = "QuasiSteady", module = "danaus.aero", frozen)]
pub struct PyQuasiSteady {
    /// The model.
    pub model: QuasiSteadyModel,
    /// The right-wing root `mu_R` (F_B, m); the left one is its mirror.
    pub right_root: Vec3,
}

impl PyQuasiSteady {
    /// Reads and broadcasts the inputs of [`Self::wing_load`].
    #[allow(clippy::too_many_arguments)]
    pub fn states(
        &self,
        side: &str,
        attitude: &Arr<'_>,
        angular_velocity: &Arr<'_>,
        angular_acceleration: Option<&Arr<'_>>,
        thorax_attitude: Option<&Arr<'_>>,
        thorax_velocity: Option<&Arr<'_>>,
        thorax_angular_velocity: Option<&Arr<'_>>,
        thorax_acceleration: Option<&Arr<'_>>,
        thorax_angular_acceleration: Option<&Arr<'_>>,
        wind: Option<&Arr<'_>>,
    ) -> PyResult<States> {
        let side = match side {
            "right" | "R" => WingSide::Right,
            "left" | "L" => WingSide::Left,
            other => {
                return Err(PyValueError::new_err(format!(
                    "side: {other:?} is not \"right\" or \"left\""
                )));
            }
        };
        let q = input("attitude", attitude, &[3, 3])?;
        let w = input("angular_velocity", angular_velocity, &[3])?;
        let w_dot = optional("angular_acceleration", angular_acceleration, &[3], &ZERO)?;
        let r = optional("thorax_attitude", thorax_attitude, &[3, 3], &IDENTITY)?;
        let v = optional("thorax_velocity", thorax_velocity, &[3], &ZERO)?;
        let o = optional(
            "thorax_angular_velocity",
            thorax_angular_velocity,
            &[3],
            &ZERO,
        )?;
        let a = optional("thorax_acceleration", thorax_acceleration, &[3], &ZERO)?;
        let o_dot = optional(
            "thorax_angular_acceleration",
            thorax_angular_acceleration,
            &[3],
            &ZERO,
        )?;
        let wind = optional("wind", wind, &[3], &ZERO)?;
        if wind.count != 1 {
            return Err(PyValueError::new_err("wind: one uniform wind, shape (3,)"));
        }
        let n = [&q, &w, &w_dot, &r, &v, &o, &a, &o_dot]
            .iter()
            .map(|i| i.count)
            .max()
            .unwrap_or(1);
        let inputs = [q, w, w_dot, r, v, o, a, o_dot];
        if let Some(bad) = inputs.iter().find(|i| i.count != 1 && i.count != n) {
            return Err(PyValueError::new_err(format!(
                "the inputs hold {} and {n} states: every array must hold n states or one",
                bad.count
            )));
        }
        let root = match side {
            WingSide::Right => self.right_root,
            WingSide::Left => Vec3::new(self.right_root.x, -self.right_root.y, self.right_root.z),
        };
        Ok(States {
            n,
            side,
            root,
            inputs,
            wind: wind.vec3(0),
        })
    }

    /// The pure-Rust loop: the load at every state, each part of [`PARTS`] into its own
    /// row-major `n x 3` buffer (allocated here, as a caller keeping the results would).
    pub fn evaluate(&self, states: &States) -> Vec<Vec<f64>> {
        let n = states.len();
        let mut parts: Vec<Vec<f64>> = (0..PARTS.len())
            .map(|_| Vec::with_capacity(3 * n))
            .collect();
        for k in 0..n {
            let (thorax, wing) = states.state(k);
            let load = self.model.wing_load(&thorax, &wing, &states.wind);
            for (part, v) in parts.iter_mut().zip(load_parts(&load)) {
                part.extend_from_slice(v.as_slice());
            }
        }
        parts
    }
}

#[pymethods]
impl PyQuasiSteady {
    /// The model of `morphology`'s wing (default: the Monarch) with the options of its
    /// `[aero]` table.
    ///
    /// Raises `AeroError` when the options or the planform are invalid.
    #[new]
    #[pyo3(signature = (morphology = None))]
    fn new(morphology: Option<PyRef<'_, PyMorphology>>) -> PyResult<Self> {
        let insect =
            morphology.map_or_else(danaus::morphology::Insect::monarch, |m| m.insect.clone());
        let options = AeroOptions::for_insect(&insect)
            .map_err(|e| AeroError::new_err(format!("aerodynamics: {e}")))?;
        let model = QuasiSteadyModel::new(insect.wing(), insect.air_density, options)
            .map_err(|e| AeroError::new_err(format!("aerodynamics: {e}")))?;
        Ok(Self {
            model,
            right_root: insect.right_wing_root(),
        })
    }

    /// The aerodynamic load on one wing at `n` states (the GIL is released while it
    /// computes). Each argument is an array for every state, `(n, 3)` / `(n, 3, 3)`, or
    /// one vector `(3,)` / matrix `(3, 3)` for all of them; float64.
    ///
    /// - `side`: `"right"` or `"left"`.
    /// - `attitude`: the wing attitude `Q_i` (F_i -> F_B), eqs. (3), (6).
    /// - `angular_velocity`: `Omega_i` relative to the thorax, in F_i (rad/s).
    /// - `angular_acceleration`: `d/dt Omega_i`, in F_i (rad/s^2); default 0.
    /// - `thorax_attitude`: `R` (F_B -> F_I); default the identity.
    /// - `thorax_velocity`: `x_dot` in F_I (m/s); default 0.
    /// - `thorax_angular_velocity`: `Omega` in F_B (rad/s); default 0.
    /// - `thorax_acceleration`: `x_ddot` in F_I (m/s^2); default 0.
    /// - `thorax_angular_acceleration`: `Omega_dot` in F_B (rad/s^2); default 0.
    /// - `wind`: uniform wind in F_I (m/s), shape `(3,)`; default 0.
    ///
    /// Returns `{part: array (n, 3)}` in the wing frame F_i: `force` (N), `moment` (N m,
    /// about the wing root) and their parts `lift`, `drag`, `rotational`, `added_mass`,
    /// `rotational_drag`, `lift_moment`, ... (disabled parts are zero).
    ///
    /// Raises `ValueError` for a wrong shape, a non-finite value or an unknown side.
    #[pyo3(signature = (
        side, attitude, angular_velocity, angular_acceleration = None, *,
        thorax_attitude = None, thorax_velocity = None, thorax_angular_velocity = None,
        thorax_acceleration = None, thorax_angular_acceleration = None, wind = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn wing_load<'py>(
        &self,
        py: Python<'py>,
        side: &str,
        attitude: Arr<'py>,
        angular_velocity: Arr<'py>,
        angular_acceleration: Option<Arr<'py>>,
        thorax_attitude: Option<Arr<'py>>,
        thorax_velocity: Option<Arr<'py>>,
        thorax_angular_velocity: Option<Arr<'py>>,
        thorax_acceleration: Option<Arr<'py>>,
        thorax_angular_acceleration: Option<Arr<'py>>,
        wind: Option<Arr<'py>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let states = self.states(
            side,
            &attitude,
            &angular_velocity,
            angular_acceleration.as_ref(),
            thorax_attitude.as_ref(),
            thorax_velocity.as_ref(),
            thorax_angular_velocity.as_ref(),
            thorax_acceleration.as_ref(),
            thorax_angular_acceleration.as_ref(),
            wind.as_ref(),
        )?;
        let n = states.len();
        let parts = py.detach(|| self.evaluate(&states));
        let d = PyDict::new(py);
        for (name, part) in PARTS.iter().zip(parts) {
            d.set_item(name, PyArray1::from_vec(py, part).reshape([n, 3])?)?;
        }
        Ok(d)
    }

    /// Number of Gauss-Legendre nodes along the span.
    #[getter]
    fn nodes(&self) -> usize {
        self.model.options().nodes
    }
}
