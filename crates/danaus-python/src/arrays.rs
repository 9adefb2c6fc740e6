//! The array argument type of the numpy-facing functions.

use numpy::{AllowTypeChange, PyArrayLikeDyn};

/// An array argument: anything numpy can turn into float64 (lists, ints, any layout).
pub type Arr<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;
