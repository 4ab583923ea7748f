//! Small serde helpers for scenario fields: a gain given as a scalar or as a per-joint list.

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};

/// A scalar applied to every entry, or one value per entry.
#[derive(Clone, Debug, PartialEq)]
pub enum ScalarOrList {
    /// The same value for every joint (or axis).
    Scalar(f64),
    /// One value per joint (or axis).
    List(Vec<f64>),
}

impl ScalarOrList {
    /// Expands to `n` values, or says what was expected.
    pub fn expand(&self, n: usize) -> Result<Vec<f64>, String> {
        match self {
            ScalarOrList::Scalar(x) => Ok(vec![*x; n]),
            ScalarOrList::List(v) if v.len() == n => Ok(v.clone()),
            ScalarOrList::List(v) => Err(format!(
                "expected a number or a list of {n} numbers, found a list of {}",
                v.len()
            )),
        }
    }
}

impl Serialize for ScalarOrList {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            ScalarOrList::Scalar(x) => s.serialize_f64(*x),
            ScalarOrList::List(v) => v.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for ScalarOrList {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ScalarOrList;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number or a list of numbers")
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> Result<Self::Value, E> {
                Ok(ScalarOrList::Scalar(x))
            }
            fn visit_i64<E: de::Error>(self, x: i64) -> Result<Self::Value, E> {
                Ok(ScalarOrList::Scalar(x as f64))
            }
            fn visit_u64<E: de::Error>(self, x: u64) -> Result<Self::Value, E> {
                Ok(ScalarOrList::Scalar(x as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    v.push(x);
                }
                Ok(ScalarOrList::List(v))
            }
        }
        d.deserialize_any(V)
    }
}
