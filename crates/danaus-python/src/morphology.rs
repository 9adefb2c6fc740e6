//! `danaus.Morphology`: the insect (paper section III.A, Table 1): masses, planform,
//! area moments and the mass model the dynamics uses.

use std::path::PathBuf;

use danaus::morphology::Insect;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::IntoPyResult;

/// The insect: thorax, abdomen, wings and air (paper section III.A, Table 1), in SI units.
/// `Morphology.monarch()` is the paper's Monarch; `str(m)` / `m.table()` is the table of
/// `danaus morphology` (the derived parameters beside Table 1).
#[pyclass(name = "Morphology", module = "danaus", frozen, from_py_object)]
#[derive(Debug, Clone)]
pub struct PyMorphology {
    /// The facade's insect.
    pub insect: Insect,
}

fn vec3<'py>(py: Python<'py>, v: &danaus::lie::Vec3) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, &[v.x, v.y, v.z])
}

fn mat3<'py>(py: Python<'py>, m: &danaus::lie::Mat3) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = (0..3)
        .flat_map(|i| (0..3).map(move |j| m[(i, j)]))
        .collect();
    PyArray1::from_vec(py, flat).reshape([3, 3])
}

fn link<'py>(
    py: Python<'py>,
    l: &danaus::morphology::mass::RigidLink,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("mass", l.mass)?;
    d.set_item("joint", vec3(py, &l.joint))?;
    d.set_item("centre_of_mass", vec3(py, &l.centre_of_mass))?;
    d.set_item("inertia", mat3(py, &l.inertia)?)?;
    Ok(d)
}

/// A planform's derived parameters (section V.A, eqs. (10)-(17)) as a dict.
fn parameters_dict<'py>(
    py: Python<'py>,
    p: &danaus::morphology::WingParameters,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("span", p.span)?;
    d.set_item("area", p.area)?;
    d.set_item("aspect_ratio", p.aspect_ratio)?;
    d.set_item("mean_chord", p.mean_chord)?;
    d.set_item("r", PyArray1::from_slice(py, &p.r))?;
    d.set_item("area_moments", PyArray1::from_slice(py, &p.area_moments))?;
    d.set_item("virtual_mass", p.virtual_mass)?;
    d.set_item("r_virtual", PyArray1::from_slice(py, &p.r_virtual))?;
    d.set_item("centre_of_pressure", p.centre_of_pressure)?;
    Ok(d)
}

#[pymethods]
impl PyMorphology {
    /// The paper's Monarch (Table 1, the embedded `monarch.toml`).
    #[staticmethod]
    fn monarch() -> Self {
        Self {
            insect: Insect::monarch(),
        }
    }

