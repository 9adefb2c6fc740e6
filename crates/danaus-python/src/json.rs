//! The facade's JSON reports (`trim.json`, `closed_loop.json`, `loads.json`) as Python
//! objects: the report is serialised by the facade's own `Serialize` (so the keys are the
//! files' keys, in one place) and turned into dicts, with numeric arrays as numpy arrays.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;

use crate::errors::IntoPyResult;

/// `value` as JSON pretty text with a final newline: the bytes the command line writes.
///
/// # Errors
/// `InvalidInputError` naming `file` when the value has no JSON form.
pub fn pretty(value: &impl serde::Serialize, file: &str) -> PyResult<String> {
    serde_json::to_string_pretty(value)
        .map(|s| s + "\n")
        .map_err(|e| danaus::Error::Invalid(format!("{file}: {e}")))
        .py()
}

/// `value` as a Python dict of its JSON fields (see [`to_py`]).
///
/// # Errors
/// `InvalidInputError` naming `file` when the value has no JSON form.
pub fn to_dict<'py>(
    py: Python<'py>,
    value: &impl serde::Serialize,
    file: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(value)
        .map_err(|e| danaus::Error::Invalid(format!("{file}: {e}")))
        .py()?;
    to_py(py, &v)
}

/// A JSON value as Python: objects are dicts, arrays of numbers float64 numpy arrays,
/// other arrays lists, integers ints, `null` None (serde writes a non-finite number as
/// `null`).
pub fn to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(f)) => f.into_pyobject(py)?.into_any(),
            (None, None) => n.to_string().into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) if !a.is_empty() && a.iter().all(Value::is_number) => {
            let x: Vec<f64> = a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect();
            PyArray1::from_vec(py, x).into_any()
        }
        Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}
