//! What every fuzz target checks of a document the core accepted: it serialises, and its own JSON
//! parses back to the same value (a parser that accepts a document must accept what it writes).

use std::fmt::Debug;

use serde::Serialize;

/// Panics (a finding for libFuzzer) unless `value` survives `to_string` and `parse` unchanged.
pub fn round_trip<T, E>(value: &T, parse: impl Fn(&str) -> Result<T, E>)
where
    T: Serialize + PartialEq + Debug,
    E: Debug,
{
    let text = serde_json::to_string(value).expect("an accepted document serialises");
    match parse(&text) {
        Ok(again) => assert_eq!(
            &again, value,
            "its own JSON parses to another value: {text}"
        ),
        Err(e) => panic!("its own JSON is refused: {e:?}\n{text}"),
    }
}

/// The UTF-8 text of a fuzz input, or None.
pub fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// The document a fuzz input parses to with `parse`, checked to [`round_trip`]; None when the input
/// is not UTF-8 or `parse` refuses it (with an error: a panic is a finding).
pub fn accepted<T, E>(data: &[u8], parse: impl Fn(&str) -> Result<T, E>) -> Option<T>
where
    T: Serialize + PartialEq + Debug,
    E: Debug,
{
    let value = parse(text(data)?).ok()?;
    round_trip(&value, parse);
    Some(value)
}
