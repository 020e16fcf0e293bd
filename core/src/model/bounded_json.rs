//! The model file's free-form `meta` object, read with a cap on the number of JSON values it
//! holds: a parsed `serde_json::Value` takes some 16–32 bytes per number, so a 64 MB array of
//! small numbers would take over 1 GB of memory for metadata nobody reads.

use std::fmt;

use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};

/// Most JSON values (numbers, strings, arrays, objects, …) `meta` may hold.
pub const MAX_META_VALUES: usize = 65_536;

/// Deserialises a `Value` of at most [`MAX_META_VALUES`] values (for `#[serde(deserialize_with)]`).
pub fn bounded_value<'de, D: Deserializer<'de>>(d: D) -> Result<Value, D::Error> {
    let mut left = MAX_META_VALUES;
    Bounded { left: &mut left }.deserialize(d)
}

struct Bounded<'a> {
    left: &'a mut usize,
}

impl Bounded<'_> {
    fn take<E: de::Error>(&mut self) -> Result<(), E> {
        if *self.left == 0 {
            return Err(E::custom(format!(
                "holds more than {MAX_META_VALUES} JSON values, the limit for `meta`"
            )));
        }
        *self.left -= 1;
        Ok(())
    }
}

impl<'de> DeserializeSeed<'de> for Bounded<'_> {
    type Value = Value;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Bounded<'_> {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any JSON value")
    }

    fn visit_bool<E: de::Error>(mut self, v: bool) -> Result<Value, E> {
        self.take()?;
        Ok(Value::Bool(v))
    }

    fn visit_i64<E: de::Error>(mut self, v: i64) -> Result<Value, E> {
        self.take()?;
        Ok(Value::from(v))
    }

    fn visit_u64<E: de::Error>(mut self, v: u64) -> Result<Value, E> {
        self.take()?;
        Ok(Value::from(v))
    }

    fn visit_f64<E: de::Error>(mut self, v: f64) -> Result<Value, E> {
        self.take()?;
        Ok(Value::from(v))
    }

    fn visit_str<E: de::Error>(mut self, v: &str) -> Result<Value, E> {
        self.take()?;
        Ok(Value::String(v.to_string()))
    }

    fn visit_string<E: de::Error>(mut self, v: String) -> Result<Value, E> {
        self.take()?;
        Ok(Value::String(v))
    }

    fn visit_unit<E: de::Error>(mut self) -> Result<Value, E> {
        self.take()?;
        Ok(Value::Null)
    }

    fn visit_none<E: de::Error>(self) -> Result<Value, E> {
        self.visit_unit()
    }

    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }

    fn visit_seq<A: SeqAccess<'de>>(mut self, mut seq: A) -> Result<Value, A::Error> {
        self.take()?;
        let mut items = Vec::new();
        while let Some(v) = seq.next_element_seed(Bounded {
            left: &mut *self.left,
        })? {
            items.push(v);
        }
        Ok(Value::Array(items))
    }

    fn visit_map<A: MapAccess<'de>>(mut self, mut map: A) -> Result<Value, A::Error> {
        self.take()?;
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            self.take()?;
            let v = map.next_value_seed(Bounded {
                left: &mut *self.left,
            })?;
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize)]
    struct Holder {
        #[serde(deserialize_with = "bounded_value")]
        meta: Value,
    }

    #[test]
    fn small_values_round_trip_and_large_ones_are_refused() {
        let text = r#"{"meta": {"tool": "eqln", "list": [1, 2.5, -3, true, null, "x"]}}"#;
        let h: Holder = serde_json::from_str(text).unwrap();
        let want: Value = serde_json::from_str(&text[9..text.len() - 1]).unwrap();
        assert_eq!(h.meta, want);
        let big = format!("{{\"meta\": [{}0]}}", "0,".repeat(MAX_META_VALUES));
        let e = serde_json::from_str::<Holder>(&big)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("limit for `meta`"), "{e}");
    }
}
