//! Errors as JavaScript classes, chosen once, here: `TypeError` for an option word or argument of
//! the wrong kind (an unknown history, light, format, distribution), `RangeError` for a value
//! outside what is allowed (a NaN, a step out of range, a length, a seed, a budget), `Error` for
//! the rest (a bad file's text, a bug). The JavaScript facade throws what it gets.

use ptri_complex::OptionError;
use ptri_hull::HullError;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_name = TypeError)]
    type JsTypeError;
    #[wasm_bindgen(constructor, js_class = "TypeError")]
    fn new(message: &str) -> JsTypeError;
}

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_name = RangeError)]
    type JsRangeError;
    #[wasm_bindgen(constructor, js_class = "RangeError")]
    fn new(message: &str) -> JsRangeError;
}

#[wasm_bindgen]
extern "C" {
    /// `Reflect.set`: marks an error object with a field (no js-sys needed for one call).
    #[wasm_bindgen(js_namespace = Reflect, js_name = set)]
    fn reflect_set(target: &JsValue, key: &JsValue, value: &JsValue) -> bool;
}

/// Which JavaScript class an error becomes.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Class {
    /// `TypeError`.
    Type,
    /// `RangeError`.
    Range,
    /// A `RangeError` with `budget: true`: a build stopped by its memory budget (the facade
    /// recognises it by that field, not by its message).
    Budget,
    /// `Error`.
    Error,
}

/// An error on its way to JavaScript: its class and message (plain Rust until it crosses).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Failure {
    /// The class it becomes.
    pub class: Class,
    /// What is wrong.
    pub message: String,
}

impl Failure {
    /// A `TypeError`.
    pub fn ty(message: impl Into<String>) -> Failure {
        Failure { class: Class::Type, message: message.into() }
    }
    /// A `RangeError`.
    pub fn range(message: impl Into<String>) -> Failure {
        Failure { class: Class::Range, message: message.into() }
    }
    /// An `Error`.
    pub fn error(message: impl Into<String>) -> Failure {
        Failure { class: Class::Error, message: message.into() }
    }
    /// A budget stop (`RangeError`, `budget: true`).
    pub fn budget(message: impl Into<String>) -> Failure {
        Failure { class: Class::Budget, message: message.into() }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl From<HullError> for Failure {
    fn from(e: HullError) -> Failure {
        let class = match e {
            HullError::Internal(_)
            | HullError::NotPolytope
            | HullError::File(_)
            | HullError::NoCompact(_)
            | HullError::Cancelled { .. } => Class::Error,
            HullError::OverBudget { .. } => Class::Budget,
            _ => Class::Range,
        };
        Failure { class, message: e.to_string() }
    }
}

impl From<ptri_delaunay::DelaunayError> for Failure {
    fn from(e: ptri_delaunay::DelaunayError) -> Failure {
        use ptri_delaunay::DelaunayError as E;
        let class = match e {
            E::Internal(_) | E::File(_) | E::Cancelled { .. } => Class::Error,
            E::OverBudget { .. } => Class::Budget,
            _ => Class::Range,
        };
        Failure { class, message: e.to_string() }
    }
}

/// A word an option does not take is a `TypeError`, a value out of its range a `RangeError`; the
/// message names the option as the core does (an argument named otherwise in JavaScript is
/// translated where it is read, by [`OptionError::named`]).
impl From<OptionError> for Failure {
    fn from(e: OptionError) -> Failure {
        Failure { class: if e.word { Class::Type } else { Class::Range }, message: e.to_string() }
    }
}

/// The complex's errors (a repeated vertex, an edge in use, a simplex not there) are `Error`s.
impl From<ptri_complex::ComplexError> for Failure {
    fn from(e: ptri_complex::ComplexError) -> Failure {
        Failure::error(e.to_string())
    }
}

/// A distribution name the library does not have is a `TypeError`.
impl From<ptri_hull::dist::UnknownDistribution> for Failure {
    fn from(e: ptri_hull::dist::UnknownDistribution) -> Failure {
        Failure::ty(e.to_string())
    }
}

/// A malformed point file is an `Error` naming the line.
impl From<ptri_hull::input::InputError> for Failure {
    fn from(e: ptri_hull::input::InputError) -> Failure {
        Failure::error(e.to_string())
    }
}

/// A face naming a point past the end is a `RangeError`.
impl From<ptri_hull::export::BadFace> for Failure {
    fn from(e: ptri_hull::export::BadFace) -> Failure {
        Failure::range(e.to_string())
    }
}

impl From<Failure> for JsValue {
    fn from(f: Failure) -> JsValue {
        match f.class {
            Class::Type => JsTypeError::new(&f.message).into(),
            Class::Range => JsRangeError::new(&f.message).into(),
            Class::Budget => {
                let e: JsValue = JsRangeError::new(&f.message).into();
                reflect_set(&e, &JsValue::from_str("budget"), &JsValue::TRUE);
                e
            }
            Class::Error => JsError::new(&f.message).into(),
        }
    }
}

/// A job stopped by its caller (`WasmJob::cancel`) after `count` of `what`: nothing of it is kept.
#[cfg(feature = "threads")]
pub(crate) fn cancelled(count: usize, what: &str) -> Failure {
    Failure::error(format!("ptri: the build was cancelled after {count} {what} (nothing of it is kept)"))
}
