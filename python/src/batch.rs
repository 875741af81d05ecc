//! The methods the core classes share, written once ([`core_class!`]): the dimensions (every
//! core), the agent's spaces (`GymCore`, `MultiCore`: their configs have the agent sections,
//! `colregs_env::agent`), the bound buffers (`BatchCore`, `MultiCore`, `MultiBatchCore`) and the
//! masks of the one core batch (`BatchCore`, `MultiBatchCore`: `colregs_env::batch::Batch`).

/// Writes a core class's one `#[pymethods]` block (PyO3 takes one per class): the shared methods
/// of the parts named, then the class's own methods. The class keeps its native value in `inner`.
///
/// * `dims`: the `obs_dim` and `action_dim` getters;
/// * `spaces`: `config()` (the complete config as a dict), the `action_kind` and `n_discrete`
///   getters, `obs_low()` and `obs_high()`, from `inner.config()`'s agent sections;
/// * `buffers`: `bind(obs, rewards, terminated, truncated, terms, flags=None, columns=None)`, into
///   the class's `buffers: Option<BoundArrays>` (`inner` is a [`crate::buffers::Rows`]);
/// * `masks`: `final_observations()`, `final_mask()`, `reset_mask()`, `collisions()`, `goals()`
///   and `groundings()` of the last batch step.
///
/// `core_class!(PyX: dims buffers; fn own(&self) {...} ...);`
macro_rules! core_class {
    (@munch $ty:ty [$($acc:tt)*] [] $($own:tt)*) => {
        #[pyo3::pymethods]
        impl $ty {
            $($acc)*
            $($own)*
        }
    };
    (@munch $ty:ty [$($acc:tt)*] [dims $($rest:ident)*] $($own:tt)*) => {
        $crate::batch::core_class!(@munch $ty [$($acc)*
            /// Length of an observation row.
            #[getter]
            fn obs_dim(&self) -> usize {
                self.inner.obs_dim()
            }

            /// Length of an action row (2 continuous, 1 discrete).
            #[getter]
            fn action_dim(&self) -> usize {
                self.inner.action_dim()
            }
        ] [$($rest)*] $($own)*);
    };
    (@munch $ty:ty [$($acc:tt)*] [spaces $($rest:ident)*] $($own:tt)*) => {
        $crate::batch::core_class!(@munch $ty [$($acc)*
            /// The complete config (every default filled in) as a dict.
            fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                $crate::convert::to_py(py, self.inner.config())
            }

            /// The action kind: `continuous`, `discrete` or `setpoint`.
            #[getter]
            fn action_kind(&self) -> String {
                use colregs_env::agent::HasAgentSections;
                self.inner.config().agent_sections().action.kind.name().to_owned()
            }

            /// The number of discrete actions, or None for the continuous action space.
            #[getter]
            fn n_discrete(&self) -> Option<usize> {
                use colregs_env::agent::HasAgentSections;
                self.inner.config().agent_sections().action.n_discrete()
            }

            /// Observation lower bounds.
            fn obs_low<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f32>> {
                use colregs_env::agent::HasAgentSections;
                let s = self.inner.config().agent_sections();
                numpy::PyArray1::from_vec(py, colregs_env::agent::obs::low(s.observation))
            }

            /// Observation upper bounds.
            fn obs_high<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f32>> {
                use colregs_env::agent::HasAgentSections;
                let s = self.inner.config().agent_sections();
                numpy::PyArray1::from_vec(py, colregs_env::agent::obs::high(s.observation))
            }
        ] [$($rest)*] $($own)*);
    };
    (@munch $ty:ty [$($acc:tt)*] [buffers $($rest:ident)*] $($own:tt)*) => {
        $crate::batch::core_class!(@munch $ty [$($acc)*
            /// Binds the output arrays, one row per env or agent slot: obs `(rows, obs_dim)`
            /// float32, rewards float64, terminated and truncated bool `(rows,)`, terms
            /// `(rows, N_REWARD_TERMS)` float64; optionally the info arrays `flags` `(3, rows)` bool
            /// (collision, goal, grounding) and `columns` `(N_REWARD_TERMS, rows)` float64 (the
            /// terms again, one row per term), both or neither, written by every step.
            #[pyo3(signature = (
                obs, rewards, terminated, truncated, terms, flags = None, columns = None
            ))]
            #[allow(clippy::too_many_arguments)]
            fn bind(
                &mut self,
                obs: Bound<'_, numpy::PyArray2<f32>>,
                rewards: Bound<'_, numpy::PyArray1<f64>>,
                terminated: Bound<'_, numpy::PyArray1<bool>>,
                truncated: Bound<'_, numpy::PyArray1<bool>>,
                terms: Bound<'_, numpy::PyArray2<f64>>,
                flags: Option<Bound<'_, numpy::PyArray2<bool>>>,
                columns: Option<Bound<'_, numpy::PyArray2<f64>>>,
            ) -> PyResult<()> {
                let rows = $crate::buffers::Rows::rows(&self.inner);
                self.buffers = Some($crate::buffers::BoundArrays::new(
                    obs,
                    rewards,
                    terminated,
                    truncated,
                    terms,
                    flags,
                    columns,
                    rows,
                    self.inner.obs_dim(),
                )?);
                Ok(())
            }
        ] [$($rest)*] $($own)*);
    };
    (@munch $ty:ty [$($acc:tt)*] [masks $($rest:ident)*] $($own:tt)*) => {
        $crate::batch::core_class!(@munch $ty [$($acc)*
            /// SAME_STEP: the final observations of the rows that ended in the last step
            /// (`rows × obs_dim` copy; other rows hold stale data).
            fn final_observations<'py>(
                &self,
                py: Python<'py>,
            ) -> PyResult<Bound<'py, numpy::PyArray2<f32>>> {
                use numpy::PyArrayMethods;
                let shape = [self.inner.rows(), self.inner.obs_dim()];
                numpy::PyArray1::from_slice(py, self.inner.final_observations()).reshape(shape)
            }

            /// Which rows ended in the last step (SAME_STEP).
            fn final_mask<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<bool>> {
                numpy::PyArray1::from_slice(py, self.inner.final_mask())
            }

            /// Which envs (worlds) were reset by the last step.
            fn reset_mask<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<bool>> {
                numpy::PyArray1::from_slice(py, self.inner.reset_mask())
            }

            /// Per row: hull contact with a ship by the last step.
            fn collisions<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<bool>> {
                numpy::PyArray1::from_slice(py, self.inner.collisions())
            }

            /// Per row: the goal reached by the last step.
            fn goals<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<bool>> {
                numpy::PyArray1::from_slice(py, self.inner.goals())
            }

            /// Per row: grounding (hull contact with land) by the last step.
            fn groundings<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<bool>> {
                numpy::PyArray1::from_slice(py, self.inner.groundings())
            }
        ] [$($rest)*] $($own)*);
    };
    ($ty:ty : $($part:ident)* ; $($own:tt)*) => {
        $crate::batch::core_class!(@munch $ty [] [$($part)*] $($own)*);
    };
}
pub(crate) use core_class;
