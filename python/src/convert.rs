//! The one conversion of documents across the binding: Python dicts and lists to the core's serde
//! types and back (`pythonize`), with no JSON text in between.
//!
//! Input is read in JSON's data model, so that a dict is accepted or refused exactly as the same
//! document in a JSON file (`Scenario::from_file`, `EnvConfig::from_json`): first the Python object
//! becomes a `serde_json::Value` (dicts with str keys; lists, tuples or sets; str, int, finite
//! float, bool, None; anything else, such as a numpy array, is refused naming its path), then the
//! value becomes the core type. Deserialising the core types straight from the Python objects would
//! be laxer than JSON: `pythonize` reads a `bool` field by truthiness (`"no"` would be `True`) and a
//! float field from `True`, but only outside `#[serde(tag = "type")]` enums, so that the same
//! scenario would be accepted by `simulate` and refused inside an env config's `source`.
//!
//! A wrong type, a missing field, an unknown key or a non-finite number raises
//! `colregs_gym.ParseError` through the single mapping point (`errors::to_py`), with the field's
//! path, worded by the core (`colregs_env::error::path_error`, as its JSON parser words it):
//! ``could not parse env config: at `reward.weights.goal`: invalid type: string "x", expected f64``.

use std::fmt;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use pythonize::Depythonizer;
use serde::de::{self, DeserializeOwned, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Number, Value};

use crate::errors;

/// Deserialises `obj` (a dict, list or scalar) into `T`; `what` names the document in the error
/// (`"scenario"`, `"env config"`, ...).
pub fn from_py<T: DeserializeOwned>(what: &str, obj: &Bound<'_, PyAny>) -> PyResult<T> {
    let mut de = Depythonizer::from_object(obj);
    let Json(value) =
        serde_path_to_error::deserialize(&mut de).map_err(|e| parse_error(what, e))?;
    serde_path_to_error::deserialize(value).map_err(|e| parse_error(what, e))
}

/// The core's one wording of a document error, through the single mapping point.
fn parse_error<E: fmt::Display>(what: &str, e: serde_path_to_error::Error<E>) -> PyErr {
    errors::to_py(colregs_env::error::path_error(what, e))
}

/// A JSON value read from Python objects (see the module doc).
struct Json(Value);

impl<'de> Deserialize<'de> for Json {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(JsonVisitor).map(Json)
    }
}

struct JsonVisitor;

impl<'de> Visitor<'de> for JsonVisitor {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value (a dict, list, str, finite number, bool or None)")
    }

    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }

    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Value, E> {
        Number::from_f64(v)
            .map(Value::Number)
            .ok_or_else(|| E::invalid_value(de::Unexpected::Float(v), &"a finite number"))
    }

    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_owned()))
    }

    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }

    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0));
        while let Some(Json(v)) = seq.next_element()? {
            out.push(v);
        }
        Ok(Value::Array(out))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            let Json(v) = map.next_value()?;
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}

/// Like [`from_py`], with `T::default()` for a missing (None) document.
pub fn from_py_or_default<T: DeserializeOwned + Default>(
    what: &str,
    obj: Option<&Bound<'_, PyAny>>,
) -> PyResult<T> {
    match obj {
        None => Ok(T::default()),
        Some(o) => from_py(what, o),
    }
}

/// Serialises `value` into plain Python objects: dicts, lists, str, float, int, bool and None, the
/// objects `json.loads` gives for the core's JSON (fixed-size arrays such as positions are lists,
/// not tuples, so that they compare equal to, and can be edited like, what a user writes).
pub fn to_py<'py, T: Serialize + ?Sized>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let obj = pythonize::pythonize(py, value)?;
    tuples_to_lists(obj)
}

/// `pythonize` writes serde tuples (`[f64; 2]`) as Python tuples; JSON's data model has lists only.
fn tuples_to_lists(obj: Bound<'_, PyAny>) -> PyResult<Bound<'_, PyAny>> {
    if let Ok(d) = obj.cast::<PyDict>() {
        let items: Vec<_> = d.iter().collect();
        for (k, v) in items {
            d.set_item(k, tuples_to_lists(v)?)?;
        }
        Ok(obj)
    } else if let Ok(l) = obj.cast::<PyList>() {
        for i in 0..l.len() {
            l.set_item(i, tuples_to_lists(l.get_item(i)?)?)?;
        }
        Ok(obj)
    } else if let Ok(t) = obj.cast::<PyTuple>() {
        let items = t
            .iter()
            .map(tuples_to_lists)
            .collect::<PyResult<Vec<_>>>()?;
        Ok(PyList::new(obj.py(), items)?.into_any())
    } else {
        Ok(obj)
    }
}
