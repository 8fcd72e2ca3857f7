//! Serde helpers for the TOML inputs (templates, projects, edit files): fixed-length arrays
//! whose wrong length is reported as such, not as a missing element.

use serde::{Deserialize, Deserializer};

/// Deserializes a fixed-size array that must have exactly `N` items (serde's own array impl
/// would silently drop extra ones from a TOML array).
pub fn exact<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    let v = Vec::<T>::deserialize(d)?;
    let n = v.len();
    v.try_into().map_err(|_| {
        serde::de::Error::invalid_length(n, &format!("an array of exactly {N} items").as_str())
    })
}

/// [`exact`] for an optional array.
pub fn exact_opt<'de, D, T, const N: usize>(d: D) -> Result<Option<[T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    #[derive(Deserialize)]
    #[serde(bound = "T: Deserialize<'de>")]
    struct W<T, const N: usize>(#[serde(deserialize_with = "exact")] [T; N]);
    Ok(Option::<W<T, N>>::deserialize(d)?.map(|w| w.0))
}

/// [`exact`] for every item of a list of arrays.
pub fn exact_vec<'de, D, T, const N: usize>(d: D) -> Result<Vec<[T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    #[derive(Deserialize)]
    #[serde(bound = "T: Deserialize<'de>")]
    struct W<T, const N: usize>(#[serde(deserialize_with = "exact")] [T; N]);
    Ok(Vec::<W<T, N>>::deserialize(d)?
        .into_iter()
        .map(|w| w.0)
        .collect())
}
