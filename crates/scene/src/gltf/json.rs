//! Reading the glTF JSON by hand, each value with its JSON path, so that
//! every error names where in the document it is (`nodes[3].mesh`) and no
//! value of the wrong type or range is ever trusted.

use serde_json::{Map, Value};

use super::error::GltfError;

/// A JSON value and where it is in the document.
#[derive(Clone)]
pub(super) struct At<'a> {
    pub value: &'a Value,
    /// The JSON path, e.g. `accessors[2].count`.
    pub path: String,
}

impl<'a> At<'a> {
    pub fn root(value: &'a Value) -> At<'a> {
        At {
            value,
            path: String::new(),
        }
    }

    fn child(&self, value: &'a Value, key: &str) -> At<'a> {
        let path = if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        };
        At { value, path }
    }

    fn element(&self, value: &'a Value, i: usize) -> At<'a> {
        At {
            value,
            path: format!("{}[{i}]", self.path),
        }
    }

    pub fn err(&self, message: impl Into<String>) -> GltfError {
        let path = if self.path.is_empty() {
            "the document".to_string()
        } else {
            self.path.clone()
        };
        GltfError::At {
            path,
            message: message.into(),
        }
    }

    fn object(&self) -> Result<&'a Map<String, Value>, GltfError> {
        self.value
            .as_object()
            .ok_or_else(|| self.err("expected a JSON object"))
    }

    /// The member `name`, or `None` when absent (or `null`).
    pub fn get(&self, name: &str) -> Result<Option<At<'a>>, GltfError> {
        Ok(self
            .object()?
            .get(name)
            .filter(|v| !v.is_null())
            .map(|value| self.child(value, name)))
    }

    /// The member `name`, which must be there.
    pub fn need(&self, name: &str) -> Result<At<'a>, GltfError> {
        self.get(name)?.ok_or_else(|| {
            self.child(&Value::Null, name)
                .err("missing: expected it to be given")
        })
    }

    /// The elements of an array, each with its path (made as it is met, so
    /// a long array costs nothing until read).
    pub fn items(&self) -> Result<impl Iterator<Item = At<'a>> + '_, GltfError> {
        let items = self
            .value
            .as_array()
            .ok_or_else(|| self.err("expected a JSON array"))?;
        Ok(items
            .iter()
            .enumerate()
            .map(|(i, value)| self.element(value, i)))
    }

    /// Element `i` of an array member such as `nodes`, with its path.
    pub fn index(&self, i: usize) -> Result<At<'a>, GltfError> {
        let items = self
            .value
            .as_array()
            .ok_or_else(|| self.err("expected a JSON array"))?;
        let value = items.get(i).ok_or_else(|| {
            self.err(format!(
                "has {} entries: index {i} is out of range",
                items.len()
            ))
        })?;
        Ok(self.element(value, i))
    }

    pub fn len(&self) -> Result<usize, GltfError> {
        self.value
            .as_array()
            .map(Vec::len)
            .ok_or_else(|| self.err("expected a JSON array"))
    }

    /// A whole number that fits `usize` (indices, counts, offsets).
    pub fn whole(&self) -> Result<usize, GltfError> {
        self.value
            .as_u64()
            .and_then(|n| usize::try_from(n).ok())
            .ok_or_else(|| self.err("expected a whole number of 0 or more"))
    }

    pub fn number(&self) -> Result<f64, GltfError> {
        self.value
            .as_f64()
            .filter(|v| v.is_finite())
            .ok_or_else(|| self.err("expected a finite number"))
    }

    pub fn string(&self) -> Result<&'a str, GltfError> {
        self.value
            .as_str()
            .ok_or_else(|| self.err("expected a string"))
    }

    /// Exactly `N` finite numbers.
    pub fn numbers<const N: usize>(&self) -> Result<[f64; N], GltfError> {
        let mut out = [0.0; N];
        if self.len()? != N {
            return Err(self.err(format!("expected an array of {N} numbers")));
        }
        for (slot, item) in out.iter_mut().zip(self.items()?) {
            *slot = item.number()?;
        }
        Ok(out)
    }

    /// An optional whole-number member.
    pub fn whole_or(&self, name: &str, default: usize) -> Result<usize, GltfError> {
        self.get(name)?.map_or(Ok(default), |v| v.whole())
    }
}
