//! The periodic frequency-domain solver (method.md): lower-structure receptances, the Floquet
//! cell equation, moving-point receptances and the multi-wheel harmonic system.
#![allow(non_snake_case)]

mod error;
mod solution;

pub use error::SolveError;
pub use solution::*;
