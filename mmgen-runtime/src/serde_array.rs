//! `[f64; K]` for any `K` as a sequence of exactly K numbers; serde's own array impls stop at
//! 32 and need a concrete length. Used through `#[serde(with = "crate::serde_array")]`.

use core::fmt;
use core::marker::PhantomData;

use serde::de::{Error, SeqAccess, Visitor};
use serde::ser::SerializeTuple;
use serde::{Deserializer, Serializer};

/// Writes the array as a sequence.
pub(crate) fn serialize<S: Serializer, const K: usize>(
    value: &[f64; K],
    serializer: S,
) -> Result<S::Ok, S::Error> {
    let mut tuple = serializer.serialize_tuple(K)?;
    for x in value {
        tuple.serialize_element(x)?;
    }
    tuple.end()
}

struct ArrayVisitor<const K: usize>(PhantomData<[f64; K]>);

impl<'de, const K: usize> Visitor<'de> for ArrayVisitor<K> {
    type Value = [f64; K];

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a list of {K} numbers")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut out = [0.0; K];
        for (i, o) in out.iter_mut().enumerate() {
            *o = seq
                .next_element()?
                .ok_or_else(|| A::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<f64>()?.is_some() {
            return Err(A::Error::invalid_length(K + 1, &self));
        }
        Ok(out)
    }
}

/// Reads a sequence of exactly `K` numbers.
pub(crate) fn deserialize<'de, D: Deserializer<'de>, const K: usize>(
    deserializer: D,
) -> Result<[f64; K], D::Error> {
    deserializer.deserialize_tuple(K, ArrayVisitor::<K>(PhantomData))
}
