//! Fixed-length arrays of the configuration read exactly: serde's own arrays
//! stop reading after their length and leave the rest of a longer TOML array
//! unread, so `[0.5, 1.0, 2.0]` would be taken as `[0.5, 1.0]` and a fourth
//! `[[vehicle.powertrain.mounts]]` dropped. These read the whole array and
//! refuse any other length, the parser naming the key and its line.

use std::collections::BTreeMap;

use serde::de::Error as _;
use serde::{Deserialize, Deserializer};

/// An array of exactly `N` values.
pub fn array<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    let v: Vec<T> = Vec::deserialize(d)?;
    let n = v.len();
    v.try_into()
        .map_err(|_| D::Error::invalid_length(n, &format!("exactly {N} values").as_str()))
}

/// An `R × C` matrix: exactly `R` rows of exactly `C` values each.
pub fn matrix<'de, D, T, const R: usize, const C: usize>(d: D) -> Result<[[T; C]; R], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    let rows: Vec<Vec<T>> = Vec::deserialize(d)?;
    let n = rows.len();
    let rows: Vec<[T; C]> = rows
        .into_iter()
        .map(|r| {
            let m = r.len();
            r.try_into().map_err(|_| {
                D::Error::invalid_length(m, &format!("rows of exactly {C} values").as_str())
            })
        })
        .collect::<Result<_, _>>()?;
    rows.try_into()
        .map_err(|_| D::Error::invalid_length(n, &format!("exactly {R} rows").as_str()))
}

/// A table of arrays of exactly `N` values each.
pub fn map_of_arrays<'de, D, T, const N: usize>(d: D) -> Result<BTreeMap<String, [T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    let m: BTreeMap<String, Vec<T>> = BTreeMap::deserialize(d)?;
    m.into_iter()
        .map(|(k, v)| {
            let n = v.len();
            let a: [T; N] = v.try_into().map_err(|_| {
                D::Error::custom(format!(
                    "`{k}` has {n} values: give exactly {N} ([lower, upper])"
                ))
            })?;
            Ok((k, a))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    struct T {
        #[serde(deserialize_with = "super::array")]
        a: [f64; 2],
    }

    #[test]
    fn a_longer_or_shorter_array_is_refused_and_the_exact_one_read() {
        let ok: Result<T, _> = toml::from_str("a = [1.0, 2.0]");
        assert_eq!(ok.map(|t| t.a).ok(), Some([1.0, 2.0]));
        for text in ["a = [1.0, 2.0, 3.0]", "a = [1.0]"] {
            let e = toml::from_str::<T>(text).err().map(|e| e.to_string());
            assert!(
                e.as_deref().is_some_and(|e| e.contains("exactly 2 values")),
                "{text}: {e:?}"
            );
        }
    }
}
