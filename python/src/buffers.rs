//! Numpy output arrays bound once to a native batch (`bind`), shared by the single-agent batch
//! (`BatchCore`) and the multi-agent cores (`MultiCore`, `MultiBatchCore`): a step then borrows
//! them, checks nothing but the borrow, and runs with the GIL released.

use colregs_env::gym::BatchBuffers;
use colregs_env::reward::N_TERMS;
use colregs_env::EnvError;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::{to_py, IntoPy};

/// An error naming the array `name`: of the wrong shape, not C-contiguous, or borrowed elsewhere.
fn refused(name: &str, got: impl ToString, want: impl Into<String>) -> PyErr {
    to_py(EnvError::invalid(name, got, want))
}

/// Checks a bound array's shape and layout.
pub(crate) fn check_array<T: numpy::Element, D: numpy::ndarray::Dimension>(
    name: &str,
    a: &Bound<'_, numpy::PyArray<T, D>>,
    want: &[usize],
) -> PyResult<()> {
    if a.shape() != want {
        return Err(refused(
            name,
            format!("an array of shape {:?}", a.shape()),
            format!("shape {want:?}"),
        ));
    }
    if !a.is_c_contiguous() {
        return Err(refused(
            name,
            "a non-contiguous array",
            "a C-contiguous numpy array",
        ));
    }
    Ok(())
}

/// The mutable data of a bound array; an error naming it when numpy cannot lend it.
pub(crate) fn lend<'a, T: numpy::Element, D: numpy::ndarray::Dimension>(
    name: &str,
    a: &'a mut numpy::PyReadwriteArray<'_, T, D>,
) -> PyResult<&'a mut [T]> {
    a.as_slice_mut()
        .map_err(|e| refused(name, e, "a C-contiguous numpy array"))
}

/// Borrows a bound array for writing; an error naming it when it is borrowed elsewhere.
pub(crate) fn borrow<'py, T: numpy::Element, D: numpy::ndarray::Dimension>(
    py: Python<'py>,
    name: &str,
    a: &Py<numpy::PyArray<T, D>>,
) -> PyResult<numpy::PyReadwriteArray<'py, T, D>> {
    a.bind(py)
        .try_readwrite()
        .map_err(|e| refused(name, e, "an array not borrowed elsewhere"))
}

/// The five output arrays of a step, bound once: observations `(rows, obs_dim)` float32, rewards
/// float64, terminated and truncated bool `(rows,)`, reward terms `(rows, N_REWARD_TERMS)` float64.
pub(crate) struct StepArrays {
    obs: Py<PyArray2<f32>>,
    rewards: Py<PyArray1<f64>>,
    terminated: Py<PyArray1<bool>>,
    truncated: Py<PyArray1<bool>>,
    terms: Py<PyArray2<f64>>,
}

impl StepArrays {
    /// Checks the arrays' shapes (`rows` rows) and layout, and keeps them.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        obs: Bound<'_, PyArray2<f32>>,
        rewards: Bound<'_, PyArray1<f64>>,
        terminated: Bound<'_, PyArray1<bool>>,
        truncated: Bound<'_, PyArray1<bool>>,
        terms: Bound<'_, PyArray2<f64>>,
        rows: usize,
        obs_dim: usize,
    ) -> PyResult<StepArrays> {
        check_array("obs", &obs, &[rows, obs_dim])?;
        check_array("rewards", &rewards, &[rows])?;
        check_array("terminated", &terminated, &[rows])?;
        check_array("truncated", &truncated, &[rows])?;
        check_array("terms", &terms, &[rows, N_TERMS])?;
        Ok(StepArrays {
            obs: obs.unbind(),
            rewards: rewards.unbind(),
            terminated: terminated.unbind(),
            truncated: truncated.unbind(),
            terms: terms.unbind(),
        })
    }

    /// Runs `f` on the buffers with the GIL released.
    pub(crate) fn with<R: Send>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(BatchBuffers) -> colregs_env::Result<R> + Send,
    ) -> PyResult<R> {
        let mut o = borrow(py, "obs", &self.obs)?;
        let mut r = borrow(py, "rewards", &self.rewards)?;
        let mut te = borrow(py, "terminated", &self.terminated)?;
        let mut tr = borrow(py, "truncated", &self.truncated)?;
        let mut t = borrow(py, "terms", &self.terms)?;
        let b = BatchBuffers {
            obs: lend("obs", &mut o)?,
            rewards: lend("rewards", &mut r)?,
            terminated: lend("terminated", &mut te)?,
            truncated: lend("truncated", &mut tr)?,
            terms: lend("terms", &mut t)?,
        };
        py.detach(move || f(b)).py()
    }
}

/// The values of a C-contiguous action array; an error naming `actions` otherwise.
pub(crate) fn actions<'a, T: numpy::Element>(
    a: &'a numpy::PyReadonlyArray2<'_, T>,
) -> PyResult<&'a [T]> {
    a.as_slice()
        .map_err(|_| refused("actions", "a non-contiguous array", "a C-contiguous array"))
}

/// The error of a step or reset before `bind`.
pub(crate) fn unbound() -> PyErr {
    to_py(EnvError::invalid(
        "buffers",
        "not bound",
        "call bind(obs, rewards, terminated, truncated, terms) first",
    ))
}
