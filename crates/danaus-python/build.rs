//! Lets `cargo test -p danaus-python` run without `LD_LIBRARY_PATH`: the test binary links
//! libpython (pyo3's `extension-module` is off outside maturin), so it gets an rpath to
//! the directory of the interpreter's shared library.
fn main() {
    pyo3_build_config::add_libpython_rpath_link_args();
}
