//! Numpy output arrays bound once to a native env or batch (`bind`), shared by the single-agent
//! batch (`BatchCore`) and the multi-agent cores (`MultiCore`, `MultiBatchCore`): a step then
//! borrows them, checks nothing but the borrow, and runs with the GIL released.

use colregs_env::batch::{Batch, BatchBuffers, BatchMember, RowEvents};
use colregs_env::multi::MultiEnv;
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
struct StepArrays {
    obs: Py<PyArray2<f32>>,
    rewards: Py<PyArray1<f64>>,
    terminated: Py<PyArray1<bool>>,
    truncated: Py<PyArray1<bool>>,
    terms: Py<PyArray2<f64>>,
}

impl StepArrays {
    /// Runs `f` on the buffers with the GIL released.
    fn with<R: Send>(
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

/// A native env or batch behind bound buffers: its rows, and what happened to each row's ship in
/// the last step.
pub(crate) trait Rows: Send {
    fn rows(&self) -> usize;
    fn events(&self) -> &[RowEvents];
}

impl<E: BatchMember + Sync> Rows for Batch<E> {
    fn rows(&self) -> usize {
        Batch::rows(self)
    }

    fn events(&self) -> &[RowEvents] {
        Batch::events(self)
    }
}

impl Rows for MultiEnv {
    fn rows(&self) -> usize {
        self.n_agents()
    }

    fn events(&self) -> &[RowEvents] {
        MultiEnv::events(self)
    }
}

/// The optional info arrays, bound once and written by every step: `flags` `(3, rows)` bool (each
/// row's collision, goal and grounding of the step) and `columns` `(N_REWARD_TERMS, rows)` float64
/// (the reward terms, one row per term).
struct InfoArrays {
    flags: Py<PyArray2<bool>>,
    columns: Py<PyArray2<f64>>,
}

/// The output arrays of a core, bound once: the step's, and optionally the infos.
pub(crate) struct BoundArrays {
    step: StepArrays,
    infos: Option<InfoArrays>,
}

impl BoundArrays {
    /// Checks the arrays' shapes (`rows` rows) and layout, and keeps them; `flags` and `columns`
    /// both or neither.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        obs: Bound<'_, PyArray2<f32>>,
        rewards: Bound<'_, PyArray1<f64>>,
        terminated: Bound<'_, PyArray1<bool>>,
        truncated: Bound<'_, PyArray1<bool>>,
        terms: Bound<'_, PyArray2<f64>>,
        flags: Option<Bound<'_, PyArray2<bool>>>,
        columns: Option<Bound<'_, PyArray2<f64>>>,
        rows: usize,
        obs_dim: usize,
    ) -> PyResult<BoundArrays> {
        let infos = match (flags, columns) {
            (None, None) => None,
            (Some(flags), Some(columns)) => {
                check_array("flags", &flags, &[3, rows])?;
                check_array("columns", &columns, &[N_TERMS, rows])?;
                Some(InfoArrays {
                    flags: flags.unbind(),
                    columns: columns.unbind(),
                })
            }
            _ => {
                return Err(refused("flags, columns", "one of them", "both or neither"));
            }
        };
        check_array("obs", &obs, &[rows, obs_dim])?;
        check_array("rewards", &rewards, &[rows])?;
        check_array("terminated", &terminated, &[rows])?;
        check_array("truncated", &truncated, &[rows])?;
        check_array("terms", &terms, &[rows, N_TERMS])?;
        let step = StepArrays {
            obs: obs.unbind(),
            rewards: rewards.unbind(),
            terminated: terminated.unbind(),
            truncated: truncated.unbind(),
            terms: terms.unbind(),
        };
        Ok(BoundArrays { step, infos })
    }

    /// Runs `f` (a reset) on `native` and the buffers with the GIL released.
    pub(crate) fn reset<N: Rows>(
        &self,
        py: Python<'_>,
        native: &mut N,
        f: impl FnOnce(&mut N, BatchBuffers) -> colregs_env::Result<()> + Send,
    ) -> PyResult<()> {
        self.step.with(py, move |buf| f(native, buf))
    }

    /// Runs `f` (a step) on `native` and the buffers with the GIL released, then fills the info
    /// arrays when bound; the number of rows whose episode ended in the step.
    pub(crate) fn step<N: Rows>(
        &self,
        py: Python<'_>,
        native: &mut N,
        f: impl FnOnce(&mut N, BatchBuffers) -> colregs_env::Result<()> + Send,
    ) -> PyResult<usize> {
        let mut infos = match &self.infos {
            Some(i) => Some((
                borrow(py, "flags", &i.flags)?,
                borrow(py, "columns", &i.columns)?,
            )),
            None => None,
        };
        let out = match &mut infos {
            Some((f, c)) => Some((lend("flags", f)?, lend("columns", c)?)),
            None => None,
        };
        self.step.with(py, move |mut buf| {
            f(native, buf.reborrow())?;
            if let Some((flags, columns)) = out {
                write_infos(native.events(), buf.terms, flags, columns);
            }
            Ok(buf.ended())
        })
    }
}

/// The bound arrays of a core, or the error of a step or reset before `bind`.
pub(crate) fn bound(b: &Option<BoundArrays>) -> PyResult<&BoundArrays> {
    b.as_ref().ok_or_else(unbound)
}

/// Copies a step's events and reward terms into the info arrays (see [`InfoArrays`]).
fn write_infos(events: &[RowEvents], terms: &[f64], flags: &mut [bool], columns: &mut [f64]) {
    let n = events.len();
    for (i, e) in events.iter().enumerate() {
        flags[i] = e.collision;
        flags[n + i] = e.goal;
        flags[2 * n + i] = e.grounding;
    }
    for (i, row) in terms.chunks_exact(N_TERMS).enumerate() {
        for (j, &v) in row.iter().enumerate() {
            columns[j * n + i] = v;
        }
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
fn unbound() -> PyErr {
    to_py(EnvError::invalid(
        "buffers",
        "not bound",
        "call bind(obs, rewards, terminated, truncated, terms) first",
    ))
}