    /// Reads a morphology TOML file (danaus-morphology's format).
    ///
    /// Raises `MorphologyError` naming the file (and the key when the content is wrong).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let insect = Insect::load(&path)
            .map_err(|e| danaus::Error::morphology_file(&path, e))
            .py()?;
        Ok(Self { insect })
    }

    /// Parses morphology TOML text.
    ///
    /// Raises `MorphologyError`.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        let insect = Insect::from_toml_str(text)
            .map_err(danaus::Error::Morphology)
            .py()?;
        Ok(Self { insect })
    }

    /// The morphology as TOML text.
    fn to_toml(&self) -> String {
        self.insect.to_toml_string()
    }

    /// Pickles through the TOML text.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let from_toml = py.get_type::<Self>().getattr("from_toml")?;
        let args = (slf.get().insect.to_toml_string(),);
        PyTuple::new(
            py,
            [from_toml.into_any(), args.into_pyobject(py)?.into_any()],
        )
    }

    /// The table of `danaus morphology`: derived parameters beside the paper's Table 1,
    /// then the mass model.
    fn table(&self) -> String {
        danaus::report::morphology_table(&self.insect)
    }

    fn __str__(&self) -> String {
        self.table()
    }

    fn __repr__(&self) -> String {
        format!(
            "Morphology(total_mass={:.6e} kg, span={:.6e} m)",
            self.total_mass(),
            self.insect.wing().span()
        )
    }

    /// Total mass `m = m_B + m_R + m_L + m_A` (kg), eq. (50).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.insect.mass_model().total_mass()
    }

    /// Thorax (with head) mass `m_B` (kg).
    #[getter]
    fn thorax_mass(&self) -> f64 {
        self.insect.thorax_mass()
    }

    /// Mass of one wing (kg).
    #[getter]
    fn wing_mass(&self) -> f64 {
        self.insect.wing_mass()
    }

    /// Abdomen mass `m_A` (kg).
    #[getter]
    fn abdomen_mass(&self) -> f64 {
        self.insect.abdomen_mass()
    }

    /// Air density `rho` (kg/m^3).
    #[getter]
    fn air_density(&self) -> f64 {
        self.insect.air_density
    }

    /// Gravitational acceleration `g` (m/s^2).
    #[getter]
    fn gravity(&self) -> f64 {
        self.insect.gravity
    }

    /// Wing span `l` (m).
    #[getter]
    fn span(&self) -> f64 {
        self.insect.wing().span()
    }

    /// Area `S` of one wing (m^2), eq. (10).
    #[getter]
    fn area(&self) -> f64 {
        self.insect.wing().area()
    }

    /// Right-wing root `mu_R`: thorax mass centre -> joint, in F_B (m), shape `(3,)`.
    #[getter]
    fn right_wing_root<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3(py, &self.insect.right_wing_root())
    }

    /// Abdomen joint `mu_A` in F_B (m), shape `(3,)`.
    #[getter]
    fn abdomen_joint<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3(py, &self.insect.abdomen_joint())
    }

    /// The wing's derived parameters (section V.A, eqs. (10)-(17)): `span` (m), `area`
    /// (m^2), `aspect_ratio`, `mean_chord` (m), `r` (non-dimensional radii of the first
    /// three moments of area), `area_moments` (m^3, m^4, m^5), `virtual_mass`,
    /// `r_virtual`, `centre_of_pressure` (m).
    fn wing_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        parameters_dict(py, &self.insect.wing().parameters())
    }

    /// The insect's name (the file's `name`).
    #[getter]
    fn name(&self) -> String {
        self.insect.name.clone()
    }

    /// The number of mirror pairs of wings (1 for the Monarch; `[wing]` and every
    /// `[[wing_pairs]]` table).
    #[getter]
    fn wing_pair_count(&self) -> usize {
        self.insect.wing_pair_count()
    }

    /// Every mirror pair of wings, the first (`"wing"`, the paper's) first: one dict per
    /// pair, `{"name", "parameters"` (its planform's derived parameters and area moments,
    /// as `wing_parameters()`), `"right", "left"` (`{"mass", "joint" (mu_i, F_B),
    /// "centre_of_mass" (nu_i, F_i), "inertia" (J_i about the hinge, F_i)}`, section V.A,
    /// eqs. (43)-(44) applied to each wing; the left the mirror of the right)`}`.
    fn wing_pairs<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.insect
            .wing_pairs()
            .iter()
            .map(|p| {
                let d = PyDict::new(py);
                d.set_item("name", &p.name)?;
                d.set_item("parameters", parameters_dict(py, &p.planform.parameters())?)?;
                d.set_item("right", link(py, &p.right)?)?;
                d.set_item("left", link(py, &p.left)?)?;
                Ok(d)
            })
            .collect()
    }

    /// The species file's `[aero]` table (its aerodynamic options, which a scenario's
    /// `[dynamics.aero]` overrides key by key), as a dict, or None when it has none.
    ///
    /// Raises `InvalidInputError` when the table has no JSON form.
    #[getter]
    fn aero<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.insect
            .aero_table()
            .map(|t| {
                let v = serde_json::to_value(t)
                    .map_err(|e| danaus::Error::Invalid(format!("[aero]: {e}")))
                    .py()?;
                crate::json::to_py(py, &v)
            })
            .transpose()
    }

    /// The mass model the dynamics uses (eqs. (42)-(44)): `thorax_mass`,
    /// `thorax_inertia` (3x3, kg m^2, about its mass centre in F_B), `gravity`, and
    /// `right_wing`, `left_wing`, `abdomen`, each `{"mass", "joint" (mu_i, F_B),
    /// "centre_of_mass" (nu_i, F_i), "inertia" (J_i about the joint, F_i)}`.
    fn mass_model<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = self.insect.mass_model();
        let d = PyDict::new(py);
        d.set_item("total_mass", m.total_mass())?;
        d.set_item("thorax_mass", m.thorax_mass)?;
        d.set_item("thorax_inertia", mat3(py, &m.thorax_inertia)?)?;
        d.set_item("gravity", m.gravity)?;
        d.set_item("right_wing", link(py, &m.right_wing)?)?;
        d.set_item("left_wing", link(py, &m.left_wing)?)?;
        d.set_item("abdomen", link(py, &m.abdomen)?)?;
        Ok(d)
    }

    /// The chord `c(r)` (m) at span positions `r` (m, from the root), any shape; zero
    /// outside `[0, span]`.
    fn chord<'py>(
        &self,
        py: Python<'py>,
        r: crate::arrays::Arr<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let w = self.insect.wing();
        let out = r.as_array().mapv(|x| w.chord(x));
        Ok(numpy::PyArray::from_owned_array(py, out).into_any())
    }
}
